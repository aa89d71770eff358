//! `poise generate PLAN.toml -o walk.mcap [--csv walk.csv] [--primary body|joints]`:
//! footstep plan → ZMP reference → CoM by Kajita's preview controller (poise-zmp, through
//! the facade), written as `poise.BodyState` on `/body` (so `poise assess walk.mcap`
//! judges the generated walk) and the full preview output on `/walk`; then the feet the
//! plan implies (cycloid swings) and poise-ik's weighted IK per sample, warm-started from
//! the previous one, for the whole-body CoM and both feet within the joint limits:
//! `sensor_msgs/msg/JointState` on `/joint_states` (the URDF joint names of poise-ik's
//! export) and the IK status and residual on `/ik` ([`joints_out`]). `/subject` carries
//! the body height and mass, so `poise assess` rebuilds the same biped.
//!
//! A plan is either a straight walk (`steps`, `step_length`, `step_width`, `first`) or
//! explicit `[[footstep]]` tables (`x`, `y`, `yaw`, `side`), with optional `[timing]`
//! (poise-zmp `GaitTiming`: single_support, double_support, initial_stand, final_stand),
//! `dt` (s), `com_height` (m), `height` (m, body height of the biped, default 1.70),
//! `mass` (kg, default 70), `swing_height` (m, swing-foot clearance, default 0.05),
//! `dorsiflexion` (deg, the ankle's dorsiflexion limit, default poise-ik's human 20°) and
//! `joints` (default true: solve the IK). A constant-height (LIPM) walk keeps both feet
//! flat and the knees bent, so the ankle's dorsiflexion limit bounds how low the CoM can
//! go: with the human 20°, a 1.70 m biped's whole-body CoM stays above ≈ 0.96 m, and lower
//! plans (like the 0.8 m of `examples/walk_plan.toml`) report `limits_active` samples
//! with their residual — raise `dorsiflexion` (robot ankles) or `height`.

mod joints_out;

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use nalgebra::Vector2;
use poise::zmp::{FootPose, FootstepPlan, GaitTiming, PreviewController, Side, straight_walk};
use serde::{Deserialize, Serialize};

use crate::mcap_io::{AtomicFile, Compression, McapOut};
use crate::schema::{self, BodyState, FootState, Time, Vec3};

/// Preview horizon, samples (1.6 s at the default 5 ms, DESIGN §4).
pub const PREVIEW: usize = 320;

/// Arguments of `poise generate`.
#[derive(clap::Args, Debug, Clone)]
pub struct GenerateArgs {
    /// Footstep plan (TOML).
    pub plan: PathBuf,
    /// Output MCAP.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the trajectories as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// The sample topic written first at each instant: `poise assess` judges the first
    /// sample topic of a log (the plan's `/body`, or the IK's `/joint_states` through
    /// forward kinematics) and counts the other as skipped.
    #[arg(long, value_enum, default_value_t = Primary::Body)]
    pub primary: Primary,
}

/// Which sample topic `poise assess` will judge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Primary {
    /// `/body` (poise.BodyState, the plan).
    Body,
    /// `/joint_states` (sensor_msgs/msg/JointState, the IK's joints).
    Joints,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct Footstep {
    x: f64,
    y: f64,
    #[serde(default)]
    yaw: f64,
    side: String,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct Plan {
    steps: Option<usize>,
    step_length: Option<f64>,
    step_width: Option<f64>,
    first: Option<String>,
    #[serde(default)]
    footstep: Vec<Footstep>,
    timing: Option<GaitTiming>,
    dt: Option<f64>,
    com_height: Option<f64>,
    height: Option<f64>,
    mass: Option<f64>,
    swing_height: Option<f64>,
    joints: Option<bool>,
    dorsiflexion: Option<f64>,
}

fn side(s: &str) -> anyhow::Result<Side> {
    match s.to_ascii_lowercase().as_str() {
        "left" | "l" => Ok(Side::Left),
        "right" | "r" => Ok(Side::Right),
        _ => bail!("side `{s}`: left or right"),
    }
}

/// One generated sample on `/walk`.
#[derive(Serialize)]
struct WalkSample {
    timestamp: Time,
    com: [f64; 3],
    com_velocity: [f64; 2],
    com_acceleration: [f64; 2],
    zmp: [f64; 2],
    zmp_ref: [f64; 2],
}

/// Runs `poise generate`.
///
/// # Errors
/// When the plan is invalid (the message names the field) or an output fails.
pub fn generate(args: &GenerateArgs) -> anyhow::Result<u8> {
    let text = std::fs::read_to_string(&args.plan)
        .with_context(|| format!("cannot read {}", args.plan.display()))?;
    let plan: Plan =
        toml::from_str(&text).with_context(|| format!("plan {}", args.plan.display()))?;
    let mut buf = vec![FootPose::new(0.0, 0.0, 0.0, Side::Left); plan.steps.unwrap_or(0) + 2];
    let steps: Vec<FootPose> = if plan.footstep.is_empty() {
        let first = side(plan.first.as_deref().unwrap_or("right"))?;
        straight_walk(
            plan.steps.unwrap_or(10),
            plan.step_length.unwrap_or(0.3),
            plan.step_width.unwrap_or(0.2),
            first,
            &mut buf,
        )
        .map_err(|e| anyhow::anyhow!("plan: {e}"))?
        .to_vec()
    } else {
        plan.footstep
            .iter()
            .map(|f| Ok(FootPose::new(f.x, f.y, f.yaw, side(&f.side)?)))
            .collect::<anyhow::Result<_>>()?
    };
    let timing = plan.timing.unwrap_or_default();
    let fp = FootstepPlan::new(&steps, timing, Vector2::zeros())
        .map_err(|e| anyhow::anyhow!("plan: {e}"))?;
    let mut settings = poise::zmp::PreviewSettings::default();
    if let Some(dt) = plan.dt {
        settings.dt = dt;
    }
    if let Some(z) = plan.com_height {
        settings.z_c = z;
    }
    let dt = settings.dt;
    let n = fp
        .sample_count(dt)
        .map_err(|e| anyhow::anyhow!("plan: {e}"))?;
    let start = fp.zmp_at(0.0);
    let mut ctl: Box<PreviewController<PREVIEW>> = Box::new(
        PreviewController::new(&settings, start).map_err(|e| anyhow::anyhow!("preview: {e}"))?,
    );
    let mut refs = (0..).map(|k| fp.zmp_at(f64::from(k) * dt));
    ctl.prime(&mut refs);
    let record = poise::SubjectRecord {
        mass: plan.mass,
        height: plan.height,
        ..poise::SubjectRecord::default()
    };
    let (subject, _) = poise::Subject::from_record(&record);
    subject
        .validate()
        .map_err(|e| anyhow::anyhow!("plan: {e}"))?;
    let mut out = McapOut::create(&args.output, Compression::Zstd)?;
    let info = crate::import::SubjectInfo {
        name: "poise generate".into(),
        mass: Some(subject.mass),
        height: Some(subject.height),
        source: args.plan.display().to_string(),
        ..Default::default()
    };
    let sub = out.json_channel("/subject", schema::SUBJECT, schema::SUBJECT_SCHEMA)?;
    out.write(sub, 0, &serde_json::to_vec(&info)?)?;
    let walk = out.json_channel("/walk", "poise.WalkSample", WALK_SCHEMA)?;
    let body = out.json_channel("/body", schema::BODY_STATE, schema::BODY_STATE_SCHEMA)?;
    let mut joints = if plan.joints.unwrap_or(true) {
        let mut model =
            crate::joints::BodyModel::new(&crate::joints::JointSettings::default(), &subject)
                .map_err(|e| anyhow::anyhow!("plan: {e}"))?;
        if let Some(d) = plan.dorsiflexion {
            if !(d.is_finite() && (0.0..90.0).contains(&d)) {
                bail!("plan: dorsiflexion must be in [0, 90) degrees");
            }
            for leg in [&mut model.biped.limits.left, &mut model.biped.limits.right] {
                leg.ankle_pitch.lower = -d.to_radians();
            }
        }
        let clearance = plan.swing_height.unwrap_or(0.05);
        if !(clearance.is_finite() && clearance >= 0.0) {
            bail!("plan: swing_height must be finite and ≥ 0");
        }
        Some(joints_out::JointsOut::new(
            &mut out, model, &fp, dt, clearance,
        )?)
    } else {
        None
    };
    let mut csv = match &args.csv {
        Some(p) => {
            let (g, mut w) = AtomicFile::create(p)?;
            let extra = if joints.is_some() {
                joints_out::csv_header()
            } else {
                String::new()
            };
            writeln!(
                w,
                "t,com_x,com_y,com_vx,com_vy,zmp_x,zmp_y,zmp_ref_x,zmp_ref_y,left_contact,right_contact{extra}"
            )?;
            Some((g, w))
        }
        None => None,
    };
    // Where each foot last stood (a swing foot keeps it, flagged out of contact).
    let mut last = [Vec3::default(); 2];
    for f in steps.iter().take(2) {
        last[usize::from(f.side == Side::Right)] = Vec3::new(f.position.x, f.position.y, 0.0);
    }
    for k in 0..n {
        let t = k as f64 * dt;
        let incoming = fp.zmp_at((k + PREVIEW + 1) as f64 * dt);
        let o = ctl
            .step(incoming)
            .map_err(|e| anyhow::anyhow!("preview at {t:.3} s: {e}"))?;
        let ts = Time::from_seconds(t);
        let sample = WalkSample {
            timestamp: ts,
            com: [o.com.x, o.com.y, settings.z_c],
            com_velocity: [o.com_velocity.x, o.com_velocity.y],
            com_acceleration: [o.com_acceleration.x, o.com_acceleration.y],
            zmp: [o.zmp.x, o.zmp.y],
            zmp_ref: [o.zmp_ref.x, o.zmp_ref.y],
        };
        let com = nalgebra::Vector3::new(o.com.x, o.com.y, settings.z_c);
        let com_v = nalgebra::Vector3::new(o.com_velocity.x, o.com_velocity.y, 0.0);
        if args.primary == Primary::Joints
            && let Some(j) = joints.as_mut()
        {
            j.sample(&mut out, &fp, t, com, com_v)?;
        }
        out.write(walk, ts.to_nanos(), &serde_json::to_vec(&sample)?)?;
        let (feet, count) = fp.contacts_at(t);
        let mut foot = |s: Side| {
            let i = usize::from(s == Side::Right);
            let f = feet.iter().take(count).find(|f| f.side == s);
            if let Some(f) = f {
                last[i] = Vec3::new(f.position.x, f.position.y, 0.0);
            }
            FootState {
                cop: Some(last[i]),
                contact: f.is_some(),
            }
        };
        let (l, r) = (foot(Side::Left), foot(Side::Right));
        let state = BodyState {
            timestamp: ts,
            frame_id: "world".into(),
            com: Some(Vec3::new(o.com.x, o.com.y, settings.z_c)),
            com_velocity: Some(Vec3::new(o.com_velocity.x, o.com_velocity.y, 0.0)),
            left: l,
            right: r,
        };
        out.write(body, ts.to_nanos(), &serde_json::to_vec(&state)?)?;
        if args.primary == Primary::Body
            && let Some(j) = joints.as_mut()
        {
            j.sample(&mut out, &fp, t, com, com_v)?;
        }
        if let Some((_, w)) = csv.as_mut() {
            let extra = joints.as_ref().map_or("", |j| j.csv.as_str());
            writeln!(
                w,
                "{t},{},{},{},{},{},{},{},{},{},{}{extra}",
                o.com.x,
                o.com.y,
                o.com_velocity.x,
                o.com_velocity.y,
                o.zmp.x,
                o.zmp.y,
                o.zmp_ref.x,
                o.zmp_ref.y,
                u8::from(l.contact),
                u8::from(r.contact)
            )?;
        }
    }
    out.finish()?;
    if let Some((g, w)) = csv {
        g.commit(w)?;
    }
    eprintln!(
        "poise: {} → {}: {n} samples at {} Hz, {} footsteps",
        args.plan.display(),
        args.output.display(),
        1.0 / dt,
        steps.len()
    );
    if let Some(j) = &joints {
        eprintln!("poise: {}", j.summary());
    }
    Ok(super::EXIT_OK)
}

/// JSON Schema of `poise.WalkSample`.
pub const WALK_SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.WalkSample",
  "description": "One sample of a generated walk (Kajita preview control, poise-zmp): CoM (m), its velocity (m/s) and acceleration (m/s^2), model ZMP and reference ZMP (m), task-space frame.",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "com": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
    "com_velocity": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
    "com_acceleration": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
    "zmp": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
    "zmp_ref": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
  }
}
"##;
