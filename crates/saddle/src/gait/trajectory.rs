//! CoM trajectory generator, Tiseo 2018 eq. 5 (with eq. 6 and eq. 7), on a straight
//! footstep sequence.
//!
//! ```text
//!   θ(t) = π f_step t + φ                    f_step = v/d_SL (DESIGN §3)
//!   x(t) = x0 + v t,  y(t) = A_y cos θ(t)    eq. 5
//!   stance k = ⌊θ/π + 1/2⌋, left when k is even (y > 0 around θ = kπ)
//!   stance CoP = (x0 + (k − φ/π) d_SL, ±d_SW/2)   the CoM passes it at θ = kπ
//!   swing CoP x from eq. 7 (clamped), y = ∓d_SW/2
//!   z(t) = h_CoM on the CoM's side of the saddle line (eq. 2–3)
//! ```
//!
//! The pendulum lengths are constant here, so z shows the inverted pendulum's known
//! overestimate of the vertical excursion (Tiseo 2018 §2.1.3); eq. 8 is a separate
//! function ([`crate::heel_strike_leg_length`]).

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::oscillator::{LateralOscillator, cadence, lateral_amplitude_eq6_as_printed};
use super::swing::swing_foot_x;
use crate::Quantity;
use crate::error::{SaddleError, SettingsError, finite};
use crate::frame::SaddleFrame;
use crate::math;
use crate::potential::{LegHeight, Side, leg_height};
use crate::settings::positive_setting;

/// Where A_y comes from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum LateralAmplitude {
    /// Eq. 6 as printed, A_y = d_SW·v/(2π d_SL²) (see
    /// [`crate::lateral_amplitude_eq6_as_printed`] for its units problem).
    Eq6AsPrinted,
    /// A given amplitude (m).
    Fixed(f64),
}

/// Settings of [`ComTrajectory`]. Defaults: a typical adult (1.75 m) at 1.2 m/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitSettings {
    /// v_des (m/s). Default 1.2 (a typical self-selected speed).
    pub speed: f64,
    /// d_SL (m). Default 0.70.
    pub step_length: f64,
    /// d_SW (m, ≥ 0). Default 0.10.
    pub step_width: f64,
    /// Pendulum length of both legs h_L = h_R (m). Default 0.57 · 1.75 = 0.9975 (eq. 8).
    pub leg_length: f64,
    /// Clamp of eq. 7 (m). Default 1.0.
    pub max_step_length: f64,
    /// Phase φ of eq. 5 (rad). Default 0: left stance, CoM at +A_y at t = 0.
    pub phase: f64,
    /// x of the CoM at t = 0 (m). Default 0.
    pub start_x: f64,
    /// A_y. Default [`LateralAmplitude::Eq6AsPrinted`].
    pub amplitude: LateralAmplitude,
}

impl Default for GaitSettings {
    fn default() -> Self {
        Self {
            speed: 1.2,
            step_length: 0.70,
            step_width: 0.10,
            leg_length: 0.57 * 1.75,
            max_step_length: 1.0,
            phase: 0.0,
            start_x: 0.0,
            amplitude: LateralAmplitude::Eq6AsPrinted,
        }
    }
}

impl GaitSettings {
    /// Checks every field; the error names the first bad one. Also rejects a leg too
    /// short to reach the CoM at the step-to-step transition.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive_setting(self.speed, "speed")?;
        positive_setting(self.step_length, "step_length")?;
        if !(self.step_width.is_finite() && self.step_width >= 0.0) {
            return Err(SettingsError::new("step_width", "must be finite and >= 0"));
        }
        positive_setting(self.leg_length, "leg_length")?;
        positive_setting(self.max_step_length, "max_step_length")?;
        if !self.phase.is_finite() {
            return Err(SettingsError::new("phase", "must be finite"));
        }
        if !self.start_x.is_finite() {
            return Err(SettingsError::new("start_x", "must be finite"));
        }
        let a = self
            .amplitude_m()
            .map_err(|_| SettingsError::new("amplitude", "must be finite and >= 0"))?;
        // Farthest the CoM gets from the stance CoP: half a step ahead, A_y + d_SW/2 aside.
        let reach = math::hypot(self.step_length / 2.0, a + self.step_width / 2.0);
        if reach >= self.leg_length || reach.is_nan() {
            return Err(SettingsError::new(
                "leg_length",
                "too short to reach the CoM over a step",
            ));
        }
        Ok(())
    }

    fn amplitude_m(&self) -> Result<f64, SaddleError> {
        match self.amplitude {
            LateralAmplitude::Eq6AsPrinted => {
                lateral_amplitude_eq6_as_printed(self.step_width, self.step_length, self.speed)
            }
            LateralAmplitude::Fixed(a) if a.is_finite() && a >= 0.0 => Ok(a),
            LateralAmplitude::Fixed(_) => Err(SaddleError::OutOfRange(Quantity::StepWidth)),
        }
    }
}

/// One sample of the generated gait (TS, SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitSample {
    /// Time t (s).
    pub t: f64,
    /// CoM position (m), eq. 5.
    pub com: Vector3<f64>,
    /// CoM velocity (m/s), the time derivative of eq. 5.
    pub com_velocity: Vector3<f64>,
    /// Left CoP (m, ground plane).
    pub left: Vector2<f64>,
    /// Right CoP (m, ground plane).
    pub right: Vector2<f64>,
    /// Stance foot of the footstep sequence.
    pub stance: Side,
    /// Index k of the current stance (k even: left when φ = 0).
    pub step_index: i64,
    /// Side whose hemisphere gives z (the CoM's side of the saddle line, eq. 2).
    pub support: Side,
    /// Eq. 7 was clamped for the swing foot.
    pub swing_clamped: bool,
}

/// The CoM trajectory generator of eq. 5–7. Stateless after construction: `sample(t)`
/// may be called in any order, `fill` writes into a caller's buffer, `samples` yields
/// one sample at a time; none allocates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ComTrajectory {
    settings: GaitSettings,
    oscillator: LateralOscillator,
}

impl ComTrajectory {
    /// Validates `settings` and sets up the oscillator.
    ///
    /// # Errors
    /// The first invalid field.
    pub fn new(settings: GaitSettings) -> Result<Self, SettingsError> {
        settings.validate()?;
        let bad = |_| SettingsError::new("speed", "gives no usable cadence");
        let f = cadence(settings.speed, settings.step_length).map_err(bad)?;
        let a = settings.amplitude_m().map_err(bad)?;
        let oscillator = LateralOscillator::new(a, f, settings.phase).map_err(bad)?;
        Ok(Self {
            settings,
            oscillator,
        })
    }

    /// The settings in use.
    #[must_use]
    pub const fn settings(&self) -> &GaitSettings {
        &self.settings
    }

    /// The lateral oscillator (A_y, f_step, φ).
    #[must_use]
    pub const fn oscillator(&self) -> &LateralOscillator {
        &self.oscillator
    }

    /// The gait at time `t` (s).
    ///
    /// # Errors
    /// A non-finite `t`, or |θ(t)| beyond 1e12 rad (step indices would lose precision).
    pub fn sample(&self, t: f64) -> Result<GaitSample, SaddleError> {
        let s = &self.settings;
        let theta = self.oscillator.angle(finite(t, Quantity::Time)?);
        if theta.abs() >= 1e12 || theta.is_nan() {
            return Err(SaddleError::OutOfRange(Quantity::Time));
        }
        let pi = core::f64::consts::PI;
        let k = math::floor(theta / pi + 0.5);
        let step_index = k as i64; // |k| < 1e12/π: exact
        let stance = if step_index % 2 == 0 {
            Side::Left
        } else {
            Side::Right
        };
        let lateral = match stance {
            Side::Left => s.step_width / 2.0,
            Side::Right => -s.step_width / 2.0,
        };
        let stance_cop = Vector2::new(s.start_x + (k - s.phase / pi) * s.step_length, lateral);
        let com_xy = Vector2::new(s.start_x + s.speed * t, self.oscillator.position(t));
        let vel_xy = Vector2::new(s.speed, self.oscillator.velocity(t));
        let swing = swing_foot_x(stance_cop, com_xy, s.step_width, s.max_step_length)?;
        let swing_cop = Vector2::new(swing.x, -lateral);
        let (left, right) = match stance {
            Side::Left => (stance_cop, swing_cop),
            Side::Right => (swing_cop, stance_cop),
        };
        let h = s.leg_length;
        // z from eq. 3 on the CoM's side of the saddle line. With d_SW = 0 the frame is
        // undefined at mid-stance (feet in line); fall back to the stance side then.
        let support = match SaddleFrame::new(left, right, h, h, 1e-9) {
            Ok(frame) => Side::of_y_ss(frame.to_saddle(com_xy).y),
            Err(_) => stance,
        };
        let cop = if support == Side::Left { left } else { right };
        let LegHeight::Within(z) = leg_height(cop, h, com_xy) else {
            return Err(SaddleError::OutOfRange(Quantity::StepLength));
        };
        // ż = −(c − p)·ċ / z, the time derivative of eq. 3 (the CoP is fixed while it
        // supports).
        let vz = -(com_xy - cop).dot(&vel_xy) / z;
        Ok(GaitSample {
            t,
            com: Vector3::new(com_xy.x, com_xy.y, z),
            com_velocity: Vector3::new(vel_xy.x, vel_xy.y, vz),
            left,
            right,
            stance,
            step_index,
            support,
            swing_clamped: swing.clamped,
        })
    }

    /// Fills `out` with samples at t0, t0 + dt, … (s).
    ///
    /// # Errors
    /// An empty buffer, a non-finite t0, a non-positive dt, or a sample error.
    pub fn fill(&self, t0: f64, dt: f64, out: &mut [GaitSample]) -> Result<(), SaddleError> {
        if out.is_empty() {
            return Err(SaddleError::EmptyBuffer);
        }
        finite(t0, Quantity::Time)?;
        crate::error::positive(dt, Quantity::TimeStep)?;
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = self.sample(t0 + dt * i as f64)?;
        }
        Ok(())
    }

    /// Yields `n` samples at t0, t0 + dt, … (s), one at a time.
    pub fn samples(
        &self,
        t0: f64,
        dt: f64,
        n: usize,
    ) -> impl Iterator<Item = Result<GaitSample, SaddleError>> + '_ {
        (0..n).map(move |i| self.sample(t0 + dt * i as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_walk_by_hand() {
        let g = ComTrajectory::new(GaitSettings::default()).unwrap();
        // t = 0: left stance k = 0, left CoP (0, 0.05), CoM (0, A_y) right above its x.
        let s = g.sample(0.0).unwrap();
        assert_eq!(
            (s.stance, s.step_index, s.support),
            (Side::Left, 0, Side::Left)
        );
        assert!((s.left - Vector2::new(0.0, 0.05)).norm() < 1e-15);
        let a = 0.1 * 1.2 / (2.0 * core::f64::consts::PI * 0.49);
        assert!((s.com.y - a).abs() < 1e-15);
        // z = sqrt(h² − (0.05 − A_y)²) with h = 0.9975.
        let z = (0.9975_f64.powi(2) - (0.05 - a).powi(2)).sqrt();
        assert!((s.com.z - z).abs() < 1e-12);
        // Mid-stance: the swing foot is level with the stance foot (Δx = 0 in eq. 7).
        assert!((s.right.x - 0.0).abs() < 1e-15);
        // Half a step later (T/2 = 0.29167 s): the transition. CoM at (0.35, 0) = s0, the
        // swing foot lands at x = 0.7 = one step ahead of the stance foot.
        let t = 0.5 * 0.7 / 1.2;
        let s = g.sample(t - 1e-9).unwrap();
        assert!((s.right.x - 0.7).abs() < 1e-6 && s.com.y.abs() < 1e-6);
        let s2 = g.sample(t + 1e-9).unwrap();
        assert_eq!((s2.stance, s2.step_index), (Side::Right, 1));
        // The feet are continuous across the switch of roles.
        assert!((s2.right.x - 0.7).abs() < 1e-6 && (s2.left.x - 0.0).abs() < 1e-6);
    }

    #[test]
    fn fill_matches_sample_and_rejects_bad_input() {
        let g = ComTrajectory::new(GaitSettings::default()).unwrap();
        let mut buf = [g.sample(0.0).unwrap(); 16];
        g.fill(0.1, 0.01, &mut buf).unwrap();
        assert_eq!(buf[5], g.sample(0.1 + 0.05).unwrap());
        assert!(g.fill(0.0, 0.0, &mut buf).is_err());
        assert!(g.fill(0.0, 0.01, &mut []).is_err());
        assert!(g.sample(f64::NAN).is_err() && g.sample(1e300).is_err());
        assert_eq!(g.samples(0.0, 0.01, 7).count(), 7);
    }

    #[test]
    fn settings_name_the_bad_field() {
        let e = GaitSettings {
            leg_length: 0.3,
            ..GaitSettings::default()
        }
        .validate();
        assert_eq!(e.map_err(|e| e.field), Err("leg_length"));
        let e = GaitSettings {
            step_width: -0.1,
            ..GaitSettings::default()
        }
        .validate();
        assert_eq!(e.map_err(|e| e.field), Err("step_width"));
    }
}
