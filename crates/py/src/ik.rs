//! poise-ik over arrays: the 14-DOF biped's FK, the 15-DOF floating-support model's task
//! vector (eq. 8.36), and weighted IK (eq. 8.31–8.40) tracking a reference.

use nalgebra::{Matrix3, Vector3};
use poise_ik::{
    Biped, BipedJoints, FloatingState, IkSettings, IkSolver, JointVector, LegJoints, Pose,
    StepStatus, Support, TaskReference, TaskVector, forward,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Col, Table, array2, matrix, rows, same_length, vector};
use crate::batch::{OnError, run};
use crate::error::{Error, Result};
use crate::settings::merged;

const DOF: usize = poise_ik::DOF;
const TASKS: usize = poise_ik::TASKS;

/// Names of the IK step statuses, in code order.
pub(crate) const IK_STATUS: [&str; 7] = [
    "tracking",
    "limits_active",
    "near_singular",
    "gimbal_lock",
    "outside_limits",
    "iteration_limit",
    "invalid_input",
];

fn status_code(s: StepStatus) -> i8 {
    match s {
        StepStatus::Tracking => 0,
        StepStatus::LimitsActive => 1,
        StepStatus::NearSingular => 2,
        StepStatus::GimbalLock => 3,
        StepStatus::OutsideLimits => 4,
        StepStatus::IterationLimit => 5,
        StepStatus::InvalidInput => 6,
        #[allow(unreachable_patterns)]
        _ => -1,
    }
}

fn biped(height: f64) -> Result<Biped> {
    Biped::from_height(height).map_err(|e| Error::settings("height", e))
}

fn support(name: &str) -> Result<Support> {
    Ok(match name {
        "left_heel" => Support::LEFT_HEEL,
        "left_toe" => Support::LEFT_TOE,
        "right_heel" => Support::RIGHT_HEEL,
        "right_toe" => Support::RIGHT_TOE,
        _ => {
            return Err(Error::input(
                "support",
                format!("expected left_heel, left_toe, right_heel or right_toe, got {name:?}"),
            ));
        }
    })
}

fn fixed<const K: usize>(what: &str, v: &[f64]) -> Result<[f64; K]> {
    <[f64; K]>::try_from(v)
        .map_err(|_| Error::input(what, format!("expected {K} values, got {}", v.len())))
}

/// FK of the 14-DOF biped: `joints` (N, 14) rad — left hip yaw, roll, pitch, knee, ankle
/// pitch, roll, toe, then the right leg — with the pelvis at `pelvis` (N, 3) m, upright.
#[pyfunction]
#[pyo3(signature = (joints, *, pelvis=None, height=1.75))]
pub(crate) fn biped_fk<'py>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    pelvis: Option<&Bound<'py, PyAny>>,
    height: f64,
) -> Result<Bound<'py, PyDict>> {
    let b = biped(height)?;
    let q = rows::<14>("joints", joints)?;
    let n = q.len();
    let p = match pelvis.filter(|p| !p.is_none()) {
        Some(p) => rows::<3>("pelvis", p)?,
        None => vec![[0.0; 3]; n],
    };
    same_length(n, &[("pelvis", p.len())])?;
    let out = run(py, n, OnError::Raise, |i| {
        if q[i].iter().chain(p[i].iter()).any(|x| !x.is_finite()) {
            return Err("joint angles (rad) and pelvis position (m) must be finite");
        }
        let mut l = [0.0; 7];
        let mut r = [0.0; 7];
        l.copy_from_slice(&q[i][..7]);
        r.copy_from_slice(&q[i][7..]);
        let joints = BipedJoints {
            left: LegJoints::from_array(l),
            right: LegJoints::from_array(r),
        };
        let pose = Pose {
            rotation: Matrix3::identity(),
            translation: Vector3::new(p[i][0], p[i][1], p[i][2]),
        };
        Ok(b.fk(&pose, &joints))
    })?;
    let leg = |f: &poise_ik::LegFrames| -> [f64; 21] {
        let mut a = [0.0; 21];
        for (k, pose) in f.joints.iter().chain(core::iter::once(&f.meta)).enumerate() {
            a[3 * k..3 * k + 3].copy_from_slice(pose.translation.as_slice());
        }
        a
    };
    let cube = |side: bool| -> Vec<f64> {
        out.items
            .iter()
            .flatten()
            .flat_map(|f| leg(if side { &f.left } else { &f.right }))
            .collect()
    };
    let d = PyDict::new(py);
    for (name, side) in [("left", true), ("right", false)] {
        let a = numpy::ndarray::Array3::from_shape_vec((n, 7, 3), cube(side))
            .map_err(|e| Error::input(name, e))?;
        d.set_item(name, numpy::IntoPyArray::into_pyarray(a, py))?;
    }
    d.set_item(
        "frames",
        [
            "hip_yaw",
            "hip_roll",
            "hip_pitch",
            "knee",
            "ankle_pitch",
            "ankle_roll",
            "meta",
        ],
    )?;
    Ok(d)
}

/// The task vector x(θ) of eq. 8.36 (17 rows: CoG angles and position, stance and swing
/// meta angles, swing meta position, knees) for each θ (N, 15) of the floating model.
#[pyfunction]
#[pyo3(signature = (theta, *, support="left_heel", anchor=None, height=1.75))]
pub(crate) fn floating_forward<'py>(
    py: Python<'py>,
    theta: &Bound<'py, PyAny>,
    support: &str,
    anchor: Option<&Bound<'py, PyAny>>,
    height: f64,
) -> Result<Bound<'py, numpy::PyArray2<f64>>> {
    let b = biped(height)?;
    let sup = self::support(support)?;
    let th = rows::<DOF>("theta", theta)?;
    let a = anchor_of(anchor)?;
    let out = run(py, th.len(), OnError::Raise, |i| {
        if th[i].iter().any(|x| !x.is_finite()) {
            return Err("theta (rad) must be finite");
        }
        let st = FloatingState {
            support: sup,
            anchor: a,
            theta: JointVector::from_row_slice(&th[i]),
        };
        Ok(forward(&b, &st))
    })?;
    let flat: Vec<f64> = out
        .items
        .iter()
        .flatten()
        .flat_map(|x| x.iter().copied().collect::<Vec<_>>())
        .collect();
    array2(py, th.len(), TASKS, flat)
}

fn anchor_of(anchor: Option<&Bound<'_, PyAny>>) -> Result<Vector3<f64>> {
    Ok(match anchor.filter(|a| !a.is_none()) {
        Some(a) => {
            let v = fixed::<3>("anchor", &vector("anchor", a)?)?;
            Vector3::new(v[0], v[1], v[2])
        }
        None => Vector3::zeros(),
    })
}

/// Weighted IK (eq. 8.31–8.40) tracking a task reference x_ref (N, 17) and ẋ_ref (N, 17)
/// from θ0 (15,) at time step `dt` (s): θ per sample (N, 15), status, max weighted error.
#[pyfunction]
#[pyo3(signature = (theta0, x_ref, *, xdot_ref=None, dt=0.01, support="left_heel", anchor=None, height=1.75, settings=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn ik_track<'py>(
    py: Python<'py>,
    theta0: &Bound<'py, PyAny>,
    x_ref: &Bound<'py, PyAny>,
    xdot_ref: Option<&Bound<'py, PyAny>>,
    dt: f64,
    support: &str,
    anchor: Option<&Bound<'py, PyAny>>,
    height: f64,
    settings: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let b = biped(height)?;
    let s: IkSettings = merged("settings", settings)?;
    let mut solver = IkSolver::new(s).map_err(|e| Error::settings("settings", e))?;
    let th0 = fixed::<DOF>("theta0", &vector("theta0", theta0)?)?;
    let (n, k, xr) = matrix("x_ref", x_ref)?;
    if k != TASKS {
        return Err(Error::input(
            "x_ref",
            format!("expected shape (N, {TASKS}), got ({n}, {k})"),
        ));
    }
    let xd = match xdot_ref.filter(|x| !x.is_none()) {
        Some(x) => {
            let (n2, k2, v) = matrix("xdot_ref", x)?;
            if n2 != n || k2 != TASKS {
                return Err(Error::input(
                    "xdot_ref",
                    format!("expected shape ({n}, {TASKS}), got ({n2}, {k2})"),
                ));
            }
            v
        }
        None => vec![0.0; n * TASKS],
    };
    let mut state = FloatingState {
        support: self::support(support)?,
        anchor: anchor_of(anchor)?,
        theta: JointVector::from_row_slice(&th0),
    };
    let (theta, status, err) = py.detach(|| {
        let mut theta = Vec::with_capacity(n * DOF);
        let mut status = Vec::with_capacity(n);
        let mut err = Vec::with_capacity(n);
        for i in 0..n {
            let r = TaskReference {
                x: TaskVector::from_row_slice(&xr[i * TASKS..(i + 1) * TASKS]),
                xdot: TaskVector::from_row_slice(&xd[i * TASKS..(i + 1) * TASKS]),
            };
            let rep = solver.step(&b, &mut state, &r, dt);
            theta.extend(state.theta.iter().copied());
            status.push(status_code(rep.status));
            err.push(rep.max_error(solver.settings()));
        }
        (theta, status, err)
    });
    let d = PyDict::new(py);
    d.set_item("theta", array2(py, n, DOF, theta)?)?;
    let mut t = Table::default();
    t.put("status", Col::Code(status)).f("max_error", err);
    for (k, v) in t.into_dict(py)?.iter() {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(biped_fk, m)?)?;
    m.add_function(wrap_pyfunction!(floating_forward, m)?)?;
    m.add_function(wrap_pyfunction!(ik_track, m)?)?;
    Ok(())
}
