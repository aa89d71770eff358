//! The seeded postures both saddle benches time (`saddle.rs` and `pieces.rs`), so their
//! figures are of the same inputs.

use nalgebra::{Vector2, Vector3};
use poise_saddle::SaddleInput;

/// Seeded postures per bench.
pub(crate) const POSTURES: usize = 1024;

/// A small deterministic generator (xorshift64*), so the postures are seeded and the
/// bench needs no extra dependency.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

pub(crate) fn postures() -> Vec<SaddleInput> {
    let mut r = Rng(0x5add_1e5e_ed00_0001);
    (0..POSTURES)
        .map(|_| {
            let right = Vector2::new(r.range(-0.5, 0.5), r.range(-0.2, 0.0));
            let ang = r.range(0.0, core::f64::consts::PI);
            let dist = r.range(0.1, 0.8);
            let left = right + Vector2::new(ang.cos(), ang.sin()) * dist;
            SaddleInput {
                left,
                right,
                h_left: r.range(0.85, 1.05),
                h_right: r.range(0.85, 1.05),
                com: Vector3::new(r.range(-0.4, 0.4), r.range(-0.15, 0.15), r.range(0.85, 1.0)),
                com_velocity: Vector3::new(
                    r.range(0.5, 2.0),
                    r.range(-0.3, 0.3),
                    r.range(-0.1, 0.1),
                ),
                mass: r.range(50.0, 90.0),
            }
        })
        .collect()
}

/// The trial loader of the real-walking test, for [`walking`].
#[allow(dead_code)] // `walking` uses only `load`, `trials` and `DATA`
#[path = "../../tests/trial/mod.rs"]
mod trial;

/// Real walking, frames in order (so branches see a real stream): the first trials of
/// `../shared/data/schreiber_moissenet_2019` (up to `max` samples), extrapolated CoPs
/// (eq. B.2), pelvis CoM with a central-difference velocity, pendulums 0.57 × height
/// (h_iF0, DESIGN §2). `None` (with a visible message) when the data is absent.
#[allow(dead_code)] // used by pieces.rs only
pub(crate) fn walking(max: usize) -> Option<Vec<SaddleInput>> {
    let Some(paths) = trial::trials().filter(|p| !p.is_empty()) else {
        eprintln!("SKIPPED: walking stream: {} not found", trial::DATA);
        return None;
    };
    let mut out = Vec::with_capacity(max);
    for path in paths {
        let Ok(t) = trial::load(&path) else { continue };
        let h = 0.57 * t.height;
        for k in 1..t.com.len() - 1 {
            if out.len() == max {
                return Some(out);
            }
            let v = (t.com[k + 1] - t.com[k - 1]) * (0.5 * t.rate);
            out.push(SaddleInput {
                left: t.cop_left[k].xy(),
                right: t.cop_right[k].xy(),
                h_left: h,
                h_right: h,
                com: t.com[k],
                com_velocity: v,
                mass: t.mass,
            });
        }
    }
    Some(out)
}
