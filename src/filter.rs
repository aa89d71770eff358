//! Causal fixed-window derivative filters: a local quadratic least-squares fit
//! (Savitzky–Golay of order 2, on the samples' own time stamps so uneven spacing and
//! dropped samples are fine) over a fixed ring of the last `window` samples.
//!
//! Evaluated `lag` samples behind the newest one, the fit is causal with a delay of
//! `lag` sample periods: `lag = (window − 1)/2` is the classic centred Savitzky–Golay
//! (least noise, no phase error on quadratics), `lag = 0` is the one-sided end-point fit
//! (no delay, about 4× the velocity noise). No allocation: the ring is a fixed array.

use nalgebra::Vector3;

/// Capacity of the ring (samples).
pub const FILTER_CAPACITY: usize = 32;

/// Position, velocity and acceleration estimated at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivatives {
    /// Smoothed position (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Acceleration (m/s²); `None` with fewer than three samples in the window.
    pub acceleration: Option<Vector3<f64>>,
}

/// A ring of the last samples of a 3-D point, fitted on demand.
#[derive(Clone, Copy, Debug)]
pub struct QuadraticFit {
    t: [f64; FILTER_CAPACITY],
    p: [[f64; 3]; FILTER_CAPACITY],
    head: usize,
    len: usize,
    window: usize,
}

impl QuadraticFit {
    /// A fit over the last `window` samples (clamped to 2..=[`FILTER_CAPACITY`]).
    #[must_use]
    pub fn new(window: usize) -> Self {
        Self {
            t: [0.0; FILTER_CAPACITY],
            p: [[0.0; 3]; FILTER_CAPACITY],
            head: 0,
            len: 0,
            window: window.clamp(2, FILTER_CAPACITY),
        }
    }

    /// Forgets every sample.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Adds a sample at time `t` (s). Non-finite samples are ignored.
    pub fn push(&mut self, t: f64, p: Vector3<f64>) {
        if !(t.is_finite() && p.iter().all(|x| x.is_finite())) {
            return;
        }
        self.head = (self.head + 1) % FILTER_CAPACITY;
        if let (Some(ts), Some(ps)) = (self.t.get_mut(self.head), self.p.get_mut(self.head)) {
            *ts = t;
            *ps = [p.x, p.y, p.z];
        }
        self.len = (self.len + 1).min(self.window);
    }

    /// Number of samples in the window.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` when no sample is held.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Fits the held samples and evaluates at time `t_eval` (s): quadratic with three
    /// or more samples, linear with two, `None` with fewer or a degenerate time base.
    #[must_use]
    pub fn estimate(&self, t_eval: f64) -> Option<Derivatives> {
        if self.len < 2 || !t_eval.is_finite() {
            return None;
        }
        // Scale τ by the window span for conditioning.
        let newest = *self.t.get(self.head)?;
        let oldest = *self
            .t
            .get((self.head + FILTER_CAPACITY + 1 - self.len) % FILTER_CAPACITY)?;
        let h = newest - oldest;
        if h.is_nan() || h <= 0.0 {
            return None;
        }
        let mut s = [0.0_f64; 5];
        let mut r = [[0.0_f64; 3]; 3];
        for k in 0..self.len {
            let i = (self.head + FILTER_CAPACITY - k) % FILTER_CAPACITY;
            let (Some(&ti), Some(pi)) = (self.t.get(i), self.p.get(i)) else {
                return None;
            };
            let tau = (ti - t_eval) / h;
            let pw = [1.0, tau, tau * tau, tau * tau * tau, tau * tau * tau * tau];
            for (sk, w) in s.iter_mut().zip(pw) {
                *sk += w;
            }
            for (rk, w) in r.iter_mut().zip(pw) {
                for (rka, x) in rk.iter_mut().zip(pi) {
                    *rka += w * x;
                }
            }
        }
        if self.len == 2 {
            // Linear: [s0 s1; s1 s2] [a0 a1] = [r0 r1].
            let det = s[0] * s[2] - s[1] * s[1];
            if det.abs() < 1e-12 {
                return None;
            }
            let mut pos = Vector3::zeros();
            let mut vel = Vector3::zeros();
            for a in 0..3 {
                pos[a] = (r[0][a] * s[2] - s[1] * r[1][a]) / det;
                vel[a] = (s[0] * r[1][a] - s[1] * r[0][a]) / det / h;
            }
            return Some(Derivatives {
                position: pos,
                velocity: vel,
                acceleration: None,
            });
        }
        // Quadratic: Cramer on the 3×3 normal equations.
        let m = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
        let det = det3(&m);
        if det.abs() < 1e-12 {
            return None;
        }
        let mut out = [Vector3::zeros(); 3];
        for a in 0..3 {
            let b = [r[0][a], r[1][a], r[2][a]];
            for (c, o) in out.iter_mut().enumerate() {
                let mut mc = m;
                for (row, bv) in mc.iter_mut().zip(b) {
                    if let Some(x) = row.get_mut(c) {
                        *x = bv;
                    }
                }
                o[a] = det3(&mc) / det;
            }
        }
        Some(Derivatives {
            position: out[0],
            velocity: out[1] / h,
            acceleration: Some(out[2] * (2.0 / (h * h))),
        })
    }
}

fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_a_quadratic() {
        // p(t) = 1 + 2t + 3t² (x), so p'(0.05) = 2 + 6·0.05 = 2.3, p'' = 6.
        let mut f = QuadraticFit::new(9);
        for k in 0..20 {
            let t = 0.01 * f64::from(k) - 0.14;
            f.push(t, Vector3::new(1.0 + 2.0 * t + 3.0 * t * t, 0.0, -t));
        }
        let d = f.estimate(0.05 - 0.04).unwrap();
        let t = 0.01;
        assert!((d.position.x - (1.0 + 2.0 * t + 3.0 * t * t)).abs() < 1e-9);
        assert!((d.velocity.x - (2.0 + 6.0 * t)).abs() < 1e-7);
        assert!((d.acceleration.unwrap().x - 6.0).abs() < 1e-5);
        assert!((d.velocity.z + 1.0).abs() < 1e-9);
    }

    #[test]
    fn linear_with_two_and_none_with_one() {
        let mut f = QuadraticFit::new(5);
        f.push(0.0, Vector3::zeros());
        assert!(f.estimate(0.0).is_none());
        f.push(0.1, Vector3::new(0.2, 0.0, 0.0));
        let d = f.estimate(0.1).unwrap();
        assert!((d.velocity.x - 2.0).abs() < 1e-9 && d.acceleration.is_none());
        f.push(f64::NAN, Vector3::zeros());
        assert_eq!(f.len(), 2);
    }
}
