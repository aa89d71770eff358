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
    match body_state_fixed(msg) {
        Some(b) => Ok(b),
        None => body_state_fields(msg),
    }
}

/// Bytes of a `poise/msg/BodyState` after the aligned `frame_id`: 12 `float64`, 2 `bool`.
const BODY_TAIL: usize = 12 * 8 + 2;

/// The hot path of [`decode_body_state`]: a little-endian message whose `frame_id` is
/// NUL-terminated ASCII and whose fields are all there is read at fixed offsets, in one
/// bounds check. Anything else (`None`) goes field by field, which gives the same value
/// or says exactly what is wrong.
fn body_state_fixed(msg: &[u8]) -> Option<BodyState> {
    // Encapsulation 00 01 (CDR, little-endian), 2 option bytes; the body starts at 4.
    let (&[0, 1, _, _, s0, s1, s2, s3, n0, n1, n2, n3, l0, l1, l2, l3], _) =
        msg.split_first_chunk::<16>()?
    else {
        return None;
    };
    let len = usize::try_from(u32::from_le_bytes([l0, l1, l2, l3])).ok()?;
    // frame_id: body bytes 12 .. 12 + len, its last byte the NUL.
    let (&0, text) = msg.get(16..16 + len)?.split_last()? else {
        return None;
    };
    if !text.is_ascii() {
        return None;
    }
    let at = 4 + (12 + len).next_multiple_of(8);
    let tail: &[u8; BODY_TAIL] = msg.get(at..at + BODY_TAIL)?.try_into().ok()?;
    let f = |i: usize| {
        let mut x = [0u8; 8];
        x.copy_from_slice(tail.get(i * 8..i * 8 + 8).unwrap_or(&[0; 8]));
        f64::from_le_bytes(x)
    };
    let v = |i: usize| Some(Vec3::new(f(i), f(i + 1), f(i + 2)));
    let sec = i32::from_le_bytes([s0, s1, s2, s3]);
    let nsec = u32::from_le_bytes([n0, n1, n2, n3]);
    let stamp = u64::try_from(sec).unwrap_or(0) * 1_000_000_000 + u64::from(nsec);
    Some(BodyState {
        timestamp: Time::from_nanos(stamp),
        frame_id: String::new(),
        com: v(0),
        com_velocity: v(3),
        left: FootState {
            cop: v(6),
            contact: tail[96] != 0,
        },
        right: FootState {
            cop: v(9),
            contact: tail[97] != 0,
        },
    })
}

/// [`decode_body_state`] field by field, with the reader's checks and errors.
fn body_state_fields(msg: &[u8]) -> Result<BodyState, CdrError> {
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

#[cfg(test)]
mod tests {
    use super::{body_state_fields, body_state_fixed, decode_body_state};
    use crate::cdr::CdrWriter;

    /// A `poise/msg/BodyState` with `frame_id` and distinct values in every field.
    fn message(frame_id: &str, i: u32) -> Vec<u8> {
        let x = |k: u32| f64::from(i * 16 + k) * 0.1 - 3.3;
        let mut w = CdrWriter::default();
        w.start()
            .header(u64::from(i) * 1_000_000_007, frame_id)
            .vec3([x(0), x(1), x(2)])
            .vec3([x(3), f64::NAN, -0.0])
            .vec3([x(6), x(7), f64::INFINITY])
            .vec3([x(9), x(10), x(11)])
            .bool(i.is_multiple_of(2))
            .bool(i.is_multiple_of(3));
        w.bytes().to_vec()
    }

    fn same(a: &super::BodyState, b: &super::BodyState) -> bool {
        // Bit for bit (NaN included): compare the Debug text of the bits.
        let bits = |s: &super::BodyState| {
            let v = |p: Option<crate::schema::Vec3>| p.map(|p| [p.x, p.y, p.z].map(f64::to_bits));
            (
                s.timestamp.to_nanos(),
                s.frame_id.clone(),
                v(s.com),
                v(s.com_velocity),
                v(s.left.cop),
                v(s.right.cop),
                s.left.contact,
                s.right.contact,
            )
        };
        bits(a) == bits(b)
    }

    /// The fixed-offset path reads what the field-by-field path reads wherever it answers,
    /// and answers for every whole little-endian message with an ASCII `frame_id`; every
    /// cut, byte flip and the big-endian form give the field path's result.
    #[test]
    fn fixed_offsets_read_what_the_fields_read() {
        for (i, frame_id) in ["", "w", "world", "base_link", "odom_1234567", "é"]
            .into_iter()
            .enumerate()
        {
            let msg = message(frame_id, i as u32 + 1);
            let slow = body_state_fields(&msg).expect("decodes");
            match body_state_fixed(&msg) {
                Some(fast) => assert!(same(&fast, &slow), "{frame_id}"),
                None => assert!(!frame_id.is_ascii(), "{frame_id}: fixed path declined"),
            }
            for cut in 0..msg.len() {
                let short = &msg[..cut];
                if let Some(fast) = body_state_fixed(short) {
                    assert!(same(&fast, &body_state_fields(short).expect("whole")));
                }
                assert_eq!(
                    decode_body_state(short).err(),
                    body_state_fields(short).err()
                );
            }
            for at in 0..msg.len() {
                for flip in [0x01u8, 0x80, 0xff] {
                    let mut bad = msg.clone();
                    bad[at] ^= flip;
                    match (decode_body_state(&bad), body_state_fields(&bad)) {
                        (Ok(a), Ok(b)) => assert!(same(&a, &b), "byte {at} ^ {flip:#x}"),
                        (a, b) => assert_eq!(a.err(), b.err(), "byte {at} ^ {flip:#x}"),
                    }
                }
            }
            let mut big = msg.clone();
            big[1] = 0;
            assert!(body_state_fixed(&big).is_none());
        }
    }
}
