//! Settings, status and result types of the SFPE.

use nalgebra::{Matrix2, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, positive};
use crate::lm::LmSettings;
use crate::math::asin_clamped;
use crate::sip::SipState;

/// Settings of the SFPE, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SfpeSettings {
    /// Bound on the inter-leg angle α (rad), default 1.05 rad (60°, a long lunge).
    pub max_alpha: f64,
    /// Bound on |α_z| (rad), default 1.0 rad.
    pub max_alpha_z: f64,
    /// Maximum step length l_max, pivot to landing point (m), default 0.9 m (≈ 0.5 H
    /// of a 1.75 m adult). Tightens α: 2 L sin(α/2) ≤ l_max.
    pub max_step_length: f64,
    /// The solver's settings.
    pub lm: LmSettings,
}

impl Default for SfpeSettings {
    fn default() -> Self {
        Self {
            max_alpha: 1.05,
            max_alpha_z: 1.0,
            max_step_length: 0.9,
            lm: LmSettings::default(),
        }
    }
}

impl SfpeSettings {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        if positive(self.max_alpha, Quantity::MaxAlpha)? >= core::f64::consts::PI {
            return Err(FpeError::OutOfRange(Quantity::MaxAlpha));
        }
        if positive(self.max_alpha_z, Quantity::MaxAlphaZ)? >= core::f64::consts::FRAC_PI_2 {
            return Err(FpeError::OutOfRange(Quantity::MaxAlphaZ));
        }
        positive(self.max_step_length, Quantity::MaxStepLength)?;
        self.lm.validate()
    }

    /// The effective bound on α for a pendulum of length `l` (rad).
    #[must_use]
    pub fn alpha_limit(&self, l: f64) -> f64 {
        self.max_alpha
            .min(2.0 * asin_clamped(self.max_step_length / (2.0 * l)))
    }
}

/// What the SFPE found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SfpeStatus {
    /// One step suffices: eq. 27 and 28 hold, α within its bound, the pendulum heads
    /// for upright after the impact.
    OneStep,
    /// Upright and at rest already: no step is needed.
    NoStepNeeded,
    /// Eq. 27 unsatisfiable: even the earliest step leaves less energy than m g L
    /// (the pendulum would fall back).
    EnergyShort,
    /// α beyond its bound: even the longest allowed step leaves more than m g L
    /// (one step is not enough).
    BeyondStepBound,
    /// Eq. 28 unsatisfiable within |α_z| ≤ α_z,max (too much spin about the vertical).
    MomentumUnbalanced,
    /// The solver stopped without meeting the tolerance inside the bounds: in practice a
    /// least-squares minimum of eq. 27–28 with r ≠ 0, i.e. no single step found. Seen
    /// for COG states moving tangentially around the pivot (orbiting, large k^γ); a
    /// second and third start (α_z = ±α_z,max/2) found nothing more in 2000 random
    /// states, and the simulator confirms the best step fails in each. (The Newton–Broyden
    /// path in front of the LM finds roots the LM alone misses for some COGs approaching
    /// the pivot — 1.4k of 50k random states, each confirmed by the simulator.)
    NoConvergence,
    /// The COG still moves towards the pivot (ω < 0) after 1.5 s of flight, or the
    /// pendulum spins upright without tilting: evaluate later.
    NotFalling,
}

/// The step (the answer when the status is `OneStep`, the best attempt otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SfpeStep {
    /// Inter-leg swing angle α (rad).
    pub alpha: f64,
    /// Swing yaw α_z about the stance leg (rad).
    pub alpha_z: f64,
    /// State at the impact, before it (rad, rad/s): θ_z⁻, θ⁻, γ⁻, ω⁻.
    pub pre: SipState,
    /// State about the new pivot after it: θ_z⁺, θ⁺, γ⁺, ω⁺.
    pub post: SipState,
    /// Landing point relative to the current pivot (m, world axes, z = 0).
    pub landing: Vector3<f64>,
    /// Step length |landing| (m).
    pub step_length: f64,
    /// Time from now to the impact (s).
    pub time_to_impact: f64,
    /// Total energy after the impact TE⁺ (J), eq. 25.
    pub energy_after: f64,
    /// Energy lost in the impact (J), ≥ 0.
    pub energy_loss: f64,
    /// k^γ⁺ about the new pivot (kg m²/s), eq. 28.
    pub vertical_momentum_after: f64,
    /// Ground impulse at the landing foot (N s), eq. 20.
    pub impulse: Vector3<f64>,
}

/// The SFPE's answer: a status (never an error) and the step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SfpeResult {
    /// What was found.
    pub status: SfpeStatus,
    /// The step found, or the best attempt.
    pub step: SfpeStep,
    /// Central inertia in the new leg frame after the impact (kg m²), for simulating on.
    pub post_inertia: nalgebra::Matrix3<f64>,
    /// Largest dimensionless residual of eq. 21–23 and 27–28 at the step.
    pub max_equation_residual: f64,
    /// Solver iterations used (≤ the cap).
    pub iterations: u32,
}

/// A caller-held warm start of the SFPE ([`crate::sfpe_warm`]): the previous sample's
/// root (α, α_z) of eq. 27–28, the one before it when that was warm too (the start is
/// then extrapolated linearly), and, when known, the Jacobian there. `Copy`, no heap;
/// [`SfpeHint::default`] is empty (a cold start).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SfpeHint {
    /// (α, α_z) (rad), if a root is held.
    root: Option<[f64; 2]>,
    /// The root of the sample before (rad), if it was reached warm from it.
    previous: Option<[f64; 2]>,
    /// ∂(r₂₇, r₂₈)/∂(α, α_z) (per rad) column-major, if known.
    jacobian: Option<[f64; 4]>,
}

impl SfpeHint {
    pub(crate) fn new(
        root: Vector2<f64>,
        previous: Option<Vector2<f64>>,
        jacobian: Option<Matrix2<f64>>,
    ) -> Self {
        Self {
            root: Some([root.x, root.y]),
            previous: previous.map(|p| [p.x, p.y]),
            jacobian: jacobian.map(|j| [j[(0, 0)], j[(1, 0)], j[(0, 1)], j[(1, 1)]]),
        }
    }

    /// The held root (α, α_z) (rad), if any.
    #[must_use]
    pub fn root(&self) -> Option<Vector2<f64>> {
        self.root.map(|[a, z]| Vector2::new(a, z))
    }

    /// Where the next warm start begins (rad): the held root, extrapolated linearly from
    /// the one before when there is one (samples equally spaced in a stream).
    #[must_use]
    pub fn start(&self) -> Option<Vector2<f64>> {
        let x = self.root()?;
        Some(match self.previous {
            Some([a, z]) => 2.0 * x - Vector2::new(a, z),
            None => x,
        })
    }

    /// The held Jacobian of eq. 27–28 at the root (per rad), if known.
    #[must_use]
    pub fn jacobian(&self) -> Option<Matrix2<f64>> {
        self.jacobian.map(|[a, b, c, d]| Matrix2::new(a, c, b, d))
    }

    /// Forgets the root: the next solve starts cold.
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}
