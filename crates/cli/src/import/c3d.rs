//! C3D → [`Recording`] (c3dio): millimetres to metres, lab axes to task space, force
//! plates to force and centre of pressure per marker frame, events, subject parameters.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};

use anyhow::{Context, bail};
use c3dio::{C3d, ParameterData};

use super::axes;
use super::c3d_params::find_param;
use super::plates::plate_samples;
use super::recording::{Recording, SubjectInfo};
use crate::schema::{GaitEventMsg, Time};

/// Parses C3D bytes into a [`Recording`]. `source` names the file in messages.
///
/// # Errors
/// When the bytes are not a readable C3D file, or it has no marker frames. A panic
/// inside the C3D parser on malformed input is caught and reported as an error.
pub fn parse_c3d(bytes: &[u8], source: &str) -> anyhow::Result<Recording> {
    let c3d = catch_unwind(AssertUnwindSafe(|| {
        C3d::from_bytes(bytes).map_err(|e| format!("{e:?}"))
    }))
    .map_err(|_| anyhow::anyhow!("{source}: the C3D parser gave up on malformed data"))?
    .map_err(|e| anyhow::anyhow!("{source}: not a readable C3D file: {e}"))?;
    let pts = &c3d.points;
    let rate = f64::from(pts.frame_rate);
    if !(rate.is_finite() && rate > 0.0) {
        bail!("{source}: POINT:RATE is {rate}, not a frame rate");
    }
    let n_frames = pts.points.rows();
    let n_markers = pts.points.cols().min(pts.labels.len());
    if n_frames == 0 || n_markers == 0 {
        bail!("{source}: no marker frames ({n_frames} frames, {n_markers} labelled markers)");
    }
    let scale = unit_scale(&pts.units.iter().collect::<String>());
    let mut frames = Vec::with_capacity(n_frames);
    for f in 0..n_frames {
        let row = (0..n_markers)
            .map(|m| {
                let p = pts.points.get(f, m)?;
                let v = p.point.map(f64::from);
                // A negative residual flags an invalid point; all-zero is the usual filler.
                let missing = p.residual < 0.0 || v == [0.0; 3] || !v.iter().all(|c| c.is_finite());
                (!missing).then(|| v.map(|c| c * scale))
            })
            .collect();
        frames.push(row);
    }
    let labels: Vec<String> = pts.labels[..n_markers]
        .iter()
        .map(|l| strip_prefix(l))
        .collect();
    let up_hint = pts.y_screen.and_then(screen_axis);
    let axes = axes::detect(&labels, &frames, up_hint);
    for row in &mut frames {
        for p in row.iter_mut().flatten() {
            *p = axes.apply(*p);
        }
    }
    // C3D times count from frame 1 at t = 0.
    let start = f64::from(pts.first_frame.saturating_sub(1)) / rate;
    let forces = catch_unwind(AssertUnwindSafe(|| {
        plate_samples(&c3d, n_frames, &axes, start, rate)
    }))
    .unwrap_or_default();
    Ok(Recording {
        rate,
        start,
        labels,
        frames,
        events: events(bytes),
        forces,
        tables: Vec::new(),
        subject: subject(&c3d, source),
        axes: axes.describe(),
    })
}

/// Reads a C3D file.
///
/// # Errors
/// See [`parse_c3d`]; also when the file cannot be read.
pub fn read_c3d(path: &std::path::Path) -> anyhow::Result<Recording> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    parse_c3d(&bytes, &path.display().to_string())
}

/// Metres per unit of a length unit string (`mm`, `cm`, `m`); unknown → mm, the C3D norm.
#[must_use]
pub fn unit_scale(units: &str) -> f64 {
    match units.trim().to_ascii_lowercase().as_str() {
        "m" => 1.0,
        "cm" => 0.01,
        "in" => 0.0254,
        _ => 0.001,
    }
}

/// `SI02:LASI` → `LASI`.
fn strip_prefix(label: &str) -> String {
    label.rsplit(':').next().unwrap_or(label).trim().to_owned()
}

/// `['+', 'Z']` → (2, +1).
fn screen_axis(s: [char; 2]) -> Option<(usize, i8)> {
    let axis = match s[1].to_ascii_uppercase() {
        'X' => 0,
        'Y' => 1,
        'Z' => 2,
        _ => return None,
    };
    Some((axis, if s[0] == '-' { -1 } else { 1 }))
}

/// Events from `EVENT:TIMES` (minutes, seconds pairs), `LABELS`, `CONTEXTS`, sorted by time.
fn events(bytes: &[u8]) -> Vec<GaitEventMsg> {
    let times = find_param(bytes, "EVENT", "TIMES")
        .map(|p| p.floats())
        .unwrap_or_default();
    let strings = |name| {
        find_param(bytes, "EVENT", name)
            .map(|p| p.strings())
            .unwrap_or_default()
    };
    let labels = strings("LABELS");
    let contexts = strings("CONTEXTS");
    let mut out: Vec<GaitEventMsg> = times
        .chunks_exact(2)
        .enumerate()
        .map(|(i, mt)| GaitEventMsg {
            // f32 seconds: rounded to the microsecond, the precision they carry.
            timestamp: Time::from_seconds(
                ((f64::from(mt[0]) * 60.0 + f64::from(mt[1])) * 1e6).round() / 1e6,
            ),
            label: labels.get(i).cloned().unwrap_or_default(),
            context: contexts.get(i).cloned().unwrap_or_default(),
            detector: None,
        })
        .collect();
    out.sort_by_key(|e| e.timestamp);
    out
}

/// A parameter as text.
fn text(data: &ParameterData) -> String {
    match data {
        ParameterData::Char(c) => c.iter().collect::<String>().trim().to_owned(),
        ParameterData::Byte(b) => format!("{b:?}"),
        ParameterData::Integer(i) => {
            if i.len() == 1 {
                i[0].to_string()
            } else {
                format!("{i:?}")
            }
        }
        ParameterData::Float(f) => {
            if f.len() == 1 {
                f[0].to_string()
            } else {
                format!("{f:?}")
            }
        }
    }
}

/// Subject parameters: `SUBJECTS`, `SUBJECT`, `PROCESSING` groups kept as text; mass,
/// height and leg length picked out (mm → m where the value is plainly in mm).
fn subject(c3d: &C3d, source: &str) -> SubjectInfo {
    let mut parameters = BTreeMap::new();
    for group in ["SUBJECTS", "SUBJECT", "PROCESSING"] {
        if let Some(g) = c3d.parameters.get_group(group) {
            for (name, p) in g {
                parameters.insert(format!("{group}:{name}"), text(&p.data));
            }
        }
    }
    let float = |g, p| match c3d.parameters.get(g, p).map(|p| &p.data) {
        Some(ParameterData::Float(v)) => v
            .first()
            .map(|&x| f64::from(x))
            .filter(|x| x.is_finite() && *x > 0.0),
        _ => None,
    };
    let metres = |x: f64| if x > 10.0 { x / 1000.0 } else { x };
    // SUBJECT group of the Schreiber–Moissenet files: LABELS / VALUES / UNITS.
    let labelled = |want: &[&str]| -> Option<f64> {
        let labels: Vec<String> = c3d
            .parameters
            .get("SUBJECT", "LABELS")
            .and_then(|p| Vec::<String>::try_from(p).ok())?;
        let values = match &c3d.parameters.get("SUBJECT", "VALUES")?.data {
            ParameterData::Float(v) => v.clone(),
            _ => return None,
        };
        let i = labels
            .iter()
            .position(|l| want.iter().any(|w| l.to_ascii_lowercase().contains(w)))?;
        values.get(i).map(|&v| f64::from(v))
    };
    let mass = float("PROCESSING", "BODYMASS").or_else(|| labelled(&["weight", "mass"]));
    let height = float("PROCESSING", "HEIGHT")
        .or_else(|| labelled(&["height"]))
        .map(metres);
    let legs: Vec<f64> = ["LLEGLENGTH", "RLEGLENGTH"]
        .iter()
        .filter_map(|p| float("PROCESSING", p))
        .collect();
    let leg_length =
        (!legs.is_empty()).then(|| metres(legs.iter().sum::<f64>() / legs.len() as f64));
    let name = c3d
        .parameters
        .get("SUBJECTS", "NAMES")
        .and_then(|p| Vec::<String>::try_from(p).ok())
        .and_then(|v| v.first().map(|s| s.trim().to_owned()))
        .unwrap_or_default();
    SubjectInfo {
        name,
        mass,
        height,
        leg_length,
        source: source.to_owned(),
        parameters,
    }
}
