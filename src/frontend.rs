//! From frames of markers to [`Sample`]s: appendix B, causal filters and gait events.
//!
//! ```text
//! frame (&[[f64; 3]], m, NaN = missing) ─► MarkerMap::read (roles, substitutions)
//!   ├─► CoM (eq. B.1) ─► QuadraticFit ─► velocity, acceleration  (delay: lag frames)
//!   ├─► extrapolated CoPs (eq. B.2) − ground level z_CoPg
//!   ├─► HeelToe (§8.1), Zeni 2008, Force threshold ─► GaitEvents ─► StepMetrics
//!   └─► delay line of `lag` frames (contacts corrected by events as they arrive)
//!         ─► Sample of the frame `lag` frames ago
//! ```
//!
//! Call order: [`MarkerFrontEnd::new`] once, [`MarkerFrontEnd::push`] per frame in time
//! order (each returns the events found and, once `lag` frames are buffered, the sample
//! of the frame `lag` frames earlier), then [`MarkerFrontEnd::finish`] repeatedly at the
//! end of a recording until it returns `None` (the last `lag` samples, their
//! derivatives from the one-sided window). So every frame gives exactly one sample.
//!
//! Delay: samples come out `lag` frames late (default: centred window, 0.04 s at
//! 100 Hz). Contact flags of a sample are exact when the contact detector's delay is at
//! most that (median 30 ms for the heel/toe machine on the recordings, at most its
//! `confirm_time`, 0.10 s), otherwise the event reaches the samples still in the delay
//! line only.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::appendix_b::{GroundLevel, extrapolated_cop, pelvis_com, pelvis_heading};
use crate::error::{SettingsError, positive};
use crate::events::{
    Detector, EventBuffer, EventKind, ForceDetector, ForceSettings, HeelToeDetector,
    HeelToeSettings, StepMetrics, StepTracker, ZeniDetector, ZeniSettings,
};
use crate::filter::{FILTER_CAPACITY, QuadraticFit};
use crate::markers::{FrameMarkers, MarkerMap};
use crate::sample::{Contact, FootSample, MAX_PLATES, PlateSample, Sample};

/// Longest delay line (frames).
const DELAY_CAPACITY: usize = FILTER_CAPACITY / 2;

/// Which detector sets the feet's contacts (and the step metrics).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactSource {
    /// Seed 001 §8.1 heel/toe state machine.
    HeelToe,
    /// Zeni et al. 2008.
    Zeni,
    /// The heel/toe machine, overridden by a force plate that a foot is loading.
    HeelToeAndForce,
}

/// Settings of the [`MarkerFrontEnd`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontEndSettings {
    /// Length of the derivative filter's window (s). Default 0.09 s (9 frames at 100 Hz).
    pub filter_window: f64,
    /// Frames between the newest frame and the one evaluated; `None` → centred
    /// ((window − 1)/2). Default `None`.
    pub filter_lag: Option<usize>,
    /// The contact source. Default [`ContactSource::HeelToeAndForce`].
    pub contact_source: ContactSource,
    /// Heel/toe machine settings.
    pub heel_toe: HeelToeSettings,
    /// Zeni settings.
    pub zeni: ZeniSettings,
    /// Force-threshold settings.
    pub force: ForceSettings,
    /// Ground level z_CoPg (eq. B.2): from a static trial, or default (running minima).
    pub ground: GroundLevel,
}

impl Default for FrontEndSettings {
    fn default() -> Self {
        Self {
            filter_window: 0.09,
            filter_lag: None,
            contact_source: ContactSource::HeelToeAndForce,
            heel_toe: HeelToeSettings::default(),
            zeni: ZeniSettings::default(),
            force: ForceSettings::default(),
            ground: GroundLevel::default(),
        }
    }
}

/// What one pushed frame produced ([`Default`]: nothing, a buffer for
/// [`MarkerFrontEnd::push_into`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FrameOutput {
    /// The sample of the frame `lag` frames ago, once available.
    pub sample: Option<Sample>,
    /// Gait events detected at this frame, by every detector.
    pub events: EventBuffer,
    /// A step completed at this frame (contact-source detector).
    pub step: Option<StepMetrics>,
}

/// The marker front end. Fixed-size state, no heap; `Clone`.
#[derive(Clone, Debug)]
pub struct MarkerFrontEnd {
    map: MarkerMap,
    contact_source: ContactSource,
    window: usize,
    lag: usize,
    ground: GroundLevel,
    fit: QuadraticFit,
    line: [Option<Sample>; DELAY_CAPACITY],
    line_len: usize,
    line_head: usize,
    heel_toe: HeelToeDetector,
    zeni: ZeniDetector,
    force: ForceDetector,
    steps: StepTracker,
    last_t: f64,
}

impl MarkerFrontEnd {
    /// A front end for frames laid out as `map` says, at `rate` frames per second (Hz).
    ///
    /// # Errors
    /// A bad setting, a rate that is not positive, a window or lag beyond the fixed
    /// buffers, or a mapping that lacks a required role with no substitute.
    pub fn new(
        settings: FrontEndSettings,
        map: MarkerMap,
        rate: f64,
    ) -> Result<Self, SettingsError> {
        positive(rate, "rate")?;
        positive(settings.filter_window, "filter_window")?;
        settings.heel_toe.validate()?;
        settings.zeni.validate()?;
        settings.force.validate()?;
        map.check()?;
        let frames = crate::math::round(settings.filter_window * rate);
        if !(frames >= 3.0 && frames <= FILTER_CAPACITY as f64) {
            return Err(SettingsError::Capacity("filter_window"));
        }
        // Exact: 3 ≤ frames ≤ 32.
        let window = frames as usize;
        let lag = settings.filter_lag.unwrap_or((window - 1) / 2);
        if lag >= DELAY_CAPACITY || lag >= window {
            return Err(SettingsError::Capacity("filter_lag"));
        }
        Ok(Self {
            map,
            contact_source: settings.contact_source,
            window,
            lag,
            ground: settings.ground,
            fit: QuadraticFit::new(window),
            line: [None; DELAY_CAPACITY],
            line_len: 0,
            line_head: 0,
            heel_toe: HeelToeDetector::new(settings.heel_toe),
            zeni: ZeniDetector::new(settings.zeni),
            force: ForceDetector::new(settings.force),
            steps: StepTracker::new(),
            last_t: f64::NEG_INFINITY,
        })
    }

    /// The delay of the samples (frames).
    #[must_use]
    pub fn lag(&self) -> usize {
        self.lag
    }

    /// The derivative filter's window (frames).
    #[must_use]
    pub fn window(&self) -> usize {
        self.window
    }

    /// Feeds one frame at time `t` (s): `markers` by column (m, TS, NaN = missing) and
    /// the force plates (TS). A frame whose time does not increase is still turned into
    /// a sample (the assessor rejects it) but skips the filters and detectors.
    pub fn push(
        &mut self,
        t: f64,
        markers: &[[f64; 3]],
        plates: &[Option<PlateSample>; MAX_PLATES],
    ) -> FrameOutput {
        let mut out = FrameOutput::default();
        self.push_into(t, markers, plates, &mut out);
        out
    }

    /// [`MarkerFrontEnd::push`] into the caller's `out` (overwritten): a loop over a
    /// recording reuses one, and the sample (~700 bytes) is not moved again on return.
    pub fn push_into(
        &mut self,
        t: f64,
        markers: &[[f64; 3]],
        plates: &[Option<PlateSample>; MAX_PLATES],
        out: &mut FrameOutput,
    ) {
        let fm = self.map.read(markers);
        out.events = EventBuffer::default();
        out.step = None;
        let in_order = t.is_finite() && t > self.last_t;
        let mut sample = self.build(t, &fm, plates);
        if in_order {
            self.last_t = t;
            if let Some(p) = fm.pelvis.as_ref() {
                self.fit.push(t, pelvis_com(p));
            }
            self.detect(t, &fm, &sample, plates, out);
            for i in 0..2 {
                if let Some(f) = sample.feet.get_mut(i) {
                    f.contact = self.contact(i);
                }
            }
        }
        self.enqueue(sample, &mut out.sample);
    }

    /// Drains the delay line at the end of a recording: one sample per call, `None` when
    /// empty.
    pub fn finish(&mut self) -> Option<Sample> {
        let mut out = None;
        self.pop_into(&mut out);
        out
    }

    /// Moves the oldest sample of the delay line, with its derivatives, into `out`
    /// (`None` when the line is empty). In place: a sample is ~700 bytes.
    fn pop_into(&mut self, out: &mut Option<Sample>) {
        if self.line_len == 0 {
            *out = None;
            return;
        }
        let i = (self.line_head + DELAY_CAPACITY + 1 - self.line_len) % DELAY_CAPACITY;
        self.line_len -= 1;
        let Some(slot) = self.line.get_mut(i) else {
            *out = None;
            return;
        };
        if let Some(s) = slot.as_mut()
            && s.missing.is_empty()
            && let Some(d) = self.fit.estimate(s.t)
        {
            s.com_velocity = Some(d.velocity);
            s.com_acceleration = d.acceleration;
        }
        *out = slot.take();
    }

    /// Appends `s` to the delay line and, once `lag` samples are held, moves the oldest
    /// into `out` (else `out` is `None`).
    fn enqueue(&mut self, s: Sample, out: &mut Option<Sample>) {
        self.line_head = (self.line_head + 1) % DELAY_CAPACITY;
        if let Some(slot) = self.line.get_mut(self.line_head) {
            *slot = Some(s);
        }
        self.line_len += 1;
        if self.line_len > self.lag {
            self.pop_into(out);
        } else {
            *out = None;
        }
    }

    fn contact(&self, i: usize) -> Contact {
        let side = if i == 0 {
            crate::Side::Left
        } else {
            crate::Side::Right
        };
        if self.contact_source == ContactSource::HeelToeAndForce
            && (0..MAX_PLATES).any(|p| self.force.loaded_by(p) == Some(side))
        {
            return Contact::On;
        }
        self.heel_toe.contact(side)
    }

    fn build(
        &mut self,
        t: f64,
        fm: &FrameMarkers,
        plates: &[Option<PlateSample>; MAX_PLATES],
    ) -> Sample {
        let nan3 = Vector3::repeat(f64::NAN);
        let com = fm.pelvis.as_ref().map_or(nan3, pelvis_com);
        let mut feet = [FootSample::from_cop(nan3, Contact::Unknown); 2];
        for (i, (slot, pts)) in feet.iter_mut().zip(fm.feet.iter()).enumerate() {
            let Some(p) = pts else { continue };
            let raw = crate::appendix_b::extrapolated_cop_raw(p).z;
            let zg = self.ground.track(i, raw);
            let d = (p.forefoot - p.heel).xy().norm();
            *slot = FootSample {
                cop: extrapolated_cop(p, zg),
                heel: Some(p.heel),
                mt1: Some(p.mt1),
                mt5: Some(p.mt5),
                toe: Some(p.forefoot),
                pitch: if d > 1e-3 {
                    crate::math::atan2((p.forefoot.z - p.heel.z) - self.pitch_offset(), d)
                } else {
                    f64::NAN
                },
                contact: Contact::Unknown,
            };
        }
        Sample {
            t,
            com,
            com_velocity: None,
            com_acceleration: None,
            feet,
            cop: None,
            plates: *plates,
            substitutions: fm.substitutions,
            missing: fm.missing,
        }
    }

    /// Forefoot-minus-heel marker height when the foot is flat (m): the difference of
    /// the ground levels, so that a flat foot has pitch 0.
    fn pitch_offset(&self) -> f64 {
        let (h, f) = self.heel_toe.ground();
        let d = f - h;
        if d.is_finite() { d } else { 0.0 }
    }

    fn detect(
        &mut self,
        t: f64,
        fm: &FrameMarkers,
        s: &Sample,
        plates: &[Option<PlateSample>; MAX_PLATES],
        out: &mut FrameOutput,
    ) {
        let feet = [
            fm.feet[0].map(|p| (p.heel, p.forefoot)),
            fm.feet[1].map(|p| (p.heel, p.forefoot)),
        ];
        self.heel_toe.push(t, feet, &mut out.events);
        let heading = fm.pelvis.as_ref().and_then(pelvis_heading);
        if let (Some(p), Some(h)) = (fm.pelvis.as_ref(), heading) {
            self.zeni.push(t, &pelvis_com(p), h, feet, &mut out.events);
        }
        let cops = [s.feet[0].cop.xy(), s.feet[1].cop.xy()];
        if cops.iter().all(|c| c.x.is_finite() && c.y.is_finite()) {
            self.force.push(t, plates, cops, &mut out.events);
        }
        let primary = match self.contact_source {
            ContactSource::Zeni => Detector::Zeni,
            _ => Detector::HeelToe,
        };
        let heading = heading.unwrap_or([1.0, 0.0]);
        let events = out.events;
        for e in events.iter().filter(|e| e.detector == primary) {
            if let Some(m) = self.steps.push(e, cops, heading) {
                out.step = Some(m);
            }
            self.correct_line(e.side, e.kind, e.t);
        }
    }

    /// Applies a contact event to the samples still in the delay line.
    fn correct_line(&mut self, side: crate::Side, kind: EventKind, t: f64) {
        let contact = match kind {
            EventKind::FootStrike => Contact::Heel,
            EventKind::FootOff => Contact::Off,
            EventKind::HeelRise => Contact::Toe,
        };
        let i = crate::sample::side_index(side);
        for s in self.line.iter_mut().flatten() {
            if s.t >= t
                && let Some(f) = s.feet.get_mut(i)
            {
                f.contact = contact;
            }
        }
    }

    /// The ground level in use (eq. B.2 z_CoPg).
    #[must_use]
    pub fn ground(&self) -> GroundLevel {
        self.ground
    }

    /// The heel/toe machine's state.
    #[must_use]
    pub fn heel_toe(&self) -> &HeelToeDetector {
        &self.heel_toe
    }
}
