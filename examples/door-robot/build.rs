//! Writes the door system as an UPPAAL model into `OUT_DIR/door.xml`.
//!
//! A build script cannot use the crate's own items, so it compiles the file
//! that defines the system as a module of its own.

#[path = "src/system.rs"]
#[allow(dead_code)]
mod system;

fn main() {
    println!("cargo:rerun-if-changed=src/system.rs");
    let door = system::door_crossing();
    if let Err(e) = plp::build::write_uppaal(door, system::QUERIES, "door.xml") {
        panic!("{e}");
    }
}
