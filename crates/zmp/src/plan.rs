//! ZMP reference plans from a footstep plan: ZMP held at the support foot in single
//! support, moved linearly across double support (DESIGN §4 "ZMP plans" (a); seed 001
//! §8.2.1: "the ZMP remains fixed in the middle of the sole of the supporting foot until
//! it moves to the opposite foot during the double stance phase").

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, non_negative, positive};
use crate::foot::{FootPose, Side, SoleRectangle, SupportPolygon, support_polygon};
use crate::math;

/// Durations of the phases of a walk, seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitTiming {
    /// Single-support duration, s (> 0).
    pub single_support: f64,
    /// Double-support duration (linear ZMP transfer), s (≥ 0; 0 makes the ZMP jump).
    pub double_support: f64,
    /// Initial stand on both feet, s (≥ 0). Make it ≥ the preview length so a preview
    /// controller starts without a transient.
    pub initial_stand: f64,
    /// Final stand on both feet after the last transfer, s (≥ 0).
    pub final_stand: f64,
}

impl Default for GaitTiming {
    /// The reference scenario: SS 0.7 s, DS 0.1 s, initial stand 2.0 s (≥ the 1.6 s
    /// preview), final stand 2.0 s.
    fn default() -> Self {
        Self {
            single_support: 0.7,
            double_support: 0.1,
            initial_stand: 2.0,
            final_stand: 2.0,
        }
    }
}

impl GaitTiming {
    /// Checks every duration, naming the bad field.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("single_support", self.single_support)?;
        non_negative("double_support", self.double_support)?;
        non_negative("initial_stand", self.initial_stand)?;
        non_negative("final_stand", self.final_stand)?;
        Ok(())
    }
}

/// What the feet are doing at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// Standing on footsteps 0 and 1 (initial) or the last two (final).
    Stand,
    /// ZMP moving linearly from the previous support onto footstep `to`; both feet down.
    DoubleSupport {
        /// Index of the footstep receiving the ZMP (for the final transfer: the last one).
        to: usize,
    },
    /// Standing on footstep `support` alone.
    SingleSupport {
        /// Index of the support footstep.
        support: usize,
    },
}

/// One polynomial piece of a ZMP reference: p(t) = Σ_i c_i τ^i, τ = t − t0 ∈ [0, duration]
/// (the form of seed 001 eq. 8.16), degree ≤ 3. Metres and seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolySegment {
    /// Start time t_j, s.
    pub t0: f64,
    /// Duration t_{j+1} − t_j, s (≥ 0).
    pub duration: f64,
    /// Coefficients c_{j,0..3}, m/s^i.
    pub coeffs: [Vector2<f64>; 4],
}

impl PolySegment {
    /// Value at local time τ, m.
    #[must_use]
    pub fn eval(&self, tau: f64) -> Vector2<f64> {
        let [c0, c1, c2, c3] = self.coeffs;
        c0 + (c1 + (c2 + c3 * tau) * tau) * tau
    }
}

/// A footstep plan: footsteps 0 and 1 are the initial stance (both feet down), then
/// each further footstep is a new placement of the foot that was not supporting.
///
/// Timeline: initial stand with the ZMP midway between the ZMP points of footsteps 0
/// and 1; for each support footstep i = 1 … n−2 a double-support transfer onto i
/// followed by single support on i (while the other foot swings to i+1); a final
/// transfer to the midpoint of the last two footsteps and the final stand.
/// The ZMP point of a foot is `zmp_offset` in its foot frame (see [`crate::foot`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootstepPlan<'a> {
    steps: &'a [FootPose],
    timing: GaitTiming,
    zmp_offset: Vector2<f64>,
}

impl<'a> FootstepPlan<'a> {
    /// A plan over `steps` (at least 3: initial stance + one step). Errors name the bad
    /// timing field, `EmptyPlan` for too few steps, `NonFinite` for NaN poses.
    pub fn new(
        steps: &'a [FootPose],
        timing: GaitTiming,
        zmp_offset: Vector2<f64>,
    ) -> Result<Self, ZmpError> {
        timing.validate()?;
        if steps.len() < 3 {
            return Err(ZmpError::EmptyPlan);
        }
        let bad = |v: f64| !v.is_finite();
        if steps
            .iter()
            .any(|s| bad(s.position.x) || bad(s.position.y) || bad(s.yaw))
            || bad(zmp_offset.x)
            || bad(zmp_offset.y)
        {
            return Err(ZmpError::NonFinite { what: "footstep" });
        }
        Ok(Self {
            steps,
            timing,
            zmp_offset,
        })
    }

    /// The footsteps.
    #[must_use]
    pub fn steps(&self) -> &'a [FootPose] {
        self.steps
    }

    /// The timing.
    #[must_use]
    pub fn timing(&self) -> GaitTiming {
        self.timing
    }

    fn zmp_point(&self, i: usize) -> Vector2<f64> {
        self.steps
            .get(i)
            .map_or_else(Vector2::zeros, |s| s.to_world(&self.zmp_offset))
    }

    fn mid(&self, i: usize) -> Vector2<f64> {
        (self.zmp_point(i) + self.zmp_point(i + 1)) * 0.5
    }

    fn period(&self) -> f64 {
        self.timing.double_support + self.timing.single_support
    }

    /// Number of single-support phases, n − 2.
    fn supports(&self) -> usize {
        self.steps.len() - 2
    }

    /// Time at which the final transfer starts, s.
    fn walk_end(&self) -> f64 {
        self.timing.initial_stand + self.supports() as f64 * self.period()
    }

    /// Total duration, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.walk_end() + self.timing.double_support + self.timing.final_stand
    }

    /// Number of knots of the piecewise-linear ZMP, 2n (n footsteps).
    #[must_use]
    pub fn knot_count(&self) -> usize {
        2 * self.steps.len()
    }

    /// Knot `k` (time s, ZMP m) of the piecewise-linear ZMP; `None` past the end.
    #[must_use]
    pub fn knot(&self, k: usize) -> Option<(f64, Vector2<f64>)> {
        let t = self.timing;
        let last = self.knot_count() - 1;
        match k {
            0 => Some((0.0, self.mid(0))),
            1 => Some((t.initial_stand, self.mid(0))),
            k if k == last => Some((self.duration(), self.mid(self.steps.len() - 2))),
            k if k == last - 1 => Some((
                self.walk_end() + t.double_support,
                self.mid(self.steps.len() - 2),
            )),
            k if k < last => {
                let i = k / 2; // support footstep 1 … n−2
                let start = t.initial_stand + (i - 1) as f64 * self.period() + t.double_support;
                let time = if k % 2 == 0 {
                    start
                } else {
                    start + t.single_support
                };
                Some((time, self.zmp_point(i)))
            }
            _ => None,
        }
    }

    /// Phase at time `t` (s); before 0 and after the end: `Stand`.
    #[must_use]
    pub fn phase_at(&self, t: f64) -> Phase {
        let tm = self.timing;
        if t.is_nan() || t < tm.initial_stand || t >= self.duration() {
            return Phase::Stand;
        }
        if t >= self.walk_end() {
            return if t < self.walk_end() + tm.double_support {
                Phase::DoubleSupport {
                    to: self.steps.len() - 1,
                }
            } else {
                Phase::Stand
            };
        }
        let u = t - tm.initial_stand;
        let cycle = math::floor(u / self.period());
        let i = (cycle as usize + 1).min(self.supports());
        let tau = u - (i - 1) as f64 * self.period();
        if tau < tm.double_support {
            Phase::DoubleSupport { to: i }
        } else {
            Phase::SingleSupport { support: i }
        }
    }

    /// Reference ZMP at time `t` (s), m. Constant before 0 and after the end; NaN `t`
    /// gives the initial ZMP.
    #[must_use]
    pub fn zmp_at(&self, t: f64) -> Vector2<f64> {
        let tm = self.timing;
        let n = self.steps.len();
        match self.phase_at(t) {
            Phase::Stand if t >= tm.initial_stand => self.mid(n - 2),
            Phase::Stand => self.mid(0),
            Phase::SingleSupport { support } => self.zmp_point(support),
            Phase::DoubleSupport { to } => {
                let (from, target, start) = if to == n - 1 {
                    (self.zmp_point(n - 2), self.mid(n - 2), self.walk_end())
                } else {
                    let from = if to == 1 {
                        self.mid(0)
                    } else {
                        self.zmp_point(to - 1)
                    };
                    (
                        from,
                        self.zmp_point(to),
                        tm.initial_stand + (to - 1) as f64 * self.period(),
                    )
                };
                let s = ((t - start) / tm.double_support).clamp(0.0, 1.0);
                from + (target - from) * s
            }
        }
    }

    /// Footsteps in contact at time `t`: one in single support, two otherwise.
    #[must_use]
    pub fn contacts_at(&self, t: f64) -> ([FootPose; 2], usize) {
        let n = self.steps.len();
        let get = |i: usize| {
            self.steps
                .get(i)
                .copied()
                .unwrap_or(FootPose::new(0.0, 0.0, 0.0, Side::Left))
        };
        match self.phase_at(t) {
            Phase::SingleSupport { support } => ([get(support), get(support)], 1),
            Phase::DoubleSupport { to } if to == n - 1 => ([get(n - 2), get(n - 1)], 2),
            Phase::DoubleSupport { to } => ([get(to - 1), get(to)], 2),
            Phase::Stand if t >= self.timing.initial_stand => ([get(n - 2), get(n - 1)], 2),
            Phase::Stand => ([get(0), get(1)], 2),
        }
    }

    /// Support polygon at time `t` (s) for soles `sole`.
    pub fn support_polygon_at(
        &self,
        t: f64,
        sole: &SoleRectangle,
    ) -> Result<SupportPolygon, ZmpError> {
        let (feet, n) = self.contacts_at(t);
        support_polygon(feet.get(..n).unwrap_or(&[]), sole)
    }

    /// Number of samples at period `dt` covering the plan, ⌊duration/dt⌋ + 1.
    pub fn sample_count(&self, dt: f64) -> Result<usize, ZmpError> {
        let dt = positive("dt", dt)?;
        Ok(math::floor(self.duration() / dt + 1e-9) as usize + 1)
    }

    /// Samples p_ref(k·dt), k = 0 … into `out`; returns how many were written
    /// ([`Self::sample_count`]). `BufferTooSmall` if `out` is shorter.
    pub fn sample_into(&self, dt: f64, out: &mut [Vector2<f64>]) -> Result<usize, ZmpError> {
        let n = self.sample_count(dt)?;
        let got = out.len();
        let dst = out
            .get_mut(..n)
            .ok_or(ZmpError::BufferTooSmall { needed: n, got })?;
        for (k, slot) in dst.iter_mut().enumerate() {
            *slot = self.zmp_at(k as f64 * dt);
        }
        Ok(n)
    }

    /// Streams p_ref(k·dt) for k = 0, 1, … without end (constant after the plan ends), so
    /// a preview controller can be fed N_L samples ahead.
    pub fn stream(&self, dt: f64) -> impl Iterator<Item = Vector2<f64>> + Clone + '_ {
        (0u64..).map(move |k| self.zmp_at(k as f64 * dt))
    }

    /// The piecewise-linear ZMP as 2n − 1 polynomial segments (degree 1) for the
    /// closed-form LQR; returns how many were written.
    pub fn segments_into(&self, out: &mut [PolySegment]) -> Result<usize, ZmpError> {
        let n = self.knot_count() - 1;
        let got = out.len();
        let dst = out
            .get_mut(..n)
            .ok_or(ZmpError::BufferTooSmall { needed: n, got })?;
        for (k, slot) in dst.iter_mut().enumerate() {
            let (Some((t0, p0)), Some((t1, p1))) = (self.knot(k), self.knot(k + 1)) else {
                return Err(ZmpError::EmptyPlan);
            };
            let h = t1 - t0;
            let slope = if h > 0.0 {
                (p1 - p0) / h
            } else {
                Vector2::zeros()
            };
            *slot = PolySegment {
                t0,
                duration: h,
                coeffs: [p0, slope, Vector2::zeros(), Vector2::zeros()],
            };
        }
        Ok(n)
    }
}

/// Writes a straight walk into `out`: the initial stance (both feet at x = 0, y = ±width/2,
/// `first` being the foot of footstep 0) then `n_steps` placements, each `step_length`
/// further along x, alternating sides. Returns the filled prefix (n_steps + 2 poses).
/// The reference scenario is `straight_walk(10, 0.3, 0.2, Side::Right, …)`.
pub fn straight_walk(
    n_steps: usize,
    step_length: f64,
    step_width: f64,
    first: Side,
    out: &mut [FootPose],
) -> Result<&[FootPose], ZmpError> {
    if !step_length.is_finite() {
        return Err(ZmpError::InvalidSetting {
            field: "step_length",
        });
    }
    positive("step_width", step_width)?;
    let n = n_steps + 2;
    let got = out.len();
    let dst = out
        .get_mut(..n)
        .ok_or(ZmpError::BufferTooSmall { needed: n, got })?;
    let mut side = first;
    for (i, slot) in dst.iter_mut().enumerate() {
        let x = if i < 2 {
            0.0
        } else {
            (i - 1) as f64 * step_length
        };
        let y = match side {
            Side::Left => step_width / 2.0,
            Side::Right => -step_width / 2.0,
        };
        *slot = FootPose::new(x, y, 0.0, side);
        side = side.other();
    }
    Ok(dst)
}
