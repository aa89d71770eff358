//! The host twin's replay: a real recording through the facade's front end at its own
//! rate (100 Hz), then linearly interpolated to the 1 kHz tick rate, as an exoskeleton's
//! state estimator would deliver it. Shared by `tests/twin.rs` and `examples/replay.rs`.
#![allow(dead_code, unreachable_pub, missing_docs)]

// The facade's C3D loader (mm → m, lab → TS axes, plates, events); read, never edited.
#[path = "../../../../tests/common/mod.rs"]
pub mod common;

use std::path::PathBuf;

use nalgebra::{Vector2, Vector3};
use poise::{
    Assessor, AssessorSettings, FootSample, FrontEndSettings, MarkerFrontEnd, MarkerMap, Missing,
    Preset, Sample, Subject, Substitutions,
};
use poise_firmware::Controller;
use poise_firmware::tick::{TICK_DT, preview_lead};

/// The recording the twin replays: gaitalytics treadmill walking, 12 s at 100 Hz (MIT).
pub const RECORDING: &str = "gaitalytics/treadmill_events.c3d";

/// `../shared/data/` relative to the repository root.
pub fn data_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    d.is_dir().then_some(d)
}

/// A replay: the subject and the 1 kHz samples.
pub struct Replay {
    pub subject: Subject,
    pub native: usize,
    pub samples: Vec<Sample>,
}

fn lerp3(a: Vector3<f64>, b: Vector3<f64>, s: f64) -> Vector3<f64> {
    a + (b - a) * s
}

fn lerp_opt(a: Option<Vector3<f64>>, b: Option<Vector3<f64>>, s: f64) -> Option<Vector3<f64>> {
    Some(lerp3(a?, b?, s))
}

fn lerp_foot(a: &FootSample, b: &FootSample, s: f64) -> FootSample {
    FootSample {
        cop: lerp3(a.cop, b.cop, s),
        heel: lerp_opt(a.heel, b.heel, s),
        mt1: lerp_opt(a.mt1, b.mt1, s),
        mt5: lerp_opt(a.mt5, b.mt5, s),
        toe: lerp_opt(a.toe, b.toe, s),
        pitch: a.pitch + (b.pitch - a.pitch) * s,
        // Discrete state: held from the earlier sample (zero-order hold).
        contact: a.contact,
    }
}

/// The sample a fraction `s` ∈ [0, 1) of the way from `a` to `b`, at time `t`.
pub fn interpolate(a: &Sample, b: &Sample, s: f64, t: f64) -> Sample {
    let [la, ra] = &a.feet;
    let [lb, rb] = &b.feet;
    Sample {
        t,
        com: lerp3(a.com, b.com, s),
        com_velocity: lerp_opt(a.com_velocity, b.com_velocity, s),
        com_acceleration: lerp_opt(a.com_acceleration, b.com_acceleration, s),
        feet: [lerp_foot(la, lb, s), lerp_foot(ra, rb, s)],
        cop: a.cop.zip(b.cop).map(|(p, q)| p + (q - p) * s),
        plates: a.plates,
        substitutions: Substitutions(a.substitutions.0 | b.substitutions.0),
        missing: Missing(a.missing.0 | b.missing.0),
    }
}

/// Loads [`RECORDING`], or prints "SKIPPED" and returns `None` without the data folder.
pub fn replay() -> Option<Replay> {
    let Some(dir) = data_dir() else {
        println!("SKIPPED: ../shared/data not found; the host twin needs {RECORDING}");
        return None;
    };
    let trial = common::load(&dir.join(RECORDING));
    let map = MarkerMap::resolve(Preset::Any, trial.labels.iter().map(String::as_str));
    let (subject, _) = Subject::from_record(&trial.subject);
    let mut front =
        MarkerFrontEnd::new(FrontEndSettings::default(), map, trial.rate).expect("front end");
    let mut native = Vec::new();
    for (k, frame) in trial.frames.iter().enumerate() {
        if let Some(s) = front.push(trial.times[k], frame, &trial.plates[k]).sample {
            native.push(s);
        }
    }
    while let Some(s) = front.finish() {
        native.push(s);
    }
    let mut samples = Vec::new();
    for pair in native.windows(2) {
        let [a, b] = pair else { continue };
        let span = b.t - a.t;
        let n = (span / TICK_DT).round() as usize;
        for i in 0..n {
            let s = i as f64 / n as f64;
            samples.push(interpolate(a, b, s, a.t + i as f64 * TICK_DT));
        }
    }
    if let Some(last) = native.last() {
        samples.push(*last);
    }
    Some(Replay {
        subject,
        native: native.len(),
        samples,
    })
}

/// The ZMP reference the preview step gets on tick `k`: the midpoint of the two
/// extrapolated CoPs `preview_lead()` later in the recording (the host knows the
/// future; an exoskeleton's planner would supply it).
pub fn zmp_ahead(samples: &[Sample], k: usize) -> Vector2<f64> {
    let lead = (preview_lead() / TICK_DT).round() as usize;
    let s = samples.get(k + lead).or(samples.last());
    s.map_or(Vector2::zeros(), |s| {
        (s.feet[0].cop.xy() + s.feet[1].cop.xy()) * 0.5
    })
}

/// The twin's controller and the reference Assessor, with the same settings.
pub fn pair(r: &Replay) -> (Controller, Assessor) {
    let first = r.samples.first().map_or(Vector3::zeros(), |s| s.com);
    let z_c = if first.z.is_finite() && first.z > 0.0 {
        first.z
    } else {
        0.9
    };
    let com0 = if first.x.is_finite() && first.y.is_finite() {
        first.xy()
    } else {
        Vector2::zeros()
    };
    let c = Controller::new(
        AssessorSettings::default(),
        r.subject,
        &Controller::preview_settings(z_c),
        com0,
    )
    .expect("controller");
    let a = Assessor::new(AssessorSettings::default(), r.subject).expect("assessor");
    (c, a)
}
