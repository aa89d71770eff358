//! Loading a Schreiber & Moissenet (2019) trial for the real-walking test: markers in
//! m, ground plane rotated so the pelvis progresses along +x, extrapolated CoPs (eq. B.2)
//! and footprints from the foot kinematics.

use std::path::{Path, PathBuf};

use c3dio::c3d::C3d;
use nalgebra::{Vector2, Vector3};

pub(crate) const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/schreiber_moissenet_2019"
);

/// Horizontal CoP speed (m/s) below which a foot counts as flat on the ground. Swing
/// speeds are 2–5 m/s and a flat foot's marker noise gives < 0.05 m/s.
pub(crate) const STILL_SPEED: f64 = 0.2;
/// Shortest run of still frames (at 100 Hz) taken as a footprint: 80 ms.
pub(crate) const MIN_STILL_FRAMES: usize = 8;

pub(crate) struct Trial {
    pub(crate) name: String,
    pub(crate) subject: String,
    pub(crate) mass: f64,
    pub(crate) height: f64,
    pub(crate) rate: f64,
    /// Per frame, in m, TS with x = progression.
    pub(crate) com: Vec<Vector3<f64>>,
    pub(crate) cop_left: Vec<Vector3<f64>>,
    pub(crate) cop_right: Vec<Vector3<f64>>,
    pub(crate) strikes: usize,
}

pub(crate) fn marker(c: &C3d, name: &str) -> Result<Vec<Vector3<f64>>, String> {
    let col = c
        .points
        .labels
        .iter()
        .position(|l| l.trim() == name)
        .ok_or_else(|| format!("marker {name} missing"))?;
    let scale = if c.points.units.iter().collect::<String>().trim() == "mm" {
        1e-3
    } else {
        1.0
    };
    (0..c.points.rows())
        .map(|f| {
            let p = c.points.get(f, col).ok_or("frame out of range")?;
            Ok(Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale)
        })
        .collect()
}

pub(crate) fn mean4(
    a: &[Vector3<f64>],
    b: &[Vector3<f64>],
    c: &[Vector3<f64>],
    d: &[Vector3<f64>],
    w: [f64; 4],
) -> Vec<Vector3<f64>> {
    let s: f64 = w.iter().sum();
    (0..a.len())
        .map(|i| (a[i] * w[0] + b[i] * w[1] + c[i] * w[2] + d[i] * w[3]) / s)
        .collect()
}

pub(crate) fn subject_value(c: &C3d, label: &str) -> Option<f64> {
    use c3dio::parameters::ParameterData;
    let labels = match &c.parameters.get("SUBJECT", "LABELS")?.data {
        ParameterData::Char(ch) => ch.clone(),
        _ => return None,
    };
    let values = match &c.parameters.get("SUBJECT", "VALUES")?.data {
        ParameterData::Float(v) => v.clone(),
        _ => return None,
    };
    let width = labels.len() / values.len().max(1);
    let i = labels
        .chunks(width.max(1))
        .position(|l| l.iter().collect::<String>().trim() == label)?;
    values.get(i).map(|v| *v as f64)
}

pub(crate) fn load(path: &Path) -> Result<Trial, String> {
    let c = C3d::load_path(path.to_path_buf()).map_err(|e| format!("{e:?}"))?;
    let m = |n: &str| marker(&c, n);
    let com = mean4(
        &m("L_IAS")?,
        &m("R_IAS")?,
        &m("L_IPS")?,
        &m("R_IPS")?,
        [1.0; 4],
    );
    let cop = |s: &str| -> Result<Vec<Vector3<f64>>, String> {
        let heel = m(&format!("{s}_FCC"))?;
        Ok(mean4(
            &heel,
            &heel,
            &m(&format!("{s}_FM1"))?,
            &m(&format!("{s}_FM5"))?,
            [1.0; 4],
        ))
    };
    let (mut cop_left, mut cop_right) = (cop("L")?, cop("R")?);
    let mut com = com;
    if com.len() < 20 {
        return Err("fewer than 20 frames".into());
    }
    // Progression direction from the pelvis: least-squares slope of x(t), y(t).
    let n = com.len() as f64;
    let tm = (n - 1.0) / 2.0;
    let mut slope = Vector2::zeros();
    let mut den = 0.0;
    for (i, p) in com.iter().enumerate() {
        slope += p.xy() * (i as f64 - tm);
        den += (i as f64 - tm).powi(2);
    }
    let dir = (slope / den).normalize();
    let rot = |p: &mut Vector3<f64>| {
        let (x, y) = (dir.x * p.x + dir.y * p.y, -dir.y * p.x + dir.x * p.y);
        p.x = x;
        p.y = y;
    };
    com.iter_mut().for_each(rot);
    cop_left.iter_mut().for_each(rot);
    cop_right.iter_mut().for_each(rot);
    let strikes = c
        .events
        .iter()
        .filter(|e| e.label.starts_with("Foot Strike"))
        .count();
    Ok(Trial {
        name: path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        subject: path
            .file_name()
            .map(|s| s.to_string_lossy()[..7].to_owned())
            .unwrap_or_default(),
        mass: subject_value(&c, "weight").unwrap_or(70.0),
        height: subject_value(&c, "height").unwrap_or(1.70),
        rate: c.points.frame_rate as f64,
        com,
        cop_left,
        cop_right,
        strikes,
    })
}

/// Footprints (mid-run frame, mean CoP xy) of one foot: runs of still frames.
pub(crate) fn footprints(cop: &[Vector3<f64>], rate: f64) -> Vec<(usize, Vector2<f64>)> {
    let still: Vec<bool> = (0..cop.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(cop.len() - 1));
            (cop[b].xy() - cop[a].xy()).norm() * rate / (b - a) as f64 <= STILL_SPEED
        })
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < still.len() {
        if !still[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < still.len() && still[i] {
            i += 1;
        }
        if i - start >= MIN_STILL_FRAMES {
            let mean =
                cop[start..i].iter().map(|p| p.xy()).sum::<Vector2<f64>>() / (i - start) as f64;
            out.push(((start + i) / 2, mean));
        }
    }
    out
}

pub(crate) fn trials() -> Option<Vec<PathBuf>> {
    let dir = Path::new(DATA);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            n.ends_with(".c3d") && (n.contains("_C4_") || n.contains("_C5_"))
        })
        .collect();
    v.sort();
    Some(v)
}
