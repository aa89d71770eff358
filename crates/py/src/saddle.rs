//! poise-saddle over arrays: saddle frames, potentials, XCoM, BoS margins (Tiseo 2018).

use nalgebra::{Vector2, Vector3};
use poise_saddle::{
    BaseOfSupport, GaitSettings, LegHeight, SaddleInput, SaddleSettings, SaddleSpace, Side,
    leg_height, natural_frequency, xcom,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Col, Table, column, rows, same_length, vector};
use crate::batch::{OnError, run, run_into};
use crate::error::Result;
use crate::saddle_columns::SaddleColumns;
use crate::settings::{merged, to_dict};

fn v2(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

pub(crate) fn side_code(s: Side) -> i8 {
    match s {
        Side::Left => 0,
        Side::Right => 1,
    }
}

fn space(settings: Option<&Bound<'_, PyAny>>) -> Result<SaddleSpace> {
    Ok(SaddleSpace::new(merged::<SaddleSettings>(
        "settings", settings,
    )?)?)
}

/// Saddle frames (Tiseo 2018 eq. 1, A.2–A.5, vector form), one per row.
#[pyfunction]
#[pyo3(signature = (left, right, h_left, h_right, *, settings=None, errors="raise"))]
pub(crate) fn saddle_frame<'py>(
    py: Python<'py>,
    left: &Bound<'py, PyAny>,
    right: &Bound<'py, PyAny>,
    h_left: &Bound<'py, PyAny>,
    h_right: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyAny>>,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let on_error = OnError::parse(errors)?;
    let sp = space(settings)?;
    let l = rows::<2>("left", left)?;
    let r = rows::<2>("right", right)?;
    let n = l.len();
    same_length(n, &[("right", r.len())])?;
    let hl = column("h_left", h_left, n)?;
    let hr = column("h_right", h_right, n)?;
    let b = run(py, n, on_error, |i| {
        sp.frame(v2(l[i]), v2(r[i]), hl[i], hr[i])
    })?;
    let mut t = Table::default();
    t.fk("origin", b.rows(|f| [f.origin.x, f.origin.y]))
        .fk("x_axis", b.rows(|f| [f.x_axis.x, f.x_axis.y]))
        .fk("y_axis", b.rows(|f| [f.y_axis.x, f.y_axis.y]))
        .f("heading", b.col(|f| f.lambda))
        .f("cop_distance", b.col(|f| f.cop_distance))
        .f("t", b.col(|f| f.t))
        .b("valid", b.valid())
        .put("error", Col::S(b.errors));
    t.into_dict(py)
}

/// The saddle space of each posture: frame, CoM/XCoM in SS, potential (eq. 2–4) and
/// BoS margins (eq. 9).
#[pyfunction]
#[pyo3(signature = (left, right, h_left, h_right, com, com_velocity, mass, *, settings=None, errors="raise"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn saddle_evaluate<'py>(
    py: Python<'py>,
    left: &Bound<'py, PyAny>,
    right: &Bound<'py, PyAny>,
    h_left: &Bound<'py, PyAny>,
    h_right: &Bound<'py, PyAny>,
    com: &Bound<'py, PyAny>,
    com_velocity: &Bound<'py, PyAny>,
    mass: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyAny>>,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let on_error = OnError::parse(errors)?;
    let sp = space(settings)?;
    let l = rows::<2>("left", left)?;
    let r = rows::<2>("right", right)?;
    let c = rows::<3>("com", com)?;
    let v = rows::<3>("com_velocity", com_velocity)?;
    let n = l.len();
    same_length(
        n,
        &[
            ("right", r.len()),
            ("com", c.len()),
            ("com_velocity", v.len()),
        ],
    )?;
    let hl = column("h_left", h_left, n)?;
    let hr = column("h_right", h_right, n)?;
    let m = column("mass", mass, n)?;
    let (cols, valid, errors) = run_into(
        py,
        n,
        on_error,
        |i| {
            sp.evaluate(&SaddleInput {
                left: v2(l[i]),
                right: v2(r[i]),
                h_left: hl[i],
                h_right: hr[i],
                com: v3(c[i]),
                com_velocity: v3(v[i]),
                mass: m[i],
            })
        },
        SaddleColumns::with_capacity(n),
        |cols, s| cols.push(s),
    )?;
    let t = cols.into_table(valid, errors);
    t.into_dict(py)
}

/// Signed distance of arbitrary ground points to the BoS border of each posture (eq. 9).
#[pyfunction]
#[pyo3(signature = (left, right, h_left, h_right, points, *, settings=None, errors="raise"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bos_margin<'py>(
    py: Python<'py>,
    left: &Bound<'py, PyAny>,
    right: &Bound<'py, PyAny>,
    h_left: &Bound<'py, PyAny>,
    h_right: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyAny>>,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let on_error = OnError::parse(errors)?;
    let sp = space(settings)?;
    let d_h = sp.settings().heel_to_cop;
    let l = rows::<2>("left", left)?;
    let r = rows::<2>("right", right)?;
    let p = rows::<2>("points", points)?;
    let n = l.len();
    same_length(n, &[("right", r.len()), ("points", p.len())])?;
    let hl = column("h_left", h_left, n)?;
    let hr = column("h_right", h_right, n)?;
    let b = run(py, n, on_error, |i| {
        let f = sp.frame(v2(l[i]), v2(r[i]), hl[i], hr[i])?;
        let pt = v2(p[i]);
        if !(pt.x.is_finite() && pt.y.is_finite()) {
            return Err(poise_saddle::SaddleError::NonFinite(
                poise_saddle::Quantity::Point,
            ));
        }
        let bos = BaseOfSupport::new(&f, d_h);
        let pss = f.to_saddle(pt);
        Ok((pss, bos.margin(&f, pss)))
    })?;
    let mut t = Table::default();
    t.fk("point_ss", b.rows(|(p, _)| [p.x, p.y]))
        .b("inside", b.flag(|(_, m)| m.inside))
        .f("margin", b.col(|(_, m)| m.distance))
        .fk("nearest", b.rows(|(_, m)| [m.nearest_ts.x, m.nearest_ts.y]))
        .fk(
            "nearest_ss",
            b.rows(|(_, m)| [m.nearest_ss.x, m.nearest_ss.y]),
        )
        .b("valid", b.valid())
        .put("error", Col::S(b.errors));
    t.into_dict(py)
}

/// Hof's extrapolated CoM XCoM = c + v/ω0 with ω0 = sqrt(g/l), per row (m, ground plane).
#[pyfunction]
#[pyo3(signature = (com, com_velocity, length, *, gravity=poise_saddle::STANDARD_GRAVITY))]
pub(crate) fn extrapolated_com<'py>(
    py: Python<'py>,
    com: &Bound<'py, PyAny>,
    com_velocity: &Bound<'py, PyAny>,
    length: &Bound<'py, PyAny>,
    gravity: f64,
) -> Result<Bound<'py, numpy::PyArray2<f64>>> {
    let c = rows::<3>("com", com)?;
    let v = rows::<3>("com_velocity", com_velocity)?;
    let n = c.len();
    same_length(n, &[("com_velocity", v.len())])?;
    let l = column("length", length, n)?;
    let b = run(py, n, OnError::Raise, |i| {
        let w = natural_frequency(gravity, l[i]);
        if !(w.is_finite() && w > 0.0) {
            return Err("pendulum length l (m) and gravity must be finite and > 0");
        }
        let x = xcom(v3(c[i]).xy(), v3(v[i]).xy(), w);
        if x.x.is_finite() && x.y.is_finite() {
            Ok([x.x, x.y])
        } else {
            Err("CoM position (m) or velocity (m/s) is not finite")
        }
    })?;
    let out: Vec<f64> = b.rows(|x| *x).into_iter().flatten().collect();
    crate::arrays::array2(py, n, 2, out)
}

/// h_CoM,i = sqrt(h_i² − |c_xy − p_i|²) per row (eq. 3), NaN where out of reach.
#[pyfunction]
pub(crate) fn leg_heights<'py>(
    py: Python<'py>,
    cop: &Bound<'py, PyAny>,
    leg_length: &Bound<'py, PyAny>,
    com: &Bound<'py, PyAny>,
) -> Result<Bound<'py, PyDict>> {
    let p = rows::<2>("cop", cop)?;
    let c = rows::<2>("com", com)?;
    let n = p.len();
    same_length(n, &[("com", c.len())])?;
    let h = column("leg_length", leg_length, n)?;
    let out: Vec<LegHeight> = py.detach(|| {
        (0..n)
            .map(|i| leg_height(v2(p[i]), h[i], v2(c[i])))
            .collect()
    });
    let mut t = Table::default();
    t.f(
        "h_com",
        out.iter()
            .map(|x| match x {
                LegHeight::Within(h) => *h,
                LegHeight::OutOfReach { .. } => f64::NAN,
            })
            .collect(),
    )
    .f(
        "overshoot",
        out.iter()
            .map(|x| match x {
                LegHeight::Within(_) => 0.0,
                LegHeight::OutOfReach { overshoot } => *overshoot,
            })
            .collect(),
    );
    t.into_dict(py)
}

/// The CoM trajectory of eq. 5–7 sampled at times `t` (s).
#[pyfunction]
#[pyo3(signature = (t, *, settings=None))]
pub(crate) fn gait_trajectory<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyAny>>,
) -> Result<Bound<'py, PyDict>> {
    let gs: GaitSettings = merged("settings", settings)?;
    let traj = poise_saddle::ComTrajectory::new(gs)?;
    let ts = vector("t", t)?;
    let b = run(py, ts.len(), OnError::Raise, |i| traj.sample(ts[i]))?;
    let mut out = Table::default();
    out.f("t", b.col(|s| s.t))
        .fk("com", b.rows(|s| [s.com.x, s.com.y, s.com.z]))
        .fk(
            "com_velocity",
            b.rows(|s| [s.com_velocity.x, s.com_velocity.y, s.com_velocity.z]),
        )
        .fk("left", b.rows(|s| [s.left.x, s.left.y]))
        .fk("right", b.rows(|s| [s.right.x, s.right.y]))
        .put(
            "stance",
            Col::Code(
                b.items
                    .iter()
                    .flatten()
                    .map(|s| side_code(s.stance))
                    .collect(),
            ),
        )
        .put(
            "support",
            Col::Code(
                b.items
                    .iter()
                    .flatten()
                    .map(|s| side_code(s.support))
                    .collect(),
            ),
        )
        .put(
            "step_index",
            Col::I(b.items.iter().flatten().map(|s| s.step_index).collect()),
        )
        .b("swing_clamped", b.flag(|s| s.swing_clamped));
    out.into_dict(py)
}

/// The documented defaults of a settings struct, as a dict (`which`: "saddle", "gait").
pub(crate) fn saddle_defaults<'py>(
    py: Python<'py>,
    which: &str,
) -> Result<Option<Bound<'py, PyAny>>> {
    Ok(match which {
        "saddle" => Some(to_dict(py, which, &SaddleSettings::default())?),
        "gait" => Some(to_dict(py, which, &GaitSettings::default())?),
        _ => None,
    })
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(saddle_frame, m)?)?;
    m.add_function(wrap_pyfunction!(saddle_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(bos_margin, m)?)?;
    m.add_function(wrap_pyfunction!(extrapolated_com, m)?)?;
    m.add_function(wrap_pyfunction!(leg_heights, m)?)?;
    m.add_function(wrap_pyfunction!(gait_trajectory, m)?)?;
    Ok(())
}
