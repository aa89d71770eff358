//! The per-sample entry point: CoM state + stance pivot → capture point, capture
//! regions, 2-D FPE, SFPE and one step requirement. Bounded time (iteration caps
//! only), no allocation, no panic on any `f64`.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::body::Body;
use crate::capture::{CaptureRegions, CaptureSettings, capture_point, capture_regions};
use crate::error::{FpeError, Quantity, finite};
use crate::fpe2d::{Fpe2d, PlanarState, fpe2d};
use crate::math::{cos, hypot, sin};
use crate::recovery::{RecoveryModel, sip_from_cog};
use crate::sfpe::{self, SfpeHint, SfpeResult, SfpeSettings, SfpeStatus};

/// One sample: where the CoM is and how it moves, relative to the stance pivot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepInput {
    /// Stance pivot (ankle / CoP on the ground) (m, world).
    pub pivot: Vector3<f64>,
    /// CoM position (m, world).
    pub com: Vector3<f64>,
    /// CoM velocity (m/s, world).
    pub com_velocity: Vector3<f64>,
    /// Heading (yaw) of the body, the way it faces (rad, world).
    pub heading: f64,
}

/// Settings of [`StepAdvisor`], with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepSettings {
    /// Capture point / capture regions (l_max, Δt_s, r_max, g). `max_step_length` also
    /// bounds the FPE and SFPE steps.
    pub capture: CaptureSettings,
    /// SFPE bounds and solver (its `max_step_length` is overridden by `capture`'s).
    pub sfpe: SfpeSettings,
    /// Reorient the body to model (a)/(b) as §6 does (default `true`).
    pub reorient: bool,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            capture: CaptureSettings::default(),
            sfpe: SfpeSettings::default(),
            reorient: true,
        }
    }
}

impl StepSettings {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        self.capture.validate()?;
        self.sfpe.validate()
    }
}

/// Where the step must go, if anywhere.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum StepRequirement {
    /// No step needed: the estimate lies within the support radius of the pivot.
    NotRequired,
    /// One step at `location` (m, world ground point) recovers balance.
    Step {
        /// Landing point (m, world).
        location: Vector2<f64>,
        /// Which estimator gave it.
        source: StepSource,
    },
    /// No single step within the bounds suffices.
    NotEnough,
}

/// The estimator behind a [`StepRequirement::Step`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum StepSource {
    /// The SFPE of Menga 2021 (3-D, inertia, impact in the future).
    Sfpe,
    /// The planar FPE of Wight 2008 (impact now), when the SFPE has no answer.
    Fpe2d,
}

/// Everything known about the next step for one sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepAdvice {
    /// LIPM capture point ξ (m, world ground point).
    pub capture_point: Vector2<f64>,
    /// 0/1/2-step capture regions about the pivot.
    pub capture: CaptureRegions,
    /// Planar FPE in the vertical plane of the horizontal CoM velocity.
    pub fpe2d: Fpe2d,
    /// Planar FPE landing point (m, world ground point).
    pub fpe2d_point: Vector2<f64>,
    /// Model (a)/(b) picked by the 45° rule.
    pub model: RecoveryModel,
    /// The SFPE (status, step relative to the pivot).
    pub sfpe: SfpeResult,
    /// The SFPE landing point (m, world ground point).
    pub sfpe_point: Vector2<f64>,
    /// The verdict.
    pub requirement: StepRequirement,
}

/// The per-sample step estimator: a body and settings, validated once.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepAdvisor {
    /// The body (mass, central inertia).
    pub body: Body,
    /// The settings.
    pub settings: StepSettings,
}

impl StepAdvisor {
    /// Validates the body and settings.
    pub fn new(body: Body, settings: StepSettings) -> Result<Self, FpeError> {
        body.validate()?;
        settings.validate()?;
        Ok(Self { body, settings })
    }

    /// Assesses one sample. `Err` only for unusable input (non-finite, CoM not above
    /// the pivot, tilt ≥ 1.2 rad).
    pub fn assess(&self, input: &StepInput) -> Result<StepAdvice, FpeError> {
        let p = self.parts(input, None, false)?;
        let f2 = fpe2d(
            &p.planar,
            self.body.mass,
            p.i_perp,
            self.settings.capture.gravity,
        )?;
        let fpe2d_point = input.com.xy() + p.dir * f2.distance;
        let requirement = self.verdict(&p, fpe2d_point);
        Ok(StepAdvice {
            capture_point: p.xi,
            capture: p.capture,
            fpe2d: f2,
            fpe2d_point,
            model: p.model,
            sfpe: p.sfpe,
            sfpe_point: p.sfpe_point,
            requirement,
        })
    }

    /// Only [`StepAdvice::requirement`] of [`StepAdvisor::assess`], the same value and the
    /// same `Err` cases, without the planar FPE's solve unless the verdict falls back to it
    /// (the SFPE found no step and did not rule one out).
    pub fn requirement(&self, input: &StepInput) -> Result<StepRequirement, FpeError> {
        self.requirement_with(input, None)
    }

    /// [`StepAdvisor::requirement`] with the SFPE warm-started from `hint`, the previous
    /// sample's root ([`crate::sfpe_warm`]): the same requirement to the solver's
    /// tolerance, in fewer residual evaluations when consecutive samples are close (a
    /// stream, 1–10 ms apart). Keep one hint per stream ([`SfpeHint::default`] to start
    /// or after a gap); it is updated in place.
    pub fn requirement_warm(
        &self,
        input: &StepInput,
        hint: &mut SfpeHint,
    ) -> Result<StepRequirement, FpeError> {
        self.requirement_with(input, Some(hint))
    }

    fn requirement_with(
        &self,
        input: &StepInput,
        hint: Option<&mut SfpeHint>,
    ) -> Result<StepRequirement, FpeError> {
        let p = self.parts(input, hint, true)?;
        let point = if falls_back(p.sfpe.status) {
            let g = self.settings.capture.gravity;
            let f2 = fpe2d(&p.planar, self.body.mass, p.i_perp, g)?;
            input.com.xy() + p.dir * f2.distance
        } else {
            Vector2::repeat(f64::NAN) // not read by `verdict`
        };
        Ok(self.verdict(&p, point))
    }

    /// Everything but the planar FPE's solve (its input checks included); with
    /// `verdict_only` the SFPE's step holds only what the verdict reads.
    fn parts(
        &self,
        input: &StepInput,
        hint: Option<&mut SfpeHint>,
        verdict_only: bool,
    ) -> Result<Parts, FpeError> {
        let s = &self.settings;
        if input.pivot.iter().any(|x| !x.is_finite()) {
            return Err(FpeError::NotFinite(Quantity::Pivot));
        }
        finite(input.heading, Quantity::Heading)?;
        let g = s.capture.gravity;
        let (xi, w0) = capture_point(&input.com, &input.com_velocity, input.pivot.z, g)?;
        let ankle = input.pivot.xy();
        let capture = capture_regions(&xi, &ankle, w0, &s.capture)?;
        let rel = input.com - input.pivot;
        let v = input.com_velocity;
        // Planar FPE in the plane of the horizontal velocity (or of the CoM offset).
        let vh = hypot(v.x, v.y);
        let (ux, uy) = if vh > 0.0 {
            (v.x / vh, v.y / vh)
        } else {
            let rh = hypot(rel.x, rel.y);
            if rh > 0.0 {
                (rel.x / rh, rel.y / rh)
            } else {
                (cos(input.heading), sin(input.heading))
            }
        };
        let axis = Vector3::new(-uy, ux, 0.0);
        // R_z(−heading) · axis, written out (axis has no z component).
        let (sh, ch) = crate::math::sin_cos(-input.heading);
        let body_axis = Vector3::new(ch * axis.x - sh * axis.y, sh * axis.x + ch * axis.y, 0.0);
        let i_perp = body_axis.dot(&(self.body.inertia * body_axis)).max(0.0);
        let planar = PlanarState {
            x: rel.x * ux + rel.y * uy,
            h: rel.z,
            vx: vh,
            vz: v.z,
        };
        crate::fpe2d::check(&planar, self.body.mass, i_perp, g)?;
        let from_cog = sip_from_cog(&self.body, &rel, &v, input.heading, g, s.reorient)?;
        let mut sfpe_settings = s.sfpe;
        sfpe_settings.max_step_length = s.capture.max_step_length;
        let sfpe = if from_cog.state.theta < 1.2 {
            let (sip, st) = (&from_cog.sip, &from_cog.state);
            match (hint, verdict_only) {
                (h, true) => sfpe::solve_for_verdict(sip, st, &sfpe_settings, h)?,
                (Some(h), false) => sfpe::solve_warm(sip, st, &sfpe_settings, h)?,
                (None, false) => sfpe::solve(sip, st, &sfpe_settings)?,
            }
        } else {
            return Err(FpeError::OutOfRange(Quantity::ComPosition));
        };
        Ok(Parts {
            xi,
            capture,
            ankle,
            dir: Vector2::new(ux, uy),
            planar,
            i_perp,
            model: from_cog.model,
            sfpe_point: ankle + sfpe.step.landing.xy(),
            sfpe,
        })
    }

    /// The verdict from the SFPE, else (see [`falls_back`]) the planar FPE's landing
    /// point `fpe2d_point`.
    fn verdict(&self, p: &Parts, fpe2d_point: Vector2<f64>) -> StepRequirement {
        let s = &self.settings;
        let r = s.capture.support_radius;
        match p.sfpe.status {
            SfpeStatus::OneStep if p.sfpe.step.step_length <= r => StepRequirement::NotRequired,
            SfpeStatus::OneStep => StepRequirement::Step {
                location: p.sfpe_point,
                source: StepSource::Sfpe,
            },
            SfpeStatus::NoStepNeeded => StepRequirement::NotRequired,
            SfpeStatus::BeyondStepBound => StepRequirement::NotEnough,
            _ => {
                let d = (fpe2d_point - p.ankle).norm();
                if d <= r {
                    StepRequirement::NotRequired
                } else if d <= s.capture.max_step_length {
                    StepRequirement::Step {
                        location: fpe2d_point,
                        source: StepSource::Fpe2d,
                    }
                } else {
                    StepRequirement::NotEnough
                }
            }
        }
    }
}

/// Whether the verdict for this SFPE status is the planar FPE's.
fn falls_back(status: SfpeStatus) -> bool {
    !matches!(
        status,
        SfpeStatus::OneStep | SfpeStatus::NoStepNeeded | SfpeStatus::BeyondStepBound
    )
}

/// The advisor's intermediate results for one sample.
struct Parts {
    xi: Vector2<f64>,
    capture: CaptureRegions,
    ankle: Vector2<f64>,
    /// Unit direction of the planar FPE's plane (world, horizontal).
    dir: Vector2<f64>,
    planar: PlanarState,
    i_perp: f64,
    model: RecoveryModel,
    sfpe: SfpeResult,
    sfpe_point: Vector2<f64>,
}
