//! The per-sample entry point: [`SaddleSpace::evaluate`].

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, SettingsError, finite3, positive};
use crate::frame::SaddleFrame;
use crate::potential::{Legs, PotentialStatus, Side, potential};
use crate::settings::{SaddleSettings, XcomLength};
use crate::support::{BaseOfSupport, Margin, natural_frequency, xcom};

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
    pub fn frame(
        &self,
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
    ) -> Result<SaddleFrame, SaddleError> {
        SaddleFrame::new(
            left,
            right,
            h_left,
            h_right,
            self.settings.feet_together_epsilon,
        )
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
    pub fn evaluate(&self, input: &SaddleInput) -> Result<SaddleState, SaddleError> {
        finite3(&input.com, Quantity::ComPosition)?;
        finite3(&input.com_velocity, Quantity::ComVelocity)?;
        positive(input.mass, Quantity::Mass)?;
        let frame = self.frame(input.left, input.right, input.h_left, input.h_right)?;
        let legs = Legs {
            left: input.left,
            right: input.right,
            h_left: input.h_left,
            h_right: input.h_right,
        };
        let com_xy = input.com.xy();
        let vel_xy = input.com_velocity.xy();
        let c_ss = frame.to_saddle(com_xy);
        let v_ss = frame.to_saddle_vector(vel_xy);
        let side = Side::of_y_ss(c_ss.y);
        let g = self.settings.gravity;
        let status = potential(&frame, &legs, com_xy, input.mass, g);

        let l = match self.settings.xcom_length {
            XcomLength::SupportLeg => legs.of(side).1,
            XcomLength::ComHeight => input.com.z,
            XcomLength::Fixed(l) => l,
        };
        let omega0 = positive(
            natural_frequency(g, positive(l, Quantity::PendulumLength)?),
            Quantity::PendulumLength,
        )?;
        let x = xcom(com_xy, vel_xy, omega0);
        if !(x.x.is_finite() && x.y.is_finite()) {
            return Err(SaddleError::OutOfRange(Quantity::ComVelocity));
        }
        let x_ss = frame.to_saddle(x);

        let bos = BaseOfSupport::new(&frame, self.settings.heel_to_cop);
        let [com_margin, xcom_margin] = bos.margins(&frame, c_ss, x_ss);
        // Finite but huge inputs (|x| ~ 1e300) can overflow on the way; say so rather
        // than hand back ∞ or NaN.
        // One probe instead of a dozen branches: the sum is finite iff every term is
        // (barring an overflow of the sum itself, which is out of range anyway).
        let probe = c_ss.x
            + c_ss.y
            + v_ss.x
            + v_ss.y
            + x_ss.x
            + x_ss.y
            + com_margin.nearest_ts.x
            + com_margin.nearest_ts.y
            + xcom_margin.nearest_ts.x
            + xcom_margin.nearest_ts.y
            + com_margin.distance
            + xcom_margin.distance;
        if !probe.is_finite() {
            return Err(SaddleError::OutOfRange(Quantity::ComPosition));
        }
        Ok(SaddleState {
            frame,
            bos,
            com_ss: Vector3::new(c_ss.x, c_ss.y, input.com.z),
            com_velocity_ss: Vector3::new(v_ss.x, v_ss.y, input.com_velocity.z),
            side,
            potential: status,
            omega0,
            xcom: x,
            xcom_ss: x_ss,
            com_margin,
            xcom_margin,
        })
    }
}

impl Default for SaddleSpace {
    /// A space with [`SaddleSettings::default`].
    fn default() -> Self {
        Self {
            settings: SaddleSettings::default(),
        }
    }
}
