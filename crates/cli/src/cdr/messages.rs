//! The ROS 2 messages poise reads: `geometry_msgs/msg/PointStamped`,
//! `sensor_msgs/msg/JointState` and `poise/msg/BodyState`.

use super::{CdrError, CdrReader, CdrWriter};
use crate::schema::{BodyState, FootState, Time, Vec3};

/// A decoded `geometry_msgs/msg/PointStamped`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointStamped<'a> {
    /// `header.stamp`, ns.
    pub stamp_ns: u64,
    /// `header.frame_id`.
    pub frame_id: &'a str,
    /// `point`, m.
    pub point: [f64; 3],
}

/// Decodes a `geometry_msgs/msg/PointStamped`.
///
/// # Errors
/// Any [`CdrError`] when the bytes are not such a message.
pub fn decode_point_stamped(msg: &[u8]) -> Result<PointStamped<'_>, CdrError> {
    let mut r = CdrReader::new(msg)?;
    let stamp_ns = r.stamp()?;
    let frame_id = r.string("header.frame_id")?;
    let point = r.vec3("point")?;
    Ok(PointStamped {
        stamp_ns,
        frame_id,
        point,
    })
}

/// A decoded `sensor_msgs/msg/JointState` (names borrowed).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct JointState<'a> {
    /// `header.stamp`, ns.
    pub stamp_ns: u64,
    /// Joint names.
    pub name: Vec<&'a str>,
    /// Joint positions, rad (or m for prismatic joints).
    pub position: Vec<f64>,
    /// Joint velocities, rad/s.
    pub velocity: Vec<f64>,
    /// Joint efforts, N·m.
    pub effort: Vec<f64>,
}

/// Decodes a `sensor_msgs/msg/JointState`, reusing `out`'s vectors.
///
/// # Errors
/// Any [`CdrError`] when the bytes are not such a message.
pub fn decode_joint_state<'a>(msg: &'a [u8], out: &mut JointState<'a>) -> Result<(), CdrError> {
    let mut r = CdrReader::new(msg)?;
    out.stamp_ns = r.stamp()?;
    let _frame = r.string("header.frame_id")?;
    out.name.clear();
    let n = r.seq_len("name", 4)?;
    for _ in 0..n {
        out.name.push(r.string("name")?);
    }
    for (field, v) in [
        ("position", &mut out.position),
        ("velocity", &mut out.velocity),
        ("effort", &mut out.effort),
    ] {
        v.clear();
        let n = r.seq_len(field, 8)?;
        for _ in 0..n {
            v.push(r.f64(field)?);
        }
    }
    Ok(())
}

/// Encodes a `sensor_msgs/msg/JointState` (little-endian CDR) into `w`; `velocity` and
/// `effort` may be empty (ROS 2: "empty when not known").
pub fn encode_joint_state(
    w: &mut CdrWriter,
    stamp_ns: u64,
    frame_id: &str,
    name: &[&str],
    position: &[f64],
    velocity: &[f64],
    effort: &[f64],
) {
    let len = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
    w.start().header(stamp_ns, frame_id).u32(len(name.len()));
    for n in name {
        w.string(n);
    }
    for seq in [position, velocity, effort] {
        w.u32(len(seq.len()));
        for v in seq {
            w.f64(*v);
        }
    }
}

/// Decodes a `poise/msg/BodyState` (see [`crate::schema::ROS_BODY_STATE_MSG`]).
/// A non-finite component is kept as it is: the assessor reports it as invalid input.
///
/// # Errors
/// Any [`CdrError`] when the bytes are not such a message.
pub fn decode_body_state(msg: &[u8]) -> Result<BodyState, CdrError> {
    let mut r = CdrReader::new(msg)?;
    let stamp = r.stamp()?;
    r.skip_string("header.frame_id")?;
    let v = |a: [f64; 3]| Some(Vec3::new(a[0], a[1], a[2]));
    let com = v(r.vec3("com")?);
    let com_velocity = v(r.vec3("com_velocity")?);
    let left_cop = v(r.vec3("left_cop")?);
    let right_cop = v(r.vec3("right_cop")?);
    let left_contact = r.bool("left_contact")?;
    let right_contact = r.bool("right_contact")?;
    Ok(BodyState {
        timestamp: Time::from_nanos(stamp),
        frame_id: String::new(),
        com,
        com_velocity,
        left: FootState {
            cop: left_cop,
            contact: left_contact,
        },
        right: FootState {
            cop: right_cop,
            contact: right_contact,
        },
    })
}
