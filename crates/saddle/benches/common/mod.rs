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
