//! The shipped example runs with README's first command.

mod common;

use common::*;

#[test]
fn readme_first_command_works_on_the_shipped_example() {
    // README: `cargo run --release -p poise-cli -- assess examples/treadmill_events.mcap`
    let o = poise()
        .current_dir(repo())
        .args(["assess", "examples/treadmill_events.mcap"])
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("samples                 1206   verdicts      1206"),
        "{err}"
    );
    assert!(err.contains("gait events (in file)"), "{err}");
    // Provenance and licence ship with it.
    assert!(
        repo()
            .join("examples/treadmill_events.LICENSE_MIT.txt")
            .is_file()
    );
    let readme =
        std::fs::read_to_string(repo().join("examples/README.md")).expect("examples/README.md");
    assert!(readme.contains("DART-Lab-LLUI/python-gaitalytics") && readme.contains("MIT"));
}
