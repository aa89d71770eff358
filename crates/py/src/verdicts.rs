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

/// Reason codes: each distinct reason text gets the next code, in order of first use
/// (so a chunked run that merges its chunks' tables in order numbers them as a serial
/// run does).
#[derive(Default)]
pub(crate) struct ReasonCodes {
    names: Vec<String>,
    /// Reasons already coded (by value, so a verdict's text is built once per reason).
    seen: Vec<(poise::Reason, i8)>,
}

impl ReasonCodes {
    /// The code of the text of `r`.
    fn of(&mut self, r: poise::Reason) -> i8 {
        if let Some((_, c)) = self.seen.iter().find(|(x, _)| *x == r) {
            return *c;
        }
        let c = self.of_text(&poise_cli::verdict::reason_text(r));
        self.seen.push((r, c));
        c
    }

    /// The code of `text`.
    fn of_text(&mut self, text: &str) -> i8 {
        let i = match self.names.iter().position(|x| x == text) {
            Some(i) => i,
            None => {
                self.names.push(text.to_owned());
                self.names.len() - 1
            }
        };
        i8::try_from(i).unwrap_or(i8::MAX)
    }
}

/// The verdict columns, filled one verdict at a time ([`VerdictColumns::push_noted`]) or, sized
/// up front, in disjoint row ranges at once ([`VerdictColumns::parts`]).
pub(crate) struct VerdictColumns {
    t: Vec<f64>,
    class: Vec<i8>,
    reason: Vec<i8>,
    codes: ReasonCodes,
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
            codes: ReasonCodes::default(),
            phase: Vec::with_capacity(n),
            f1: (0..F1.len()).map(|_| Vec::with_capacity(n)).collect(),
            f2: (0..F2.len()).map(|_| Vec::with_capacity(n)).collect(),
            swing_clamped: Vec::with_capacity(n),
            substitutions: Vec::with_capacity(n),
            missing: Vec::with_capacity(n),
        }
    }

    /// `n` rows of zeros, to be overwritten through [`VerdictColumns::parts`]. Zeroed
    /// allocations are lazy (calloc), so each page is first touched by the thread that
    /// writes its rows.
    pub(crate) fn zeroed(n: usize) -> Self {
        Self {
            t: vec![0.0; n],
            class: vec![0; n],
            reason: vec![0; n],
            codes: ReasonCodes::default(),
            phase: vec![0; n],
            f1: (0..F1.len()).map(|_| vec![0.0; n]).collect(),
            f2: (0..F2.len()).map(|_| vec![[0.0; 2]; n]).collect(),
            swing_clamped: vec![false; n],
            substitutions: vec![0; n],
            missing: vec![0; n],
        }
    }

    /// Appends one verdict whose reason the CLI replaces by `note` (an undecodable
    /// message, a marker set that could not be read).
    pub(crate) fn push_noted(&mut self, v: &Verdict, note: Option<&str>) {
        self.t.push(v.t);
        self.class.push(class_code(v.class));
        let code = match note {
            None => self.codes.of(v.reason),
            Some(text) => self.codes.of_text(text),
        };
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

    /// Writers of consecutive row ranges of `lens` rows each (their sum must be
    /// [`VerdictColumns::len`]; a shortfall leaves the last parts short), one per chunk
    /// of a parallel run. Hand them back to [`VerdictColumns::merge`] in order.
    pub(crate) fn parts(&mut self, lens: &[usize]) -> Vec<Part<'_>> {
        let mut parts: Vec<Part<'_>> = lens.iter().map(|_| Part::default()).collect();
        for (p, s) in parts.iter_mut().zip(carve(&mut self.t, lens)) {
            p.t = s;
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.class, lens)) {
            p.class = s;
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.reason, lens)) {
            p.reason = s;
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.phase, lens)) {
            p.phase = s;
        }
        for (j, col) in self.f1.iter_mut().enumerate() {
            for (p, s) in parts.iter_mut().zip(carve(col, lens)) {
                if let Some(slot) = p.f1.get_mut(j) {
                    *slot = s;
                }
            }
        }
        for (j, col) in self.f2.iter_mut().enumerate() {
            for (p, s) in parts.iter_mut().zip(carve(col, lens)) {
                if let Some(slot) = p.f2.get_mut(j) {
                    *slot = s;
                }
            }
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.swing_clamped, lens)) {
            p.swing_clamped = s;
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.substitutions, lens)) {
            p.substitutions = s;
        }
        for (p, s) in parts.iter_mut().zip(carve(&mut self.missing, lens)) {
            p.missing = s;
        }
        parts
    }

    /// Renumbers the parts' reason codes into one table, as a serial run numbers them
    /// (first use first), and keeps that table.
    pub(crate) fn merge(parts: Vec<Part<'_>>) -> ReasonCodes {
        let mut all = ReasonCodes::default();
        for p in parts {
            let map: Vec<i8> = p.codes.names.iter().map(|n| all.of_text(n)).collect();
            let identity = map
                .iter()
                .enumerate()
                .all(|(i, c)| usize::try_from(*c) == Ok(i));
            if !identity {
                for r in p.reason.iter_mut() {
                    let code = usize::try_from(*r).ok().and_then(|i| map.get(i));
                    *r = code.copied().unwrap_or(-1);
                }
            }
        }
        all
    }

    /// Adopts the reason table [`VerdictColumns::merge`] made.
    pub(crate) fn set_codes(&mut self, codes: ReasonCodes) {
        self.codes = codes;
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
            .put("reason_names", Col::S(self.codes.names));
        t.into_dict(py)
    }
}

/// Splits `s` into consecutive pieces of `lens` rows (short or empty where `s` runs out).
fn carve<'a, T>(mut s: &'a mut [T], lens: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(lens.len());
    for &n in lens {
        let (head, tail) = s.split_at_mut(n.min(s.len()));
        out.push(head);
        s = tail;
    }
    out
}

/// One chunk's rows of [`VerdictColumns`], written in order by [`Part::push`], with the
/// chunk's own reason codes until [`VerdictColumns::merge`].
#[derive(Default)]
pub(crate) struct Part<'a> {
    t: &'a mut [f64],
    class: &'a mut [i8],
    reason: &'a mut [i8],
    codes: ReasonCodes,
    phase: &'a mut [i8],
    f1: [&'a mut [f64]; F1.len()],
    f2: [&'a mut [[f64; 2]]; F2.len()],
    swing_clamped: &'a mut [bool],
    substitutions: &'a mut [i64],
    missing: &'a mut [i64],
    at: usize,
}

impl Part<'_> {
    /// Writes the next row (ignored past the part's end).
    pub(crate) fn push(&mut self, v: &Verdict) {
        let i = self.at;
        let Some(t) = self.t.get_mut(i) else {
            return;
        };
        *t = v.t;
        self.at += 1;
        self.class[i] = class_code(v.class);
        self.reason[i] = self.codes.of(v.reason);
        self.phase[i] = phase_code(v.phase);
        for (col, x) in self.f1.iter_mut().zip(f1(v)) {
            col[i] = x;
        }
        for (col, x) in self.f2.iter_mut().zip(f2(v)) {
            col[i] = x;
        }
        self.swing_clamped[i] = v.swing_clamped;
        self.substitutions[i] = i64::from(v.substitutions.0);
        self.missing[i] = i64::from(v.missing.0);
    }

    /// Starts the part over (a chunk re-run from the true stream state).
    pub(crate) fn rewind(&mut self) {
        self.at = 0;
        self.codes = ReasonCodes::default();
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
