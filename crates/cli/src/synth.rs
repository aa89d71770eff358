//! Synthetic logs for benchmarks and tests: a walker's body state at a fixed rate, as
//! `poise/msg/BodyState` (CDR) or `poise.BodyState` (JSON). Deterministic.
//!
//! Two walks, 0.95 m CoM height, ±3 cm lateral sway once per stride, steps 0.2 m wide with
//! 20 % of each step in double support: *treadmill* (belt at 1.2 m/s: the CoM stays near
//! the origin, each stance foot travels back with the belt from +0.3 m to −0.3 m, as in
//! the shipped treadmill recording), and *overground* (CoM forward at 1.2 m/s, feet fixed
//! on the ground, 0.6 m steps). These are inputs for the core, not a model of anything
//! the core computes.

use std::f64::consts::PI;
use std::path::Path;

use crate::cdr::CdrWriter;
use crate::mcap_io::{Compression, McapOut};
use crate::schema::{self, BodyState, FootState, Time, Vec3};

/// Message encoding of a synthetic log.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Encoding {
    /// `poise/msg/BodyState`, CDR.
    Cdr,
    /// `poise.BodyState`, JSON.
    Json,
}

/// Which synthetic walk.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Scenario {
    /// On a treadmill (mostly stable verdicts, like the shipped recording).
    Treadmill,
    /// Over ground (mostly step-required verdicts: the core's foot-placement solver runs).
    Overground,
}

/// The body state of sample `i` at `rate` Hz.
#[must_use]
pub fn body_state(i: u64, rate: f64, scenario: Scenario) -> BodyState {
    let t = i as f64 / rate;
    let (speed, step, width, period) = (1.2, 0.6, 0.2, 0.5);
    let k = (t / period).floor();
    let phase = t / period - k;
    let left_stance = (k as i64) % 2 == 0;
    let double = phase < 0.2;
    let sway = 0.03 * (PI * t / period).cos();
    let (x, vx, lx, rx) = match scenario {
        Scenario::Overground => {
            let stance_x = k * step + 0.3;
            let (lx, rx) = if left_stance {
                (stance_x, stance_x - step)
            } else {
                (stance_x - step, stance_x)
            };
            (speed * t, speed, lx, rx)
        }
        Scenario::Treadmill => {
            // Stance foot: +0.3 → −0.3 with the belt; swing foot: −0.3 → +0.3.
            let stance_x = 0.3 - step * phase;
            let swing_x = -0.3 + step * phase;
            let (lx, rx) = if left_stance {
                (stance_x, swing_x)
            } else {
                (swing_x, stance_x)
            };
            (
                0.02 * (2.0 * PI * t / period).sin(),
                0.02 * 2.0 * PI / period * (2.0 * PI * t / period).cos(),
                lx,
                rx,
            )
        }
    };
    BodyState {
        timestamp: Time::from_seconds(t),
        frame_id: String::new(),
        com: Some(Vec3::new(x, sway, 0.95)),
        com_velocity: Some(Vec3::new(
            vx,
            -0.03 * PI / period * (PI * t / period).sin(),
            0.0,
        )),
        left: FootState {
            cop: Some(Vec3::new(lx, width / 2.0, 0.0)),
            contact: left_stance || double,
        },
        right: FootState {
            cop: Some(Vec3::new(rx, -width / 2.0, 0.0)),
            contact: !left_stance || double,
        },
    }
}

/// Encodes a body state as `poise/msg/BodyState` CDR.
pub fn encode_cdr(b: &BodyState, w: &mut CdrWriter) {
    let v = |p: Option<Vec3>| p.map_or([f64::NAN; 3], |p| [p.x, p.y, p.z]);
    w.start()
        .header(b.timestamp.to_nanos(), "world")
        .vec3(v(b.com))
        .vec3(v(b.com_velocity))
        .vec3(v(b.left.cop))
        .vec3(v(b.right.cop))
        .bool(b.left.contact)
        .bool(b.right.contact);
}

/// Writes `n` samples of `scenario` at `rate` Hz to `path` on topic `/body`.
///
/// # Errors
/// When the file cannot be written.
pub fn write_log(
    path: &Path,
    n: u64,
    rate: f64,
    scenario: Scenario,
    encoding: Encoding,
    compression: Compression,
) -> anyhow::Result<()> {
    let mut out = McapOut::create(path, compression)?;
    let ch = match encoding {
        Encoding::Cdr => out.channel(
            "/body",
            schema::ROS_BODY_STATE,
            "ros2msg",
            schema::ROS_BODY_STATE_MSG.as_bytes(),
            "cdr",
        )?,
        Encoding::Json => {
            out.json_channel("/body", schema::BODY_STATE, schema::BODY_STATE_SCHEMA)?
        }
    };
    let mut w = CdrWriter::default();
    let mut buf = Vec::with_capacity(512);
    for i in 0..n {
        let b = body_state(i, rate, scenario);
        let ns = b.timestamp.to_nanos();
        match encoding {
            Encoding::Cdr => {
                encode_cdr(&b, &mut w);
                out.write(ch, ns, w.bytes())?;
            }
            Encoding::Json => {
                buf.clear();
                serde_json::to_writer(&mut buf, &b)?;
                out.write(ch, ns, &buf)?;
            }
        }
    }
    out.finish()
}
