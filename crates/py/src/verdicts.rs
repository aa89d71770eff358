//! Verdicts as columns: one row per sample, the core's fields unchanged (NaN = not
//! computed), class/reason/phase as codes into name lists shared with the CLI's CSV.

use poise::{SupportPhase, Verdict, VerdictClass};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Col, Table};
use crate::error::Result;

/// Class names, in code order (the CLI's names).
pub(crate) const CLASS_NAMES: [VerdictClass; 5] = poise_cli::verdict::CLASSES;

/// Phase codes in order.
const PHASES: [SupportPhase; 5] = [
    SupportPhase::Unknown,
    SupportPhase::Double,
    SupportPhase::LeftSingle,
    SupportPhase::RightSingle,
    SupportPhase::Flight,
];

fn class_code(c: VerdictClass) -> i8 {
    CLASS_NAMES
        .iter()
        .position(|x| *x == c)
        .map_or(-1, |i| i as i8)
}

fn phase_code(p: SupportPhase) -> i8 {
    PHASES.iter().position(|x| *x == p).map_or(-1, |i| i as i8)
}

/// The verdict columns, filled one verdict at a time.
pub(crate) struct VerdictColumns {
    t: Vec<f64>,
    class: Vec<i8>,
    reason: Vec<i8>,
    reasons: Vec<String>,
    /// Reasons already coded (by value, so a verdict's text is built once per reason).
    seen: Vec<(poise::Reason, i8)>,
    phase: Vec<i8>,
    f1: Vec<Vec<f64>>,
    f2: Vec<Vec<[f64; 2]>>,
    swing_clamped: Vec<bool>,
    substitutions: Vec<i64>,
    missing: Vec<i64>,
}

/// Scalar fields, in output order.
const F1: [&str; 12] = [
    "saddle_heading",
    "cop_distance",
    "omega0",
    "potential_energy",
    "model_com_height",
    "com_margin",
    "xcom_margin",
    "zmp_margin",
    "cop_margin",
    "capture_margin",
    "step_length_required",
    "landing_margin",
];

fn f1(v: &Verdict) -> [f64; 12] {
    [
        v.saddle_heading,
        v.cop_distance,
        v.omega0,
        v.potential_energy,
        v.model_com_height,
        v.com_margin,
        v.xcom_margin,
        v.zmp_margin,
        v.cop_margin,
        v.capture_margin,
        v.step_length_required,
        v.landing_margin,
    ]
}

/// (x, y) fields, in output order.
const F2: [&str; 10] = [
    "saddle_point",
    "com_ss",
    "com_velocity_ss",
    "xcom",
    "xcom_ss",
    "mos_ml",
    "zmp",
    "cop",
    "step_target",
    "swing_landing",
];

fn f2(v: &Verdict) -> [[f64; 2]; 10] {
    [
        v.saddle_point,
        v.com_ss,
        v.com_velocity_ss,
        v.xcom,
        v.xcom_ss,
        v.mos_ml,
        v.zmp,
        v.cop,
        v.step_target,
        v.swing_landing,
    ]
}

impl VerdictColumns {
    /// Room for `n` verdicts.
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            class: Vec::with_capacity(n),
            reason: Vec::with_capacity(n),
            reasons: Vec::new(),
            seen: Vec::new(),
            phase: Vec::with_capacity(n),
            f1: (0..12).map(|_| Vec::with_capacity(n)).collect(),
            f2: (0..10).map(|_| Vec::with_capacity(n)).collect(),
            swing_clamped: Vec::with_capacity(n),
            substitutions: Vec::with_capacity(n),
            missing: Vec::with_capacity(n),
        }
    }

    /// Appends one verdict.
    pub(crate) fn push(&mut self, v: &Verdict) {
        self.push_noted(v, None);
    }

    /// Appends one verdict whose reason the CLI replaces by `note` (an undecodable
    /// message, a marker set that could not be read).
    pub(crate) fn push_noted(&mut self, v: &Verdict, note: Option<&str>) {
        self.t.push(v.t);
        self.class.push(class_code(v.class));
        let known = match note {
            None => self.seen.iter().find(|(r, _)| *r == v.reason).map(|x| x.1),
            Some(_) => None,
        };
        let code = known.unwrap_or_else(|| {
            let text = note.map_or_else(|| poise_cli::verdict::reason_text(v.reason), Into::into);
            let i = match self.reasons.iter().position(|r| *r == text) {
                Some(i) => i,
                None => {
                    self.reasons.push(text.into_owned());
                    self.reasons.len() - 1
                }
            };
            let c = i8::try_from(i).unwrap_or(i8::MAX);
            if note.is_none() {
                self.seen.push((v.reason, c));
            }
            c
        });
        self.reason.push(code);
        self.phase.push(phase_code(v.phase));
        for (col, x) in self.f1.iter_mut().zip(f1(v)) {
            col.push(x);
        }
        for (col, x) in self.f2.iter_mut().zip(f2(v)) {
            col.push(x);
        }
        self.swing_clamped.push(v.swing_clamped);
        self.substitutions.push(i64::from(v.substitutions.0));
        self.missing.push(i64::from(v.missing.0));
    }

    /// The number of verdicts.
    pub(crate) fn len(&self) -> usize {
        self.t.len()
    }

    /// As a dict of arrays; `reason` codes index the list under `reason_names`.
    pub(crate) fn into_dict(self, py: Python<'_>) -> Result<Bound<'_, PyDict>> {
        let mut t = Table::default();
        t.f("t", self.t)
            .put("class", Col::Code(self.class))
            .put("reason", Col::Code(self.reason))
            .put("phase", Col::Code(self.phase));
        for (name, col) in F2.iter().zip(self.f2) {
            t.fk(name, col);
        }
        for (name, col) in F1.iter().zip(self.f1) {
            t.f(name, col);
        }
        t.b("swing_clamped", self.swing_clamped)
            .put("substitutions", Col::I(self.substitutions))
            .put("missing", Col::I(self.missing))
            .put("reason_names", Col::S(self.reasons));
        t.into_dict(py)
    }
}

/// Name lists for the code columns: `class`, `phase`, `side`, `sfpe_status`,
/// `requirement`, `ik_status`.
pub(crate) fn names(py: Python<'_>) -> Result<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let classes: Vec<&str> = CLASS_NAMES
        .iter()
        .map(|c| poise_cli::verdict::class_name(*c))
        .collect();
    let phases: Vec<&str> = PHASES
        .iter()
        .map(|p| poise_cli::verdict::phase_name(*p))
        .collect();
    d.set_item("class", classes)?;
    d.set_item("phase", phases)?;
    d.set_item("side", ["left", "right"])?;
    d.set_item("sfpe_status", crate::fpe::SFPE_STATUS)?;
    d.set_item("requirement", crate::fpe::REQUIREMENT)?;
    d.set_item("ik_status", crate::ik::IK_STATUS)?;
    Ok(d)
}
