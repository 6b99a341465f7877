//! System documents: written, read back equal, and every malformed document
//! a coded diagnostic (never a panic).

use plp::Code;

fn first_code(text: &str) -> (Code, String) {
    let err = plp::system_file::from_str(text, "s.plp.json").expect_err("rejected");
    let d = err.iter().next().expect("a diagnostic").clone();
    (d.code, d.to_string())
}

#[test]
fn every_built_in_system_round_trips() {
    for system in [
        plp::reference::door_crossing().expect("builds"),
        plp::reference::fetch().expect("builds"),
        plp::reference::benchmarks::tree(3).expect("builds"),
    ] {
        let path =
            std::env::temp_dir().join(format!("{}-{}.plp.json", system.name, std::process::id()));
        plp::system_file::write(&system, &path).expect("written");
        let back = plp::system_file::read(&path).expect("read");
        assert_eq!(back, system);
        let _ = std::fs::remove_file(&path);
    }
}

#[test]
fn malformed_documents_are_coded() {
    let (code, text) = first_code("not json");
    assert_eq!(code, Code::SystemDocument);
    assert!(
        text.contains("not a JSON object") && text.contains("s.plp.json:1:"),
        "{text}"
    );
    let (code, text) = first_code(r#"{"format": "uppaal", "version": 1}"#);
    assert_eq!(code, Code::SystemDocument);
    assert!(text.contains(r#"its `format` is "uppaal""#), "{text}");
    let (code, text) = first_code(r#"{"format": "plp-system", "version": 2, "system": {}}"#);
    assert_eq!(code, Code::SystemDocument);
    assert!(text.contains("version 2"), "{text}");
    let (code, text) = first_code(
        r#"{"format": "plp-system", "version": 1, "system": {"name": "door", "plps": [{"name": 3}]}}"#,
    );
    assert_eq!(code, Code::SystemDocument);
    assert!(text.contains("expected a string"), "{text}");
    // Well-formed but invalid: validation's own code.
    let door = plp::reference::door_crossing().expect("builds");
    let text = plp::system_file::to_string(&door).replace("\"open_door\"", "\"open door\"");
    let (code, _) = first_code(&text);
    assert_ne!(code, Code::SystemDocument);
}
