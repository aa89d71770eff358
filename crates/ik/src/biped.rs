//! The 14-DOF biped (thesis ch. 6: per leg 3 hip, 1 knee, 2 ankle, 1 toe): joint
//! vectors, leg chains from the pelvis and forward kinematics of every leg frame.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::limits::JointLimits;
use crate::pose::{Axis, Pose};
use crate::{IkError, Segments};

/// Body side, in the task-space frame (y left).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// Left (+y).
    Left,
    /// Right (−y).
    Right,
}

impl Side {
    /// The other side.
    #[must_use]
    #[inline]
    pub fn other(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }

    /// +1 for left, −1 for right (the sign of the lateral hip offset).
    #[must_use]
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Self::Left => 1.0,
            Self::Right => -1.0,
        }
    }
}

/// The point of the stance foot that the floating-support model pivots about (§8.1
/// state machine: heel or tip support).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SupportPoint {
    /// The heel contact point, [`Segments::heel`] behind the meta.
    Heel,
    /// The toe joint (MTP) on the sole, [`Segments::l7`] in front of the meta.
    Toe,
}

/// One of the four support models of §8.3: stance side × support point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Support {
    /// The stance leg.
    pub side: Side,
    /// The point it pivots about.
    pub point: SupportPoint,
}

impl Support {
    /// Left heel support.
    pub const LEFT_HEEL: Self = Self {
        side: Side::Left,
        point: SupportPoint::Heel,
    };
    /// Left toe (tip) support.
    pub const LEFT_TOE: Self = Self {
        side: Side::Left,
        point: SupportPoint::Toe,
    };
    /// Right heel support.
    pub const RIGHT_HEEL: Self = Self {
        side: Side::Right,
        point: SupportPoint::Heel,
    };
    /// Right toe (tip) support.
    pub const RIGHT_TOE: Self = Self {
        side: Side::Right,
        point: SupportPoint::Toe,
    };
}

/// Joint angles of one leg, rad. Each angle turns the distal segment relative to the
/// proximal one about the joint axis by the right-hand rule (x forward, y left, z up):
/// hip and knee *flexion* are −/+ pitch (knee flexion > 0, hip flexion < 0), ankle
/// dorsiflexion is negative pitch; for the left leg positive roll is abduction/eversion
/// and positive yaw is external rotation (mirrored for the right leg).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LegJoints {
    /// Hip rotation about z (θ3-Hip of eq. 8.34), rad.
    pub hip_yaw: f64,
    /// Hip ab/adduction about x (θ2-Hip), rad.
    pub hip_roll: f64,
    /// Hip flexion/extension about y (θ1-Hip), rad.
    pub hip_pitch: f64,
    /// Knee flexion about y, rad.
    pub knee: f64,
    /// Ankle plantar/dorsiflexion about y (θ2-Ankle), rad.
    pub ankle_pitch: f64,
    /// Ankle inversion/eversion about x (θ1-Ankle), rad.
    pub ankle_roll: f64,
    /// Toe (MTP) flexion about y, rad. Locked at its value by the floating-support model.
    pub toe: f64,
}

impl LegJoints {
    /// As an array in chain order: hip yaw, roll, pitch, knee, ankle pitch, roll, toe.
    #[must_use]
    #[inline]
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.hip_yaw,
            self.hip_roll,
            self.hip_pitch,
            self.knee,
            self.ankle_pitch,
            self.ankle_roll,
            self.toe,
        ]
    }

    /// From an array in chain order (see [`Self::to_array`]).
    #[must_use]
    #[inline]
    pub fn from_array(a: [f64; 7]) -> Self {
        let [
            hip_yaw,
            hip_roll,
            hip_pitch,
            knee,
            ankle_pitch,
            ankle_roll,
            toe,
        ] = a;
        Self {
            hip_yaw,
            hip_roll,
            hip_pitch,
            knee,
            ankle_pitch,
            ankle_roll,
            toe,
        }
    }
}

/// The 14 joint angles of the biped, rad.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BipedJoints {
    /// Left leg.
    pub left: LegJoints,
    /// Right leg.
    pub right: LegJoints,
}

impl BipedJoints {
    /// The leg of `side`.
    #[must_use]
    pub fn leg(&self, side: Side) -> &LegJoints {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The leg of `side`, mutable.
    pub fn leg_mut(&mut self, side: Side) -> &mut LegJoints {
        match side {
            Side::Left => &mut self.left,
            Side::Right => &mut self.right,
        }
    }
}

/// The six actuated joint axes of a leg in chain order from the pelvis (hip yaw, roll,
/// pitch, knee, ankle pitch, roll).
pub const LEG_AXES: [Axis; 6] = [Axis::Z, Axis::X, Axis::Y, Axis::Y, Axis::Y, Axis::X];

/// Every frame of one leg, in the pelvis (CoG) frame. Each joint frame is the frame
/// *after* that joint's rotation (its axis is the same before and after).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegFrames {
    /// Frames of hip yaw, hip roll, hip pitch (the HJC, thigh frame), knee (shank
    /// frame), ankle pitch, ankle roll (the foot, at the ankle).
    pub joints: [Pose; 6],
    /// The meta: sole point below the ankle, foot-fixed (F1/F2 of §8.3).
    pub meta: Pose,
    /// The heel contact point, foot-fixed.
    pub heel: Pose,
    /// The toe link after the toe joint, at the toe joint (MTP).
    pub toe: Pose,
}

/// A configured biped: segments and joint limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Biped {
    /// Segment lengths, m.
    pub segments: Segments,
    /// Joint position and velocity limits.
    pub limits: JointLimits,
}

impl Biped {
    /// A biped of body height `height` (m) with [`Segments::from_height`] and the default
    /// limits.
    pub fn from_height(height: f64) -> Result<Self, IkError> {
        Ok(Self {
            segments: Segments::from_height(height)?,
            limits: JointLimits::default(),
        })
    }

    /// Checks segments and limits.
    pub fn validate(&self) -> Result<(), IkError> {
        self.segments.validate()?;
        self.limits.validate()
    }

    /// Fixed offset of joint `k` (0…5, chain order) in the frame of the previous joint
    /// (the pelvis for k = 0), m. All joint frames are parallel to the pelvis at zero angles.
    #[must_use]
    #[inline]
    pub fn joint_offset(&self, side: Side, k: usize) -> Vector3<f64> {
        let s = &self.segments;
        match k {
            0 => Vector3::new(0.0, side.sign() * s.l1, -s.l2),
            1 => Vector3::new(0.0, 0.0, -s.l3),
            2 => Vector3::zeros(),
            3 => Vector3::new(0.0, 0.0, -s.l4),
            4 => Vector3::new(0.0, 0.0, -s.l5),
            _ => Vector3::new(0.0, 0.0, -s.l6),
        }
    }

    /// Meta (sole point) in the ankle-roll frame, m.
    #[must_use]
    #[inline]
    pub fn meta_offset(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -self.segments.l8)
    }

    /// A support point in the meta frame, m.
    #[must_use]
    #[inline]
    pub fn support_offset(&self, point: SupportPoint) -> Vector3<f64> {
        match point {
            SupportPoint::Heel => Vector3::new(-self.segments.heel, 0.0, 0.0),
            SupportPoint::Toe => Vector3::new(self.segments.l7, 0.0, 0.0),
        }
    }

    /// The six joint frames and the meta of one leg in the pelvis frame (the part of
    /// [`Self::leg_frames`] that the IK needs).
    #[must_use]
    #[inline]
    pub fn leg_chain(&self, side: Side, q: &LegJoints) -> ([Pose; 6], Pose) {
        let a = q.to_array();
        let mut joints = [Pose::IDENTITY; 6];
        let mut t = Pose::IDENTITY;
        for (k, (frame, axis)) in joints.iter_mut().zip(LEG_AXES).enumerate() {
            t.translation += t.rotation * self.joint_offset(side, k);
            t.rotation = axis.post_rotate(&t.rotation, a[k]);
            *frame = t;
        }
        let meta = Pose {
            rotation: t.rotation,
            translation: t.transform_point(&self.meta_offset()),
        };
        (joints, meta)
    }

    /// Forward kinematics of one leg from the pelvis (CoG) frame: every joint frame, the
    /// meta, heel and toe (product of homogeneous transforms, thesis eq. 8.30).
    #[must_use]
    pub fn leg_frames(&self, side: Side, q: &LegJoints) -> LegFrames {
        let (joints, meta) = self.leg_chain(side, q);
        let heel = meta.compose(&Pose::from_translation(
            self.support_offset(SupportPoint::Heel),
        ));
        let mut toe = meta.compose(&Pose::from_translation(
            self.support_offset(SupportPoint::Toe),
        ));
        toe.rotation = Axis::Y.post_rotate(&toe.rotation, q.toe);
        LegFrames {
            joints,
            meta,
            heel,
            toe,
        }
    }

    /// Meta (sole) pose of one leg in the pelvis frame; the 6 actuated joints only.
    #[must_use]
    pub fn meta_in_pelvis(&self, side: Side, q: &LegJoints) -> Pose {
        self.leg_frames(side, q).meta
    }

    /// Forward kinematics of the whole 14-DOF biped given the pelvis (CoG frame) pose in
    /// the world: every leg frame in the world.
    #[must_use]
    pub fn fk(&self, pelvis: &Pose, joints: &BipedJoints) -> BipedFrames {
        let world = |f: LegFrames| LegFrames {
            joints: f.joints.map(|j| pelvis.compose(&j)),
            meta: pelvis.compose(&f.meta),
            heel: pelvis.compose(&f.heel),
            toe: pelvis.compose(&f.toe),
        };
        BipedFrames {
            pelvis: *pelvis,
            left: world(self.leg_frames(Side::Left, &joints.left)),
            right: world(self.leg_frames(Side::Right, &joints.right)),
        }
    }
}

/// Every frame of the biped in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BipedFrames {
    /// The pelvis = CoG frame of §8.3.
    pub pelvis: Pose,
    /// Left leg frames.
    pub left: LegFrames,
    /// Right leg frames.
    pub right: LegFrames,
}

impl BipedFrames {
    /// The frames of the leg of `side`.
    #[must_use]
    pub fn leg(&self, side: Side) -> &LegFrames {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }
}
