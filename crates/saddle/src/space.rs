//! The per-sample entry point: [`SaddleSpace::evaluate`].

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, SettingsError, positive};
use crate::frame::SaddleFrame;
use crate::potential::{Legs, PotentialStatus, Side, potential_streamed};
use crate::settings::SaddleSettings;
use crate::support::{BaseOfSupport, Margin, MarginForm};

mod stability;

#[cfg(test)]
mod reference;

/// One posture: what [`SaddleSpace::evaluate`] needs per sample (SI, TS frame: x
/// forward, y left, z up, origin on the ground).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SaddleInput {
    /// Left extrapolated CoP p_L (m, ground plane).
    pub left: Vector2<f64>,
    /// Right extrapolated CoP p_R (m, ground plane).
    pub right: Vector2<f64>,
    /// Left pendulum length h_L (m), e.g. [`crate::leg_length`] (eq. 8).
    pub h_left: f64,
    /// Right pendulum length h_R (m).
    pub h_right: f64,
    /// CoM position c (m).
    pub com: Vector3<f64>,
    /// CoM velocity v (m/s).
    pub com_velocity: Vector3<f64>,
    /// Body mass M (kg).
    pub mass: f64,
}

/// Everything the saddle space says about one posture, with the two margins of the form
/// `M`: a [`Margin`] (signed distance and nearest border point) from
/// [`SaddleSpace::evaluate`], the signed distance alone (m, `f64`) in a
/// [`SaddleSummary`] from [`SaddleSpace::evaluate_summary`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SaddleState<M = Margin> {
    /// The saddle frame (s0, λ, axes), eq. 1 and A.2–A.5.
    pub frame: SaddleFrame,
    /// The BoS of eq. 9 (d_h, r_L, r_R).
    pub bos: BaseOfSupport,
    /// CoM in SS (m): (x_SS, y_SS, z) — z is unchanged by eq. 1.
    pub com_ss: Vector3<f64>,
    /// CoM velocity in SS (m/s); (y_SS, v_y,SS) is the phase-portrait point of fig. 4.
    pub com_velocity_ss: Vector3<f64>,
    /// The side of the saddle line the CoM is on (y_SS ≥ 0 → left), eq. 2.
    pub side: Side,
    /// U, h_CoM and F on that side (eq. 2–4), or out of reach.
    pub potential: PotentialStatus,
    /// ω0 = sqrt(g/l) (1/s) used for the XCoM.
    pub omega0: f64,
    /// XCoM = c + v/ω0 in TS (m, ground plane), Hof et al. 2005.
    pub xcom: Vector2<f64>,
    /// XCoM in SS (m).
    pub xcom_ss: Vector2<f64>,
    /// Margin of the CoM to the BoS border (eq. 9; distance in m, + inside, the sign bit
    /// set exactly when the CoM is outside).
    pub com_margin: M,
    /// Margin of the XCoM to the BoS border (eq. 9; distance in m, + inside).
    pub xcom_margin: M,
}

/// [`SaddleState`] with the margins as signed distances only (m), from
/// [`SaddleSpace::evaluate_summary`] (for callers that read no nearest border point).
pub type SaddleSummary = SaddleState<f64>;

/// The saddle-space evaluator: validated settings, no state, no allocation.
///
/// Call order: [`SaddleSpace::new`] once, then [`SaddleSpace::evaluate`] per sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SaddleSpace {
    settings: SaddleSettings,
    /// 1/g (s²/m), so 1/ω0 = sqrt(l·(1/g)) costs no division per sample. Derived from
    /// `settings`, so not serialised.
    #[serde(skip)]
    inv_gravity: f64,
}

impl SaddleSpace {
    /// Validates `settings`.
    ///
    /// # Errors
    /// The first invalid field of `settings`.
    pub fn new(settings: SaddleSettings) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self {
            settings,
            inv_gravity: 1.0 / settings.gravity,
        })
    }

    /// The settings in use.
    #[must_use]
    pub const fn settings(&self) -> &SaddleSettings {
        &self.settings
    }

    /// The saddle frame of a posture (eq. 1, A.2–A.5) with this space's epsilon.
    ///
    /// # Errors
    /// As [`SaddleFrame::new`].
    #[inline(always)]
    pub fn frame(
        &self,
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
    ) -> Result<SaddleFrame, SaddleError> {
        SaddleFrame::build(
            left,
            right,
            h_left,
            h_right,
            self.settings.feet_together_epsilon,
        )
    }

    /// The stability part of [`SaddleSpace::evaluate`] only — the saddle frame and the
    /// margins of the CoM and XCoM to the BoS border (eq. 1, A.2–A.5, 9) — for loops
    /// that need nothing else (a 1 kHz controller). `mass` is not used or checked.
    ///
    /// # Errors
    /// As [`SaddleSpace::evaluate`], minus the mass.
    #[inline]
    pub fn margins(&self, input: &SaddleInput) -> Result<Margins, SaddleError> {
        self.stability(input).map(|s| Margins {
            frame: s.frame,
            com: s.com_margin,
            xcom: s.xcom_margin,
        })
    }

    /// Evaluates one posture: frame (eq. 1, A.2–A.5), CoM and XCoM in SS, potential and
    /// force (eq. 2–4), and both margins to the BoS border (eq. 9).
    ///
    /// A CoM out of reach of its supporting leg is not an error: `potential` says so and
    /// the geometry is still returned.
    ///
    /// # Errors
    /// A non-finite input, a non-positive mass or leg length, feet together, or an XCoM
    /// pendulum length that is not positive (e.g. [`XcomLength::ComHeight`] with the CoM
    /// at or below the ground).
    #[inline]
    pub fn evaluate(&self, input: &SaddleInput) -> Result<SaddleState, SaddleError> {
        self.evaluate_in::<Margin>(input)
    }

    /// [`SaddleSpace::evaluate`] with the two margins as signed distances only (no
    /// nearest border points, which are most of the margins' cost): every other value
    /// and every error is that of `evaluate`, bit for bit.
    ///
    /// # Errors
    /// As [`SaddleSpace::evaluate`].
    #[inline]
    pub fn evaluate_summary(&self, input: &SaddleInput) -> Result<SaddleSummary, SaddleError> {
        self.evaluate_in::<f64>(input)
    }

    /// What [`SaddleSpace::evaluate`] and [`SaddleSpace::evaluate_summary`] share: the
    /// checked stability core with margins of the form `M`, and the potential, as a state.
    #[inline(always)]
    fn evaluate_in<M: MarginForm>(
        &self,
        input: &SaddleInput,
    ) -> Result<SaddleState<M>, SaddleError> {
        let s = self.unchecked::<M>(input);
        let mass = input.mass;
        // The mass joins the quick test (finite through the sum, positive here); a sample
        // it cannot vouch for takes the documented checks in order, mass first.
        if !(self.plainly_good(input, &s, mass) & (mass > 0.0))
            && let Some(e) = Self::mass_error(mass).or_else(|| self.first_error(input))
        {
            return Err(e);
        }
        // By the side's own comparison (y_SS ≥ 0), not `s.right`'s (y_SS < 0): selects
        // of f64 that share a comparison compile to a branch on x86, and this one would be
        // mispredicted on a stream of random postures.
        let legs = Legs {
            left: input.left,
            right: input.right,
            h_left: input.h_left,
            h_right: input.h_right,
        };
        let (cop, h) = legs.of(s.side);
        let potential =
            potential_streamed(s.side, cop, h, input.com.xy(), mass * self.settings.gravity);
        Ok(SaddleState {
            frame: s.frame,
            bos: s.bos,
            com_ss: Vector3::new(s.c_ss.x, s.c_ss.y, input.com.z),
            com_velocity_ss: Vector3::new(s.v_ss.x, s.v_ss.y, input.com_velocity.z),
            side: s.side,
            potential,
            // ω0 > 0 and finite: l and g are positive and finite, and 1/ω0 passed the probe.
            omega0: 1.0 / s.inv_omega0,
            xcom: s.xcom,
            xcom_ss: s.x_ss,
            com_margin: s.com_margin,
            xcom_margin: s.xcom_margin,
        })
    }

    /// The mass check of [`SaddleSpace::evaluate`], on the cold path.
    #[cold]
    #[inline(never)]
    fn mass_error(mass: f64) -> Option<SaddleError> {
        positive(mass, Quantity::Mass).err()
    }
}

/// The frame and both margins, from [`SaddleSpace::margins`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Margins {
    /// The saddle frame (eq. 1, A.2–A.5).
    pub frame: SaddleFrame,
    /// Margin of the CoM to the BoS border (eq. 9).
    pub com: Margin,
    /// Margin of the XCoM to the BoS border (eq. 9).
    pub xcom: Margin,
}

impl Default for SaddleSpace {
    /// A space with [`SaddleSettings::default`].
    fn default() -> Self {
        let settings = SaddleSettings::default();
        Self {
            settings,
            inv_gravity: 1.0 / settings.gravity,
        }
    }
}
