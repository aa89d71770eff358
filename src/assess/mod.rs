//! The per-sample assessment: [`Assessor::assess`] turns a [`Sample`] into a
//! [`Verdict`].

mod classify;
mod polygon;
mod settings;
mod step;
mod validate;

pub use polygon::{SupportPolygon, support_polygon};
pub use settings::AssessorSettings;

use nalgebra::{Vector2, Vector3};
use poise_saddle::{SaddleInput, SaddleSpace, SaddleSummary};

use crate::Side;
use crate::error::SettingsError;
use crate::sample::{Contact, Sample, side_index};
use crate::subject::Subject;
use crate::verdict::{Input, Reason, Verdict};

/// The balance assessor: validated settings and subject, plus the little state a stream
/// needs (previous time and CoM, last measured step width). No heap; `Copy`.
///
/// Call order: [`Assessor::new`] once, then [`Assessor::assess`] once per sample in
/// time order (a sample whose time does not increase is rejected as invalid-input and
/// leaves the state unchanged), [`Assessor::reset`] between trials.
#[derive(Clone, Copy, Debug)]
pub struct Assessor {
    settings: AssessorSettings,
    subject: Subject,
    space: SaddleSpace,
    fpe: Option<poise_fpe::StepAdvisor>,
    last_t: Option<f64>,
    last_com: Option<(f64, Vector3<f64>)>,
    step_width: f64,
    /// The support polygon of the sample being assessed: rebuilt from scratch on every
    /// sample (no state carried), kept here so that its ~700 bytes are not zeroed anew
    /// per sample.
    support: SupportPolygon,
}

impl Assessor {
    /// Validates `settings` and `subject`.
    ///
    /// # Errors
    /// The first invalid field of either.
    pub fn new(settings: AssessorSettings, subject: Subject) -> Result<Self, SettingsError> {
        settings.validate()?;
        subject.validate()?;
        let mut saddle = settings.saddle;
        saddle.heel_to_cop = subject.heel_to_cop;
        let space = SaddleSpace::new(saddle)?;
        let fpe = if settings.use_fpe {
            let mut fs = poise_fpe::StepSettings::default();
            fs.capture.max_step_length = settings.max_step_per_height * subject.height;
            fs.capture.gravity = settings.saddle.gravity;
            poise_fpe::Body::anthropometric(subject.mass, subject.height)
                .and_then(|b| poise_fpe::StepAdvisor::new(b, fs))
                .ok()
        } else {
            None
        };
        Ok(Self {
            settings,
            subject,
            space,
            fpe,
            last_t: None,
            last_com: None,
            step_width: settings.default_step_width,
            support: SupportPolygon::default(),
        })
    }

    /// The settings in use.
    #[must_use]
    pub fn settings(&self) -> &AssessorSettings {
        &self.settings
    }

    /// The subject in use.
    #[must_use]
    pub fn subject(&self) -> &Subject {
        &self.subject
    }

    /// The stream state carried from one sample to the next: everything besides the
    /// settings and subject that [`Assessor::assess`] reads. Two assessors with the same
    /// settings, subject and stream state give the same verdicts on the same samples —
    /// the seam test a chunked (parallel) run over one recording needs.
    #[must_use]
    pub fn stream_state(&self) -> StreamState {
        StreamState {
            last_t: self.last_t,
            last_com: self.last_com,
            step_width: self.step_width,
        }
    }

    /// Continues from `state`, as if the samples that led to it had just been assessed.
    pub fn resume(&mut self, state: StreamState) {
        self.last_t = state.last_t;
        self.last_com = state.last_com;
        self.step_width = state.step_width;
    }

    /// Forgets the stream state (previous sample, measured step width).
    pub fn reset(&mut self) {
        self.last_t = None;
        self.last_com = None;
        self.step_width = self.settings.default_step_width;
    }

    /// Assesses one sample. Never panics, never allocates; unusable input gives an
    /// invalid-input verdict whose reason names the problem.
    #[must_use]
    pub fn assess(&mut self, s: &Sample) -> Verdict {
        // One verdict, filled in place and returned on every path: it is a few hundred
        // bytes, and a second value (an early return) would make the return a copy.
        let mut v = Verdict::invalid(s.t, Reason::XcomInside);
        match self.check_time(s.t) {
            Err(reason) => v.reason = reason,
            Ok(()) => {
                self.last_t = Some(s.t);
                if let Err(reason) = self.evaluate(s, &mut v) {
                    v = Verdict::invalid(s.t, reason);
                }
                v.substitutions = s.substitutions;
                v.missing = s.missing;
            }
        }
        v
    }

    /// The time must be finite and increase from sample to sample.
    fn check_time(&self, t: f64) -> Result<(), Reason> {
        if !t.is_finite() {
            return Err(Reason::NotFinite(Input::Time));
        }
        match self.last_t {
            Some(prev) if t <= prev => Err(Reason::TimeNotIncreasing),
            _ => Ok(()),
        }
    }

    fn evaluate(&mut self, s: &Sample, v: &mut Verdict) -> Result<(), Reason> {
        // `first` walks every role; the emptiness test is one compare.
        if !s.missing.is_empty()
            && let Some(role) = s.missing.first()
        {
            return Err(Reason::MissingMarker(role));
        }
        validate::sample(s, self.settings.max_speed)?;
        // The two calls of the per-sample path first, while no number is live: every
        // value live across a call is spilled and reloaded (on every sample, where LLVM
        // puts the spills). Both depend on the sample and the subject only; on a sample
        // rejected below they are wasted, which does not change its verdict.
        polygon::support_polygon(&mut self.support, s, &self.subject);
        // The heel-strike extension calls libm's sine.
        let (h_left, h_right) = (
            self.leg_length(s, Side::Left),
            self.leg_length(s, Side::Right),
        );
        let velocity = self.velocity(s)?;
        let left = s.feet[0].cop.xy();
        let right = s.feet[1].cop.xy();
        // Squared: no root on the way to the saddle space.
        let ft = self.settings.feet_together;
        if (left - right).norm_squared() < ft * ft {
            return Err(Reason::FeetTogether);
        }
        let input = SaddleInput {
            left,
            right,
            h_left,
            h_right,
            com: s.com,
            com_velocity: velocity,
            mass: self.subject.mass,
        };
        let state = self
            .space
            .evaluate_summary(&input)
            .map_err(validate::saddle_reason)?;
        let phase = s.phase();
        if phase == crate::SupportPhase::Double {
            let w = crate::math::abs(left.y - right.y);
            if w.is_finite() && w > self.settings.feet_together {
                self.step_width = w;
            }
        }
        fill_saddle(v, &state);
        v.phase = phase;
        for side in [Side::Left, Side::Right] {
            let i = side_index(side);
            let sign = if side == Side::Left { 1.0 } else { -1.0 };
            if let (Some(m), Some(f)) = (v.mos_ml.get_mut(i), s.feet.get(i)) {
                *m = sign * (f.cop.y - state.xcom.y);
            }
        }
        classify::finish(self, s, &state, velocity, &self.support, v);
        Ok(())
    }

    /// CoM velocity: the sample's, else a backward difference with the previous sample.
    fn velocity(&mut self, s: &Sample) -> Result<Vector3<f64>, Reason> {
        let prev = self.last_com.replace((s.t, s.com));
        match (s.com_velocity, prev) {
            (Some(v), _) => Ok(v),
            (None, Some((t0, c0))) if s.t > t0 => Ok((s.com - c0) / (s.t - t0)),
            _ => Err(Reason::NoVelocity),
        }
    }

    /// Pendulum length of `side`: h_iF0, extended by eq. 8 during heel contact.
    fn leg_length(&self, s: &Sample, side: Side) -> f64 {
        let base = self.subject.leg_length(side);
        let Some(f) = s.feet.get(side_index(side)) else {
            return base;
        };
        if self.settings.heel_strike_extension && f.contact == Contact::Heel && f.pitch.is_finite()
        {
            poise_saddle::heel_strike_leg_length(base, self.subject.heel_to_cop, f.pitch.max(0.0))
                .unwrap_or(base)
        } else {
            base
        }
    }

    pub(crate) fn max_step_length(&self) -> f64 {
        self.settings.max_step_per_height * self.subject.height
    }

    pub(crate) fn space(&self) -> &SaddleSpace {
        &self.space
    }

    pub(crate) fn step_width(&self) -> f64 {
        self.step_width
    }
}

/// What an [`Assessor`] carries between samples ([`Assessor::stream_state`],
/// [`Assessor::resume`]). `PartialEq` compares the values exactly (a NaN never compares
/// equal, which only makes a seam test conservative).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamState {
    /// Time of the last accepted sample (s), `None` before the first.
    pub last_t: Option<f64>,
    /// Time (s) and CoM (m, TS) of the last sample that reached the velocity estimate.
    pub last_com: Option<(f64, Vector3<f64>)>,
    /// Last measured step width (m), the default before the first double support.
    pub step_width: f64,
}

fn arr(v: Vector2<f64>) -> [f64; 2] {
    [v.x, v.y]
}

fn fill_saddle(v: &mut Verdict, st: &SaddleSummary) {
    v.saddle_point = arr(st.frame.origin);
    v.saddle_heading = st.frame.lambda;
    v.cop_distance = st.frame.cop_distance;
    v.com_ss = [st.com_ss.x, st.com_ss.y];
    v.com_velocity_ss = [st.com_velocity_ss.x, st.com_velocity_ss.y];
    v.xcom = arr(st.xcom);
    v.xcom_ss = arr(st.xcom_ss);
    v.omega0 = st.omega0;
    if let poise_saddle::PotentialStatus::Supported(p) = st.potential {
        v.potential_energy = p.energy;
        v.model_com_height = p.h_com;
    }
    v.com_margin = st.com_margin;
    v.xcom_margin = st.xcom_margin;
}
