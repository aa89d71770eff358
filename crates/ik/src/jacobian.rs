//! The 17 task variables x of eq. 8.36 and the analytic Jacobian J_A (eq. 8.31–8.37):
//! geometric columns a × (p − o) / a, with the angular rows mapped to ZYX-angle rates.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::angles::{zyx_from_rotation, zyx_rate_matrix_from_rotation};
use crate::floating::{DOF, FloatingState, Kinematics, joint};
use crate::pose::Pose;
use crate::{Biped, math};

/// Number of task rows: φ_CoG, p_CoG, φ_F1, φ_F2, p_F2 (3 each) and the two knees.
pub const TASKS: usize = 17;

/// The task vector x of eq. 8.36 (angles rad, positions m), see [`task`].
pub type TaskVector = SVector<f64, TASKS>;

/// The analytic Jacobian J_A(θ), 17 × 15.
pub type Jacobian = SMatrix<f64, TASKS, DOF>;

/// Row indices into [`TaskVector`] (eq. 8.36/8.37 order; each angle triple is ZYX:
/// yaw, pitch, roll).
pub mod task {
    /// φ_CoG: CoG frame yaw, pitch, roll.
    pub const COG_ANGLES: usize = 0;
    /// p_CoG: CoG position x, y, z.
    pub const COG_POSITION: usize = 3;
    /// φ_F1: stance meta yaw, pitch, roll.
    pub const F1_ANGLES: usize = 6;
    /// φ_F2: swing meta yaw, pitch, roll.
    pub const F2_ANGLES: usize = 9;
    /// p_F2: swing meta position x, y, z.
    pub const F2_POSITION: usize = 12;
    /// θKnee1: stance knee angle.
    pub const KNEE1: usize = 15;
    /// θKnee2: swing knee angle.
    pub const KNEE2: usize = 16;
    /// Rows that are angles (wrapped to (−π, π] when differenced).
    pub const fn is_angle(row: usize) -> bool {
        row < 3 || (row >= 6 && row < 12) || row >= 15
    }
}

/// |cos pitch| below which a frame counts as at the ZYX gimbal lock; the rate map is
/// clamped there (see [`crate::angles::zyx_rate_matrix`]).
pub const GIMBAL_MIN_COS: f64 = 1e-6;

#[inline]
fn put_angles(x: &mut TaskVector, row: usize, p: &Pose) -> bool {
    let a = zyx_from_rotation(&p.rotation);
    x[row] = a.yaw;
    x[row + 1] = a.pitch;
    x[row + 2] = a.roll;
    math::cos(a.pitch).abs() < GIMBAL_MIN_COS
}

/// The task vector x(θ) = K(θ) (eq. 8.27/8.29) from precomputed kinematics; also returns
/// whether any frame is at the gimbal lock.
#[must_use]
#[inline]
pub fn task_vector(state: &FloatingState, k: &Kinematics) -> (TaskVector, bool) {
    let mut x = TaskVector::zeros();
    let mut lock = put_angles(&mut x, task::COG_ANGLES, &k.cog);
    x.fixed_rows_mut::<3>(task::COG_POSITION)
        .copy_from(&k.cog.translation);
    lock |= put_angles(&mut x, task::F1_ANGLES, &k.f1);
    lock |= put_angles(&mut x, task::F2_ANGLES, &k.f2);
    x.fixed_rows_mut::<3>(task::F2_POSITION)
        .copy_from(&k.f2.translation);
    x[task::KNEE1] = state.theta[joint::STANCE_KNEE];
    x[task::KNEE2] = state.theta[joint::SWING_KNEE];
    (x, lock)
}

/// Forward kinematics to the task vector: x = K(θ), eq. 8.27.
#[must_use]
pub fn forward(biped: &Biped, state: &FloatingState) -> TaskVector {
    task_vector(state, &state.kinematics(biped)).0
}

/// Number of leading columns that can be non-zero in task row `row` (the CoG rows do
/// not depend on the swing leg, the F1 rows only on the support rotations); the knee
/// rows have a single 1 and report 0.
#[must_use]
#[inline]
pub const fn row_support(row: usize) -> usize {
    match row {
        0..=5 => 9,
        6..=8 => 3,
        9..=14 => DOF,
        _ => 0,
    }
}

/// Which frames each joint moves: (CoG, F1, F2) and the sign of its effect (stance-leg
/// joints are traversed against their anatomical direction, so they turn the pelvis by −θ̇).
#[inline]
fn column_kind(j: usize) -> (bool, bool, bool, f64) {
    match j {
        0..=2 => (true, true, true, 1.0),
        3..=8 => (true, false, true, -1.0),
        _ => (false, false, true, 1.0),
    }
}

/// The analytic Jacobian J_A = ∂K/∂θ (eq. 8.32), 17 × 15, written into `jac`: for joint
/// j with world axis a and origin o, the angular velocity column is ±a and the linear
/// velocity of a point p is ±a × (p − o); angular rows are mapped to ZYX-angle rates
/// with [`crate::angles::zyx_rate_matrix`] at the frame's current angles (eq. 8.33),
/// evaluated from the rotation matrices directly.
pub fn jacobian_into(k: &Kinematics, jac: &mut Jacobian) {
    let e_cog: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.cog.rotation, GIMBAL_MIN_COS);
    let e_f1: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.f1.rotation, GIMBAL_MIN_COS);
    let e_f2: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.f2.rotation, GIMBAL_MIN_COS);
    *jac = Jacobian::zeros();
    // Write each 3-vector into its column directly (column-major storage: the three rows
    // of a block are adjacent).
    let put = |jac: &mut Jacobian, row: usize, col: usize, v: &Vector3<f64>| {
        jac[(row, col)] = v.x;
        jac[(row + 1, col)] = v.y;
        jac[(row + 2, col)] = v.z;
    };
    for j in 0..DOF {
        let (cog, f1, f2, sign) = column_kind(j);
        let a: Vector3<f64> = k.axes[j] * sign;
        let o = k.origins[j];
        if cog {
            put(jac, task::COG_ANGLES, j, &(e_cog * a));
            put(
                jac,
                task::COG_POSITION,
                j,
                &a.cross(&(k.cog.translation - o)),
            );
        }
        if f1 {
            put(jac, task::F1_ANGLES, j, &(e_f1 * a));
        }
        if f2 {
            put(jac, task::F2_ANGLES, j, &(e_f2 * a));
            put(jac, task::F2_POSITION, j, &a.cross(&(k.f2.translation - o)));
        }
    }
    jac[(task::KNEE1, joint::STANCE_KNEE)] = 1.0;
    jac[(task::KNEE2, joint::SWING_KNEE)] = 1.0;
}

/// The analytic Jacobian at `state` (convenience over [`jacobian_into`]).
#[must_use]
pub fn jacobian(biped: &Biped, state: &FloatingState) -> Jacobian {
    let k = state.kinematics(biped);
    let mut j = Jacobian::zeros();
    jacobian_into(&k, &mut j);
    j
}

/// x_ref − x with angle rows wrapped to (−π, π] (the tracking error of eq. 8.40).
#[must_use]
#[inline]
pub fn task_error(reference: &TaskVector, x: &TaskVector) -> TaskVector {
    let mut e = reference - x;
    for (row, v) in e.iter_mut().enumerate() {
        if task::is_angle(row) {
            *v = math::wrap_angle(*v);
        }
    }
    e
}
