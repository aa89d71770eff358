//! Shared loader for the real recordings in `../shared/data/`: C3D via c3dio, mm → m,
//! axes normalised to TS (x progression, y left, z up), force plates → TS force and CoP,
//! events from the EVENT parameter group (c3dio 0.8 reads event times from the header,
//! which these files leave empty, so the group is parsed here).
#![allow(dead_code, unreachable_pub, missing_docs, clippy::all)]

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector2, Vector3};
use poise::{MAX_PLATES, MarkerMap, PlateSample, Preset, Role, Sample, SubjectRecord};

pub struct Trial {
    pub path: PathBuf,
    pub name: String,
    pub rate: f64,
    pub labels: Vec<String>,
    /// Per frame, per column: TS metres, NaN = missing.
    pub frames: Vec<Vec<[f64; 3]>>,
    /// Time of each frame (s), aligned with the C3D event times.
    pub times: Vec<f64>,
    pub plates: Vec<[Option<PlateSample>; MAX_PLATES]>,
    pub n_plates: usize,
    /// (side "Left"/"Right", label e.g. "Foot Strike", time s)
    pub events: Vec<(String, String, f64)>,
    pub subject: SubjectRecord,
    /// lab → TS rotation.
    pub rot: Matrix3<f64>,
}

/// Vertical force (N) on the plates of `s` loaded above 20 N: how much of the body is
/// "on the plates" for the stance checks.
pub fn plate_load(s: &Sample) -> f64 {
    s.plates
        .iter()
        .flatten()
        .map(|p| p.force.z)
        .filter(|f| *f > 20.0)
        .sum()
}

pub fn data_dir() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    d.is_dir().then_some(d)
}

/// Every C3D in the three data folders, sorted.
pub fn all_files() -> Vec<PathBuf> {
    let Some(d) = data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return Vec::new();
    };
    let mut v = Vec::new();
    for sub in [
        "gaitalytics",
        "opensim_core_c3d",
        "schreiber_moissenet_2019",
    ] {
        if let Ok(rd) = std::fs::read_dir(d.join(sub)) {
            for e in rd.flatten() {
                let p = e.path();
                if p.extension().is_some_and(|x| x.eq_ignore_ascii_case("c3d")) {
                    v.push(p);
                }
            }
        }
    }
    v.sort();
    v
}

fn f32s(c: &c3dio::C3d, g: &str, p: &str) -> Option<Vec<f32>> {
    match &c.parameters.get(g, p)?.data {
        c3dio::ParameterData::Float(v) => Some(v.clone()),
        c3dio::ParameterData::Integer(v) => Some(v.iter().map(|x| *x as f32).collect()),
        _ => None,
    }
}

fn first(c: &c3dio::C3d, g: &str, p: &str) -> Option<f64> {
    f32s(c, g, p)?
        .first()
        .map(|x| *x as f64)
        .filter(|x| x.is_finite() && *x > 0.0)
}

pub fn load(path: &Path) -> Trial {
    let bytes = std::fs::read(path).expect("read");
    let c = c3dio::C3d::from_bytes(&bytes).expect("parse c3d");
    let rate = c.points.frame_rate as f64;
    let labels: Vec<String> = c
        .points
        .labels
        .iter()
        .map(|s| s.trim().to_string())
        .collect();
    let (n, m) = c.points.points.size();
    let mut raw: Vec<Vec<[f64; 3]>> = Vec::with_capacity(n);
    for k in 0..n {
        let mut row = Vec::with_capacity(m);
        for j in 0..m {
            let p = &c.points.points[(k, j)];
            let v = [
                p.point[0] as f64 / 1000.0,
                p.point[1] as f64 / 1000.0,
                p.point[2] as f64 / 1000.0,
            ];
            let invalid =
                p.residual < 0.0 || v.iter().all(|x| *x == 0.0) || v.iter().any(|x| !x.is_finite());
            row.push(if invalid { [f64::NAN; 3] } else { v });
        }
        raw.push(row);
    }
    let rot = ts_rotation(&labels, &raw);
    let frames: Vec<Vec<[f64; 3]>> = raw
        .iter()
        .map(|row| {
            row.iter()
                .map(|p| {
                    let v = rot * Vector3::new(p[0], p[1], p[2]);
                    [v.x, v.y, v.z]
                })
                .collect()
        })
        .collect();
    let first_frame = c.points.first_frame as f64;
    let times = (0..n)
        .map(|k| (first_frame - 1.0 + k as f64) / rate)
        .collect();
    let (plates, n_plates) = plates(&c, n, &rot);
    let events = parse_events(&bytes);
    let mut subject = SubjectRecord {
        mass: first(&c, "PROCESSING", "BODYMASS"),
        height: first(&c, "PROCESSING", "HEIGHT").map(|h| h / 1000.0),
        leg_length_left: first(&c, "PROCESSING", "LLEGLENGTH").map(|h| h / 1000.0),
        leg_length_right: first(&c, "PROCESSING", "RLEGLENGTH").map(|h| h / 1000.0),
        foot_length: None,
    };
    subject_from_group(&c, &mut subject);
    Trial {
        path: path.to_path_buf(),
        name: format!(
            "{}/{}",
            path.parent()
                .and_then(|p| p.file_name())
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            path.file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        ),
        rate,
        labels,
        frames,
        times,
        plates,
        n_plates,
        events,
        subject,
        rot,
    }
}

/// Schreiber–Moissenet files carry SUBJECT:LABELS/VALUES (e.g. "Weight", "Height").
fn subject_from_group(c: &c3dio::C3d, s: &mut SubjectRecord) {
    let Some(vals) = f32s(c, "SUBJECT", "VALUES") else {
        return;
    };
    let Some(p) = c.parameters.get("SUBJECT", "LABELS") else {
        return;
    };
    let c3dio::ParameterData::Char(chars) = &p.data else {
        return;
    };
    let len = p.dimensions.first().copied().unwrap_or(0) as usize;
    if len == 0 {
        return;
    }
    for (i, chunk) in chars.chunks(len).enumerate() {
        let name: String = chunk.iter().collect::<String>().trim().to_ascii_lowercase();
        let Some(v) = vals.get(i).map(|v| *v as f64) else {
            continue;
        };
        if !(v.is_finite() && v > 0.0) {
            continue;
        }
        if name.contains("weight") || name.contains("mass") {
            s.mass.get_or_insert(v);
        } else if name.contains("height") {
            s.height.get_or_insert(if v > 3.0 { v / 1000.0 } else { v });
        }
    }
}

/// Lab → TS: z up (the axis along which the pelvis is far above the heels), x the mean
/// pelvis heading (PSIS → ASIS) in the horizontal plane, y = z × x.
fn ts_rotation(labels: &[String], raw: &[Vec<[f64; 3]>]) -> Matrix3<f64> {
    let map = MarkerMap::resolve(Preset::Any, labels.iter().map(String::as_str));
    let col = |r: Role| map.column(r);
    let mut up = Vector3::zeros();
    let mut fwd = Vector3::zeros();
    for row in raw {
        let g = |r: Role| {
            col(r)
                .and_then(|c| row.get(c))
                .map(|p| Vector3::new(p[0], p[1], p[2]))
        };
        if let (Some(la), Some(ra), Some(lh), Some(rh)) = (
            g(Role::LeftAsis),
            g(Role::RightAsis),
            g(Role::LeftHeel),
            g(Role::RightHeel),
        ) {
            let d = (la + ra - lh - rh) * 0.5;
            if d.iter().all(|x| x.is_finite()) {
                up += d;
            }
            let back = match (g(Role::LeftPsis), g(Role::RightPsis), g(Role::Sacrum)) {
                (Some(lp), Some(rp), _) if (lp + rp).iter().all(|x| x.is_finite()) => {
                    (lp + rp) * 0.5
                }
                (_, _, Some(s)) => s,
                _ => continue,
            };
            let f = (la + ra) * 0.5 - back;
            if f.iter().all(|x| x.is_finite()) {
                fwd += f;
            }
        }
    }
    // Vertical = the lab axis closest to `up`.
    let (ax, _) = (0..3)
        .map(|i| (i, up[i].abs()))
        .fold((2, -1.0), |a, b| if b.1 > a.1 { b } else { a });
    let mut z = Vector3::zeros();
    z[ax] = up[ax].signum();
    let mut x = fwd - z * fwd.dot(&z);
    if x.norm() < 1e-9 {
        x = Vector3::new(1.0, 0.0, 0.0) - z * z.x;
    }
    let x = x.normalize();
    let y = z.cross(&x);
    Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}

fn plates(
    c: &c3dio::C3d,
    n: usize,
    rot: &Matrix3<f64>,
) -> (Vec<[Option<PlateSample>; MAX_PLATES]>, usize) {
    let np = c.forces.len().min(MAX_PLATES);
    let mut out = vec![[None; MAX_PLATES]; n];
    let spf = c.analog.samples_per_channel_per_frame.max(1) as usize;
    for p in 0..np {
        let fp = &c.forces[p];
        if !matches!(
            fp.plate_type,
            c3dio::ForcePlatformType::Type2 | c3dio::ForcePlatformType::Type4
        ) {
            continue;
        }
        let corners: Vec<Vector3<f64>> = (0..4)
            .map(|i| {
                Vector3::new(
                    fp.corners[i][0] as f64,
                    fp.corners[i][1] as f64,
                    fp.corners[i][2] as f64,
                )
            })
            .collect();
        let centre = (corners[0] + corners[1] + corners[2] + corners[3]) / 4.0;
        let xp = ((corners[0] + corners[3]) - (corners[1] + corners[2])).normalize();
        let yp = ((corners[0] + corners[1]) - (corners[2] + corners[3])).normalize();
        let zp = xp.cross(&yp);
        let r = Matrix3::from_columns(&[xp, yp, zp]);
        let o = Vector3::new(
            fp.origin[0] as f64,
            fp.origin[1] as f64,
            fp.origin[2] as f64,
        );
        for k in 0..n {
            let mut ch = [0.0f64; 6];
            let mut ok = true;
            for (i, slot) in ch.iter_mut().enumerate() {
                let idx = fp.channels[i] as usize;
                if idx == 0 {
                    ok = false;
                    break;
                }
                let mut sum = 0.0;
                for s in 0..spf {
                    match c.analog.analog.get(k * spf + s, idx - 1) {
                        Some(v) => sum += *v,
                        None => ok = false,
                    }
                }
                *slot = sum / spf as f64;
            }
            if !ok {
                continue;
            }
            let f = Vector3::new(ch[0], ch[1], ch[2]);
            let m = Vector3::new(ch[3], ch[4], ch[5]);
            let mc = m + o.cross(&f);
            let cop_local = if f.z.abs() > 1e-6 {
                Vector3::new(-mc.y / f.z, mc.x / f.z, 0.0)
            } else {
                Vector3::repeat(f64::NAN)
            };
            let cop_lab = (centre + r * cop_local) / 1000.0;
            // With these files' corner order the channels give the force on the body, z up.
            let force_ts = rot * (r * f);
            let cop_ts = rot * cop_lab;
            out[k][p] = Some(PlateSample {
                force: force_ts,
                cop: Vector2::new(cop_ts.x, cop_ts.y),
            });
        }
    }
    (out, np)
}

/// Parses the EVENT group (TIMES, LABELS, CONTEXTS) from the raw parameter section.
pub fn parse_events(b: &[u8]) -> Vec<(String, String, f64)> {
    let Some(&block) = b.first() else {
        return Vec::new();
    };
    let start = (block as usize).saturating_sub(1) * 512;
    let Some(ptype) = b.get(start + 3).copied() else {
        return Vec::new();
    };
    let rd_i16 = |o: usize| -> i16 {
        let x = [
            b.get(o).copied().unwrap_or(0),
            b.get(o + 1).copied().unwrap_or(0),
        ];
        if ptype == 86 {
            i16::from_be_bytes(x)
        } else {
            i16::from_le_bytes(x)
        }
    };
    let rd_f32 = |o: usize| -> f32 {
        let x: [u8; 4] = [0, 1, 2, 3].map(|i| b.get(o + i).copied().unwrap_or(0));
        match ptype {
            85 => f32::from_le_bytes([x[2], x[3], x[0], x[1]]) / 4.0,
            86 => f32::from_be_bytes(x),
            _ => f32::from_le_bytes(x),
        }
    };
    let mut groups = std::collections::HashMap::new();
    let mut params: Vec<(i8, String, i8, Vec<u8>, usize)> = Vec::new();
    let mut o = start + 4;
    loop {
        let Some(&nl) = b.get(o) else { break };
        let nl = (nl as i8).unsigned_abs() as usize;
        if nl == 0 {
            break;
        }
        let id = b.get(o + 1).copied().unwrap_or(0) as i8;
        let name = String::from_utf8_lossy(b.get(o + 2..o + 2 + nl).unwrap_or(&[])).to_string();
        let next_pos = o + 2 + nl;
        let next = rd_i16(next_pos);
        let body = next_pos + 2;
        if id < 0 {
            groups.insert(-id, name.to_ascii_uppercase());
        } else {
            let t = b.get(body).copied().unwrap_or(0) as i8;
            let nd = b.get(body + 1).copied().unwrap_or(0) as usize;
            let dims: Vec<u8> = b.get(body + 2..body + 2 + nd).unwrap_or(&[]).to_vec();
            params.push((id, name.to_ascii_uppercase(), t, dims, body + 2 + nd));
        }
        if next <= 0 {
            break;
        }
        o = next_pos + next as usize;
    }
    let Some((&gid, _)) = groups.iter().find(|(_, n)| n.as_str() == "EVENT") else {
        return Vec::new();
    };
    let get = |name: &str| params.iter().find(|p| p.0 == gid && p.1 == name);
    let strings = |name: &str| -> Vec<String> {
        let Some((_, _, _, dims, off)) = get(name) else {
            return Vec::new();
        };
        let len = dims.first().copied().unwrap_or(0) as usize;
        let count = dims.get(1).copied().unwrap_or(1) as usize;
        (0..count)
            .map(|i| {
                String::from_utf8_lossy(b.get(off + i * len..off + (i + 1) * len).unwrap_or(&[]))
                    .trim()
                    .to_string()
            })
            .collect()
    };
    let labels = strings("LABELS");
    let contexts = strings("CONTEXTS");
    let Some((_, _, _, dims, off)) = get("TIMES") else {
        return Vec::new();
    };
    let count = dims.get(1).copied().unwrap_or(0) as usize;
    let mut out = Vec::new();
    for i in 0..count.min(labels.len()) {
        let minutes = rd_f32(off + i * 8) as f64;
        let secs = rd_f32(off + i * 8 + 4) as f64;
        out.push((
            contexts.get(i).cloned().unwrap_or_default(),
            labels[i].clone(),
            minutes * 60.0 + secs,
        ));
    }
    out
}
