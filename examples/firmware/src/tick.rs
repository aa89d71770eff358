//! The 1 kHz control tick: assess one sample (every tick), run one preview-control step
//! (every [`PREVIEW_DECIMATION`]-th tick).
//!
//! Call order: [`Controller::new`] once at start-up (it solves the preview gains: a
//! DARE, milliseconds, not for the tick), then [`Controller::tick`] once per millisecond
//! with samples in time order.
//!
//! Why the preview step is decimated: Kajita's controller (seed 001 eq. 3.35) costs one
//! multiply-add per axis per preview sample. At the reference T = 5 ms and a 1.6 s
//! horizon that is N_L = 320 samples; run at 1 kHz with the same horizon it would be
//! 1600, i.e. 3200 double-precision multiply-adds per tick, and the Cortex-M4F has no
//! double-precision FPU (f64 is soft-float, tens of cycles per operation). So the
//! preview runs at 200 Hz, phase-locked to the tick, and its output is held between
//! steps — the usual multi-rate layout of a walking controller.

use nalgebra::Vector2;
use poise::{Assessor, AssessorSettings, Sample, SettingsError, Subject, Verdict};
use poise_zmp::{PreviewController, PreviewOutput, PreviewSettings, ZmpError};

/// Tick period (s): 1 kHz.
pub const TICK_DT: f64 = 0.001;

/// The preview step runs every this many ticks: T = 5 ms, the reference sample time of
/// DESIGN §4.
pub const PREVIEW_DECIMATION: u32 = 5;

/// Preview horizon N_L (samples of T = 5 ms): 320 = 1.6 s, DESIGN §4.
pub const PREVIEW_HORIZON: usize = 320;

/// What one tick consumes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickInput {
    /// The posture to assess (TS frame, SI units).
    pub sample: Sample,
    /// The ZMP reference p_ref(k + N_L + 1) (m, ground plane) for the preview step, from
    /// the gait planner. Read only on preview ticks.
    pub zmp_ahead: Vector2<f64>,
}

/// What the preview controller did on this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreviewStatus {
    /// Not a preview tick: the last output is held.
    Held,
    /// One step ran (seed 001 eq. 3.35 and 3.27).
    Stepped,
    /// The step refused its input (e.g. a non-finite reference); the state is unchanged.
    Refused(ZmpError),
}

/// Everything one tick produced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutput {
    /// Tick counter (wraps at 2³²).
    pub tick: u32,
    /// The Assessor's verdict on the tick's sample.
    pub verdict: Verdict,
    /// What the preview controller did.
    pub preview_status: PreviewStatus,
    /// The latest preview output (CoM, ZMP and jerk command), held between steps;
    /// `None` until the first step.
    pub preview: Option<PreviewOutput>,
}

/// Why [`Controller::new`] failed.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SetupError {
    /// The Assessor's settings or the subject.
    Assessor(SettingsError),
    /// The preview settings or gains (or their `dt` is not
    /// [`TICK_DT`] · [`PREVIEW_DECIMATION`]).
    Preview(ZmpError),
}

impl core::fmt::Display for SetupError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SetupError::Assessor(e) => write!(f, "assessor set-up: {e}"),
            SetupError::Preview(e) => write!(f, "preview set-up: {e}"),
        }
    }
}

impl core::error::Error for SetupError {}

/// The controller state: the Assessor (stream state: previous sample, step width) and
/// the preview controller (cart-table state, error integral, reference ring buffer).
/// No heap; about 8 KiB (the 320 preview gains and references dominate).
#[derive(Clone, Debug)]
pub struct Controller {
    assessor: Assessor,
    preview: PreviewController<PREVIEW_HORIZON>,
    ticks: u32,
    last_preview: Option<PreviewOutput>,
}

impl Controller {
    /// Validates the settings, solves the preview gains and starts the CoM model at rest
    /// at `com` (m, ground plane) with every ZMP reference there.
    ///
    /// # Errors
    /// [`SetupError`] naming the bad field.
    pub fn new(
        settings: AssessorSettings,
        subject: Subject,
        preview: &PreviewSettings,
        com: Vector2<f64>,
    ) -> Result<Self, SetupError> {
        let expected = TICK_DT * f64::from(PREVIEW_DECIMATION);
        if (preview.dt - expected).abs() > 1e-12 {
            return Err(SetupError::Preview(ZmpError::InvalidSetting {
                field: "dt",
            }));
        }
        Ok(Self {
            assessor: Assessor::new(settings, subject).map_err(SetupError::Assessor)?,
            preview: PreviewController::new(preview, com).map_err(SetupError::Preview)?,
            ticks: 0,
            last_preview: None,
        })
    }

    /// The preview settings for this tick rate: the DESIGN §4 reference
    /// (T = 5 ms, Q_e = 1, R = 1e-6) at CoM height `z_c` (m).
    #[must_use]
    pub fn preview_settings(z_c: f64) -> PreviewSettings {
        PreviewSettings {
            dt: TICK_DT * f64::from(PREVIEW_DECIMATION),
            z_c,
            ..PreviewSettings::default()
        }
    }

    /// One control tick. Never panics, never allocates: unusable input gives an
    /// invalid-input verdict (see its reason) and a refused preview step.
    #[must_use]
    pub fn tick(&mut self, input: &TickInput) -> TickOutput {
        let verdict = self.assessor.assess(&input.sample);
        let preview_status = if self.ticks.is_multiple_of(PREVIEW_DECIMATION) {
            match self.preview.step(input.zmp_ahead) {
                Ok(out) => {
                    self.last_preview = Some(out);
                    PreviewStatus::Stepped
                }
                Err(e) => PreviewStatus::Refused(e),
            }
        } else {
            PreviewStatus::Held
        };
        let out = TickOutput {
            tick: self.ticks,
            verdict,
            preview_status,
            preview: self.last_preview,
        };
        self.ticks = self.ticks.wrapping_add(1);
        out
    }

    /// The Assessor (e.g. to read its settings).
    #[must_use]
    pub fn assessor(&self) -> &Assessor {
        &self.assessor
    }

    /// The preview controller.
    #[must_use]
    pub fn preview(&self) -> &PreviewController<PREVIEW_HORIZON> {
        &self.preview
    }
}

/// How far ahead (s) the preview step's incoming reference lies: p_ref(k + N_L + 1) at
/// the preview rate, (N_L + 1) · T.
#[must_use]
pub fn preview_lead() -> f64 {
    (PREVIEW_HORIZON as f64 + 1.0) * TICK_DT * f64::from(PREVIEW_DECIMATION)
}
