//! The outputs of `poise assess`: verdict MCAP (with Foxglove scene entities and the
//! detected gait events), CSV, and the summary counts. Files are written through a
//! temporary name and renamed only when complete.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use poise::{GaitEvent, Sample, Verdict};

use super::engine::Sink;
use super::scene;
use super::summary::Summary;
use crate::mcap_io::{AtomicFile, Compression, McapOut};
use crate::schema::{self, GaitEventMsg, Time};
use crate::verdict::{VerdictMsg, class_name, phase_name, reason_text};

/// Topic of the verdicts.
pub const VERDICT_TOPIC: &str = "/poise/verdict";
/// Topic of the Foxglove scene.
pub const SCENE_TOPIC: &str = "/poise/scene";
/// Topic of the gait events detected by the core.
pub const EVENT_TOPIC: &str = "/poise/events";

struct McapSink {
    out: McapOut,
    verdict: u16,
    scene: u16,
    events: u16,
    scene_period_ns: u64,
    next_scene_ns: u64,
}

/// The CSV columns.
pub const CSV_HEADER: &str = "log_time_ns,t,source,class,reason,phase,com_x,com_y,com_z,xcom_x,xcom_y,com_margin,xcom_margin,\
capture_margin,zmp_x,zmp_y,zmp_margin,cop_x,cop_y,cop_margin,mos_ml_left,mos_ml_right,step_length_required,landing_margin,potential_energy";

/// Verdict outputs.
pub struct Outputs {
    mcap: Option<McapSink>,
    csv: Option<(AtomicFile, BufWriter<File>)>,
    /// Topic names by channel id (for the `source` field).
    pub topics: Vec<String>,
    /// The counts.
    pub summary: Summary,
    buf: Vec<u8>,
}

impl std::fmt::Debug for Outputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Outputs")
            .field("verdicts", &self.summary.verdicts)
            .finish_non_exhaustive()
    }
}

impl Outputs {
    /// Opens the requested outputs. `scene_hz` limits scene updates (0: none).
    ///
    /// # Errors
    /// When an output cannot be created.
    pub fn create(
        mcap: Option<&Path>,
        csv: Option<&Path>,
        compression: Compression,
        scene_hz: f64,
    ) -> anyhow::Result<Self> {
        let mcap = match mcap {
            Some(p) => {
                let mut out = McapOut::create(p, compression)?;
                let verdict =
                    out.json_channel(VERDICT_TOPIC, schema::VERDICT, schema::VERDICT_SCHEMA)?;
                let scene = out.json_channel(
                    SCENE_TOPIC,
                    schema::SCENE_UPDATE,
                    scene::SCENE_UPDATE_SCHEMA,
                )?;
                let events =
                    out.json_channel(EVENT_TOPIC, schema::GAIT_EVENT, schema::EVENT_SCHEMA)?;
                let scene_period_ns = if scene_hz > 0.0 {
                    (1e9 / scene_hz) as u64
                } else {
                    u64::MAX
                };
                Some(McapSink {
                    out,
                    verdict,
                    scene,
                    events,
                    scene_period_ns,
                    next_scene_ns: 0,
                })
            }
            None => None,
        };
        let csv = match csv {
            Some(p) => {
                let (guard, mut w) = AtomicFile::create(p)?;
                writeln!(w, "{CSV_HEADER}")?;
                Some((guard, w))
            }
            None => None,
        };
        Ok(Self {
            mcap,
            csv,
            topics: Vec::new(),
            summary: Summary::default(),
            buf: Vec::with_capacity(2048),
        })
    }

    /// Finishes and renames every output into place.
    ///
    /// # Errors
    /// When writing or renaming fails.
    pub fn finish(self) -> anyhow::Result<()> {
        if let Some(m) = self.mcap {
            m.out.finish()?;
        }
        if let Some((guard, w)) = self.csv {
            guard.commit(w)?;
        }
        Ok(())
    }
}

/// A CSV cell: empty when not finite.
fn cell(w: &mut impl Write, x: f64) -> std::io::Result<()> {
    if x.is_finite() {
        write!(w, ",{x}")
    } else {
        w.write_all(b",")
    }
}

impl Sink for Outputs {
    fn verdict(
        &mut self,
        log_ns: u64,
        channel: u16,
        v: &Verdict,
        sample: Option<&Sample>,
        note: Option<&str>,
    ) -> anyhow::Result<()> {
        let reason = note.map_or_else(|| reason_text(v.reason), std::borrow::Cow::Borrowed);
        self.summary.verdict(log_ns, v, &reason);
        let source = self
            .topics
            .get(usize::from(channel))
            .map_or("", String::as_str);
        if let Some(m) = self.mcap.as_mut() {
            self.buf.clear();
            serde_json::to_writer(
                &mut self.buf,
                &VerdictMsg::new(log_ns, source, v, sample, note),
            )?;
            m.out.write(m.verdict, log_ns, &self.buf)?;
            if log_ns >= m.next_scene_ns {
                m.next_scene_ns = log_ns.saturating_add(m.scene_period_ns);
                self.buf.clear();
                serde_json::to_writer(&mut self.buf, &scene::update(log_ns, v, sample))?;
                m.out.write(m.scene, log_ns, &self.buf)?;
            }
        }
        if let Some((_, w)) = self.csv.as_mut() {
            let com = sample.map_or([f64::NAN; 3], |s| [s.com.x, s.com.y, s.com.z]);
            write!(w, "{log_ns}")?;
            cell(w, v.t)?;
            write!(
                w,
                ",{},{},{},{}",
                csv_text(source),
                class_name(v.class),
                csv_text(&reason),
                phase_name(v.phase)
            )?;
            for x in [
                com[0],
                com[1],
                com[2],
                v.xcom[0],
                v.xcom[1],
                v.com_margin,
                v.xcom_margin,
                v.capture_margin,
                v.zmp[0],
                v.zmp[1],
                v.zmp_margin,
                v.cop[0],
                v.cop[1],
                v.cop_margin,
                v.mos_ml[0],
                v.mos_ml[1],
                v.step_length_required,
                v.landing_margin,
                v.potential_energy,
            ] {
                cell(w, x)?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }

    fn channel(&mut self, id: u16, topic: &str) {
        let i = usize::from(id);
        if self.topics.len() <= i {
            self.topics.resize(i + 1, String::new());
        }
        topic.clone_into(&mut self.topics[i]);
    }

    fn event(&mut self, e: &GaitEvent) -> anyhow::Result<()> {
        self.summary.event(e);
        if let Some(m) = self.mcap.as_mut() {
            let msg = GaitEventMsg {
                timestamp: Time::from_seconds(e.t),
                label: format!("{:?}", e.kind),
                context: format!("{:?}", e.side),
            };
            m.out.write(
                m.events,
                Time::from_seconds(e.detected_at).to_nanos(),
                &serde_json::to_vec(&msg)?,
            )?;
        }
        Ok(())
    }
}

/// Quotes a CSV field when it holds a comma or a quote.
fn csv_text(s: &str) -> std::borrow::Cow<'_, str> {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"")).into()
    } else {
        s.into()
    }
}
