//! The per-sample entry point: [`SaddleSpace::evaluate`].

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, SettingsError, finite3, positive};
use crate::frame::SaddleFrame;
use crate::math;
use crate::potential::{Legs, PotentialStatus, Side, potential};
use crate::settings::{SaddleSettings, XcomLength};
use crate::support::{BaseOfSupport, Margin};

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

/// Everything the saddle space says about one posture.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SaddleState {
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
    /// Margin of the CoM to the BoS border (eq. 9).
    pub com_margin: Margin,
    /// Margin of the XCoM to the BoS border (eq. 9).
    pub xcom_margin: Margin,
}

/// The saddle-space evaluator: validated settings, no state, no allocation.
///
/// Call order: [`SaddleSpace::new`] once, then [`SaddleSpace::evaluate`] per sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SaddleSpace {
    settings: SaddleSettings,
}

impl SaddleSpace {
    /// Validates `settings`.
    ///
    /// # Errors
    /// The first invalid field of `settings`.
    pub fn new(settings: SaddleSettings) -> Result<Self, SettingsError> {
        settings.validate()?;
        Ok(Self { settings })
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
        positive(input.mass, Quantity::Mass)?;
        let s = self.stability(input)?;
        let legs = Legs {
            left: input.left,
            right: input.right,
            h_left: input.h_left,
            h_right: input.h_right,
        };
        // ω0 > 0 and finite: l and g are positive and finite, and 1/ω0 passed the probe.
        let omega0 = 1.0 / s.inv_omega0;
        let status = potential(
            &s.frame,
            &legs,
            input.com.xy(),
            input.mass,
            self.settings.gravity,
        );
        Ok(SaddleState {
            frame: s.frame,
            bos: s.bos,
            com_ss: Vector3::new(s.c_ss.x, s.c_ss.y, input.com.z),
            com_velocity_ss: Vector3::new(s.v_ss.x, s.v_ss.y, input.com_velocity.z),
            side: s.side,
            potential: status,
            omega0,
            xcom: s.xcom,
            xcom_ss: s.x_ss,
            com_margin: s.com_margin,
            xcom_margin: s.xcom_margin,
        })
    }

    /// Frame, CoM/XCoM in SS and both margins: what `evaluate` and `margins` share.
    ///
    /// Everything is computed first and checked afterwards, in the order the errors are
    /// documented (CoM, velocity, frame, pendulum length, range): one straight block of
    /// arithmetic, so the compiler picks values with masks rather than branches that a
    /// stream of postures would mispredict. Bad inputs only make NaN or ∞ on the way.
    #[inline(always)]
    fn stability(&self, input: &SaddleInput) -> Result<Stability, SaddleError> {
        let g = self.settings.gravity;
        let (l_left, l_right) = match self.settings.xcom_length {
            XcomLength::SupportLeg => (input.h_left, input.h_right),
            XcomLength::ComHeight => (input.com.z, input.com.z),
            XcomLength::Fixed(l) => (l, l),
        };
        // 1/ω0 = sqrt(l/g) of both sides, ahead of knowing the CoM's side: the XCoM then
        // does not wait for a division and a root after the CoM is in SS.
        let inv_omega0_left = math::sqrt(l_left / g);
        let inv_omega0_right = math::sqrt(l_right / g);
        let frame = SaddleFrame::unchecked(input.left, input.right, input.h_left, input.h_right);
        let com_xy = input.com.xy();
        let vel_xy = input.com_velocity.xy();
        let c_ss = frame.to_saddle(com_xy);
        let v_ss = frame.to_saddle_vector(vel_xy);
        let side = Side::of_y_ss(c_ss.y);
        let left_side = c_ss.y >= 0.0;
        let l = if left_side { l_left } else { l_right };
        let inv_omega0 = if left_side {
            inv_omega0_left
        } else {
            inv_omega0_right
        };
        // XCoM = c + v/ω0 (Hof 2005); in SS directly, since eq. 1 is affine.
        let x_ss = c_ss + v_ss * inv_omega0;
        let bos = BaseOfSupport::new(&frame, self.settings.heel_to_cop);
        let [com_margin, xcom_margin] = bos.margins(&frame, c_ss, x_ss);
        let xcom = frame.to_task(x_ss);

        finite3(&input.com, Quantity::ComPosition)?;
        finite3(&input.com_velocity, Quantity::ComVelocity)?;
        frame.check(
            input.left,
            input.right,
            input.h_left,
            input.h_right,
            self.settings.feet_together_epsilon,
        )?;
        positive(l, Quantity::PendulumLength)?;
        // One probe instead of a dozen branches: a sum is finite iff every term is
        // (barring an overflow of the sum itself, out of range anyway). c_ss and x_ss
        // cover every input that reaches the margins (x_ss = c_ss + v_ss/ω0), the frame
        // is already checked, and the XCoM in TS covers the way back.
        let probe = (c_ss.x + c_ss.y) + (x_ss.x + x_ss.y) + (xcom.x + xcom.y);
        if !probe.is_finite() {
            return Err(SaddleError::OutOfRange(Quantity::ComPosition));
        }
        Ok(Stability {
            frame,
            bos,
            c_ss,
            v_ss,
            side,
            inv_omega0,
            xcom,
            x_ss,
            com_margin,
            xcom_margin,
        })
    }
}

/// What `evaluate` and `margins` share.
struct Stability {
    frame: SaddleFrame,
    bos: BaseOfSupport,
    c_ss: Vector2<f64>,
    v_ss: Vector2<f64>,
    side: Side,
    inv_omega0: f64,
    xcom: Vector2<f64>,
    x_ss: Vector2<f64>,
    com_margin: Margin,
    xcom_margin: Margin,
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
        Self {
            settings: SaddleSettings::default(),
        }
    }
}
