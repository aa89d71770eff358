//! Files, through the CLI's library (no second MCAP or C3D implementation): C3D/TRC
//! import, poise's MCAP recordings in and out, and `assess_mcap`, which runs exactly the
//! CLI's `poise assess` pipeline into arrays.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use mcap::records::{Channel, MessageHeader, SchemaHeader};
use poise_cli::assess::{Engine, EngineSettings, Run, Sink};
use poise_cli::import::{Recording, SubjectInfo, read_c3d, read_trc};
use poise_cli::mcap_io::{self, Compression, ReadEnd, SkippedChunk, Visitor};
use poise_cli::schema::{self, ForceSample, GaitEventMsg, MarkerFrame, Time, Vec3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use crate::arrays::{Col, Table, array2, cube, vector};
use crate::error::{Error, Result};
use crate::settings::{merged, to_py};
use crate::verdicts::VerdictColumns;

fn err(path: &str) -> impl Fn(anyhow::Error) -> Error + '_ {
    move |e| Error::file(path, format!("{e:#}"))
}

/// Recording → dict: labels, rate (Hz), t (s), markers (F, M, 3) m with NaN where
/// missing, events, forces, subject.
fn recording_dict<'py>(py: Python<'py>, r: &Recording) -> Result<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let f = r.frames.len();
    let m = r.labels.len();
    let mut flat = Vec::with_capacity(f * m * 3);
    for row in &r.frames {
        for j in 0..m {
            let p = row.get(j).copied().flatten().unwrap_or([f64::NAN; 3]);
            flat.extend_from_slice(&p);
        }
    }
    let arr = numpy::ndarray::Array3::from_shape_vec((f, m, 3), flat)
        .map_err(|e| Error::input("markers", e))?;
    d.set_item("labels", r.labels.clone())?;
    d.set_item("rate", r.rate)?;
    d.set_item(
        "t",
        numpy::IntoPyArray::into_pyarray(
            numpy::ndarray::Array1::from((0..f).map(|i| r.frame_time(i)).collect::<Vec<_>>()),
            py,
        ),
    )?;
    d.set_item("markers", numpy::IntoPyArray::into_pyarray(arr, py))?;
    d.set_item("events", events_dict(py, &r.events)?)?;
    let forces = PyList::empty(py);
    for plate in &r.forces {
        forces.append(forces_dict(py, plate)?)?;
    }
    d.set_item("forces", forces)?;
    let subj = serde_json::to_value(&r.subject).map_err(|e| Error::input("subject", e))?;
    d.set_item("subject", to_py(py, &subj)?)?;
    d.set_item("axes", r.axes.clone())?;
    Ok(d)
}

fn events_dict<'py>(py: Python<'py>, ev: &[GaitEventMsg]) -> Result<Bound<'py, PyDict>> {
    let mut t = Table::default();
    t.f("t", ev.iter().map(|e| e.timestamp.seconds()).collect())
        .put(
            "label",
            Col::S(ev.iter().map(|e| e.label.clone()).collect()),
        )
        .put(
            "context",
            Col::S(ev.iter().map(|e| e.context.clone()).collect()),
        );
    t.into_dict(py)
}

fn v3(v: Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn forces_dict<'py>(py: Python<'py>, s: &[ForceSample]) -> Result<Bound<'py, PyDict>> {
    let mut t = Table::default();
    t.f("t", s.iter().map(|x| x.timestamp.seconds()).collect())
        .fk("force", s.iter().map(|x| v3(x.force)).collect())
        .fk("moment", s.iter().map(|x| v3(x.moment)).collect())
        .fk(
            "cop",
            s.iter().map(|x| x.cop.map_or([f64::NAN; 3], v3)).collect(),
        );
    t.into_dict(py)
}

/// Reads a C3D (or OpenSim TRC) recording into SI units and the task-space frame.
#[pyfunction]
pub(crate) fn import_c3d<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> Result<Bound<'py, PyDict>> {
    let p = path.display().to_string();
    let is_trc = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("trc"));
    let rec = py
        .detach(|| {
            if is_trc {
                read_trc(&path, None)
            } else {
                read_c3d(&path)
            }
        })
        .map_err(err(&p))?;
    recording_dict(py, &rec)
}

/// Collects every message of an MCAP file by topic.
#[derive(Default)]
struct Collect {
    schemas: BTreeMap<u16, (String, String)>,
    channels: BTreeMap<u16, (String, String, String)>,
    frames: Vec<(u64, MarkerFrame)>,
    events: Vec<GaitEventMsg>,
    forces: BTreeMap<u32, Vec<ForceSample>>,
    subject: Option<Value>,
    other: BTreeMap<String, Vec<(u64, Value)>>,
    skipped: Vec<String>,
}

impl Visitor for Collect {
    fn schema(&mut self, h: &SchemaHeader, _data: &[u8]) {
        self.schemas
            .insert(h.id, (h.name.clone(), h.encoding.clone()));
    }

    fn channel(&mut self, c: &Channel) {
        let schema = self
            .schemas
            .get(&c.schema_id)
            .map_or_else(String::new, |s| s.0.clone());
        self.channels
            .insert(c.id, (c.topic.clone(), schema, c.message_encoding.clone()));
    }

    fn message(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        let Some((topic, schema_name, enc)) = self.channels.get(&h.channel_id).cloned() else {
            return Ok(());
        };
        // Verdicts are CDR by default (`poise assess`), JSON on request: both arrive as the
        // same JSON value, so the columns do not depend on the encoding.
        if poise_cli::verdict::is_verdict_schema(&schema_name) {
            let v = poise_cli::verdict::decode(&enc, data)
                .map_err(|e| anyhow::anyhow!("{topic} at {} ns: {e}", h.log_time))?;
            let value = serde_json::to_value(&v)
                .map_err(|e| anyhow::anyhow!("{topic} at {} ns: {e}", h.log_time))?;
            self.other
                .entry(topic.clone())
                .or_default()
                .push((h.log_time, value));
            return Ok(());
        }
        if enc != "json" {
            if !self.skipped.iter().any(|s| s.starts_with(&topic)) {
                self.skipped
                    .push(format!("{topic}: {enc} messages are not decoded here"));
            }
            return Ok(());
        }
        let bad = |e: serde_json::Error| anyhow::anyhow!("{topic} at {} ns: {e}", h.log_time);
        match schema_name.as_str() {
            schema::MARKER_FRAME => self
                .frames
                .push((h.log_time, serde_json::from_slice(data).map_err(bad)?)),
            schema::GAIT_EVENT => self.events.push(serde_json::from_slice(data).map_err(bad)?),
            schema::FORCE_SAMPLE => {
                let s: ForceSample = serde_json::from_slice(data).map_err(bad)?;
                self.forces.entry(s.plate).or_default().push(s);
            }
            schema::SUBJECT => self.subject = Some(serde_json::from_slice(data).map_err(bad)?),
            _ => self
                .other
                .entry(topic.clone())
                .or_default()
                .push((h.log_time, serde_json::from_slice(data).map_err(bad)?)),
        }
        Ok(())
    }

    fn chunk_skipped(&mut self, s: &SkippedChunk) {
        self.skipped.push(format!(
            "damaged chunk at byte {} skipped: {:?}",
            s.offset, s.reason
        ));
    }
}

fn end_text(e: &ReadEnd) -> String {
    match e {
        ReadEnd::Complete => "complete".to_owned(),
        ReadEnd::Truncated { offset } => format!("truncated at byte {offset}"),
        ReadEnd::Corrupt { offset, reason } => format!("corrupt at byte {offset}: {reason}"),
    }
}

fn open(path: &Path, p: &str) -> Result<BufReader<File>> {
    File::open(path)
        .map(BufReader::new)
        .map_err(|e| Error::file(p, e))
}

/// Flattens JSON messages into columns: numbers (null → NaN) and bools as arrays,
/// strings as lists, nested objects as `a.b`, fixed arrays as `a.0`, `a.1`.
fn columns<'py>(py: Python<'py>, msgs: &[(u64, Value)]) -> Result<Bound<'py, PyDict>> {
    let mut flat: BTreeMap<String, Vec<Value>> = BTreeMap::new();
    for (i, (_, v)) in msgs.iter().enumerate() {
        let mut row = BTreeMap::new();
        flatten("", v, &mut row);
        for (k, x) in row {
            let col = flat.entry(k).or_insert_with(|| vec![Value::Null; i]);
            col.resize(i, Value::Null);
            col.push(x);
        }
    }
    let d = PyDict::new(py);
    d.set_item(
        "log_time_ns",
        msgs.iter().map(|(t, _)| *t).collect::<Vec<u64>>(),
    )?;
    for (k, mut col) in flat {
        col.resize(msgs.len(), Value::Null);
        if col.iter().all(|x| x.is_number() || x.is_null()) {
            let v: Vec<f64> = col.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect();
            d.set_item(
                k,
                numpy::IntoPyArray::into_pyarray(numpy::ndarray::Array1::from(v), py),
            )?;
        } else {
            let items = col
                .iter()
                .map(|x| to_py(py, x))
                .collect::<Result<Vec<_>>>()?;
            d.set_item(k, items)?;
        }
    }
    Ok(d)
}

fn flatten(prefix: &str, v: &Value, out: &mut BTreeMap<String, Value>) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                flatten(&key(k), x, out);
            }
        }
        Value::Array(a) if a.len() <= 4 && a.iter().all(|x| !x.is_object()) => {
            for (i, x) in a.iter().enumerate() {
                flatten(&key(&i.to_string()), x, out);
            }
        }
        _ => {
            out.insert(prefix.to_owned(), v.clone());
        }
    }
}

/// Reads a poise MCAP log: the recording (markers, events, force plates, subject) in the
/// form of [`import_c3d`], plus every other JSON topic as columns.
#[pyfunction]
pub(crate) fn read_mcap<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
) -> Result<Bound<'py, PyDict>> {
    let p = path.display().to_string();
    let input = open(&path, &p)?;
    let (c, end) = py
        .detach(|| {
            let mut c = Collect::default();
            mcap_io::read_mcap(input, &mut c).map(|end| (c, end))
        })
        .map_err(err(&p))?;
    if c.channels.is_empty() && !end.is_complete() {
        return Err(Error::file(
            &p,
            format!("not a readable MCAP file ({})", end_text(&end)),
        ));
    }
    let mut labels: Vec<String> = Vec::new();
    for (_, f) in &c.frames {
        for m in &f.markers {
            if !labels.contains(&m.name) {
                labels.push(m.name.clone());
            }
        }
    }
    let rate = match c.frames.as_slice() {
        [a, .., b] => {
            (c.frames.len() - 1) as f64 / (b.1.timestamp.seconds() - a.1.timestamp.seconds())
        }
        _ => f64::NAN,
    };
    let rec = Recording {
        rate,
        start: c.frames.first().map_or(0.0, |f| f.1.timestamp.seconds()),
        frames: c
            .frames
            .iter()
            .map(|(_, f)| {
                labels
                    .iter()
                    .map(|l| {
                        f.markers
                            .iter()
                            .find(|m| &m.name == l)
                            .and_then(|m| m.position.map(v3))
                    })
                    .collect()
            })
            .collect(),
        labels,
        events: c.events.clone(),
        forces: c.forces.values().cloned().collect(),
        ..Recording::default()
    };
    let d = recording_dict(py, &rec)?;
    // Exact frame times from the messages (the recording's start + i/rate is rounded).
    let t: Vec<f64> = c
        .frames
        .iter()
        .map(|(_, f)| f.timestamp.seconds())
        .collect();
    d.set_item(
        "t",
        numpy::IntoPyArray::into_pyarray(numpy::ndarray::Array1::from(t), py),
    )?;
    d.set_item(
        "log_time_ns",
        c.frames.iter().map(|(t, _)| *t).collect::<Vec<u64>>(),
    )?;
    d.set_item(
        "subject",
        c.subject
            .as_ref()
            .map_or_else(|| Ok(py.None().into_bound(py)), |s| to_py(py, s))?,
    )?;
    let topics = PyDict::new(py);
    for (k, v) in &c.other {
        topics.set_item(k, columns(py, v)?)?;
    }
    d.set_item("topics", topics)?;
    d.set_item("end", end_text(&end))?;
    d.set_item("skipped", c.skipped)?;
    Ok(d)
}

/// Writes a recording dict (the form [`import_c3d`] and [`read_mcap`] return) as a poise
/// MCAP log: `/markers` (`poise.MarkerFrame`), `/events`, `/force/<n>`, `/subject`.
#[pyfunction]
#[pyo3(signature = (path, recording, *, compression="zstd"))]
pub(crate) fn write_mcap(
    py: Python<'_>,
    path: std::path::PathBuf,
    recording: &Bound<'_, PyDict>,
    compression: &str,
) -> Result<usize> {
    let p = path.display().to_string();
    let get = |k: &str| -> Result<Bound<'_, PyAny>> {
        recording
            .get_item(k)?
            .ok_or_else(|| Error::input("recording", format!("missing key {k:?}")))
    };
    let labels: Vec<String> = get("labels")?.extract()?;
    let (f, m, data) = cube("recording['markers']", &get("markers")?, 3)?;
    if m != labels.len() {
        return Err(Error::input(
            "recording['markers']",
            format!("has {m} markers per frame, labels has {}", labels.len()),
        ));
    }
    let t = vector("recording['t']", &get("t")?)?;
    if t.len() != f {
        return Err(Error::input(
            "recording['t']",
            format!("has {} times for {f} frames", t.len()),
        ));
    }
    let frames = (0..f)
        .map(|i| {
            (0..m)
                .map(|j| {
                    let k = (i * m + j) * 3;
                    let pt = [data[k], data[k + 1], data[k + 2]];
                    pt.iter().all(|x| x.is_finite()).then_some(pt)
                })
                .collect()
        })
        .collect();
    let rate = match t.as_slice() {
        [a, .., b] => (f - 1) as f64 / (b - a),
        _ => 100.0,
    };
    let mut events = Vec::new();
    if let Some(ev) = recording.get_item("events")?.filter(|e| !e.is_none()) {
        let et = vector("recording['events']['t']", &ev.get_item("t")?)?;
        let labels: Vec<String> = ev.get_item("label")?.extract()?;
        let ctx: Vec<String> = ev.get_item("context")?.extract()?;
        for ((t, label), context) in et.into_iter().zip(labels).zip(ctx) {
            events.push(GaitEventMsg {
                timestamp: Time::from_seconds(t),
                label,
                context,
                detector: None,
            });
        }
    }
    let subject: SubjectInfo = match recording.get_item("subject")?.filter(|s| !s.is_none()) {
        Some(s) => merged_subject(&s)?,
        None => SubjectInfo::default(),
    };
    let rec = Recording {
        rate,
        start: t.first().copied().unwrap_or(0.0),
        labels,
        frames,
        events,
        subject,
        axes: "x=+X y=+Y z=+Z".to_owned(),
        ..Recording::default()
    };
    let comp = match compression {
        "zstd" => Compression::Zstd,
        "lz4" => Compression::Lz4,
        "none" => Compression::None,
        _ => {
            return Err(Error::input(
                "compression",
                "expected \"zstd\", \"lz4\" or \"none\"",
            ));
        }
    };
    py.detach(|| rec.write_mcap(&path, comp)).map_err(err(&p))
}

fn merged_subject(s: &Bound<'_, PyAny>) -> Result<SubjectInfo> {
    let v = crate::settings::to_json("recording['subject']", s)?;
    let mut info = SubjectInfo::default();
    let num = |k: &str| v.get(k).and_then(Value::as_f64);
    info.mass = num("mass");
    info.height = num("height");
    info.leg_length = num("leg_length");
    if let Some(n) = v.get("name").and_then(Value::as_str) {
        info.name = n.to_owned();
    }
    if let Some(n) = v.get("source").and_then(Value::as_str) {
        info.source = n.to_owned();
    }
    Ok(info)
}

/// Collects what the CLI's engine emits.
struct Collector {
    log_ns: Vec<u64>,
    verdicts: VerdictColumns,
    com: Vec<[f64; 3]>,
    events: Vec<poise::GaitEvent>,
}

impl Sink for Collector {
    fn verdict(
        &mut self,
        log_ns: u64,
        _channel: u16,
        v: &poise::Verdict,
        sample: Option<&poise::Sample>,
        note: Option<&str>,
    ) -> anyhow::Result<()> {
        self.log_ns.push(log_ns);
        self.verdicts.push_noted(v, note);
        self.com
            .push(sample.map_or([f64::NAN; 3], |s| [s.com.x, s.com.y, s.com.z]));
        Ok(())
    }

    fn event(&mut self, e: &poise::GaitEvent) -> anyhow::Result<()> {
        self.events.push(*e);
        Ok(())
    }
}

/// Runs the CLI's `poise assess` pipeline on an MCAP log: one verdict per input sample.
#[pyfunction]
#[pyo3(signature = (path, *, preset="any", subject=None, settings=None, front_end=None))]
pub(crate) fn assess_mcap<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    preset: &str,
    subject: Option<&Bound<'py, PyAny>>,
    settings: Option<&Bound<'py, PyAny>>,
    front_end: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let p = path.display().to_string();
    let es = EngineSettings {
        preset: crate::assess::preset(preset)?,
        roles: Vec::new(),
        subject: crate::assess::subject(subject)?,
        frontend: merged("front_end", front_end)?,
        assessor: merged("settings", settings)?,
        joints: poise_cli::joints::JointSettings::default(),
    };
    let engine = Engine::new(es).map_err(err(&p))?;
    let input = open(&path, &p)?;
    let from_log = subject.is_none_or(|s| s.is_none());
    let (sink, end, setup) = py
        .detach(move || -> anyhow::Result<_> {
            let sink = Collector {
                log_ns: Vec::new(),
                verdicts: VerdictColumns::with_capacity(0),
                com: Vec::new(),
                events: Vec::new(),
            };
            let mut run = Run::new(engine, sink);
            run.subject_from_log = from_log;
            let end = mcap_io::read_mcap(input, &mut run)?;
            run.finish()?;
            let setup = run.engine.setup_error.clone();
            Ok((run.sink, end, setup))
        })
        .map_err(err(&p))?;
    if sink.verdicts.len() == 0 && !end.is_complete() {
        return Err(Error::file(
            &p,
            format!("not a readable MCAP log ({})", end_text(&end)),
        ));
    }
    let d = PyDict::new(py);
    let n = sink.com.len();
    let v = sink.verdicts.into_dict(py)?;
    v.set_item("log_time_ns", sink.log_ns)?;
    v.set_item(
        "com",
        array2(py, n, 3, sink.com.into_iter().flatten().collect())?,
    )?;
    d.set_item("verdicts", v)?;
    d.set_item("events", crate::assess::events_of(py, &sink.events)?)?;
    d.set_item("end", end_text(&end))?;
    d.set_item("setup_error", setup)?;
    Ok(d)
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(import_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(read_mcap, m)?)?;
    m.add_function(wrap_pyfunction!(write_mcap, m)?)?;
    m.add_function(wrap_pyfunction!(assess_mcap, m)?)?;
    Ok(())
}
