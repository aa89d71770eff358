//! The 15-DOF floating-support model of thesis §8.3: the stance foot pivots about its
//! support point (three ZYX rotations), the stance leg is traversed foot → pelvis, the
//! swing leg pelvis → foot. Four support models (left/right × heel/toe) and the
//! re-basing of the configuration when the support changes.

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::angles::{Zyx, zyx_from_rotation};
use crate::biped::{BipedJoints, LEG_AXES, LegJoints};
use crate::pose::{Axis, Pose};
use crate::{Biped, IkError, Side, Support, math};

/// Degrees of freedom of the floating-support model.
pub const DOF: usize = 15;

/// The configuration θ of eq. 8.34, rad, in the thesis's order (see [`joint`]).
pub type JointVector = SVector<f64, DOF>;

/// Indices into [`JointVector`], eq. 8.34 order: support rotations, stance leg from the
/// foot up, swing leg from the pelvis down.
pub mod joint {
    /// θ1-F1: stance foot yaw about the support point (z).
    pub const SUPPORT_YAW: usize = 0;
    /// θ2-F1: stance foot pitch (y).
    pub const SUPPORT_PITCH: usize = 1;
    /// θ3-F1: stance foot roll (x).
    pub const SUPPORT_ROLL: usize = 2;
    /// θ1-Ankle1: stance ankle roll.
    pub const STANCE_ANKLE_ROLL: usize = 3;
    /// θ2-Ankle1: stance ankle pitch.
    pub const STANCE_ANKLE_PITCH: usize = 4;
    /// θKnee1: stance knee.
    pub const STANCE_KNEE: usize = 5;
    /// θ1-Hip1: stance hip pitch.
    pub const STANCE_HIP_PITCH: usize = 6;
    /// θ2-Hip1: stance hip roll.
    pub const STANCE_HIP_ROLL: usize = 7;
    /// θ3-Hip1: stance hip yaw.
    pub const STANCE_HIP_YAW: usize = 8;
    /// θ3-Hip2: swing hip yaw.
    pub const SWING_HIP_YAW: usize = 9;
    /// θ2-Hip2: swing hip roll.
    pub const SWING_HIP_ROLL: usize = 10;
    /// θ1-Hip2: swing hip pitch.
    pub const SWING_HIP_PITCH: usize = 11;
    /// θKnee2: swing knee.
    pub const SWING_KNEE: usize = 12;
    /// θ2-Ankle2: swing ankle pitch.
    pub const SWING_ANKLE_PITCH: usize = 13;
    /// θ1-Ankle2: swing ankle roll.
    pub const SWING_ANKLE_ROLL: usize = 14;
}

/// θ index of chain joint `k` (0 = hip yaw … 5 = ankle roll) of the stance leg.
#[must_use]
#[inline]
pub const fn stance_index(k: usize) -> usize {
    3 + (5 - k)
}

/// θ index of chain joint `k` of the swing leg.
#[must_use]
#[inline]
pub const fn swing_index(k: usize) -> usize {
    9 + k
}

/// A configuration of the floating-support model: which support model, where its base
/// frame (frame 0, on the support point, attached to the terrain, axes parallel to the
/// world) is in the world, and θ.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FloatingState {
    /// Active support model.
    pub support: Support,
    /// World position of the support point (the §8.3 "distance to the global frame"), m.
    pub anchor: Vector3<f64>,
    /// Joint angles, rad, eq. 8.34 order.
    pub theta: JointVector,
}

/// The frames of one configuration that FK and the Jacobian need, in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// CoG (pelvis) frame, T(0→CoG).
    pub cog: Pose,
    /// Stance meta, T(0→F1).
    pub f1: Pose,
    /// Swing meta, T(0→F2).
    pub f2: Pose,
    /// World axis of each joint (unit), θ order.
    pub axes: [Vector3<f64>; DOF],
    /// World position of each joint, m, θ order.
    pub origins: [Vector3<f64>; DOF],
}

impl FloatingState {
    /// The stance leg's joints from θ.
    #[must_use]
    #[inline]
    pub fn stance_leg(&self) -> LegJoints {
        let mut a = [0.0; 7];
        for (k, v) in a.iter_mut().take(6).enumerate() {
            *v = self.theta[stance_index(k)];
        }
        LegJoints::from_array(a)
    }

    /// The swing leg's joints from θ.
    #[must_use]
    #[inline]
    pub fn swing_leg(&self) -> LegJoints {
        let mut a = [0.0; 7];
        for (k, v) in a.iter_mut().take(6).enumerate() {
            *v = self.theta[swing_index(k)];
        }
        LegJoints::from_array(a)
    }

    /// The 14 biped joints (toes 0: the floating model keeps the foot rigid).
    #[must_use]
    pub fn joints(&self) -> BipedJoints {
        let mut j = BipedJoints::default();
        *j.leg_mut(self.support.side) = self.stance_leg();
        *j.leg_mut(self.support.side.other()) = self.swing_leg();
        j
    }

    /// Builds a floating state from a pelvis pose and the biped joints (toes ignored):
    /// θF1 are the ZYX angles of the stance meta (Algorithm 1), the anchor is the world
    /// position of the support point.
    pub fn from_joints(
        biped: &Biped,
        support: Support,
        pelvis: &Pose,
        joints: &BipedJoints,
    ) -> Result<Self, IkError> {
        if !pelvis.is_finite() {
            return Err(IkError::InvalidInput("pelvis pose"));
        }
        let stance = joints.leg(support.side);
        let swing = joints.leg(support.side.other());
        let meta = pelvis.compose(&biped.meta_in_pelvis(support.side, stance));
        let a = zyx_from_rotation(&meta.rotation);
        let mut theta = JointVector::zeros();
        theta[joint::SUPPORT_YAW] = a.yaw;
        theta[joint::SUPPORT_PITCH] = a.pitch;
        theta[joint::SUPPORT_ROLL] = a.roll;
        let (st, sw) = (stance.to_array(), swing.to_array());
        for k in 0..6 {
            theta[stance_index(k)] = st[k];
            theta[swing_index(k)] = sw[k];
        }
        if theta.iter().any(|v| !v.is_finite()) {
            return Err(IkError::InvalidInput("joint angles"));
        }
        let anchor = meta.transform_point(&biped.support_offset(support.point));
        Ok(Self {
            support,
            anchor,
            theta,
        })
    }

    /// The pelvis (CoG) pose in the world.
    #[must_use]
    pub fn pelvis(&self, biped: &Biped) -> Pose {
        self.kinematics(biped).cog
    }

    /// Forward kinematics of the CoG, F1 and F2 frames and of every joint axis (thesis
    /// eq. 8.30: T(0→F1), T(0→CoG), T(0→F2)).
    ///
    /// One pass over the chain, in the world: the support rotations give F1; the stance
    /// leg is walked foot → pelvis with each joint's inverse transform
    /// (T_{k−1} = T_k Rot(axis_k, −θ_k) Trans(−offset_k)), which ends at the CoG frame;
    /// the swing leg is walked pelvis → foot from there. Every joint's world axis and
    /// origin is read off its frame on the way, with no second transform.
    #[must_use]
    #[inline]
    pub fn kinematics(&self, biped: &Biped) -> Kinematics {
        let t = &self.theta;
        let mut axes = [Vector3::zeros(); DOF];
        let mut origins = [self.anchor; DOF];
        // Frame 0 → stance foot: ZYX rotations about the support point.
        let r0 = Axis::Z.rotation(t[0]);
        let r1 = Axis::Y.post_rotate(&r0, t[1]);
        let r2 = Axis::X.post_rotate(&r1, t[2]);
        axes[0] = Vector3::z();
        axes[1] = Axis::Y.column_of(&r0);
        axes[2] = Axis::X.column_of(&r1);
        let s = biped.support_offset(self.support.point);
        let f1 = Pose {
            rotation: r2,
            translation: self.anchor - r2 * s,
        };
        // Stance leg, foot → pelvis: start at the ankle-roll frame (the meta's rotation,
        // the meta offset undone), chain index k = 5 … 0.
        let (stance_side, swing_side) = (self.support.side, self.support.side.other());
        let mut w = Pose {
            rotation: f1.rotation,
            translation: f1.translation - f1.rotation * biped.meta_offset(),
        };
        for (k, &ax) in LEG_AXES.iter().enumerate().rev() {
            let j = stance_index(k);
            axes[j] = ax.column_of(&w.rotation);
            origins[j] = w.translation;
            let (sn, cs) = math::sin_cos(t[j]);
            w.rotation = ax.post_rotate_sc(&w.rotation, -sn, cs);
            w.translation -= w.rotation * biped.joint_offset(stance_side, k);
        }
        let cog = w;
        // Swing leg, pelvis → foot.
        for (k, &ax) in LEG_AXES.iter().enumerate() {
            let j = swing_index(k);
            w.translation += w.rotation * biped.joint_offset(swing_side, k);
            let (sn, cs) = math::sin_cos(t[j]);
            w.rotation = ax.post_rotate_sc(&w.rotation, sn, cs);
            axes[j] = ax.column_of(&w.rotation);
            origins[j] = w.translation;
        }
        let f2 = Pose {
            rotation: w.rotation,
            translation: w.transform_point(&biped.meta_offset()),
        };
        Kinematics {
            cog,
            f1,
            f2,
            axes,
            origins,
        }
    }

    /// Re-bases the configuration onto a new support model (thesis §8.3), keeping every
    /// Cartesian frame where it is:
    /// - same stance side (heel ↔ toe): θ unchanged (θ_LH = θ_LT), the anchor moves to
    ///   the new support point;
    /// - stance leg swapped: the new θF1 are the ZYX angles of the new stance meta
    ///   (Algorithm 1) in the world, the leg angles are the same with their order
    ///   reversed, the anchor is the new support point.
    #[must_use]
    pub fn rebase(&self, biped: &Biped, new: Support) -> Self {
        let k = self.kinematics(biped);
        if new.side == self.support.side {
            let anchor = k.f1.transform_point(&biped.support_offset(new.point));
            return Self {
                support: new,
                anchor,
                theta: self.theta,
            };
        }
        let a: Zyx = zyx_from_rotation(&k.f2.rotation);
        let mut theta = JointVector::zeros();
        theta[joint::SUPPORT_YAW] = a.yaw;
        theta[joint::SUPPORT_PITCH] = a.pitch;
        theta[joint::SUPPORT_ROLL] = a.roll;
        for j in 0..6 {
            theta[stance_index(j)] = self.theta[swing_index(j)];
            theta[swing_index(j)] = self.theta[stance_index(j)];
        }
        let anchor = k.f2.transform_point(&biped.support_offset(new.point));
        Self {
            support: new,
            anchor,
            theta,
        }
    }
}

/// Which side's leg a θ index belongs to, and its chain index (None for the support
/// rotations).
#[must_use]
pub fn leg_joint_of(support: Support, index: usize) -> Option<(Side, usize)> {
    match index {
        3..=8 => Some((support.side, 8 - index)),
        9..=14 => Some((support.side.other(), index - 9)),
        _ => None,
    }
}
