//! H = JᵀWJ + λ²I and g = JᵀW v of the weighted IK step (eq. 8.38–8.39), assembled
//! from the kinematics by J_A's block structure rather than from the dense 17 × 15 matrix.
//!
//! J's rows split by frame: φ_CoG, p_CoG (columns 0–8: the swing leg does not move the
//! pelvis), φ_F1 (columns 0–2: only the support rotations turn the stance foot), φ_F2,
//! p_F2 (all 15 columns) and the two knee rows (a single 1 each). With W diagonal:
//! - linear rows: H_ij += (W_l (a_i × r_i)) · (a_j × r_j), r = p_frame − o, per frame;
//! - angular rows, J = E a (eq. 8.33): (E a_i)ᵀ W_a (E a_j) = a_iᵀ M a_j with the 3 × 3
//!   M = Eᵀ W_a E of the frame. The frames that move column i are nested (F2 ⊇ CoG ⊇
//!   F1 as i decreases), so for j ≤ i the angular part of every frame moving both is
//!   a_j · b_i with b_i = (Σ_frames of i M) a_i: one 3-term dot per entry for all three
//!   frames.
//!
//! So each H entry (j ≤ i) is one 6-term dot ([b_i, W_l l2_i] · [a_j, l2_j]) plus, for
//! i < 9, a 3-term dot for p_CoG, held in registers and written once to both triangles.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::angles::zyx_rate_matrix_from_rotation;
use crate::floating::{DOF, FloatingState, Kinematics, joint};
use crate::jacobian::{
    GIMBAL_MIN_COS, TaskVector, column_sign, task, task_error, task_vector_from,
};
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

/// A frame's angular rows folded onto the joint axes: M = Eᵀ W_a E (3 × 3, symmetric)
/// and q = Eᵀ W_a v_a, so that (E a_i)ᵀ W_a (E a_j) = a_iᵀ M a_j and (E a_i)ᵀ W_a v_a =
/// a_i · q.
#[inline(always)]
fn fold(e: &Matrix3<f64>, w: &[f64; 3], v: &[f64; 3]) -> (Matrix3<f64>, Vector3<f64>) {
    let we = Matrix3::from_fn(|r, c| w[r] * e[(r, c)]);
    let et = e.transpose();
    (
        et * we,
        et * Vector3::new(w[0] * v[0], w[1] * v[1], w[2] * v[2]),
    )
}

/// The three entries of a vector as an array.
#[inline(always)]
fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// [a, b] as one six-entry array.
#[inline(always)]
fn cat(a: [f64; 3], b: [f64; 3]) -> [f64; 6] {
    [a[0], a[1], a[2], b[0], b[1], b[2]]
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
    assemble(&k, s, &v, &mut out.h, &mut out.g);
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
/// reference velocity of eq. 8.40, J = J_A at `k` (eq. 8.32, as [`crate::jacobian_into`]
/// writes it); every entry of `h` and `g` is written.
#[inline]
fn assemble(
    k: &Kinematics,
    settings: &IkSettings,
    v: &TaskVector,
    h: &mut SMatrix<f64, DOF, DOF>,
    g: &mut SVector<f64, DOF>,
) {
    let w = &settings.weights;
    let v = v.as_slice();
    let block = |from| (rows::<3>(w, from), rows::<3>(v, from));
    let (wa_cog, va_cog) = block(task::COG_ANGLES);
    let (wl_cog, vl_cog) = block(task::COG_POSITION);
    let (wa_f1, va_f1) = block(task::F1_ANGLES);
    let (wa_f2, va_f2) = block(task::F2_ANGLES);
    let (wl_f2, vl_f2) = block(task::F2_POSITION);
    let rate = |p: &crate::Pose| zyx_rate_matrix_from_rotation(&p.rotation, GIMBAL_MIN_COS);
    let (m_f2, q_f2) = fold(&rate(&k.f2), &wa_f2, &va_f2);
    let (m_cog, q_cog) = fold(&rate(&k.cog), &wa_cog, &va_cog);
    let (m_f1, q_f1) = fold(&rate(&k.f1), &wa_f1, &va_f1);
    // Σ of M and q over the frames that move a column of each class (see module docs).
    let (m_stance, q_stance) = (m_f2 + m_cog, q_f2 + q_cog);
    let (m_support, q_support) = (m_stance + m_f1, q_stance + q_f1);
    // Per column j: p[j] = [a_j, l2_j] (the signed axis, the p_F2 rows), u[j] = [b_j,
    // W_l l2_j], gq[j] = [a_j, W_l l2_j] · [q, v_l2] = the F2 and angular part of g_j;
    // lc[j], wlc[j] = the p_CoG rows (j < 9), plain and weighted.
    let mut p = [[0.0f64; 6]; DOF];
    let mut u = [[0.0f64; 6]; DOF];
    let mut gq = [0.0f64; DOF];
    let mut lc = [[0.0f64; 3]; 9];
    let mut wlc = [[0.0f64; 3]; 9];
    for (j, (((pj, uj), gj), (axis, o))) in p
        .iter_mut()
        .zip(u.iter_mut())
        .zip(gq.iter_mut())
        .zip(k.axes.iter().zip(&k.origins))
        .enumerate()
    {
        let a = axis * column_sign(j);
        let (m, q) = match j {
            0..=2 => (&m_support, &q_support),
            3..=8 => (&m_stance, &q_stance),
            _ => (&m_f2, &q_f2),
        };
        let l2 = arr(&a.cross(&(k.f2.translation - o)));
        let wl2 = core::array::from_fn(|r| wl_f2[r] * l2[r]);
        *pj = cat(arr(&a), l2);
        *uj = cat(arr(&(m * a)), wl2);
        *gj = dot6(&cat(arr(&a), wl2), &cat(arr(q), vl_f2));
        if let (Some(lcj), Some(wlcj)) = (lc.get_mut(j), wlc.get_mut(j)) {
            *lcj = arr(&a.cross(&(k.cog.translation - o)));
            *wlcj = core::array::from_fn(|r| wl_cog[r] * lcj[r]);
        }
    }
    // Column-major storage of H (`hm[j]` = column j), filled symmetrically.
    let hm = &mut h.data.0;
    let [g] = &mut g.data.0;
    for (i, (ui, gqi)) in u.iter().zip(&gq).enumerate() {
        let ci = wlc.get(i);
        let mut gi = *gqi;
        if let Some(ci) = ci {
            gi += dot3(ci, &vl_cog);
        }
        g[i] = gi;
        for (j, pj) in p.iter().take(i + 1).enumerate() {
            let mut hij = dot6(ui, pj);
            if let (Some(ci), Some(cj)) = (ci, lc.get(j)) {
                hij += dot3(ci, cj);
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
