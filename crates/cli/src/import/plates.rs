//! Force plates of a C3D file → one [`ForceSample`] per marker frame, task-space frame.
//!
//! Type-2 plates (Fx Fy Fz Mx My Mz about the transducer origin O). C3D's
//! `FORCE_PLATFORM:ORIGIN` is the vector from the plate's surface centre to O in plate
//! axes, so the surface lies at z_s = −ORIGIN_z in O's frame. With the moment of a force
//! F applied at P on the surface, M = P × F (free moment about the normal aside):
//! P_x = (z_s F_x − M_y)/F_z and P_y = (M_x + z_s F_y)/F_z. Plate axes in the lab come
//! from the corners (corner 1 in the +x +y quadrant, 2 in −x +y, 3 in −x −y, 4 in +x −y),
//! and P_lab = centre + R (ORIGIN + P). The analog samples inside a marker frame are
//! averaged first. The sign of the force is chosen so that the vertical reaction on the
//! body points up, whatever the plate's own convention.

use c3dio::C3d;

use super::axes::Axes;
use super::c3d::unit_scale;
use crate::schema::{ForceSample, Time, Vec3};

/// Vertical force below which a plate counts as unloaded (no CoP), N.
pub const UNLOADED_N: f64 = 20.0;

/// Per plate, one sample per marker frame (empty when the file has no usable plates).
#[must_use]
pub(super) fn plate_samples(
    c3d: &C3d,
    n_frames: usize,
    axes: &Axes,
    start: f64,
    rate: f64,
) -> Vec<Vec<ForceSample>> {
    let analog = &c3d.analog;
    let spf = usize::from(analog.samples_per_channel_per_frame.max(1));
    let mut out = Vec::new();
    for (k, plate) in c3d.forces.force_platforms.iter().enumerate() {
        let ch = plate.channels;
        if ch[..6]
            .iter()
            .any(|&c| c == 0 || usize::from(c) > analog.analog.cols())
        {
            continue;
        }
        // Moments in N·mm → N·m; lengths of corners/origin in the point units.
        let moment_scale = |c: u8| {
            let u = analog
                .units
                .get(usize::from(c) - 1)
                .map_or("", String::as_str)
                .to_ascii_lowercase();
            if u.contains("mm") { 0.001 } else { 1.0 }
        };
        let ms = [
            moment_scale(ch[3]),
            moment_scale(ch[4]),
            moment_scale(ch[5]),
        ];
        let len = unit_scale(&c3d.points.units.iter().collect::<String>());
        let corners: Vec<[f64; 3]> = plate
            .corners
            .iter()
            .map(|c| c.map(|v| f64::from(v) * len))
            .collect();
        let origin = plate.origin.map(|v| f64::from(v) * len);
        let centre = avg(&corners);
        let ex = unit(sub(
            avg(&[corners[0], corners[3]]),
            avg(&[corners[1], corners[2]]),
        ));
        let ey = unit(sub(
            avg(&[corners[0], corners[1]]),
            avg(&[corners[2], corners[3]]),
        ));
        let ez = cross(ex, ey);
        let to_lab = |v: [f64; 3]| [0, 1, 2].map(|a| ex[a] * v[0] + ey[a] * v[1] + ez[a] * v[2]);
        let mut raw = Vec::with_capacity(n_frames);
        for f in 0..n_frames {
            let mut acc = [0.0f64; 6];
            let mut n = 0usize;
            for s in f * spf..(f + 1) * spf {
                let vals: Option<Vec<f64>> = ch[..6]
                    .iter()
                    .map(|&c| analog.analog.get(s, usize::from(c) - 1).copied())
                    .collect();
                if let Some(v) = vals {
                    for i in 0..6 {
                        acc[i] += v[i];
                    }
                    n += 1;
                }
            }
            let m = if n == 0 {
                [f64::NAN; 6]
            } else {
                acc.map(|a| a / n as f64)
            };
            raw.push((
                [m[0], m[1], m[2]],
                [m[3] * ms[0], m[4] * ms[1], m[5] * ms[2]],
            ));
        }
        // Orientation of the reaction: upward on the body in most loaded frames.
        let up_votes: f64 = raw
            .iter()
            .map(|(fp, _)| to_lab(*fp)[2])
            .filter(|z| z.abs() > UNLOADED_N)
            .map(f64::signum)
            .sum();
        let sign = if up_votes < 0.0 { -1.0 } else { 1.0 };
        let zs = -origin[2];
        let samples = raw
            .iter()
            .enumerate()
            .map(|(f, (fp, mp))| {
                let grf = to_lab(*fp).map(|c| sign * c);
                let cop = (grf[2] > UNLOADED_N && fp[2].abs() > f64::EPSILON).then(|| {
                    let px = (zs * fp[0] - mp[1]) / fp[2];
                    let py = (mp[0] + zs * fp[1]) / fp[2];
                    let local = [origin[0] + px, origin[1] + py, 0.0];
                    let lab = to_lab(local);
                    let p =
                        axes.apply([centre[0] + lab[0], centre[1] + lab[1], centre[2] + lab[2]]);
                    Vec3::new(p[0], p[1], p[2])
                });
                let g = axes.apply(grf);
                ForceSample {
                    timestamp: Time::from_seconds(start + f as f64 / rate),
                    plate: u32::try_from(k + 1).unwrap_or(u32::MAX),
                    force: Vec3::new(g[0], g[1], g[2]),
                    moment: Vec3::new(mp[0], mp[1], mp[2]),
                    cop,
                }
            })
            .collect();
        out.push(samples);
    }
    out
}

fn avg(ps: &[[f64; 3]]) -> [f64; 3] {
    let n = ps.len().max(1) as f64;
    [0, 1, 2].map(|a| ps.iter().map(|p| p[a]).sum::<f64>() / n)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n > 0.0 { a.map(|c| c / n) } else { a }
}
