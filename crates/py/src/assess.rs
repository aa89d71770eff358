//! The facade over whole recordings: [`poise::Assessor`] on arrays of samples, and the
//! marker front end + assessor on arrays of marker frames (verdicts, gait events, steps).

use nalgebra::{Vector2, Vector3};
use poise::{
    Assessor, AssessorSettings, Contact, FootSample, FrontEndSettings, MAX_PLATES, MarkerFrontEnd,
    MarkerMap, Preset, Role, Sample, Subject,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Col, Flat, Table, column, column_in, row, rows_in, same_length};
use crate::chunked::{self, Plan};
use crate::error::{Error, Result};
use crate::recording;
use crate::settings::merged;

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Contacts: bools (on/off) or codes 0 unknown, 1 off, 2 on, 3 heel, 4 toe.
fn contacts(what: &str, obj: Option<&Bound<'_, PyAny>>, n: usize) -> Result<Vec<Contact>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(vec![Contact::Unknown; n]);
    };
    let codes = column(what, obj, n)?;
    codes
        .iter()
        .enumerate()
        .map(|(i, c)| match *c as i64 {
            _ if !c.is_finite() || c.fract() != 0.0 => {
                Err(Error::at(i, format!("{what}: {c} is not a contact code")))
            }
            0 => Ok(Contact::Unknown),
            1 => Ok(Contact::Off),
            2 => Ok(Contact::On),
            3 => Ok(Contact::Heel),
            4 => Ok(Contact::Toe),
            _ => Err(Error::at(
                i,
                format!(
                    "{what}: {c} is not a contact code (0 unknown, 1 off, 2 on, 3 heel, 4 toe)"
                ),
            )),
        })
        .collect()
}

/// The subject: the default, `Subject.from_height` when only mass/height are given, the
/// rest laid over by serde.
pub(crate) fn subject(obj: Option<&Bound<'_, PyAny>>) -> Result<Subject> {
    let Some(d) = obj.filter(|o| !o.is_none()) else {
        return Ok(Subject::default());
    };
    let get = |k: &str| -> Result<Option<f64>> {
        Ok(match d.get_item(k) {
            Ok(v) if !v.is_none() => Some(
                v.extract::<f64>()
                    .map_err(|_| Error::settings("subject", format!("{k} must be a number")))?,
            ),
            _ => None,
        })
    };
    let base = match (get("mass")?, get("height")?) {
        (Some(m), Some(h)) => Subject::from_height(m, h),
        (Some(m), None) => Subject::from_height(m, Subject::default().height),
        (None, Some(h)) => Subject::from_height(Subject::default().mass, h),
        (None, None) => Subject::default(),
    };
    let s: Subject = crate::settings::merged_onto("subject", base, Some(d))?;
    s.validate().map_err(|e| Error::settings("subject", e))?;
    Ok(s)
}

fn assessor(
    subject_obj: Option<&Bound<'_, PyAny>>,
    settings: Option<&Bound<'_, PyAny>>,
) -> Result<Assessor> {
    let s: AssessorSettings = merged("settings", settings)?;
    Assessor::new(s, subject(subject_obj)?).map_err(|e| Error::settings("settings", e))
}

/// `(N, K)` rows in place, if given; N must be `n`.
fn optional_in<'py, const K: usize>(
    what: &str,
    obj: Option<&Bound<'py, PyAny>>,
    n: usize,
) -> Result<Option<Flat<'py>>> {
    match obj.filter(|o| !o.is_none()) {
        None => Ok(None),
        Some(o) => {
            let (m, f) = rows_in::<K>(what, o)?;
            same_length(n, &[(what, m)])?;
            Ok(Some(f))
        }
    }
}

/// The samples' arrays, checked, read in place with the GIL released (row-major
/// float64: t (N,), the rest (N, 3) or (N, 2)).
struct Inputs<'a> {
    t: &'a [f64],
    com: &'a [f64],
    left: &'a [f64],
    right: &'a [f64],
    velocity: Option<&'a [f64]>,
    acceleration: Option<&'a [f64]>,
    cop: Option<&'a [f64]>,
    left_contact: Vec<Contact>,
    right_contact: Vec<Contact>,
}

impl Inputs<'_> {
    /// Sample `i` (`i < n`, else a NaN sample the assessor refuses).
    fn sample(&self, i: usize) -> Sample {
        let get = |v: &[f64]| v3(row::<3>(v, i).unwrap_or([f64::NAN; 3]));
        let contact = |c: &[Contact]| c.get(i).copied().unwrap_or(Contact::Unknown);
        let feet = [
            FootSample::from_cop(get(self.left), contact(&self.left_contact)),
            FootSample::from_cop(get(self.right), contact(&self.right_contact)),
        ];
        let t = self.t.get(i).copied().unwrap_or(f64::NAN);
        let mut s = Sample::new(t, get(self.com), self.velocity.map(get), feet);
        s.com_acceleration = self.acceleration.map(get);
        s.cop = self
            .cop
            .and_then(|p| row::<2>(p, i))
            .map(|[x, y]| Vector2::new(x, y));
        s
    }
}

/// The Assessor over N samples given as arrays (one verdict per row, in order), on
/// `threads` threads in chunks whose seams are exact (see [`crate::chunked`]).
#[pyfunction]
#[pyo3(signature = (t, com, left_cop, right_cop, *, com_velocity=None, com_acceleration=None,
    left_contact=None, right_contact=None, cop=None, subject=None, settings=None, threads=None,
    min_chunk=Plan::MIN_CHUNK, warmup=Plan::WARMUP))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn assess<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    com: &Bound<'py, PyAny>,
    left_cop: &Bound<'py, PyAny>,
    right_cop: &Bound<'py, PyAny>,
    com_velocity: Option<&Bound<'py, PyAny>>,
    com_acceleration: Option<&Bound<'py, PyAny>>,
    left_contact: Option<&Bound<'py, PyAny>>,
    right_contact: Option<&Bound<'py, PyAny>>,
    cop: Option<&Bound<'py, PyAny>>,
    subject: Option<&Bound<'py, PyAny>>,
    settings: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    min_chunk: usize,
    warmup: usize,
) -> Result<Bound<'py, PyDict>> {
    let plan = Plan::new(threads, min_chunk, warmup)?;
    let a = assessor(subject, settings)?;
    let (n, c) = rows_in::<3>("com", com)?;
    let ts = column_in("t", t, n)?;
    let (nl, l) = rows_in::<3>("left_cop", left_cop)?;
    let (nr, r) = rows_in::<3>("right_cop", right_cop)?;
    same_length(n, &[("left_cop", nl), ("right_cop", nr)])?;
    let v = optional_in::<3>("com_velocity", com_velocity, n)?;
    let acc = optional_in::<3>("com_acceleration", com_acceleration, n)?;
    let cp = optional_in::<2>("cop", cop, n)?;
    let inputs = Inputs {
        t: ts.slice(),
        com: c.slice(),
        left: l.slice(),
        right: r.slice(),
        velocity: v.as_ref().map(Flat::slice),
        acceleration: acc.as_ref().map(Flat::slice),
        cop: cp.as_ref().map(Flat::slice),
        left_contact: contacts("left_contact", left_contact, n)?,
        right_contact: contacts("right_contact", right_contact, n)?,
    };
    let (cols, seams) = py.detach(|| chunked::run(&a, n, |i| inputs.sample(i), plan));
    let d = cols.into_dict(py)?;
    seams.put(&d)?;
    Ok(d)
}

/// A marker preset by name, with the names the CLI's `--markers` accepts.
pub(crate) fn preset(name: &str) -> Result<Preset> {
    Ok(
        match name
            .to_ascii_lowercase()
            .replace(['-', '_', ' '], "")
            .as_str()
        {
            "any" => Preset::Any,
            "plugingait" | "pig" => Preset::PlugInGait,
            "isb" => Preset::Isb,
            "hbm2" => Preset::Hbm2,
            "opensim" => Preset::OpenSim,
            "fullbody2009" | "fullbody" => Preset::FullBody2009,
            _ => {
                return Err(Error::input(
                    "preset",
                    format!(
                        "unknown preset {name:?}; known: any, plug-in-gait, isb, hbm2, opensim, fullbody2009"
                    ),
                ));
            }
        },
    )
}

fn role(name: &str) -> Option<Role> {
    let key = name.to_ascii_lowercase().replace(['_', '-'], " ");
    Role::ALL
        .into_iter()
        .find(|r| r.name().to_ascii_lowercase() == key)
}

/// Marker frames → front end (CoM, CoPs, contacts, events) → Assessor, whole recording.
#[pyfunction]
#[pyo3(signature = (labels, markers, rate, *, t0=0.0, plates=None, subject=None, preset="any",
    mapping=None, settings=None, front_end=None, threads=None, min_chunk=Plan::MIN_CHUNK,
    warmup=Plan::WARMUP))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn assess_markers<'py>(
    py: Python<'py>,
    labels: Vec<String>,
    markers: &Bound<'py, PyAny>,
    rate: f64,
    t0: f64,
    plates: Option<&Bound<'py, PyAny>>,
    subject: Option<&Bound<'py, PyAny>>,
    preset: &str,
    mapping: Option<&Bound<'py, PyDict>>,
    settings: Option<&Bound<'py, PyAny>>,
    front_end: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    min_chunk: usize,
    warmup: usize,
) -> Result<Bound<'py, PyDict>> {
    let plan = Plan::new(threads, min_chunk, warmup)?;
    let (frames, m, data) = crate::arrays::cube_in("markers", markers, 3)?;
    if m != labels.len() {
        return Err(Error::input(
            "markers",
            format!("has {m} markers per frame, labels has {}", labels.len()),
        ));
    }
    let mut map = MarkerMap::resolve(self::preset(preset)?, labels.iter().map(String::as_str));
    if let Some(d) = mapping {
        for (k, v) in d.iter() {
            let rn: String = k.extract()?;
            let label: String = v.extract()?;
            let r = role(&rn).ok_or_else(|| {
                let known: Vec<&str> = Role::ALL.iter().map(|r| r.name()).collect();
                Error::input(
                    "mapping",
                    format!("unknown role {rn:?}; known: {}", known.join(", ")),
                )
            })?;
            if !map.map_label(r, &label, labels.iter().map(String::as_str)) {
                return Err(Error::MissingMarker(format!(
                    "mapping: no marker labelled {label:?} for {rn}"
                )));
            }
        }
    }
    if let Err(e) = map.check() {
        return Err(Error::MissingMarker(format!(
            "markers: {e} (labels: {})",
            labels.join(", ")
        )));
    }
    let fe: FrontEndSettings = merged("front_end", front_end)?;
    let front = MarkerFrontEnd::new(fe, map, rate).map_err(|e| Error::settings("front_end", e))?;
    let a = assessor(subject, settings)?;
    let pl = match plates.filter(|o| !o.is_none()) {
        None => None,
        Some(o) => {
            let (pf, np, pd) = crate::arrays::cube("plates", o, 5)?;
            if pf != frames || np > MAX_PLATES {
                return Err(Error::input(
                    "plates",
                    format!(
                        "expected shape ({frames}, P <= {MAX_PLATES}, 5): fx, fy, fz (N), cop x, y (m); got ({pf}, {np}, 5)"
                    ),
                ));
            }
            Some((np, pd))
        }
    };
    let (markers, _) = data.slice().as_chunks::<3>();
    let frames = recording::Frames {
        markers,
        count: m,
        plates: pl.as_ref().map(|(np, pd)| (*np, pd.as_slice())),
        t0,
        rate,
        len: frames,
    };
    let (cols, seams, ev) = py.detach(|| recording::assess(frames, &front, &a, plan));
    let d = PyDict::new(py);
    let verdicts = cols.into_dict(py)?;
    seams.put(&verdicts)?;
    d.set_item("verdicts", verdicts)?;
    let (events, steps) = ev.into_dicts(py)?;
    d.set_item("events", events)?;
    d.set_item("steps", steps)?;
    Ok(d)
}

/// Gait events and step metrics collected from the front end.
#[derive(Default)]
pub(crate) struct Events {
    events: Vec<poise::GaitEvent>,
    steps: Vec<poise::StepMetrics>,
}

fn side_code(s: poise::Side) -> i8 {
    i8::try_from(poise::side_index(s)).unwrap_or(-1)
}

impl Events {
    /// Keeps the events and the step of one frame.
    pub(crate) fn take(&mut self, o: &poise::FrameOutput) {
        self.events.extend(o.events.iter().copied());
        self.steps.extend(o.step);
    }

    fn into_dicts(self, py: Python<'_>) -> Result<(Bound<'_, PyDict>, Bound<'_, PyDict>)> {
        let mut s = Table::default();
        let st = &self.steps;
        s.put(
            "side",
            Col::Code(st.iter().map(|x| side_code(x.side)).collect()),
        )
        .f("t", st.iter().map(|x| x.t).collect())
        .f("length", st.iter().map(|x| x.length).collect())
        .f("width", st.iter().map(|x| x.width).collect())
        .f("duration", st.iter().map(|x| x.duration).collect())
        .f(
            "double_support_share",
            st.iter().map(|x| x.double_support_share).collect(),
        );
        Ok((events_of(py, &self.events)?, s.into_dict(py)?))
    }
}

/// Gait events as columns: kind, side, detector as codes; t and detected_at (s).
pub(crate) fn events_of<'py>(
    py: Python<'py>,
    ev: &[poise::GaitEvent],
) -> Result<Bound<'py, PyDict>> {
    let kind = |k: poise::EventKind| match k {
        poise::EventKind::FootStrike => 0,
        poise::EventKind::FootOff => 1,
        poise::EventKind::HeelRise => 2,
        #[allow(unreachable_patterns)]
        _ => -1,
    };
    let det = |d: poise::Detector| match d {
        poise::Detector::HeelToe => 0,
        poise::Detector::Zeni => 1,
        poise::Detector::Force => 2,
        #[allow(unreachable_patterns)]
        _ => -1,
    };
    let mut e = Table::default();
    e.put("kind", Col::Code(ev.iter().map(|x| kind(x.kind)).collect()))
        .put(
            "side",
            Col::Code(ev.iter().map(|x| side_code(x.side)).collect()),
        )
        .f("t", ev.iter().map(|x| x.t).collect())
        .f("detected_at", ev.iter().map(|x| x.detected_at).collect())
        .put(
            "detector",
            Col::Code(ev.iter().map(|x| det(x.detector)).collect()),
        );
    e.into_dict(py)
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(assess, m)?)?;
    m.add_function(wrap_pyfunction!(assess_markers, m)?)?;
    Ok(())
}
