//! The exported file passes the exporter's own structure checks.

#[test]
fn exported_file_is_well_formed() {
    let ds = plp::uppaal::check_document(door_robot::UPPAAL_XML);
    assert!(!ds.has_errors(), "{ds}");
    assert!(door_robot::UPPAAL_XML.contains("move_to"));
    assert!(door_robot::UPPAAL_XML.contains("<queries>"));
}

#[test]
fn components_keep_their_code() {
    assert_eq!(door_robot::system::move_to(2), 2);
    assert!(door_robot::system::is_door_open::look());
    assert_eq!(door_robot::system::move_to::plp().name, "move_to");
}

#[test]
fn the_build_script_writes_the_system_document_for_the_command_line() {
    // `plp verify <this path> --query …` takes the same system.
    let path = env!("PLP_SYSTEM_DOOR_CROSSING");
    let read = plp::system_file::read(path).expect("a system document");
    assert_eq!(read, door_robot::system::door_crossing());
    assert!(env!("PLP_UPPAAL_DOOR_CROSSING").ends_with("door.xml"));
}
