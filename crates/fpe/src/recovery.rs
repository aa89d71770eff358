//! Balance recovery by one step (Menga 2021 §6): the 45° rule choosing model (a) or
//! (b), the SIP state from a measured COG (eq. 29), and the SFPE.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::body::Body;
use crate::error::{FpeError, Quantity, finite};
use crate::math::{acos_clamped, atan2, hypot, wrap_angle};
use crate::sip::{Sip, SipState, inertia_in_leg_frame};

/// Which swing-leg kinematics of fig. 2 the 45° rule of §6 picks, and the side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum RecoveryModel {
    /// Model (a), fig. 2a: falling within 45° of straight ahead; forward step.
    Forward,
    /// Model (a), fig. 2a: falling within 45° of straight back; backward step.
    Backward,
    /// Model (b), fig. 2b: falling to the body's left; side shuffle to the left.
    Left,
    /// Model (b), fig. 2b: falling to the body's right; side shuffle to the right.
    Right,
}

impl RecoveryModel {
    /// The 45° rule: the model for a fall in direction `fall` (rad, world) of a body
    /// facing `heading` (rad, world).
    #[must_use]
    pub fn select(fall: f64, heading: f64) -> Self {
        let d = wrap_angle(fall - heading);
        if d.abs() <= FRAC_PI_4 {
            Self::Forward
        } else if d.abs() >= 3.0 * FRAC_PI_4 {
            Self::Backward
        } else if d > 0.0 {
            Self::Left
        } else {
            Self::Right
        }
    }

    /// Yaw ψ of the body about its leg relative to the leg frame F (rad): the biped
    /// reorients with the minimal rotation so that the fall plane is its sagittal
    /// (model a) or frontal (model b) plane.
    #[must_use]
    pub const fn body_yaw(self) -> f64 {
        match self {
            Self::Forward => 0.0,
            Self::Backward => PI,
            Self::Left => -FRAC_PI_2,
            Self::Right => FRAC_PI_2,
        }
    }

    /// `true` for model (b), the side shuffle of fig. 2b.
    #[must_use]
    pub const fn is_side_shuffle(self) -> bool {
        matches!(self, Self::Left | Self::Right)
    }
}

/// A measured COG state relative to the stance pivot, turned into the SIP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SipFromCog {
    /// The pendulum with L = |COG − pivot| and the body inertia in the leg frame.
    pub sip: Sip,
    /// The SIP state (θ ≥ 0, θ_z towards the COG; rad, rad/s).
    pub state: SipState,
    /// The model the 45° rule picked.
    pub model: RecoveryModel,
    /// Direction of the horizontal COG velocity (rad, world), the fall direction.
    pub fall_direction: f64,
}

/// Builds the SIP from the COG position `cog` relative to the pivot (m), the COG
/// velocity `velocity` (m/s), the body and its heading (rad). The fall direction is that
/// of the horizontal COG velocity (§6: atan2(v_y, v_x)). With `reorient` the body faces
/// the fall direction turned by the model's yaw (0, π, ∓π/2: the minimal rotation of §6);
/// without it the body keeps its measured heading.
pub fn sip_from_cog(
    body: &Body,
    cog: &Vector3<f64>,
    velocity: &Vector3<f64>,
    heading: f64,
    gravity: f64,
    reorient: bool,
) -> Result<SipFromCog, FpeError> {
    if cog.iter().any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::ComPosition));
    }
    if velocity.iter().any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::ComVelocity));
    }
    finite(heading, Quantity::Heading)?;
    let l = cog.norm();
    if cog.z.is_nan() || cog.z <= 0.0 || l <= 0.0 {
        return Err(FpeError::OutOfRange(Quantity::ComPosition));
    }
    let horiz = hypot(cog.x, cog.y);
    let vh = hypot(velocity.x, velocity.y);
    let fall_direction = if vh > 0.0 {
        atan2(velocity.y, velocity.x)
    } else if horiz > 0.0 {
        atan2(cog.y, cog.x)
    } else {
        heading
    };
    let theta_z = if horiz > 1e-9 * l {
        atan2(cog.y, cog.x)
    } else {
        fall_direction
    };
    let theta = acos_clamped(cog.z / l);
    let model = RecoveryModel::select(fall_direction, heading);
    // Body heading in the model: the fall direction turned by the model's yaw (minimal
    // rotation, §6) or the measured heading; ψ is that heading relative to the leg frame.
    let body_heading = if reorient {
        fall_direction + model.body_yaw()
    } else {
        heading
    };
    let psi = wrap_angle(body_heading - theta_z);
    let inertia: Matrix3<f64> = inertia_in_leg_frame(&body.inertia, psi);
    let sip = Sip::new(body.mass, l, inertia, gravity)?;
    let (omega, gamma) = sip.rates_from_cog_velocity(theta_z, theta, velocity)?;
    Ok(SipFromCog {
        sip,
        state: SipState {
            theta_z,
            theta,
            gamma,
            omega,
        },
        model,
        fall_direction,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sip::STANDARD_GRAVITY;

    #[test]
    fn the_45_degree_rule() {
        let d = |x: f64| x.to_radians();
        assert_eq!(RecoveryModel::select(d(20.0), 0.0), RecoveryModel::Forward);
        assert_eq!(RecoveryModel::select(d(110.0), 0.0), RecoveryModel::Left);
        assert_eq!(RecoveryModel::select(d(-100.0), 0.0), RecoveryModel::Right);
        assert_eq!(
            RecoveryModel::select(d(170.0), 0.0),
            RecoveryModel::Backward
        );
        assert_eq!(
            RecoveryModel::select(d(110.0), d(90.0)),
            RecoveryModel::Forward
        );
    }

    #[test]
    fn cog_state_roundtrip() {
        let body = Body::default();
        let sip = Sip::new(body.mass, 1.0, body.inertia, STANDARD_GRAVITY).unwrap();
        let st = SipState {
            theta_z: 0.3,
            theta: 0.1,
            gamma: 0.2,
            omega: 0.5,
        };
        let c = sip.cog(st.theta_z, st.theta);
        let v = sip.cog_velocity(&st);
        let r = sip_from_cog(&body, &c, &v, 0.0, STANDARD_GRAVITY, true).unwrap();
        assert!((r.state.theta - 0.1).abs() < 1e-12 && (r.state.theta_z - 0.3).abs() < 1e-12);
        assert!((r.state.omega - 0.5).abs() < 1e-12 && (r.state.gamma - 0.2).abs() < 1e-12);
        assert!(sip_from_cog(&body, &Vector3::new(0.0, 0.0, -1.0), &v, 0.0, 9.8, true).is_err());
    }
}

/// A push (Menga 2021 §6): an impulsive horizontal velocity of the COG of a body
/// standing upright, detected when the tilt reaches `detection_angle`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// Direction of the push (rad, world; 0 = along x).
    pub direction: f64,
    /// COG speed right after the push (m/s), > 0.
    pub speed: f64,
    /// Tilt at which the fall is detected (rad), > 0 (§6: 0.1 rad).
    pub detection_angle: f64,
}

/// The state of the pushed pendulum at detection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushScenario {
    /// The SIP, with the body yawed as the 45° rule picks.
    pub sip: Sip,
    /// The SIP state at detection, rebuilt from the COG state by eq. 29.
    pub detected: SipState,
    /// Time from the push to the detection (s).
    pub detection_time: f64,
    /// The model picked from the falling velocity at detection.
    pub model: RecoveryModel,
}

/// Simulates a push on a body facing `heading` (rad) from upright rest until the tilt
/// reaches the detection angle (RK4, 1 ms, at most 5 s), then rebuilds the SIP state
/// from the COG position and velocity (eq. 29) as §6 does.
pub fn push_scenario(
    body: &Body,
    push: &Push,
    heading: f64,
    gravity: f64,
) -> Result<PushScenario, FpeError> {
    body.validate()?;
    finite(push.direction, Quantity::Push)?;
    crate::error::positive(push.speed, Quantity::Push)?;
    crate::error::positive(push.detection_angle, Quantity::Angle)?;
    if push.detection_angle >= 1.0 {
        return Err(FpeError::OutOfRange(Quantity::Angle));
    }
    let model = RecoveryModel::select(push.direction, heading);
    let sip = Sip::new(
        body.mass,
        body.com_height,
        inertia_in_leg_frame(&body.inertia, model.body_yaw()),
        gravity,
    )?;
    let mut st = SipState {
        theta_z: push.direction,
        theta: 0.0,
        gamma: 0.0,
        omega: push.speed / body.com_height,
    };
    let dt = 1e-3;
    let mut t = 0.0;
    for _ in 0..5000 {
        if st.theta >= push.detection_angle {
            break;
        }
        st = crate::simulate::rk4(&sip, &st, dt);
        t += dt;
    }
    let cog = sip.cog(st.theta_z, st.theta);
    let v = sip.cog_velocity(&st);
    let from = sip_from_cog(body, &cog, &v, heading, gravity, true)?;
    Ok(PushScenario {
        sip: from.sip,
        detected: from.state,
        detection_time: t,
        model: from.model,
    })
}
