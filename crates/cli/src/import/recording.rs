//! A recording in memory, already in SI units and the task-space frame, and its MCAP form.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::mcap_io::{Compression, McapOut};
use crate::schema::{self, ForceSample, GaitEventMsg, MarkerFrame, NamedPoint, Time, Vec3};

/// Subject parameters kept from the source file.
#[derive(Serialize, Deserialize, Clone, Debug, Default, PartialEq)]
pub struct SubjectInfo {
    /// Name or code.
    pub name: String,
    /// Body mass, kg.
    pub mass: Option<f64>,
    /// Body height, m.
    pub height: Option<f64>,
    /// Leg length, m.
    pub leg_length: Option<f64>,
    /// Source file name.
    pub source: String,
    /// Every subject/processing parameter as recorded (`GROUP:NAME` → text).
    pub parameters: BTreeMap<String, String>,
}

/// A table of named numbers: topic name, column labels, rows of (time s, values).
pub type Table = (String, Vec<String>, Vec<(f64, Vec<f64>)>);

/// A whole recording: markers, force plates, events and subject.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Marker frame rate, Hz.
    pub rate: f64,
    /// Time of the first frame, s.
    pub start: f64,
    /// Marker labels.
    pub labels: Vec<String>,
    /// Frames × markers, m, task-space frame; `None` where a marker is missing.
    pub frames: Vec<Vec<Option<[f64; 3]>>>,
    /// Events, task-space times.
    pub events: Vec<GaitEventMsg>,
    /// Per plate, one sample per marker frame.
    pub forces: Vec<Vec<ForceSample>>,
    /// Extra tables (e.g. joint angles of a MOT file): name, column labels, rows (time, values).
    pub tables: Vec<Table>,
    /// Subject parameters.
    pub subject: SubjectInfo,
    /// How source axes map to task-space axes, e.g. `x=-Y y=+X z=+Z`.
    pub axes: String,
}

impl Recording {
    /// Time of frame `i`, s.
    #[must_use]
    pub fn frame_time(&self, i: usize) -> f64 {
        self.start + i as f64 / self.rate
    }

    /// Keeps only the markers labelled in `keep` (in the recording's order).
    ///
    /// # Errors
    /// When a label in `keep` is not in the recording (the message lists the labels).
    pub fn keep_markers(&mut self, keep: &[String]) -> anyhow::Result<()> {
        for k in keep {
            if !self.labels.iter().any(|l| l == k) {
                anyhow::bail!(
                    "--keep {k}: no such marker; the labels are {}",
                    self.labels.join(",")
                );
            }
        }
        let cols: Vec<usize> = (0..self.labels.len())
            .filter(|&i| keep.contains(&self.labels[i]))
            .collect();
        self.labels = cols.iter().map(|&i| self.labels[i].clone()).collect();
        for row in &mut self.frames {
            *row = cols
                .iter()
                .map(|&i| row.get(i).copied().flatten())
                .collect();
        }
        Ok(())
    }

    /// Writes the recording as MCAP: `/markers` (`poise.MarkerFrame`), `/events`,
    /// `/force/<n>`, `/subject`, plus metadata `poise.import`.
    ///
    /// # Errors
    /// When the output cannot be written.
    pub fn write_mcap(&self, out: &Path, compression: Compression) -> anyhow::Result<usize> {
        let mut mcap = McapOut::create(out, compression)?;
        let markers = mcap.json_channel(
            "/markers",
            schema::MARKER_FRAME,
            schema::MARKER_FRAME_SCHEMA,
        )?;
        let subject = mcap.json_channel("/subject", schema::SUBJECT, schema::SUBJECT_SCHEMA)?;
        let t0 = Time::from_seconds(self.start).to_nanos();
        mcap.write(subject, t0, &serde_json::to_vec(&self.subject)?)?;
        let events = if self.events.is_empty() {
            None
        } else {
            Some(mcap.json_channel("/events", schema::GAIT_EVENT, schema::EVENT_SCHEMA)?)
        };
        let mut plates = Vec::new();
        for (i, _) in self.forces.iter().enumerate() {
            plates.push(mcap.json_channel(
                &format!("/force/{}", i + 1),
                schema::FORCE_SAMPLE,
                schema::FORCE_SCHEMA,
            )?);
        }
        let mut tables = Vec::new();
        for (name, _, _) in &self.tables {
            tables.push(mcap.json_channel(&format!("/{name}"), "poise.Table", TABLE_SCHEMA)?);
        }
        // Messages in log-time order: frame by frame, events and plate samples interleaved.
        let mut ev = self.events.iter().peekable();
        let mut buf = Vec::with_capacity(4096);
        let mut frame = MarkerFrame {
            frame_id: "world".into(),
            ..MarkerFrame::default()
        };
        for (i, row) in self.frames.iter().enumerate() {
            let t = Time::from_seconds(self.frame_time(i));
            while let (Some(ch), Some(e)) = (events, ev.peek()) {
                if e.timestamp > t {
                    break;
                }
                mcap.write(ch, e.timestamp.to_nanos(), &serde_json::to_vec(e)?)?;
                ev.next();
            }
            frame.timestamp = t;
            frame.markers.clear();
            frame
                .markers
                .extend(self.labels.iter().zip(row).map(|(name, p)| NamedPoint {
                    name: name.clone(),
                    position: p.map(|p| Vec3::new(p[0], p[1], p[2])),
                }));
            buf.clear();
            serde_json::to_writer(&mut buf, &frame)?;
            mcap.write(markers, t.to_nanos(), &buf)?;
            for (ch, samples) in plates.iter().zip(&self.forces) {
                if let Some(s) = samples.get(i) {
                    buf.clear();
                    serde_json::to_writer(&mut buf, s)?;
                    mcap.write(*ch, t.to_nanos(), &buf)?;
                }
            }
        }
        if let Some(ch) = events {
            for e in ev {
                mcap.write(ch, e.timestamp.to_nanos(), &serde_json::to_vec(e)?)?;
            }
        }
        for (ch, (_, cols, rows)) in tables.iter().zip(&self.tables) {
            for (t, values) in rows {
                let t = Time::from_seconds(*t);
                let map: BTreeMap<&str, f64> = cols
                    .iter()
                    .map(String::as_str)
                    .zip(values.iter().copied())
                    .collect();
                let msg = serde_json::json!({"timestamp": t, "values": map});
                mcap.write(*ch, t.to_nanos(), &serde_json::to_vec(&msg)?)?;
            }
        }
        let mut meta = BTreeMap::new();
        meta.insert("source".to_owned(), self.subject.source.clone());
        meta.insert("axes".to_owned(), self.axes.clone());
        meta.insert("rate_hz".to_owned(), format!("{}", self.rate));
        meta.insert("frames".to_owned(), self.frames.len().to_string());
        mcap.metadata("poise.import", meta)?;
        mcap.finish()?;
        Ok(self.frames.len())
    }
}

/// JSON Schema of `poise.Table` (one row of named numbers, e.g. joint angles from a MOT file).
pub const TABLE_SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.Table",
  "description": "One row of named numbers (units as in the source file).",
  "type": "object",
  "required": ["timestamp", "values"],
  "properties": {
    "timestamp": {"type": "object", "required": ["sec", "nsec"],
      "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "values": {"type": "object", "additionalProperties": {"type": "number"}}
  }
}
"##;
