//! The summary of a run: counts, minimum margins and when, events, invalid samples, damage.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;

use poise::{Detector, GaitEvent, Verdict, VerdictClass};

use crate::mcap_io::{ReadEnd, SkippedChunk};
use crate::schema::{GaitEventMsg, Time};
use crate::verdict::{CLASSES, class_name, substitution_name};

/// The event detectors, in the order of [`Summary::detected_events`] and of the table.
pub const DETECTORS: [Detector; 3] = [Detector::HeelToe, Detector::Zeni, Detector::Force];

/// Snake-case name of a detector, as written in the `detector` field of `/poise/events`.
#[must_use]
pub fn detector_name(d: Detector) -> &'static str {
    match d {
        Detector::HeelToe => "heel_toe",
        Detector::Zeni => "zeni",
        Detector::Force => "force",
    }
}

/// How the summary table names a detector.
fn detector_title(d: Detector) -> &'static str {
    match d {
        Detector::HeelToe => "heel/toe",
        Detector::Zeni => "Zeni",
        Detector::Force => "force",
    }
}

/// Use of one marker substitution over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SubstitutionUse {
    /// Verdicts whose sample made it.
    pub samples: u64,
    /// Log time of the first of them, ns.
    pub first_ns: u64,
    /// Whether checking the marker mapping decided it (the log has no marker for the role,
    /// so every frame needs it).
    pub by_mapping: bool,
}

/// A minimum and the log time where it occurred.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MinAt {
    /// Smallest finite value seen, m.
    pub value: Option<f64>,
    /// Its log time, ns.
    pub at_ns: u64,
}

impl MinAt {
    fn add(&mut self, x: f64, ns: u64) {
        if x.is_finite() && self.value.is_none_or(|v| x < v) {
            self.value = Some(x);
            self.at_ns = ns;
        }
    }
}

/// Everything the summary table says.
#[derive(Debug, Default)]
pub struct Summary {
    /// Sample messages read (each gets a verdict).
    pub input_samples: u64,
    /// Verdicts written.
    pub verdicts: u64,
    /// Verdicts per class, in [`CLASSES`] order.
    pub per_class: [u64; 5],
    /// Minimum XCoM margin.
    pub min_xcom: MinAt,
    /// Minimum CoM margin.
    pub min_com: MinAt,
    /// Minimum capture-point margin.
    pub min_capture: MinAt,
    /// Minimum measured-CoP margin.
    pub min_cop: MinAt,
    /// Invalid samples: reason → (count, first log time).
    pub invalid: BTreeMap<String, (u64, u64)>,
    /// Gait events detected by the core, per detector ([`DETECTORS`] order):
    /// "side kind" → count.
    pub detected_events: [BTreeMap<String, u64>; 3],
    /// Marker substitutions, per bit of `poise::Substitutions` (index: bit number).
    pub substitutions: [SubstitutionUse; 32],
    /// Gait events in the file: label and context → count.
    pub file_events: BTreeMap<String, u64>,
    /// Damaged chunks skipped.
    pub skipped_chunks: Vec<SkippedChunk>,
    /// Messages on unsupported channels, by channel.
    pub unsupported_messages: HashMap<u16, u64>,
    /// Messages on further sample channels (only the first one is assessed), by channel.
    pub other_sample_messages: HashMap<u16, u64>,
    /// Messages whose channel was never declared.
    pub orphan_messages: u64,
    /// PointStamped messages that did not decode.
    pub undecodable_points: u64,
    /// Force-plate messages that did not decode.
    pub undecodable_plates: u64,
    /// Event messages that did not decode.
    pub undecodable_events: u64,
}

impl Summary {
    /// Counts one verdict.
    pub fn verdict(&mut self, log_ns: u64, v: &Verdict, reason: &str) {
        self.verdicts += 1;
        if let Some(i) = CLASSES.iter().position(|c| *c == v.class) {
            self.per_class[i] += 1;
        }
        self.min_xcom.add(v.xcom_margin, log_ns);
        self.min_com.add(v.com_margin, log_ns);
        self.min_capture.add(v.capture_margin, log_ns);
        self.min_cop.add(v.cop_margin, log_ns);
        let mut bits = v.substitutions.0;
        while bits != 0 {
            let n = bits.trailing_zeros();
            bits &= bits - 1;
            if let Some(u) = self.substitutions.get_mut(n as usize) {
                if u.samples == 0 {
                    u.first_ns = log_ns;
                }
                u.samples += 1;
            }
        }
        if v.class == VerdictClass::InvalidInput {
            // Look up before inserting: a known reason costs no allocation.
            match self.invalid.get_mut(reason) {
                Some(e) => e.0 += 1,
                None => {
                    self.invalid.insert(reason.to_owned(), (1, log_ns));
                }
            }
        }
    }

    /// Counts one detected event, under its detector.
    pub fn event(&mut self, e: &GaitEvent) {
        let i = DETECTORS.iter().position(|d| *d == e.detector).unwrap_or(0);
        *self.detected_events[i]
            .entry(format!("{:?} {:?}", e.side, e.kind))
            .or_insert(0) += 1;
    }

    /// Marks the substitutions that checking the marker mapping decided (a bit set).
    pub fn mapping_substitutions(&mut self, bits: u32) {
        for (n, u) in self.substitutions.iter_mut().enumerate() {
            if bits & (1 << n) != 0 {
                u.by_mapping = true;
            }
        }
    }

    /// Counts one event from the file.
    pub fn file_event(&mut self, e: &GaitEventMsg) {
        *self
            .file_events
            .entry(format!("{} {}", e.context, e.label).trim().to_owned())
            .or_insert(0) += 1;
    }

    /// Number of verdicts of `class`.
    #[must_use]
    pub fn count(&self, class: VerdictClass) -> u64 {
        CLASSES
            .iter()
            .position(|c| *c == class)
            .map_or(0, |i| self.per_class[i])
    }

    /// The table printed at the end of `poise assess`.
    #[must_use]
    pub fn table(&self, topics: &dyn Fn(u16) -> String, end: &ReadEnd) -> String {
        let mut s = String::new();
        let t = |ns: u64| format!("{:.3} s", Time::from_nanos(ns).seconds());
        let _ = writeln!(
            s,
            "samples            {:>9}   verdicts {:>9}",
            self.input_samples, self.verdicts
        );
        for (c, n) in CLASSES.iter().zip(self.per_class) {
            let pct = if self.verdicts > 0 {
                100.0 * n as f64 / self.verdicts as f64
            } else {
                0.0
            };
            let _ = writeln!(s, "  {:<16} {n:>9}   {pct:5.1} %", class_name(*c));
        }
        for (name, m) in [
            ("xcom_margin", self.min_xcom),
            ("com_margin", self.min_com),
            ("capture_margin", self.min_capture),
            ("cop_margin", self.min_cop),
        ] {
            if let Some(v) = m.value {
                let _ = writeln!(s, "min {name:<15} {v:>+9.4} m at {}", t(m.at_ns));
            }
        }
        // Each detector on its own line: the three see the same feet, so their sum
        // would count every step up to three times.
        for (d, events) in DETECTORS.iter().zip(&self.detected_events) {
            if !events.is_empty() {
                let ev: Vec<String> = events.iter().map(|(k, n)| format!("{k} {n}")).collect();
                let what = format!("gait events ({})", detector_title(*d));
                let _ = writeln!(s, "{what:<23} {}", ev.join(", "));
            }
        }
        if !self.file_events.is_empty() {
            let ev: Vec<String> = self
                .file_events
                .iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect();
            let _ = writeln!(s, "gait events (in file)   {}", ev.join(", "));
        }
        for (n, u) in self.substitutions.iter().enumerate() {
            if u.samples == 0 && !u.by_mapping {
                continue;
            }
            let name = substitution_name(1 << n);
            let pct = if self.verdicts > 0 {
                100.0 * u.samples as f64 / self.verdicts as f64
            } else {
                0.0
            };
            let _ = write!(
                s,
                "substitution {name:<27} {:>9} samples {pct:5.1} %",
                u.samples
            );
            if u.samples > 0 {
                let _ = write!(s, " from {}", t(u.first_ns));
            }
            if u.by_mapping {
                // The name's "X for Y": the marker set has no Y, so every frame needs it.
                let stood_for = name.rsplit(" for ").next().unwrap_or("the role");
                let _ = write!(s, " (the marker set has no {stood_for})");
            }
            s.push('\n');
        }
        if !self.invalid.is_empty() {
            let _ = writeln!(s, "invalid samples by reason:");
            for (r, (n, first)) in &self.invalid {
                let _ = writeln!(s, "  {n:>9}  {r}  (first at {})", t(*first));
            }
        }
        for (id, n) in &self.unsupported_messages {
            let _ = writeln!(s, "skipped {n} messages on {}", topics(*id));
        }
        for (id, n) in &self.other_sample_messages {
            let _ = writeln!(
                s,
                "not assessed: {n} samples on {} (only the first sample topic is assessed)",
                topics(*id)
            );
        }
        for c in &self.skipped_chunks {
            let _ = writeln!(
                s,
                "skipped damaged chunk at byte {} (log time {} to {}): {}",
                c.offset,
                t(c.start_ns),
                t(c.end_ns),
                c.reason
            );
        }
        for (what, n) in [
            ("messages on undeclared channels", self.orphan_messages),
            ("undecodable PointStamped messages", self.undecodable_points),
            ("undecodable force-plate messages", self.undecodable_plates),
            ("undecodable event messages", self.undecodable_events),
        ] {
            if n > 0 {
                let _ = writeln!(s, "ignored {n} {what}");
            }
        }
        match end {
            ReadEnd::Complete => {}
            ReadEnd::Truncated { offset } => {
                let _ = writeln!(s, "input truncated at byte {offset}");
            }
            ReadEnd::Corrupt { offset, reason } => {
                let _ = writeln!(s, "input corrupt at byte {offset}: {reason}");
            }
        }
        s
    }
}

impl Summary {
    /// Takes the verdict-side counts of `other` (the outputs count verdicts, the reader
    /// counts inputs).
    pub fn merge_verdicts(&mut self, other: &Self) {
        self.verdicts = other.verdicts;
        self.per_class = other.per_class;
        self.min_xcom = other.min_xcom;
        self.min_com = other.min_com;
        self.min_capture = other.min_capture;
        self.min_cop = other.min_cop;
        self.invalid.clone_from(&other.invalid);
        self.detected_events.clone_from(&other.detected_events);
        self.substitutions = other.substitutions;
    }
}
