//! From what an exoskeleton measures to a [`Sample`]: joint encoders, a pelvis IMU and
//! foot switches → poise-ik forward kinematics (seed 001 eq. 8.28–8.30) → whole-body
//! CoM (Winter 2009 segment table) and heel, meta and toe points of both feet → the
//! extrapolated CoPs of Tiseo 2018 eq. B.2.
//!
//! FK gives every point relative to the pelvis; the world position comes from leg
//! odometry: the support point of the stance foot (heel, or toe in toe-only contact)
//! stays where it touched down, on the ground (z = 0). When the stance foot changes,
//! the new one is anchored where FK puts it. A reading with a non-finite angle leaves
//! the odometry untouched (the sample it gives is invalid-input, and the next good
//! reading continues from the last good anchor).

use nalgebra::{Matrix3, Vector3};
use poise::{Contact, FootSample, Sample};
use poise_ik::{
    Biped, BipedFrames, BipedJoints, IkError, LegFrames, LegJoints, SegmentMasses, Side,
};

/// One reading of the exoskeleton's sensors (what the DMA puts in the sensor buffer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReading {
    /// Time (s).
    pub t: f64,
    /// Left leg joint angles (rad), chain order: hip yaw, roll, pitch, knee, ankle
    /// pitch, roll, toe (see [`LegJoints`]).
    pub left: [f32; 7],
    /// Right leg joint angles (rad), same order.
    pub right: [f32; 7],
    /// Pelvis orientation from the IMU (rad): yaw, pitch, roll (ZYX, eq. 8.29).
    pub pelvis_ypr: [f32; 3],
    /// Heel switch closed, left and right.
    pub heel: [bool; 2],
    /// Forefoot switch closed, left and right.
    pub toe: [bool; 2],
}

/// The leg-odometry anchor: which foot point is held on the ground, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Anchor {
    side: Side,
    heel: bool,
    world: Vector3<f64>,
}

/// The points of one foot FK gives, in the level pelvis-origin frame (m; unit axes).
#[derive(Clone, Copy, Debug, PartialEq)]
struct FootPoints {
    heel: Vector3<f64>,
    meta: Vector3<f64>,
    toe: Vector3<f64>,
    /// The sole's x axis (forward).
    forward: Vector3<f64>,
    /// The sole's y axis (left).
    lateral: Vector3<f64>,
}

impl FootPoints {
    /// The foot of `side` (destructured: no index, no bounds check).
    fn of(points: &[FootPoints; 2], side: Side) -> &FootPoints {
        let [left, right] = points;
        match side {
            Side::Left => left,
            Side::Right => right,
        }
    }

    fn new(l: &LegFrames, rot: &Matrix3<f64>) -> Self {
        let m = rot * l.meta.rotation;
        Self {
            heel: rot * l.heel.translation,
            meta: rot * l.meta.translation,
            toe: rot * l.toe.translation,
            forward: m.column(0).into_owned(),
            lateral: m.column(1).into_owned(),
        }
    }
}

/// FK of the 14-DOF biped plus leg odometry.
#[derive(Clone, Copy, Debug)]
pub struct FootKinematics {
    biped: Biped,
    masses: SegmentMasses,
    half_foot_width: f64,
    anchor: Option<Anchor>,
}

fn contact(heel: bool, toe: bool) -> Contact {
    match (heel, toe) {
        (true, true) => Contact::On,
        (true, false) => Contact::Heel,
        (false, true) => Contact::Toe,
        (false, false) => Contact::Off,
    }
}

fn leg(a: [f32; 7]) -> LegJoints {
    LegJoints::from_array(a.map(f64::from))
}

const fn index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

impl FootKinematics {
    /// A biped of body `height` (m) and `mass` (kg) with the thesis segment proportions
    /// and Winter's segment masses; `foot_width` (m) spreads MT1/MT5 about the meta.
    ///
    /// # Errors
    /// A non-positive or non-finite height, mass or foot width.
    pub fn new(height: f64, mass: f64, foot_width: f64) -> Result<Self, IkError> {
        if !(foot_width.is_finite() && foot_width > 0.0) {
            return Err(IkError::InvalidLength("foot_width"));
        }
        Ok(Self {
            biped: Biped::from_height(height)?,
            masses: SegmentMasses::winter(height, mass)?,
            half_foot_width: 0.5 * foot_width,
            anchor: None,
        })
    }

    /// The biped model in use.
    #[must_use]
    pub fn biped(&self) -> &Biped {
        &self.biped
    }

    /// One reading → one sample (velocity `None`: the Assessor differentiates).
    #[must_use]
    pub fn sample(&mut self, r: &JointReading) -> Sample {
        let [yaw, pitch, roll] = r.pelvis_ypr.map(f64::from);
        let rot = poise_ik::rotation_zyx(yaw, pitch, roll);
        // FK in the pelvis frame (Biped::leg_frames, eq. 8.30), then only the points
        // used are turned into the level, pelvis-origin frame: the same numbers as
        // `Biped::fk` with pelvis pose (R, 0) and `whole_body_com` (linear in the
        // positions), without composing all 18 leg frames with R (a third of the FK).
        let joints = BipedJoints {
            left: leg(r.left),
            right: leg(r.right),
        };
        let local = BipedFrames {
            pelvis: poise_ik::Pose::IDENTITY,
            left: self.biped.leg_frames(Side::Left, &joints.left),
            right: self.biped.leg_frames(Side::Right, &joints.right),
        };
        let points = [Side::Left, Side::Right].map(|s| FootPoints::new(local.leg(s), &rot));
        let offset = self.odometry(r, &points);
        let com = rot * poise_ik::whole_body_com(&self.biped, &self.masses, &local) + offset;
        let feet = [Side::Left, Side::Right].map(|s| self.foot(r, &points, s, offset));
        Sample::new(r.t, com, None, feet)
    }

    /// World offset of the pelvis-origin FK frame, updating the anchor.
    fn odometry(&mut self, r: &JointReading, points: &[FootPoints; 2]) -> Vector3<f64> {
        let point = |side: Side, heel: bool| {
            let p = FootPoints::of(points, side);
            if heel { p.heel } else { p.toe }
        };
        let loaded = |s: Side| {
            let i = index(s);
            r.heel.get(i).copied().unwrap_or(false) || r.toe.get(i).copied().unwrap_or(false)
        };
        let heel_down = |s: Side| r.heel.get(index(s)).copied().unwrap_or(false);
        let previous = self.anchor;
        let offset_of = |a: &Anchor| a.world - point(a.side, a.heel);
        // Keep the stance foot while it is loaded and its support point unchanged.
        let candidate = match previous {
            Some(a) if loaded(a.side) && heel_down(a.side) == a.heel => a,
            _ => {
                let Some(side) = [Side::Left, Side::Right].into_iter().find(|&s| loaded(s)) else {
                    // Flight or no contact yet: hold the last offset.
                    return previous.map_or(Vector3::zeros(), |a| offset_of(&a));
                };
                let heel = heel_down(side);
                let base = previous.map_or(Vector3::zeros(), |a| offset_of(&a));
                let mut world = point(side, heel) + base;
                world.z = 0.0;
                Anchor { side, heel, world }
            }
        };
        let offset = offset_of(&candidate);
        if offset.iter().all(|v| v.is_finite()) {
            self.anchor = Some(candidate);
        }
        offset
    }

    /// One foot in the world: heel, MT1/MT5 (meta ± half the foot width along the
    /// foot's y axis), toe, the extrapolated CoP of eq. B.2 and the sole pitch.
    fn foot(
        &self,
        r: &JointReading,
        points: &[FootPoints; 2],
        side: Side,
        offset: Vector3<f64>,
    ) -> FootSample {
        let i = index(side);
        let p = FootPoints::of(points, side);
        let heel = p.heel + offset;
        let meta = p.meta + offset;
        let lateral = p.lateral * self.half_foot_width;
        let (mt1, mt5) = match side {
            Side::Left => (meta - lateral, meta + lateral),
            Side::Right => (meta + lateral, meta - lateral),
        };
        let toe = p.toe + offset;
        let cop = (heel * 2.0 + mt1 + mt5) * 0.25;
        let fwd = p.forward;
        let pitch = libm::atan2(fwd.z, libm::hypot(fwd.x, fwd.y));
        FootSample {
            cop,
            heel: Some(heel),
            mt1: Some(mt1),
            mt5: Some(mt5),
            toe: Some(toe),
            pitch,
            contact: contact(
                r.heel.get(i).copied().unwrap_or(false),
                r.toe.get(i).copied().unwrap_or(false),
            ),
        }
    }
}
