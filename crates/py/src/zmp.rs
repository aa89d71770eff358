//! poise-zmp over arrays: ZMP plans from footsteps, Kajita preview control (gains and a
//! whole simulation), Tedrake's closed-form LQR, and support-polygon margins.

use nalgebra::{Vector2, Vector4};
use poise_zmp::{
    ClosedFormLqr, ClosedFormSettings, ConvexPolygon, FootPose, FootstepPlan, GaitTiming,
    PolySegment, PreviewController, PreviewSettings, Side, ZmpError, solve_gains, straight_walk,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Table, array2, rows, vector};
use crate::error::{Error, Result};
use crate::settings::merged;

fn zerr(what: &str) -> impl Fn(ZmpError) -> Error + '_ {
    move |e| Error::input(what, e)
}

fn footsteps(steps: &[[f64; 3]], sides: &[f64]) -> Result<Vec<FootPose>> {
    if sides.len() != steps.len() {
        return Err(Error::input(
            "sides",
            format!(
                "expected {} values (one per step), got {}",
                steps.len(),
                sides.len()
            ),
        ));
    }
    steps
        .iter()
        .zip(sides)
        .enumerate()
        .map(|(i, (s, side))| {
            let side = match *side as i64 {
                0 if *side == 0.0 => Side::Left,
                1 if *side == 1.0 => Side::Right,
                _ => return Err(Error::at(i, "sides: expected 0 (left) or 1 (right)")),
            };
            Ok(FootPose::new(s[0], s[1], s[2], side))
        })
        .collect()
}

/// A straight walk: footsteps (K, 3) [x m, y m, yaw rad] and sides (K,) (0 left, 1 right).
#[pyfunction]
#[pyo3(signature = (n_steps, step_length, step_width, *, first="right"))]
pub(crate) fn straight_walk_plan<'py>(
    py: Python<'py>,
    n_steps: usize,
    step_length: f64,
    step_width: f64,
    first: &str,
) -> Result<Bound<'py, PyDict>> {
    let side = match first {
        "left" => Side::Left,
        "right" => Side::Right,
        _ => return Err(Error::input("first", "expected \"left\" or \"right\"")),
    };
    let mut buf = vec![FootPose::new(0.0, 0.0, 0.0, Side::Left); n_steps + 2];
    let steps = straight_walk(n_steps, step_length, step_width, side, &mut buf)
        .map_err(zerr("straight_walk"))?;
    let d = PyDict::new(py);
    let flat: Vec<f64> = steps
        .iter()
        .flat_map(|s| [s.position.x, s.position.y, s.yaw])
        .collect();
    d.set_item("steps", array2(py, steps.len(), 3, flat)?)?;
    let sides: Vec<f64> = steps
        .iter()
        .map(|s| if s.side == Side::Left { 0.0 } else { 1.0 })
        .collect();
    d.set_item(
        "sides",
        numpy::IntoPyArray::into_pyarray(numpy::ndarray::Array1::from(sides), py),
    )?;
    Ok(d)
}

/// The ZMP reference of a footstep plan sampled at times `t` (s): held at each support
/// foot in single support, moved linearly across double support. (N, 2) m.
#[pyfunction]
#[pyo3(signature = (steps, sides, t, *, timing=None, zmp_offset=(0.0, 0.0)))]
pub(crate) fn zmp_reference<'py>(
    py: Python<'py>,
    steps: &Bound<'py, PyAny>,
    sides: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    timing: Option<&Bound<'py, PyAny>>,
    zmp_offset: (f64, f64),
) -> Result<Bound<'py, numpy::PyArray2<f64>>> {
    let st = rows::<3>("steps", steps)?;
    let poses = footsteps(&st, &vector("sides", sides)?)?;
    let timing: GaitTiming = merged("timing", timing)?;
    let plan = FootstepPlan::new(&poses, timing, Vector2::new(zmp_offset.0, zmp_offset.1))
        .map_err(zerr("plan"))?;
    let ts = vector("t", t)?;
    let out: Vec<f64> = py.detach(|| {
        ts.iter()
            .flat_map(|t| {
                let z = plan.zmp_at(*t);
                [z.x, z.y]
            })
            .collect()
    });
    array2(py, ts.len(), 2, out)
}

/// Kajita's preview gains (eq. 3.27–3.35): integral gain G_i, state gain G_x (3,) and
/// preview gains G_p (preview,) for `settings` (dt s, z_c m, g, Q_e, Q_x, R).
#[pyfunction]
#[pyo3(signature = (*, preview=320, settings=None))]
pub(crate) fn preview_gains<'py>(
    py: Python<'py>,
    preview: usize,
    settings: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let s: PreviewSettings = merged("settings", settings)?;
    let mut gp = vec![0.0; preview];
    let fb = py
        .detach(|| solve_gains(&s, &mut gp))
        .map_err(zerr("preview_gains"))?;
    let d = PyDict::new(py);
    d.set_item("gi", fb.gi)?;
    d.set_item("gx", vec![fb.gx[0], fb.gx[1], fb.gx[2]])?;
    d.set_item(
        "gp",
        numpy::IntoPyArray::into_pyarray(numpy::ndarray::Array1::from(gp), py),
    )?;
    d.set_item("iterations", fb.iterations)?;
    Ok(d)
}

/// Runs the preview controller (N_L = 320 samples of preview) over a whole ZMP reference
/// `zmp_ref` (N, 2) m sampled at the settings' dt; the reference past its end is held.
/// Returns com, com_velocity, com_acceleration, zmp, jerk (N, 2).
#[pyfunction]
#[pyo3(signature = (zmp_ref, *, com0=None, settings=None))]
pub(crate) fn preview_simulate<'py>(
    py: Python<'py>,
    zmp_ref: &Bound<'py, PyAny>,
    com0: Option<(f64, f64)>,
    settings: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    const NL: usize = 320;
    let s: PreviewSettings = merged("settings", settings)?;
    let r = rows::<2>("zmp_ref", zmp_ref)?;
    let Some(first) = r.first().copied() else {
        return Err(Error::input("zmp_ref", "is empty"));
    };
    let c0 = com0.map_or(Vector2::new(first[0], first[1]), |c| Vector2::new(c.0, c.1));
    let n = r.len();
    let out = py.detach(move || -> Result<Vec<[f64; 10]>> {
        let mut ctl = PreviewController::<NL>::new(&s, c0).map_err(zerr("preview"))?;
        let at = |k: usize| {
            let p = r[k.min(n - 1)];
            Vector2::new(p[0], p[1])
        };
        let mut refs = (0..).map(at);
        ctl.prime(&mut refs);
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let o = ctl.step(at(k + NL)).map_err(|e| Error::at(k, e))?;
            out.push([
                o.com.x,
                o.com.y,
                o.com_velocity.x,
                o.com_velocity.y,
                o.com_acceleration.x,
                o.com_acceleration.y,
                o.zmp.x,
                o.zmp.y,
                o.jerk.x,
                o.jerk.y,
            ]);
        }
        Ok(out)
    })?;
    let mut t = Table::default();
    for (name, j) in [
        ("com", 0),
        ("com_velocity", 2),
        ("com_acceleration", 4),
        ("zmp", 6),
        ("jerk", 8),
    ] {
        t.fk(
            name,
            out.iter()
                .map(|o| [o[j], o[j + 1]])
                .collect::<Vec<[f64; 2]>>(),
        );
    }
    t.into_dict(py)
}

/// Tedrake's closed-form LQR (eq. 8.13–8.25) for a footstep plan, from CoM state x0 =
/// [c_x, c_y, ċ_x, ċ_y], sampled at times `t` (s): com, com_velocity (N, 2), the
/// optimal acceleration u* (N, 2) and the ZMP (N, 2).
#[pyfunction]
#[pyo3(signature = (steps, sides, t, *, x0=None, timing=None, settings=None))]
pub(crate) fn lqr_closed_form<'py>(
    py: Python<'py>,
    steps: &Bound<'py, PyAny>,
    sides: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    x0: Option<(f64, f64, f64, f64)>,
    timing: Option<&Bound<'py, PyAny>>,
    settings: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let st = rows::<3>("steps", steps)?;
    let poses = footsteps(&st, &vector("sides", sides)?)?;
    let timing: GaitTiming = merged("timing", timing)?;
    let s: ClosedFormSettings = merged("settings", settings)?;
    let plan = FootstepPlan::new(&poses, timing, Vector2::zeros()).map_err(zerr("plan"))?;
    let lqr = ClosedFormLqr::new(&s).map_err(|e| Error::settings("settings", e))?;
    let mut segs = vec![
        PolySegment {
            t0: 0.0,
            duration: 0.0,
            coeffs: [Vector2::zeros(); 4]
        };
        4 * poses.len() + 8
    ];
    let k = plan.segments_into(&mut segs).map_err(zerr("plan"))?;
    let start = plan.zmp_at(0.0);
    let x = x0.map_or(Vector4::new(start.x, start.y, 0.0, 0.0), |x| {
        Vector4::new(x.0, x.1, x.2, x.3)
    });
    let mut sol = vec![poise_zmp::SegmentSolution::default(); k];
    let cf = lqr
        .plan(&segs[..k], &x, &mut sol)
        .map_err(zerr("lqr_closed_form"))?;
    let ts = vector("t", t)?;
    let out = py.detach(|| -> Result<Vec<[Vector2<f64>; 4]>> {
        ts.iter()
            .enumerate()
            .map(|(i, t)| cf.sample_at(*t).map_err(|e| Error::at(i, e)))
            .collect()
    })?;
    let mut tb = Table::default();
    for (name, j) in [
        ("com", 0),
        ("com_velocity", 1),
        ("com_acceleration", 2),
        ("zmp", 3),
    ] {
        tb.fk(
            name,
            out.iter()
                .map(|o| [o[j].x, o[j].y])
                .collect::<Vec<[f64; 2]>>(),
        );
    }
    tb.into_dict(py)
}

/// Signed distance (m, + inside) of points (N, 2) to the convex hull of `vertices` (K, 2),
/// K ≤ 64.
#[pyfunction]
pub(crate) fn polygon_margin<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
) -> Result<Bound<'py, numpy::PyArray1<f64>>> {
    let v: Vec<Vector2<f64>> = rows::<2>("vertices", vertices)?
        .iter()
        .map(|p| Vector2::new(p[0], p[1]))
        .collect();
    let poly = ConvexPolygon::<64>::hull(&v).map_err(zerr("vertices"))?;
    let p = rows::<2>("points", points)?;
    let d: Vec<f64> = py.detach(|| {
        p.iter()
            .map(|q| poly.signed_distance(&Vector2::new(q[0], q[1])))
            .collect()
    });
    Ok(numpy::IntoPyArray::into_pyarray(
        numpy::ndarray::Array1::from(d),
        py,
    ))
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(straight_walk_plan, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_reference, m)?)?;
    m.add_function(wrap_pyfunction!(preview_gains, m)?)?;
    m.add_function(wrap_pyfunction!(preview_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(lqr_closed_form, m)?)?;
    m.add_function(wrap_pyfunction!(polygon_margin, m)?)?;
    Ok(())
}
