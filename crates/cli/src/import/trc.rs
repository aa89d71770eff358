//! OpenSim TRC (markers) and MOT/STO (forces, joint angles) → [`Recording`].
//!
//! TRC: a `PathFileType` line, a line of keys (`DataRate … Units …`) and one of values,
//! the marker names (`Frame# Time M1 (blank) (blank) M2 …`), a line of `X1 Y1 Z1 …`, then
//! one row per frame; an empty cell is a missing coordinate. MOT: header lines up to
//! `endheader`, a line of column names, rows of numbers. Groups of columns named
//! `<p>_vx/_vy/_vz` (force), `<p>_px/_py/_pz` (point of application) and
//! `<p>torque_x/_y/_z` become force-plate samples; the other columns a `poise.Table`.

use std::collections::BTreeMap;

use anyhow::{Context, bail};

use super::axes;
use super::c3d::unit_scale;
use super::recording::{Recording, SubjectInfo};
use crate::schema::{ForceSample, Time, Vec3};

/// Parses a TRC file's text.
///
/// # Errors
/// When the header is malformed or no frame parses; the message names the line.
pub fn parse_trc(text: &str, source: &str) -> anyhow::Result<Recording> {
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() < 5 {
        bail!(
            "{source}: a TRC file has at least 5 header lines, this one has {}",
            lines.len()
        );
    }
    let keys: Vec<&str> = lines[1].split('\t').map(str::trim).collect();
    let vals: Vec<&str> = lines[2].split('\t').map(str::trim).collect();
    let get = |k: &str| {
        keys.iter()
            .position(|x| x.eq_ignore_ascii_case(k))
            .and_then(|i| vals.get(i).copied())
    };
    let rate: f64 = get("DataRate")
        .and_then(|v| v.parse().ok())
        .filter(|r: &f64| r.is_finite() && *r > 0.0)
        .with_context(|| format!("{source}:3: no positive DataRate"))?;
    let scale = unit_scale(get("Units").unwrap_or("mm"));
    // Marker names: every third cell from column 2.
    let names: Vec<String> = lines[3]
        .split('\t')
        .skip(2)
        .step_by(3)
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .collect();
    if names.is_empty() {
        bail!("{source}:4: no marker names");
    }
    let mut frames = Vec::new();
    let mut times = Vec::new();
    for (i, line) in lines.iter().enumerate().skip(5) {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split('\t').collect();
        let t: f64 = cells
            .get(1)
            .and_then(|c| c.trim().parse().ok())
            .with_context(|| format!("{source}:{}: no time in column 2", i + 1))?;
        let coord = |j: usize| {
            cells
                .get(j)
                .and_then(|c| c.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
        };
        let row = (0..names.len())
            .map(|m| {
                let b = 2 + 3 * m;
                Some([
                    coord(b)? * scale,
                    coord(b + 1)? * scale,
                    coord(b + 2)? * scale,
                ])
            })
            .collect();
        times.push(t);
        frames.push(row);
    }
    if frames.is_empty() {
        bail!("{source}: no data rows after the header");
    }
    let axes = axes::detect(&names, &frames, Some((1, 1)));
    for row in &mut frames {
        for p in row.iter_mut().flatten() {
            *p = axes.apply(*p);
        }
    }
    Ok(Recording {
        rate,
        start: times[0],
        labels: names,
        frames,
        subject: SubjectInfo {
            source: source.to_owned(),
            ..SubjectInfo::default()
        },
        axes: axes.describe(),
        ..Recording::default()
    })
}

/// Reads a TRC file and, if given, a MOT file of the same trial.
///
/// # Errors
/// When a file cannot be read or parsed.
pub fn read_trc(trc: &std::path::Path, mot: Option<&std::path::Path>) -> anyhow::Result<Recording> {
    let text =
        std::fs::read_to_string(trc).with_context(|| format!("cannot read {}", trc.display()))?;
    let mut rec = parse_trc(&text, &trc.display().to_string())?;
    if let Some(mot) = mot {
        let text = std::fs::read_to_string(mot)
            .with_context(|| format!("cannot read {}", mot.display()))?;
        parse_mot(&text, &mot.display().to_string(), &mut rec)?;
    }
    Ok(rec)
}

/// Parses a MOT/STO file into `rec` (force plates, resampled to the marker frames by
/// nearest time, and a table of the other columns). Axes follow the markers' mapping.
///
/// # Errors
/// When there is no `endheader` or a row does not parse; the message names the line.
pub fn parse_mot(text: &str, source: &str, rec: &mut Recording) -> anyhow::Result<()> {
    let mut lines = text.lines().enumerate();
    let mut in_degrees = false;
    for (_, line) in lines.by_ref() {
        in_degrees |= line.trim().eq_ignore_ascii_case("inDegrees=yes");
        if line.trim().eq_ignore_ascii_case("endheader") {
            break;
        }
    }
    let (_, head) = lines
        .next()
        .with_context(|| format!("{source}: no column names after endheader"))?;
    let cols: Vec<String> = head.split_whitespace().map(str::to_owned).collect();
    let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let v: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse::<f64>).collect();
        let v = v.with_context(|| format!("{source}:{}: not a row of numbers", i + 1))?;
        let (&t, rest) = v
            .split_first()
            .with_context(|| format!("{source}:{}: empty row", i + 1))?;
        rows.push((t, rest.to_vec()));
    }
    let names = &cols[1.min(cols.len())..];
    let idx: BTreeMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let mut used = vec![false; names.len()];
    let mut plates = Vec::new();
    for (i, n) in names.iter().enumerate() {
        let Some(prefix) = n.strip_suffix("_vx") else {
            continue;
        };
        let find = |s: &str| idx.get(format!("{prefix}{s}").as_str()).copied();
        let (Some(vy), Some(vz)) = (find("_vy"), find("_vz")) else {
            continue;
        };
        let p = [find("_px"), find("_py"), find("_pz")];
        let base = prefix.trim_end_matches("force").trim_end_matches('_');
        let m = [0, 1, 2].map(|k| {
            idx.get(format!("{base}_torque_{}", ['x', 'y', 'z'][k]).as_str())
                .copied()
        });
        for c in [Some(i), Some(vy), Some(vz)]
            .into_iter()
            .chain(p)
            .chain(m)
            .flatten()
        {
            used[c] = true;
        }
        plates.push((i, vy, vz, p, m));
    }
    let nearest = |t: f64| -> Option<&(f64, Vec<f64>)> {
        let k = rows.partition_point(|(rt, _)| *rt < t);
        [k.checked_sub(1), Some(k)]
            .into_iter()
            .flatten()
            .filter_map(|j| rows.get(j))
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
    };
    let axes = parse_axes(&rec.axes);
    for (k, (fx, fy, fz, p, m)) in plates.iter().enumerate() {
        let samples = (0..rec.frames.len())
            .filter_map(|f| {
                let t = rec.frame_time(f);
                let (_, v) = nearest(t)?;
                let at = |c: Option<usize>| c.and_then(|c| v.get(c).copied()).unwrap_or(f64::NAN);
                let force = axes.apply([at(Some(*fx)), at(Some(*fy)), at(Some(*fz))]);
                let cop = p
                    .iter()
                    .all(Option::is_some)
                    .then(|| axes.apply([at(p[0]), at(p[1]), at(p[2])]));
                let loaded = force[2] > super::UNLOADED_N;
                Some(ForceSample {
                    timestamp: Time::from_seconds(t),
                    plate: u32::try_from(k + 1).unwrap_or(u32::MAX),
                    force: Vec3::new(force[0], force[1], force[2]),
                    moment: Vec3::new(at(m[0]), at(m[1]), at(m[2])),
                    cop: cop.filter(|_| loaded).map(|c| Vec3::new(c[0], c[1], c[2])),
                })
            })
            .collect();
        rec.forces.push(samples);
    }
    let rest: Vec<usize> = (0..names.len()).filter(|&i| !used[i]).collect();
    if !rest.is_empty() {
        let table_cols = rest.iter().map(|&i| names[i].clone()).collect();
        let table_rows = rows
            .iter()
            .map(|(t, v)| {
                (
                    *t,
                    rest.iter()
                        .map(|&i| v.get(i).copied().unwrap_or(f64::NAN))
                        .collect(),
                )
            })
            .collect();
        let name = if in_degrees { "mot_deg" } else { "mot" };
        rec.tables.push((name.to_owned(), table_cols, table_rows));
    }
    Ok(())
}

/// Inverse of [`axes::Axes::describe`] (a recording keeps only the text).
fn parse_axes(text: &str) -> axes::Axes {
    let mut a = axes::Axes::default();
    for (k, part) in text.split_whitespace().enumerate().take(3) {
        let b = part.as_bytes();
        if let [_, b'=', sign, axis] = b {
            a.map[k] = (
                usize::from(axis.saturating_sub(b'X')).min(2),
                if *sign == b'-' { -1 } else { 1 },
            );
        }
    }
    a
}
