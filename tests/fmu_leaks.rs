//! 1000 instantiate / initialize / step / get-state / free cycles of each FMU leak no memory
//! (valgrind's memcheck: no bytes definitely or indirectly lost, no invalid accesses).

mod common;

use std::path::Path;
use std::process::Command;

#[test]
fn a_thousand_instances_leak_nothing() {
    let valgrind = Command::new("valgrind").arg("--version").output();
    assert!(
        valgrind.is_ok_and(|o| o.status.success()),
        "valgrind is needed for the leak check (apt-get install valgrind)"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let libraries = vbi::package::fmu_libraries().expect("FMU libraries");
    let scenario = root.join("scenarios/thesis-k2-two-25m.toml");
    for (identifier, library) in libraries {
        let out = Command::new("valgrind")
            .args(["--leak-check=full", "--errors-for-leak-kinds=definite,indirect", "--error-exitcode=3", "--quiet"])
            .arg(common::example("instantiate_cycles"))
            .args([library.to_str().unwrap(), scenario.to_str().unwrap(), "1000"])
            .output()
            .expect("valgrind runs");
        let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        assert!(out.status.success() && text.contains("1000 cycles done"), "{identifier}: valgrind reports\n{text}");
    }
}
