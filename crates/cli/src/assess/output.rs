//! The outputs of `poise assess`: verdict MCAP (verdicts in CDR or JSON, Foxglove scene
//! entities at a set rate, the detected gait events), CSV, and the summary counts. Files
//! are written through a temporary name and renamed only when complete. The per-sample
//! path reuses its buffers: after the first samples it does not allocate.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use poise::{GaitEvent, Sample, Subject, Verdict};

use super::engine::Sink;
use super::scene::{self, SceneWriter};
use super::summary::{Summary, detector_name};
use crate::mcap_io::{AtomicFile, Compression, McapOut};
use crate::schema::{self, GaitEventMsg, Time};
use crate::verdict::{
    VerdictEncoding, VerdictMsg, append_verdict_cdr, class_name, phase_name, write_json,
    write_reason, write_substitutions,
};

/// Topic of the verdicts.
pub const VERDICT_TOPIC: &str = "/poise/verdict";
/// Topic of the Foxglove scene.
pub const SCENE_TOPIC: &str = "/poise/scene";
/// Topic of the gait events detected by the core.
pub const EVENT_TOPIC: &str = "/poise/events";

/// Default scene rate, updates per second of log time: smooth in Foxglove's 3-D panel,
/// a few percent of a 1 kHz log's messages.
pub const DEFAULT_SCENE_RATE: f64 = 30.0;

/// How the verdict MCAP is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputSettings {
    /// Chunk compression. Default LZ4 (~234 MB per 10⁶ CDR verdicts with the 30 Hz
    /// CDR scene; zstd ~108 MB and slower; none ~483 MB and faster).
    pub compression: Compression,
    /// Compression level: 0 for the default (zstd's own; LZ4's fast mode at acceleration
    /// 4); zstd 1–22; LZ4 1–2 acceleration 1, 3–12 LZ4 HC.
    pub compression_level: u32,
    /// Verdict encoding, also the scene's. Default CDR (`poise/msg/Verdict`, with a
    /// `foxglove_msgs/msg/SceneUpdate` CDR scene).
    pub verdict_encoding: VerdictEncoding,
    /// Scene updates per second of log time, Hz; 0 writes one with every verdict; `None`
    /// writes no scene channel. Default [`DEFAULT_SCENE_RATE`]. A scene is written with
    /// the first verdict and then with the first verdict at least 1/rate after the last.
    pub scene_rate: Option<f64>,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            compression: Compression::Lz4,
            compression_level: 0,
            verdict_encoding: VerdictEncoding::Cdr,
            scene_rate: Some(DEFAULT_SCENE_RATE),
        }
    }
}

/// An invalid output setting: which field and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputSettingsError {
    /// The field.
    pub field: &'static str,
    /// What is wrong.
    pub reason: &'static str,
}

impl std::fmt::Display for OutputSettingsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.reason)
    }
}

impl std::error::Error for OutputSettingsError {}

impl OutputSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// `scene_rate` negative or not finite.
    pub fn validate(&self) -> Result<(), OutputSettingsError> {
        match self.scene_rate {
            Some(r) if !(r.is_finite() && r >= 0.0) => Err(OutputSettingsError {
                field: "scene_rate",
                reason: "must be finite and >= 0 Hz",
            }),
            _ => Ok(()),
        }
    }
}

struct McapSink {
    out: McapOut,
    encoding: VerdictEncoding,
    verdict: u16,
    scene: Option<u16>,
    events: u16,
    scene_period_ns: u64,
    next_scene_ns: u64,
}

/// The CSV columns.
pub const CSV_HEADER: &str = "log_time_ns,t,source,class,reason,phase,com_x,com_y,com_z,xcom_x,xcom_y,com_margin,xcom_margin,\
capture_margin,zmp_x,zmp_y,zmp_margin,cop_x,cop_y,cop_margin,mos_ml_left,mos_ml_right,step_length_required,landing_margin,potential_energy,\
substitutions";

/// Reused per-sample buffers.
#[derive(Default)]
struct Buffers {
    bytes: Vec<u8>,
    reason: String,
    /// The reason whose text `reason` holds (`None`: a note, or nothing yet): a run of
    /// verdicts with one reason writes its text once.
    reason_of: Option<poise::Reason>,
    scene: SceneWriter,
}

/// Verdict outputs.
pub struct Outputs {
    mcap: Option<McapSink>,
    csv: Option<(AtomicFile, BufWriter<File>)>,
    /// Topic names by channel id (for the `source` field).
    pub topics: Vec<String>,
    /// The counts.
    pub summary: Summary,
    /// The subject being assessed (d_h and foot geometry of the scene outlines).
    pub subject: Subject,
    buf: Buffers,
}

impl std::fmt::Debug for Outputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Outputs")
            .field("verdicts", &self.summary.verdicts)
            .finish_non_exhaustive()
    }
}

impl Outputs {
    /// Opens the requested outputs.
    ///
    /// # Errors
    /// Invalid settings, or an output that cannot be created.
    pub fn create(
        mcap: Option<&Path>,
        csv: Option<&Path>,
        settings: &OutputSettings,
    ) -> anyhow::Result<Self> {
        settings.validate()?;
        let mcap = match mcap {
            Some(p) => {
                let mut out = McapOut::create_with_level(
                    p,
                    settings.compression,
                    settings.compression_level,
                )?;
                let (name, schema_enc, schema_text, enc) = settings.verdict_encoding.channel();
                let verdict =
                    out.channel(VERDICT_TOPIC, name, schema_enc, schema_text.as_bytes(), enc)?;
                let scene = match settings.scene_rate {
                    Some(_) => {
                        let (name, schema_enc, text, enc) =
                            scene::scene_channel(settings.verdict_encoding);
                        Some(out.channel(SCENE_TOPIC, name, schema_enc, text.as_bytes(), enc)?)
                    }
                    None => None,
                };
                let events =
                    out.json_channel(EVENT_TOPIC, schema::GAIT_EVENT, schema::EVENT_SCHEMA)?;
                let scene_period_ns = match settings.scene_rate {
                    Some(r) if r > 0.0 => (1e9 / r) as u64,
                    _ => 0,
                };
                Some(McapSink {
                    out,
                    encoding: settings.verdict_encoding,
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
        let mut buf = Buffers {
            scene: SceneWriter::new(settings.verdict_encoding),
            ..Buffers::default()
        };
        buf.bytes.reserve(4096);
        Ok(Self {
            mcap,
            csv,
            topics: Vec::new(),
            summary: Summary::default(),
            subject: Subject::default(),
            buf,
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
        let b = &mut self.buf;
        match note {
            Some(n) => {
                b.reason.clear();
                b.reason.push_str(n);
                b.reason_of = None;
            }
            None if b.reason_of == Some(v.reason) => {}
            None => {
                write_reason(v.reason, &mut b.reason);
                b.reason_of = Some(v.reason);
            }
        }
        let reason = b.reason.as_str();
        self.summary.verdict(log_ns, v, reason);
        let source = self
            .topics
            .get(usize::from(channel))
            .map_or("", String::as_str);
        if let Some(m) = self.mcap.as_mut() {
            match m.encoding {
                VerdictEncoding::Cdr => {
                    m.out.write_with(m.verdict, log_ns, |out| {
                        append_verdict_cdr(log_ns, source, v, sample, reason, out);
                    })?;
                }
                VerdictEncoding::Json => {
                    let msg = VerdictMsg::new(log_ns, source, v, sample, Some(reason));
                    b.bytes.clear();
                    write_json(&msg, &mut b.bytes);
                    m.out.write(m.verdict, log_ns, &b.bytes)?;
                }
            }
            if let Some(ch) = m.scene
                && log_ns >= m.next_scene_ns
            {
                m.next_scene_ns = log_ns.saturating_add(m.scene_period_ns);
                let mut scene = Ok(());
                m.out.write_with(ch, log_ns, |out| {
                    scene = b.scene.write(log_ns, v, sample, &self.subject, out);
                })?;
                scene?;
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
                csv_text(reason),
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
            // Names, `;`-separated (empty: none): readable in a spreadsheet, and
            // `str.contains("SACR for")` in pandas; none holds a comma.
            w.write_all(b",")?;
            write_substitutions(v.substitutions.0, w)?;
            w.write_all(b"\n")?;
        }
        Ok(())
    }

    fn subject(&mut self, s: &Subject) {
        self.subject = *s;
    }

    fn channel(&mut self, id: u16, topic: &str) {
        let i = usize::from(id);
        if self.topics.len() <= i {
            self.topics.resize(i + 1, String::new());
        }
        topic.clone_into(&mut self.topics[i]);
    }

    fn mapping_substitutions(&mut self, bits: u32) {
        self.summary.mapping_substitutions(bits);
    }

    fn event(&mut self, e: &GaitEvent) -> anyhow::Result<()> {
        self.summary.event(e);
        if let Some(m) = self.mcap.as_mut() {
            let msg = GaitEventMsg {
                timestamp: Time::from_seconds(e.t),
                label: format!("{:?}", e.kind),
                context: format!("{:?}", e.side),
                detector: Some(detector_name(e.detector).to_owned()),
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
