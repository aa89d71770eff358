//! poise-fpe over arrays: LIPM capture point, planar FPE (Wight 2008) and the step
//! advisor with the SFPE (Menga 2021) — one step, or not enough.

use nalgebra::Vector3;
use poise_fpe::{
    Body, PlanarState, SfpeStatus, StepAdvisor, StepInput, StepRequirement, StepSettings,
    StepSource, capture_point, fpe2d,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{Col, Table, column, rows, same_length};
use crate::batch::{OnError, run};
use crate::error::{Error, Result};
use crate::settings::merged;

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Names of the SFPE statuses, in code order.
pub(crate) const SFPE_STATUS: [&str; 7] = [
    "one_step",
    "no_step_needed",
    "energy_short",
    "beyond_step_bound",
    "momentum_unbalanced",
    "no_convergence",
    "not_falling",
];

/// Names of the step requirements, in code order.
pub(crate) const REQUIREMENT: [&str; 3] = ["not_required", "step", "not_enough"];

fn status_code(s: SfpeStatus) -> i8 {
    match s {
        SfpeStatus::OneStep => 0,
        SfpeStatus::NoStepNeeded => 1,
        SfpeStatus::EnergyShort => 2,
        SfpeStatus::BeyondStepBound => 3,
        SfpeStatus::MomentumUnbalanced => 4,
        SfpeStatus::NoConvergence => 5,
        SfpeStatus::NotFalling => 6,
        #[allow(unreachable_patterns)]
        _ => -1,
    }
}

/// LIPM capture point ξ = c + ċ/ω0, ω0 = sqrt(g/(c_z − ground_z)) (Koolen 2012 eq. 9).
#[pyfunction]
#[pyo3(signature = (com, com_velocity, *, ground_z=0.0, gravity=poise_fpe::STANDARD_GRAVITY, errors="raise"))]
pub(crate) fn capture_points<'py>(
    py: Python<'py>,
    com: &Bound<'py, PyAny>,
    com_velocity: &Bound<'py, PyAny>,
    ground_z: f64,
    gravity: f64,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let c = rows::<3>("com", com)?;
    let v = rows::<3>("com_velocity", com_velocity)?;
    same_length(c.len(), &[("com_velocity", v.len())])?;
    let b = run(py, c.len(), OnError::parse(errors)?, |i| {
        capture_point(&v3(c[i]), &v3(v[i]), ground_z, gravity)
    })?;
    let mut t = Table::default();
    t.fk("capture_point", b.rows(|(x, _)| [x.x, x.y]))
        .f("omega0", b.col(|(_, w)| *w))
        .b("valid", b.valid())
        .put("error", Col::S(b.errors));
    t.into_dict(py)
}

/// Planar foot placement estimator (Wight 2008) per row: pivot-relative CoM x, height h
/// (m), velocities vx, vz (m/s), for a body of `mass` (kg) and central `inertia` (kg m²).
#[pyfunction]
#[pyo3(signature = (x, h, vx, vz, *, mass, inertia, gravity=poise_fpe::STANDARD_GRAVITY, errors="raise"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn fpe_planar<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    h: &Bound<'py, PyAny>,
    vx: &Bound<'py, PyAny>,
    vz: &Bound<'py, PyAny>,
    mass: f64,
    inertia: f64,
    gravity: f64,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let xs = crate::arrays::vector("x", x)?;
    let n = xs.len();
    let hs = column("h", h, n)?;
    let vxs = column("vx", vx, n)?;
    let vzs = column("vz", vz, n)?;
    let b = run(py, n, OnError::parse(errors)?, |i| {
        let st = PlanarState {
            x: xs[i],
            h: hs[i],
            vx: vxs[i],
            vz: vzs[i],
        };
        fpe2d(&st, mass, inertia, gravity)
    })?;
    let mut t = Table::default();
    t.f("distance", b.col(|f| f.distance))
        .f("from_pivot", b.col(|f| f.from_pivot))
        .f("leg_angle", b.col(|f| f.leg_angle))
        .f("rate_after", b.col(|f| f.rate_after))
        .f("kinetic_before", b.col(|f| f.kinetic_before))
        .f("kinetic_after", b.col(|f| f.kinetic_after))
        .b("valid", b.valid())
        .put("error", Col::S(b.errors));
    t.into_dict(py)
}

/// The step advisor per row: capture point and regions, planar FPE, SFPE, and whether one
/// step recovers balance (`requirement`: not_required / step / not_enough).
#[pyfunction]
#[pyo3(signature = (pivot, com, com_velocity, heading, *, mass=75.0, height=1.75, settings=None, errors="raise"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn step_advice<'py>(
    py: Python<'py>,
    pivot: &Bound<'py, PyAny>,
    com: &Bound<'py, PyAny>,
    com_velocity: &Bound<'py, PyAny>,
    heading: &Bound<'py, PyAny>,
    mass: f64,
    height: f64,
    settings: Option<&Bound<'py, PyAny>>,
    errors: &str,
) -> Result<Bound<'py, PyDict>> {
    let body = Body::anthropometric(mass, height).map_err(|e| Error::settings("mass/height", e))?;
    let s: StepSettings = merged("settings", settings)?;
    let adv = StepAdvisor::new(body, s).map_err(|e| Error::settings("settings", e))?;
    let p = rows::<3>("pivot", pivot)?;
    let c = rows::<3>("com", com)?;
    let v = rows::<3>("com_velocity", com_velocity)?;
    let n = p.len();
    same_length(n, &[("com", c.len()), ("com_velocity", v.len())])?;
    let hd = column("heading", heading, n)?;
    let b = run(py, n, OnError::parse(errors)?, |i| {
        adv.assess(&StepInput {
            pivot: v3(p[i]),
            com: v3(c[i]),
            com_velocity: v3(v[i]),
            heading: hd[i],
        })
    })?;
    let req = |a: &poise_fpe::StepAdvice| match a.requirement {
        StepRequirement::NotRequired => (0, [f64::NAN; 2], -1),
        StepRequirement::Step { location, source } => (
            1,
            [location.x, location.y],
            match source {
                StepSource::Sfpe => 0,
                StepSource::Fpe2d => 1,
                #[allow(unreachable_patterns)]
                _ => -1,
            },
        ),
        StepRequirement::NotEnough => (2, [f64::NAN; 2], -1),
        #[allow(unreachable_patterns)]
        _ => (-1, [f64::NAN; 2], -1),
    };
    let codes = |f: &dyn Fn(&poise_fpe::StepAdvice) -> i8| -> Vec<i8> {
        b.items.iter().map(|a| a.as_ref().map_or(-1, f)).collect()
    };
    let mut t = Table::default();
    t.fk(
        "capture_point",
        b.rows(|a| [a.capture_point.x, a.capture_point.y]),
    )
    .f("omega0", b.col(|a| a.capture.omega0))
    .f("icp_distance", b.col(|a| a.capture.icp_distance))
    .f(
        "steps_needed",
        b.col(|a| a.capture.steps_needed.map_or(f64::NAN, f64::from)),
    )
    .fk(
        "fpe2d_point",
        b.rows(|a| [a.fpe2d_point.x, a.fpe2d_point.y]),
    )
    .f("fpe2d_distance", b.col(|a| a.fpe2d.distance))
    .put(
        "sfpe_status",
        Col::Code(codes(&|a| status_code(a.sfpe.status))),
    )
    .fk("sfpe_point", b.rows(|a| [a.sfpe_point.x, a.sfpe_point.y]))
    .f("sfpe_step_length", b.col(|a| a.sfpe.step.step_length))
    .f("sfpe_time_to_impact", b.col(|a| a.sfpe.step.time_to_impact))
    .put("requirement", Col::Code(codes(&|a| req(a).0)))
    .fk("step_location", b.rows(|a| req(a).1))
    .put("step_source", Col::Code(codes(&|a| req(a).2)))
    .b("valid", b.valid())
    .put("error", Col::S(b.errors));
    t.into_dict(py)
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(capture_points, m)?)?;
    m.add_function(wrap_pyfunction!(fpe_planar, m)?)?;
    m.add_function(wrap_pyfunction!(step_advice, m)?)?;
    Ok(())
}
