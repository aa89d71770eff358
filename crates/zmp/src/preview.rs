//! Kajita's preview controller, per sample, two axes (seed 001 eq. 3.35):
//! u(k) = −G_i Σ_{i≤k} e(i) − G_x x(k) − Σ_{j=1}^{N_L} G_p(j) p_ref(k+j).
//!
//! Call order: [`PreviewController::new`] (solves the gains), then
//! [`PreviewController::prime`] with p_ref(0 … N_L), then once per sample
//! [`PreviewController::step`] with the reference N_L + 1 samples ahead. Any future
//! reference can be rewritten between steps with [`PreviewController::set_preview`].

use nalgebra::{RowVector3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::cart_table::DiscreteCartTable;
use crate::error::ZmpError;
use crate::preview_gains::{FeedbackGains, PreviewSettings, solve_gains};

/// Gains for a horizon of `N` samples (N_L = N), solved off the hot path and swappable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreviewGains<const N: usize> {
    /// Settings the gains were solved for.
    pub settings: PreviewSettings,
    /// G_i and G_x.
    pub feedback: FeedbackGains,
    /// G_p(1 … N).
    pub gp: [f64; N],
}

impl<const N: usize> PreviewGains<N> {
    /// Solves the gains (DARE + preview recursion). `N` must be ≥ 1.
    pub fn solve(settings: &PreviewSettings) -> Result<Self, ZmpError> {
        if N == 0 {
            return Err(ZmpError::InvalidSetting { field: "N" });
        }
        let mut gp = [0.0; N];
        let feedback = solve_gains(settings, &mut gp)?;
        Ok(Self {
            settings: *settings,
            feedback,
            gp,
        })
    }
}

/// What one step produced, at sample k (before the state advances).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PreviewOutput {
    /// CoM position c(k), m.
    pub com: Vector2<f64>,
    /// CoM velocity ċ(k), m/s.
    pub com_velocity: Vector2<f64>,
    /// CoM acceleration c̈(k), m/s².
    pub com_acceleration: Vector2<f64>,
    /// Model ZMP p(k) = C x(k), m.
    pub zmp: Vector2<f64>,
    /// Reference p_ref(k), m.
    pub zmp_ref: Vector2<f64>,
    /// Jerk input u(k) applied from k to k+1, m/s³.
    pub jerk: Vector2<f64>,
}

/// The preview controller for both axes with a ring buffer of N future references.
#[derive(Clone, Debug)]
pub struct PreviewController<const N: usize> {
    gains: PreviewGains<N>,
    model: DiscreteCartTable,
    x: [Vector3<f64>; 2],
    err_sum: Vector2<f64>,
    /// p_ref(k).
    current: Vector2<f64>,
    /// p_ref(k+1 … k+N); `ring[head]` is p_ref(k+1).
    ring: [[f64; 2]; N],
    head: usize,
}

/// Σ g_j r_j over one contiguous run, four independent accumulators so the sum
/// pipelines (and vectorises) instead of waiting on one add chain.
#[inline]
fn dot_run(g: &[f64], r: &[[f64; 2]]) -> [f64; 2] {
    let mut acc = [[0.0f64; 2]; 4];
    let gc = g.chunks_exact(4);
    let rc = r.chunks_exact(4);
    let (gt, rt) = (gc.remainder(), rc.remainder());
    for (gs, rs) in gc.zip(rc) {
        for ((a, gv), rv) in acc.iter_mut().zip(gs).zip(rs) {
            a[0] += gv * rv[0];
            a[1] += gv * rv[1];
        }
    }
    let mut out = [
        (acc[0][0] + acc[1][0]) + (acc[2][0] + acc[3][0]),
        (acc[0][1] + acc[1][1]) + (acc[2][1] + acc[3][1]),
    ];
    for (gv, rv) in gt.iter().zip(rt) {
        out[0] += gv * rv[0];
        out[1] += gv * rv[1];
    }
    out
}

impl<const N: usize> PreviewController<N> {
    /// Solves the gains for `settings` and starts at rest with the CoM at `com` (m) and
    /// every reference equal to `com`.
    pub fn new(settings: &PreviewSettings, com: Vector2<f64>) -> Result<Self, ZmpError> {
        Self::with_gains(PreviewGains::solve(settings)?, com)
    }

    /// Starts from gains solved elsewhere.
    pub fn with_gains(gains: PreviewGains<N>, com: Vector2<f64>) -> Result<Self, ZmpError> {
        if !(com.x.is_finite() && com.y.is_finite()) {
            return Err(ZmpError::NonFinite { what: "com" });
        }
        let model = gains.settings.model()?;
        Ok(Self {
            gains,
            model,
            x: [Vector3::new(com.x, 0.0, 0.0), Vector3::new(com.y, 0.0, 0.0)],
            err_sum: Vector2::zeros(),
            current: com,
            ring: [[com.x, com.y]; N],
            head: 0,
        })
    }

    /// The gains in use.
    #[must_use]
    pub fn gains(&self) -> &PreviewGains<N> {
        &self.gains
    }

    /// Swaps in gains solved off the hot path (e.g. for a new CoM height). The state,
    /// the error integral and the preview buffer are kept. The sample time must match.
    pub fn replace_gains(&mut self, gains: PreviewGains<N>) -> Result<(), ZmpError> {
        if gains.settings.dt != self.gains.settings.dt {
            return Err(ZmpError::InvalidSetting { field: "dt" });
        }
        self.model = gains.settings.model()?;
        self.gains = gains;
        Ok(())
    }

    /// Re-solves the gains for a new CoM height `z_c` (m) and swaps them in. Not for the
    /// hot path: it runs the DARE (see the `gains` benchmark).
    pub fn set_com_height(&mut self, z_c: f64) -> Result<(), ZmpError> {
        let settings = PreviewSettings {
            z_c,
            ..self.gains.settings
        };
        self.replace_gains(PreviewGains::solve(&settings)?)
    }

    /// Resets to rest with the CoM at `com` (m); references untouched.
    pub fn reset(&mut self, com: Vector2<f64>) {
        self.x = [Vector3::new(com.x, 0.0, 0.0), Vector3::new(com.y, 0.0, 0.0)];
        self.err_sum = Vector2::zeros();
    }

    /// Fills p_ref(k … k+N) from `refs` (N + 1 values); returns how many were taken.
    pub fn prime<I: Iterator<Item = Vector2<f64>>>(&mut self, refs: &mut I) -> usize {
        let mut taken = 0;
        for j in 0..=N {
            let Some(v) = refs.next() else { break };
            if self.set_preview(j, v).is_ok() {
                taken += 1;
            }
        }
        taken
    }

    /// p_ref(k + j) for j = 0 … N, m.
    #[must_use]
    pub fn preview(&self, j: usize) -> Option<Vector2<f64>> {
        if j == 0 {
            return Some(self.current);
        }
        let idx = (self.head + j - 1) % N.max(1);
        self.ring
            .get(idx)
            .filter(|_| j <= N)
            .map(|r| Vector2::new(r[0], r[1]))
    }

    /// Rewrites p_ref(k + j) (m) for j = 0 … N: the plan ahead may change on any tick.
    pub fn set_preview(&mut self, j: usize, value: Vector2<f64>) -> Result<(), ZmpError> {
        if !(value.x.is_finite() && value.y.is_finite()) {
            return Err(ZmpError::NonFinite {
                what: "zmp reference",
            });
        }
        if j == 0 {
            self.current = value;
            return Ok(());
        }
        let idx = (self.head + j - 1) % N.max(1);
        match self.ring.get_mut(idx).filter(|_| j <= N) {
            Some(slot) => {
                *slot = [value.x, value.y];
                Ok(())
            }
            None => Err(ZmpError::BufferTooSmall { needed: j, got: N }),
        }
    }

    /// One control sample: computes u(k) (eq. 3.35), advances x(k+1) = A x(k) + B u(k)
    /// (eq. 3.27), shifts the preview and appends `incoming` = p_ref(k + N + 1).
    /// A non-finite `incoming` is refused and nothing changes.
    pub fn step(&mut self, incoming: Vector2<f64>) -> Result<PreviewOutput, ZmpError> {
        if !(incoming.x.is_finite() && incoming.y.is_finite()) {
            return Err(ZmpError::NonFinite {
                what: "zmp reference",
            });
        }
        let (gi, gx): (f64, RowVector3<f64>) = (self.gains.feedback.gi, self.gains.feedback.gx);
        // Ring order: ring[head..] holds j = 1 … N − head, ring[..head] the rest.
        let preview = match (
            self.ring.split_at_checked(self.head),
            self.gains.gp.split_at_checked(N - self.head),
        ) {
            (Some((older, newer)), Some((g_new, g_old))) => {
                let a = dot_run(g_new, newer);
                let b = dot_run(g_old, older);
                [a[0] + b[0], a[1] + b[1]]
            }
            _ => [0.0, 0.0],
        };
        let c = self.model.c;
        let mut out = PreviewOutput {
            com: Vector2::zeros(),
            com_velocity: Vector2::zeros(),
            com_acceleration: Vector2::zeros(),
            zmp: Vector2::zeros(),
            zmp_ref: self.current,
            jerk: Vector2::zeros(),
        };
        // Both axes share the gains; indices 0 and 1 are always in range.
        #[allow(clippy::needless_range_loop)]
        for axis in 0..2 {
            let x = self.x[axis];
            let p = (c * x)[0];
            self.err_sum[axis] += p - self.current[axis];
            let u = -gi * self.err_sum[axis] - (gx * x)[0] - preview[axis];
            out.com[axis] = x[0];
            out.com_velocity[axis] = x[1];
            out.com_acceleration[axis] = x[2];
            out.zmp[axis] = p;
            out.jerk[axis] = u;
            self.x[axis] = self.model.a * x + self.model.b * u;
        }
        if let Some(slot) = self.ring.get_mut(self.head) {
            self.current = Vector2::new(slot[0], slot[1]);
            *slot = [incoming.x, incoming.y];
        }
        self.head = if self.head + 1 >= N { 0 } else { self.head + 1 };
        Ok(out)
    }

    /// Current CoM state per axis: [position, velocity, acceleration] for x and y.
    #[must_use]
    pub fn state(&self) -> [Vector3<f64>; 2] {
        self.x
    }
}
