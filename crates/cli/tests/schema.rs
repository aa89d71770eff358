//! `poise schema` prints every schema poise writes or reads: the JSON Schemas and the
//! `ros2msg` texts of the CDR messages (verdicts are CDR by default).

mod common;

use common::*;

#[test]
fn schema_lists_json_and_ros2msg_schemas() {
    let o = run(&["schema"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).expect("utf-8");
    for name in [
        "poise.MarkerFrame",
        "poise.BodyState",
        "poise.Verdict",
        "poise/msg/Verdict",
        "poise/msg/BodyState",
        "sensor_msgs/msg/JointState",
        "geometry_msgs/msg/PointStamped",
        "foxglove_msgs/msg/SceneUpdate",
        "foxglove.SceneUpdate",
    ] {
        assert!(out.contains(&format!("# {name}\n")), "{name} missing");
    }
}

#[test]
fn schema_prints_the_cdr_verdict_message_definition() {
    let o = run(&["schema", "poise/msg/Verdict"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    // A ros2msg definition: `type name` lines; the verdict's class and margins are there.
    assert!(text.contains("string class"), "{text}");
    assert!(text.contains("float64 xcom_margin"), "{text}");
}

#[test]
fn unknown_schema_names_the_known_ones() {
    let o = run(&["schema", "nope"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("no schema `nope`") && e.contains("poise/msg/Verdict"),
        "{e}"
    );
}
