//! H = JᵀWJ + λ²I and g = JᵀW v of the weighted IK step (eq. 8.38–8.39), assembled
//! from J_A's blocks ([`crate::jacobian::Columns`]) rather than from the dense 17 × 15
//! matrix.
//!
//! J's rows split by frame: φ_CoG, p_CoG (6 rows, columns 0–8: the swing leg does not
//! move the pelvis), φ_F1 (3 rows, columns 0–2: only the support rotations turn the
//! stance foot), φ_F2, p_F2 (6 rows, all 15 columns) and the two knee rows (a single 1
//! each). With W diagonal, H_ij = Σ_frames (W_f J_f,i) · J_f,j, a sum of at most three
//! fixed-length dot products (6 + 6 + 3 terms) per entry, held in registers and written
//! once to both triangles — ~1000 multiply–adds instead of the dense product's ~3800.

use nalgebra::{SMatrix, SVector};

use crate::floating::{DOF, FloatingState, joint};
use crate::jacobian::{Columns, TaskVector, columns, task, task_error, task_vector_from};
use crate::solve::{NormalEquations, TaskReference};
use crate::{Biped, IkSettings, JointLimit};

/// a · b over six entries, as three independent pairs (short dependency chain).
#[inline(always)]
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]) + (a[4] * b[4] + a[5] * b[5])
}

/// a · b over three entries.
#[inline(always)]
fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The entries `from..from + N` of `v`.
#[inline(always)]
fn rows<const N: usize>(v: &[f64], from: usize) -> [f64; N] {
    let mut out = [0.0; N];
    if let Some(src) = v.get(from..from + N) {
        out.copy_from_slice(src);
    }
    out
}

/// Each column's entries times the weights of their rows (W_f J_f).
#[inline(always)]
fn weigh<const R: usize, const C: usize>(cols: &[[f64; R]; C], w: &[f64; R]) -> [[f64; R]; C] {
    cols.map(|c| core::array::from_fn(|r| w[r] * c[r]))
}

/// Steps 1–2 and the set-up of step 3 of [`crate::solve`] into `out`: FK, J_A's blocks,
/// e = x_ref − x, the integral (clamped; not updated by a non-finite error), the
/// PI-corrected v = ẋ_ref + G e + G_i ∫e (eq. 8.40), H, g and the velocity box. Returns
/// the error, the gimbal flag and the outside-limits flag.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn build(
    settings: &IkSettings,
    integral: &mut TaskVector,
    biped: &Biped,
    state: &FloatingState,
    reference: &TaskReference,
    dt: f64,
    limits: &[JointLimit; DOF],
    out: &mut NormalEquations,
) -> (TaskVector, bool, bool) {
    let k = state.kinematics(biped);
    let (x, gimbal) = task_vector_from(state, &k, true);
    let cols = columns(&k);
    let e = task_error(&reference.x, &x);
    let s = settings;
    let mut v = reference.xdot;
    // A non-finite error (NaN geometry) must not poison the integral for good.
    let integrate = e.iter().fold(true, |ok, v| ok & v.is_finite());
    let lim = s.integral_limit;
    for (r, ((vr, ir), er)) in v.iter_mut().zip(integral.iter_mut()).zip(&e).enumerate() {
        if integrate {
            *ir = (*ir + er * dt).clamp(-lim, lim);
        }
        *vr += s.gain_p[r] * er + s.gain_i[r] * *ir;
    }
    assemble(&cols, s, &v, &mut out.h, &mut out.g);
    let mut outside = false;
    let rate = 1.0 / dt;
    for (((l, q), lo), hi) in limits
        .iter()
        .zip(state.theta.iter())
        .zip(out.lo.iter_mut())
        .zip(out.hi.iter_mut())
    {
        outside |= *q < l.lower || *q > l.upper;
        (*lo, *hi) = l.velocity_box_rate(*q, rate);
    }
    (e, gimbal, outside)
}

/// H = JᵀWJ + λ²I and g = JᵀW v (eq. 8.39's normal equations with the damping of
/// [`IkSettings::damping`]), W = diag(`settings.weights`), `v` the PI-corrected
/// reference velocity of eq. 8.40; every entry of `h` and `g` is written.
#[inline]
fn assemble(
    cols: &Columns,
    settings: &IkSettings,
    v: &TaskVector,
    h: &mut SMatrix<f64, DOF, DOF>,
    g: &mut SVector<f64, DOF>,
) {
    let w = &settings.weights;
    let v = v.as_slice();
    let (w_cog, v_cog) = (
        rows::<6>(w, task::COG_ANGLES),
        rows::<6>(v, task::COG_ANGLES),
    );
    let (w_f1, v_f1) = (rows::<3>(w, task::F1_ANGLES), rows::<3>(v, task::F1_ANGLES));
    let (w_f2, v_f2) = (rows::<6>(w, task::F2_ANGLES), rows::<6>(v, task::F2_ANGLES));
    let wcog = weigh(&cols.cog, &w_cog);
    let wf1 = weigh(&cols.f1, &w_f1);
    let wf2 = weigh(&cols.f2, &w_f2);
    // Column-major storage of H (`hm[j]` = column j), filled symmetrically.
    let hm = &mut h.data.0;
    let [g] = &mut g.data.0;
    for (i, wi) in wf2.iter().enumerate() {
        let (ci, c1) = (wcog.get(i), wf1.get(i));
        let mut gi = dot6(wi, &v_f2);
        if let Some(ci) = ci {
            gi += dot6(ci, &v_cog);
        }
        if let Some(c1) = c1 {
            gi += dot3(c1, &v_f1);
        }
        g[i] = gi;
        for (j, cj) in cols.f2.iter().take(i + 1).enumerate() {
            let mut hij = dot6(wi, cj);
            if let (Some(ci), Some(cj)) = (ci, cols.cog.get(j)) {
                hij += dot6(ci, cj);
            }
            if let (Some(c1), Some(cj)) = (c1, cols.f1.get(j)) {
                hij += dot3(c1, cj);
            }
            hm[j][i] = hij;
            hm[i][j] = hij;
        }
    }
    // The knee rows: J = e_knee, so W adds to one diagonal entry and one entry of g.
    for (r, c) in [
        (task::KNEE1, joint::STANCE_KNEE),
        (task::KNEE2, joint::SWING_KNEE),
    ] {
        hm[c][c] += w[r];
        g[c] += w[r] * v[r];
    }
    for (i, col) in hm.iter_mut().enumerate() {
        col[i] += settings.damping;
    }
}
