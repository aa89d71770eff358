//! The joint-space outputs of `poise generate`: per sample, poise-ik's weighted IK for the
//! planned CoM and feet, written as `sensor_msgs/msg/JointState` (CDR) on
//! `/joint_states` and the IK's status and residual on `/ik`, plus CSV columns.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use nalgebra::Vector3;
use poise::zmp::FootstepPlan;
use serde::Serialize;

use crate::cdr::{CdrWriter, encode_joint_state};
use crate::joints::walk::{CONVERGED, Feet, WalkIk, feet_at, leg_rates, status_name};
use crate::joints::{BodyModel, JOINT_NAMES, URDF_JOINT_NAMES, urdf_values};
use crate::mcap_io::McapOut;
use crate::schema::{self, Time};

/// Topic of the generated joint states.
pub(super) const JOINT_TOPIC: &str = "/joint_states";
/// Topic of the IK status per sample.
pub(super) const IK_TOPIC: &str = "/ik";

/// One `/ik` message.
#[derive(Serialize)]
struct IkMsg<'a> {
    timestamp: Time,
    status: &'a str,
    converged: bool,
    iterations: u32,
    residual_m: f64,
    residual_rad: f64,
    support: &'a str,
}

/// Per-run IK statistics, for the closing line.
#[derive(Debug, Default)]
pub(super) struct IkStats {
    /// Samples per status.
    pub(super) status: BTreeMap<&'static str, usize>,
    /// Samples whose residual exceeded [`CONVERGED`].
    pub(super) unconverged: usize,
    /// Largest position residual, m.
    pub(super) max_residual_m: f64,
    /// Largest angle residual, rad.
    pub(super) max_residual_rad: f64,
}

/// The IK walker and its channels.
pub(super) struct JointsOut {
    walker: WalkIk,
    joints: u16,
    ik: u16,
    cdr: CdrWriter,
    clearance: f64,
    /// What the run saw.
    pub(super) stats: IkStats,
    /// The CSV columns of the last sample (after the base columns, comma-led).
    pub(super) csv: String,
}

impl std::fmt::Debug for JointsOut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JointsOut").finish_non_exhaustive()
    }
}

/// The CSV header of the joint columns (comma-led): planned sole centres, the twelve
/// joint angles (rad), the IK status, iterations and residuals.
#[must_use]
pub(super) fn csv_header() -> String {
    let mut h = String::from(",left_x,left_y,left_z,right_x,right_y,right_z");
    for n in JOINT_NAMES {
        h.push(',');
        h.push_str(n);
    }
    h.push_str(",ik_status,ik_iterations,ik_residual_m,ik_residual_rad");
    h
}

impl JointsOut {
    /// Declares the channels and starts the walker on the plan's first feet.
    ///
    /// # Errors
    /// An MCAP or IK-settings error.
    pub(super) fn new(
        out: &mut McapOut,
        model: BodyModel,
        plan: &FootstepPlan<'_>,
        dt: f64,
        clearance: f64,
    ) -> anyhow::Result<Self> {
        let joints = out.channel(
            JOINT_TOPIC,
            schema::ROS_JOINT_STATE,
            "ros2msg",
            schema::ROS_JOINT_STATE_MSG.as_bytes(),
            "cdr",
        )?;
        let ik = out.json_channel(IK_TOPIC, "poise.IkSample", IK_SCHEMA)?;
        let walker = WalkIk::new(model, &feet_at(plan, 0.0, clearance), dt)?;
        Ok(Self {
            walker,
            joints,
            ik,
            cdr: CdrWriter::default(),
            clearance,
            stats: IkStats::default(),
            csv: String::new(),
        })
    }

    /// Solves and writes the sample at `t` (s) for the planned CoM `com` (m) moving at
    /// `com_velocity` (m/s); fills [`Self::csv`].
    ///
    /// # Errors
    /// An MCAP or JSON error.
    pub(super) fn sample(
        &mut self,
        out: &mut McapOut,
        plan: &FootstepPlan<'_>,
        t: f64,
        com: Vector3<f64>,
        com_velocity: Vector3<f64>,
    ) -> anyhow::Result<()> {
        let feet: Feet = feet_at(plan, t, self.clearance);
        let s = self.walker.step(&com, &com_velocity, &feet);
        let ts = Time::from_seconds(t);
        let q = urdf_values(&s.state.joints());
        let r = leg_rates(s.state.support.side, &s.theta_dot);
        let mut qd = [0.0; 14];
        qd[..6].copy_from_slice(&r[..6]);
        qd[7..13].copy_from_slice(&r[6..]);
        encode_joint_state(
            &mut self.cdr,
            ts.to_nanos(),
            "",
            &URDF_JOINT_NAMES,
            &q,
            &qd,
            &[],
        );
        out.write(self.joints, ts.to_nanos(), self.cdr.bytes())?;
        let status = status_name(s.status);
        let converged = s.residual_m <= CONVERGED && s.residual_rad <= CONVERGED;
        let msg = IkMsg {
            timestamp: ts,
            status,
            converged,
            iterations: s.iterations,
            residual_m: s.residual_m,
            residual_rad: s.residual_rad,
            support: match s.state.support.side {
                poise_ik::Side::Left => "left",
                poise_ik::Side::Right => "right",
            },
        };
        out.write(self.ik, ts.to_nanos(), &serde_json::to_vec(&msg)?)?;
        let st = &mut self.stats;
        *st.status.entry(status).or_insert(0) += 1;
        st.unconverged += usize::from(!converged);
        st.max_residual_m = st.max_residual_m.max(s.residual_m);
        st.max_residual_rad = st.max_residual_rad.max(s.residual_rad);
        self.csv.clear();
        for f in &feet.targets {
            let _ = write!(self.csv, ",{},{},{}", f.cop.x, f.cop.y, f.cop.z);
        }
        let legs = s.state.joints();
        for v in legs
            .left
            .to_array()
            .iter()
            .take(6)
            .chain(legs.right.to_array().iter().take(6))
        {
            let _ = write!(self.csv, ",{v}");
        }
        let _ = write!(
            self.csv,
            ",{status},{},{},{}",
            s.iterations, s.residual_m, s.residual_rad
        );
        Ok(())
    }

    /// The closing line's IK part.
    #[must_use]
    pub(super) fn summary(&self) -> String {
        let st = &self.stats;
        let counts: Vec<String> = st.status.iter().map(|(k, n)| format!("{k} {n}")).collect();
        format!(
            "IK: max residual {:.2e} m, {:.2e} rad; {} samples above {CONVERGED:e}; status: {}",
            st.max_residual_m,
            st.max_residual_rad,
            st.unconverged,
            counts.join(", ")
        )
    }
}

/// JSON Schema of `poise.IkSample`.
pub(super) const IK_SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.IkSample",
  "description": "poise-ik's weighted IK for one generated sample: status of the last step (tracking, limits_active, near_singular, gimbal_lock, outside_limits, iteration_limit, invalid_input), whether the residual is within 1e-9, Newton iterations, largest position (m) and angle (rad) error of the CoM and feet against the plan, support side.",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "status": {"type": "string"},
    "converged": {"type": "boolean"},
    "iterations": {"type": "integer"},
    "residual_m": {"type": "number"},
    "residual_rad": {"type": "number"},
    "support": {"type": "string", "enum": ["left", "right"]}
  }
}
"##;
