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
    // |cos pitch| < GIMBAL_MIN_COS without a cos call: the principal pitch is
    // −asin R₃₁, so cos pitch = √(1 − R₃₁²) (and exactly ±π/2 on the lock branch).
    let r31 = p.rotation[(2, 0)].clamp(-1.0, 1.0);
    let locked = a.pitch.abs() == core::f64::consts::FRAC_PI_2;
    locked || (1.0 - r31 * r31) < GIMBAL_MIN_COS * GIMBAL_MIN_COS
}

/// The task vector x(θ) = K(θ) (eq. 8.27/8.29) from precomputed kinematics; also returns
/// whether any frame is at the gimbal lock.
#[must_use]
#[inline]
pub fn task_vector(state: &FloatingState, k: &Kinematics) -> (TaskVector, bool) {
    task_vector_from(state, k, false)
}

/// [`task_vector`]; with `k_of_state` (the caller guarantees `k` = kinematics of `state`)
/// φ_F1 is read off θ1–θ3 when they are the principal ZYX angles of T(0→F1) — R(0→F1) =
/// Rz(θ1) Ry(θ2) Rx(θ3) by construction (eq. 8.29) — instead of three inverse
/// trigonometric calls on the matrix; the same angles up to round-off.
#[inline]
pub(crate) fn task_vector_from(
    state: &FloatingState,
    k: &Kinematics,
    k_of_state: bool,
) -> (TaskVector, bool) {
    use core::f64::consts::{FRAC_PI_2, PI};
    let mut x = TaskVector::zeros();
    let mut lock = put_angles(&mut x, task::COG_ANGLES, &k.cog);
    x.fixed_rows_mut::<3>(task::COG_POSITION)
        .copy_from(&k.cog.translation);
    let t = &state.theta;
    let (yaw, pitch, roll) = (
        t[joint::SUPPORT_YAW],
        t[joint::SUPPORT_PITCH],
        t[joint::SUPPORT_ROLL],
    );
    // Principal branch, clear of the gimbal band (|pitch| ≥ π/2 − 1.4e-6) and of ±π.
    if k_of_state && pitch.abs() < FRAC_PI_2 - 1e-5 && yaw.abs() < PI && roll.abs() < PI {
        x[task::F1_ANGLES] = yaw;
        x[task::F1_ANGLES + 1] = pitch;
        x[task::F1_ANGLES + 2] = roll;
    } else {
        lock |= put_angles(&mut x, task::F1_ANGLES, &k.f1);
    }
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

/// The sign of joint j's effect: stance-leg joints are traversed against their
/// anatomical direction, so they turn the pelvis by −θ̇.
#[inline]
pub(crate) fn column_sign(j: usize) -> f64 {
    if (3..=8).contains(&j) { -1.0 } else { 1.0 }
}

/// The non-zero blocks of J_A (see [`row_support`]), column by column: J's columns
/// restricted to the rows of one frame. `cog[j]` = rows φ_CoG, p_CoG of column j < 9;
/// `f1[j]` = rows φ_F1 of column j < 3; `f2[j]` = rows φ_F2, p_F2 of every column. The
/// knee rows are the constant unit entries and are not stored.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Columns {
    pub(crate) cog: [[f64; 6]; 9],
    pub(crate) f1: [[f64; 3]; 3],
    pub(crate) f2: [[f64; 6]; DOF],
}

/// One frame's six rows of a column: ZYX-angle rates E·a (eq. 8.33) and the linear
/// velocity a × (p − o) of the frame origin p.
#[inline]
fn six(e: &Matrix3<f64>, a: &Vector3<f64>, p: &Vector3<f64>, o: &Vector3<f64>) -> [f64; 6] {
    let w = e * a;
    let v = a.cross(&(p - o));
    [w.x, w.y, w.z, v.x, v.y, v.z]
}

/// The blocks of J_A from precomputed kinematics (eq. 8.32): for joint j with world
/// axis a and origin o, the angular velocity column is ±a and the linear velocity of a
/// point p is ±a × (p − o); angular rows are mapped to ZYX-angle rates with
/// [`crate::angles::zyx_rate_matrix`] at the frame's current angles (eq. 8.33),
/// evaluated from the rotation matrices directly.
#[inline]
pub(crate) fn columns(k: &Kinematics) -> Columns {
    let e_cog: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.cog.rotation, GIMBAL_MIN_COS);
    let e_f1: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.f1.rotation, GIMBAL_MIN_COS);
    let e_f2: Matrix3<f64> = zyx_rate_matrix_from_rotation(&k.f2.rotation, GIMBAL_MIN_COS);
    let mut c = Columns {
        cog: [[0.0; 6]; 9],
        f1: [[0.0; 3]; 3],
        f2: [[0.0; 6]; DOF],
    };
    for (j, (f2, (axis, o))) in
        c.f2.iter_mut()
            .zip(k.axes.iter().zip(&k.origins))
            .enumerate()
    {
        let a = axis * column_sign(j);
        *f2 = six(&e_f2, &a, &k.f2.translation, o);
        if let Some(cog) = c.cog.get_mut(j) {
            *cog = six(&e_cog, &a, &k.cog.translation, o);
        }
        if let Some(f1) = c.f1.get_mut(j) {
            let w = e_f1 * a;
            *f1 = [w.x, w.y, w.z];
        }
    }
    c
}

/// The analytic Jacobian J_A = ∂K/∂θ (eq. 8.32), 17 × 15, written into `jac`: its
/// non-zero blocks (see [`row_support`]) at their rows, zeros elsewhere, and the knee
/// rows' unit entries.
pub fn jacobian_into(k: &Kinematics, jac: &mut Jacobian) {
    let c = columns(k);
    *jac = Jacobian::zeros();
    for (j, mut col) in jac.column_iter_mut().enumerate() {
        let rows = col.as_mut_slice();
        if let (Some(dst), Some(src)) = (rows.get_mut(task::F2_ANGLES..TASKS - 2), c.f2.get(j)) {
            dst.copy_from_slice(src);
        }
        if let (Some(dst), Some(src)) = (
            rows.get_mut(task::COG_ANGLES..task::F1_ANGLES),
            c.cog.get(j),
        ) {
            dst.copy_from_slice(src);
        }
        if let (Some(dst), Some(src)) =
            (rows.get_mut(task::F1_ANGLES..task::F2_ANGLES), c.f1.get(j))
        {
            dst.copy_from_slice(src);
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
