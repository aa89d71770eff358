//! Forward kinematics of one floating-support configuration to what the Assessor needs:
//! the CoM (whole-body or CoG frame), its velocity from joint rates through the CoM
//! Jacobian, and both feet (sole points, extrapolated CoP, pitch, lowest point).

use nalgebra::Vector3;
use poise_ik::floating::leg_joint_of;
use poise_ik::{
    Biped, BipedFrames, FloatingState, JointLimits, JointVector, Kinematics, Pose, SegmentMasses,
    Segments, Side, whole_body_com,
};

use super::settings::{ComModel, JointSettings};

/// Chain index of the joint each leg body hangs from: thigh after hip pitch (2), shank
/// after the knee (3), foot after ankle roll (5) (`poise_ik::LegFrames::joints`).
const ATTACH: [usize; 3] = [2, 3, 5];

/// A body that carries mass: world CoM (m), mass (kg), and its leg and attachment joint
/// (None for the pelvis/HAT).
type Body = (Vector3<f64>, f64, Option<(Side, usize)>);

/// The body model of the JointState path: the biped, its masses (None: the CoG frame is
/// the CoM) and the foot width for the metatarsal points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyModel {
    /// Segments and limits.
    pub biped: Biped,
    /// Winter's segment masses, or None for the CoG-frame CoM.
    pub masses: Option<SegmentMasses>,
    /// Foot width at the metatarsal heads, m.
    pub foot_width: f64,
}

/// One foot from FK, world frame, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootFk {
    /// The meta frame (sole point below the ankle; F1/F2 of §8.3).
    pub meta: Pose,
    /// Heel contact point.
    pub heel: Vector3<f64>,
    /// Toe joint (MTP) on the sole.
    pub toe: Vector3<f64>,
    /// 1st metatarsal head: MTP moved medially by half the foot width.
    pub mt1: Vector3<f64>,
    /// 5th metatarsal head: MTP moved laterally by half the foot width.
    pub mt5: Vector3<f64>,
    /// Extrapolated CoP (2·heel + MT1 + MT5)/4, Tiseo 2018 eq. B.2 (= half-way heel–MTP).
    pub cop: Vector3<f64>,
    /// Sole pitch, toes up positive, rad.
    pub pitch: f64,
    /// Height of the lowest of heel, MT1, MT5, m.
    pub lowest: f64,
}

/// CoM and feet of one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyFk {
    /// CoM (whole-body or CoG frame origin), m.
    pub com: Vector3<f64>,
    /// dCoM/dt from the joint rates, m/s (None without rates).
    pub com_velocity: Option<Vector3<f64>>,
    /// Left, right foot.
    pub feet: [FootFk; 2],
    /// The floating-support kinematics (CoG, F1, F2, joint axes).
    pub kinematics: Kinematics,
}

impl BodyModel {
    /// From the settings and the subject (segments from its height unless given, Winter
    /// masses from its height and mass for the whole-body CoM).
    ///
    /// # Errors
    /// The settings' or poise-ik's message when a length or mass is unusable.
    pub fn new(settings: &JointSettings, subject: &poise::Subject) -> Result<Self, String> {
        settings.validate().map_err(|e| e.to_string())?;
        let segments = match settings.segments {
            Some(s) => s,
            None => Segments::from_height(subject.height)
                .map_err(|e| format!("segments from the subject's height: {e}"))?,
        };
        let masses = match settings.com {
            ComModel::WholeBody => Some(
                SegmentMasses::winter(subject.height, subject.mass)
                    .map_err(|e| format!("segment masses: {e}"))?,
            ),
            ComModel::Cog => None,
        };
        Ok(Self {
            biped: Biped {
                segments,
                limits: JointLimits::default(),
            },
            masses,
            foot_width: subject.foot_width,
        })
    }

    /// Distance from the meta forward to the sole centre (the extrapolated CoP of a flat
    /// foot), m: (l7 − heel)/2.
    #[must_use]
    pub fn sole_centre(&self) -> f64 {
        0.5 * (self.biped.segments.l7 - self.biped.segments.heel)
    }

    fn foot(&self, frames: &BipedFrames, side: Side) -> FootFk {
        let leg = frames.leg(side);
        let heel = leg.heel.translation;
        let toe = leg.toe.translation;
        let lateral: Vector3<f64> = leg.meta.rotation.column(1).into_owned();
        // Medial is toward the body's midline: −y for the left foot, +y for the right.
        let half = lateral * (0.5 * self.foot_width * side.sign());
        let (mt1, mt5) = (toe - half, toe + half);
        let d = (toe - heel).xy().norm();
        FootFk {
            meta: leg.meta,
            heel,
            toe,
            mt1,
            mt5,
            cop: (heel * 2.0 + mt1 + mt5) * 0.25,
            pitch: if d > 1e-9 {
                (toe.z - heel.z).atan2(d)
            } else {
                f64::NAN
            },
            lowest: heel.z.min(mt1.z).min(mt5.z),
        }
    }

    /// The bodies that carry mass: (world CoM, mass, leg and attachment joint; None for
    /// the pelvis/HAT). The CoG model has the pelvis origin alone.
    fn bodies(&self, frames: &BipedFrames) -> ([Body; 7], usize) {
        let mut out = [(frames.pelvis.translation, 1.0, None); 7];
        let Some(m) = &self.masses else {
            return (out, 1);
        };
        let (m_hat, m_thigh, m_shank, m_foot) = m.masses();
        let hat = m.local_coms(&self.biped, Side::Left)[0];
        out[0] = (frames.pelvis.transform_point(&hat), m_hat, None);
        let mut n = 1;
        for side in [Side::Left, Side::Right] {
            let leg = frames.leg(side);
            let c = m.local_coms(&self.biped, side);
            for (s, mass) in [m_thigh, m_shank, m_foot].into_iter().enumerate() {
                let a = ATTACH[s];
                if let (Some(slot), Some(frame), Some(local)) =
                    (out.get_mut(n), leg.joints.get(a), c.get(s + 1))
                {
                    *slot = (frame.transform_point(local), mass, Some((side, a)));
                    n += 1;
                }
            }
        }
        (out, n)
    }

    /// FK of `state`; with `theta_dot` (rad/s, θ order) also the CoM velocity
    /// v = Σ_j (Σ_b m_b s_j a_j × (c_b − o_j) / M) θ̇_j over the bodies b each joint
    /// moves with the support foot fixed (the CoM Jacobian of the floating-support
    /// model; s_j = −1 for stance-leg joints, traversed foot → pelvis, as in thesis
    /// eq. 8.32's columns).
    #[must_use]
    pub fn evaluate(&self, state: &FloatingState, theta_dot: Option<&JointVector>) -> BodyFk {
        let k = state.kinematics(&self.biped);
        let frames = self.biped.fk(&k.cog, &state.joints());
        let com = match &self.masses {
            Some(m) => whole_body_com(&self.biped, m, &frames),
            None => k.cog.translation,
        };
        let com_velocity = theta_dot.map(|qd| {
            let (bodies, n) = self.bodies(&frames);
            let bodies = bodies.get(..n).unwrap_or(&[]);
            let total: f64 = bodies.iter().map(|b| b.1).sum();
            let support = state.support;
            let mut v = Vector3::zeros();
            for (j, (&w, (a, o))) in qd.iter().zip(k.axes.iter().zip(&k.origins)).enumerate() {
                if w == 0.0 {
                    continue;
                }
                let joint = leg_joint_of(support, j);
                let stance = joint.is_some_and(|(side, _)| side == support.side);
                for (c, m, body) in bodies {
                    let moved = match (joint, body) {
                        (None, _) => true,
                        (Some(_), None) => stance,
                        (Some((js, jk)), Some((bs, ba))) if stance => !(js == *bs && jk <= *ba),
                        (Some((js, jk)), Some((bs, ba))) => js == *bs && jk <= *ba,
                    };
                    if moved {
                        let sign = if stance { -1.0 } else { 1.0 };
                        v += a.cross(&(c - o)) * (sign * w * m);
                    }
                }
            }
            v / total
        });
        BodyFk {
            com,
            com_velocity,
            feet: [
                self.foot(&frames, Side::Left),
                self.foot(&frames, Side::Right),
            ],
            kinematics: k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use poise_ik::Support;

    fn model(com: ComModel) -> BodyModel {
        let settings = JointSettings {
            com,
            ..JointSettings::default()
        };
        BodyModel::new(&settings, &poise::Subject::default()).unwrap()
    }

    fn posture(support: Support) -> FloatingState {
        let mut s = FloatingState::standing(&model(ComModel::Cog).biped, support, 0.3);
        let d = [
            0.05, 0.02, -0.03, 0.03, -0.08, 0.25, -0.2, 0.05, 0.04, -0.05, -0.03, -0.45, 0.5, 0.05,
            0.02,
        ];
        for (t, d) in s.theta.iter_mut().zip(d) {
            *t += d;
        }
        s
    }

    /// The CoM Jacobian against a central difference of the FK CoM along θ̇ (a second
    /// formulation), for both CoM models and both stance sides.
    #[test]
    fn com_velocity_matches_a_central_difference() {
        let rates = JointVector::from_fn(|i, _| 0.3 + 0.1 * (i as f64).sin());
        for com in [ComModel::WholeBody, ComModel::Cog] {
            let m = model(com);
            for support in [Support::LEFT_HEEL, Support::RIGHT_TOE] {
                let s = posture(support);
                let v = m.evaluate(&s, Some(&rates)).com_velocity.unwrap();
                let h = 1e-6;
                let (mut a, mut b) = (s, s);
                a.theta += rates * h;
                b.theta -= rates * h;
                let fd = (m.evaluate(&a, None).com - m.evaluate(&b, None).com) / (2.0 * h);
                assert!((v - fd).amax() < 1e-8, "{com:?} {support:?}: {v} vs {fd}");
            }
        }
    }

    /// The CoG model's velocity is poise-ik's task Jacobian rows p_CoG times θ̇.
    #[test]
    fn cog_velocity_is_the_task_jacobian() {
        let m = model(ComModel::Cog);
        let s = posture(Support::RIGHT_HEEL);
        let rates = JointVector::from_fn(|i, _| 0.2 - 0.03 * i as f64);
        let v = m.evaluate(&s, Some(&rates)).com_velocity.unwrap();
        let j = poise_ik::jacobian(&m.biped, &s);
        let row = poise_ik::task::COG_POSITION;
        let want = j.fixed_rows::<3>(row) * rates;
        assert!((v - want).amax() < 1e-12, "{v} vs {want}");
    }

    /// A flat foot: pitch 0, CoP half-way heel–MTP on the sole, MT1 medial.
    #[test]
    fn flat_foot_points() {
        let m = model(ComModel::WholeBody);
        let s = FloatingState::standing(&m.biped, Support::LEFT_HEEL, 0.2);
        let f = m.evaluate(&s, None).feet;
        let seg = m.biped.segments;
        for (i, foot) in f.iter().enumerate() {
            assert!(foot.pitch.abs() < 1e-12 && foot.lowest.abs() < 1e-12);
            assert!((foot.toe.x - foot.heel.x - (seg.l7 + seg.heel)).abs() < 1e-12);
            assert!(
                (foot.cop - foot.meta.translation - Vector3::new(m.sole_centre(), 0.0, 0.0)).amax()
                    < 1e-12
            );
            // Left foot (i = 0): MT1 on the right of MT5 (−y); right foot mirrored.
            let medial = if i == 0 { -1.0 } else { 1.0 };
            assert!((foot.mt1.y - foot.mt5.y) * medial > 0.0);
        }
    }
}
