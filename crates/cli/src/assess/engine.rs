//! Drives the core over a stream of decoded messages: marker frames through
//! [`poise::MarkerFrontEnd`] (which delays samples by its filter lag), body states
//! straight to [`poise::Assessor`]. Keeps the one-verdict-per-input-sample promise: every
//! sample message, even an undecodable one, gets exactly one verdict at its log time.

use std::collections::VecDeque;

use nalgebra::{Vector2, Vector3};
use poise::{
    Assessor, AssessorSettings, Contact, FootSample, FrontEndSettings, GaitEvent, Input,
    MAX_PLATES, MarkerFrontEnd, MarkerMap, PlateSample, Preset, Reason, Role, Sample, Subject,
    Verdict,
};

use crate::schema::{BodyState, ForceSample, Vec3};

/// Where verdicts and detected events go.
pub trait Sink {
    /// One verdict for the input sample logged at `log_ns` on channel `channel`.
    ///
    /// # Errors
    /// An output error; it stops the run.
    fn verdict(
        &mut self,
        log_ns: u64,
        channel: u16,
        v: &Verdict,
        sample: Option<&Sample>,
        note: Option<&str>,
    ) -> anyhow::Result<()>;
    /// A gait event detected by the core.
    ///
    /// # Errors
    /// An output error; it stops the run.
    fn event(&mut self, e: &GaitEvent) -> anyhow::Result<()>;
    /// A channel was declared (for naming the source of verdicts).
    fn channel(&mut self, _id: u16, _topic: &str) {}
    /// The subject being assessed: at the start, and again when the log's `/subject`
    /// message replaces it (before the first sample).
    fn subject(&mut self, _subject: &Subject) {}
    /// The substitutions that checking the marker mapping decided (a
    /// [`poise::Substitutions`] bit set): the log has no marker for these roles, so every
    /// frame substitutes them. Called once, when the front end is built.
    fn mapping_substitutions(&mut self, _bits: u32) {}
}

/// How to read markers and whom they belong to.
#[derive(Clone, Debug)]
pub struct EngineSettings {
    /// Marker-set preset.
    pub preset: Preset,
    /// Explicit role → label mappings, applied after the preset.
    pub roles: Vec<(Role, String)>,
    /// The subject.
    pub subject: Subject,
    /// Front-end settings.
    pub frontend: FrontEndSettings,
    /// Assessor settings.
    pub assessor: AssessorSettings,
    /// The `sensor_msgs/msg/JointState` path (names, segments, CoM model, contacts).
    pub joints: crate::joints::JointSettings,
}

impl Default for EngineSettings {
    /// Any known marker-set preset, no explicit roles, the default subject
    /// ([`poise::SubjectRecord::default`]) and default front-end, assessor and joint
    /// settings: what `poise assess` uses without `--markers` and `--subject`.
    fn default() -> Self {
        Self {
            preset: Preset::Any,
            roles: Vec::new(),
            subject: Subject::from_record(&poise::SubjectRecord::default()).0,
            frontend: FrontEndSettings::default(),
            assessor: AssessorSettings::default(),
            joints: crate::joints::JointSettings::default(),
        }
    }
}

/// Frame rate assumed when a log has a single marker frame, Hz.
pub const SINGLE_FRAME_RATE: f64 = 100.0;

/// One marker frame waiting to enter the front end.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Log time, ns.
    pub log_ns: u64,
    /// Sample time, s.
    pub t: f64,
    /// Input channel.
    pub channel: u16,
    /// Markers by column (NaN = missing).
    pub markers: Vec<[f64; 3]>,
    /// Force plates at this instant.
    pub plates: [Option<PlateSample>; MAX_PLATES],
    /// Why the message could not be decoded, if it could not.
    pub note: Option<String>,
}

#[derive(Debug)]
struct Pending {
    log_ns: u64,
    channel: u16,
    note: Option<String>,
}

/// The marker path: labels, front end (built once the frame rate is known), delay queue.
#[derive(Debug)]
pub struct Engine {
    settings: EngineSettings,
    /// Column labels of the marker stream.
    pub labels: Vec<String>,
    frontend: Option<MarkerFrontEnd>,
    /// Why the front end could not be built (every frame then gets an invalid verdict).
    pub setup_error: Option<String>,
    first: Option<Frame>,
    queue: VecDeque<Pending>,
    assessor: Assessor,
    last_body_t: Option<f64>,
    /// JointState front end, built at the first JointState (after any `/subject`).
    joints: Option<crate::joints::JointInput>,
}

impl Engine {
    /// A new engine.
    ///
    /// # Errors
    /// When the assessor settings or the subject are invalid (the message names the field).
    pub fn new(settings: EngineSettings) -> anyhow::Result<Self> {
        let assessor = Assessor::new(settings.assessor, settings.subject)
            .map_err(|e| anyhow::anyhow!("assessor settings: {e}"))?;
        Ok(Self {
            settings,
            labels: Vec::new(),
            frontend: None,
            setup_error: None,
            first: None,
            queue: VecDeque::new(),
            assessor,
            last_body_t: None,
            joints: None,
        })
    }

    /// Replaces the subject (from the log's `/subject` message), before the first sample.
    ///
    /// # Errors
    /// When the subject is invalid.
    pub fn set_subject(&mut self, record: &poise::SubjectRecord) -> anyhow::Result<()> {
        let (subject, _) = Subject::from_record(record);
        self.settings.subject = subject;
        self.assessor = Assessor::new(self.settings.assessor, subject)
            .map_err(|e| anyhow::anyhow!("subject from the log: {e}"))?;
        Ok(())
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// Sets the marker labels (columns), from the first frame.
    pub fn set_labels(&mut self, labels: Vec<String>) {
        self.labels = labels;
    }

    fn build_frontend(&mut self, rate: f64, sink: &mut impl Sink) {
        let labels = || self.labels.iter().map(String::as_str);
        let mut map = MarkerMap::resolve(self.settings.preset, labels());
        for (role, label) in &self.settings.roles {
            if !map.map_label(*role, label, labels()) {
                self.setup_error = Some(format!(
                    "--markers maps {} to `{label}`, which is not a label of this log",
                    role.name()
                ));
                return;
            }
        }
        match map.check() {
            // Reported, never silent: the summary lists them beside the per-sample counts.
            Ok(subs) => sink.mapping_substitutions(subs.0),
            Err(e) => {
                self.setup_error = Some(format!("marker set ({:?}): {e}", self.settings.preset));
                return;
            }
        }
        match MarkerFrontEnd::new(self.settings.frontend, map, rate) {
            Ok(fe) => self.frontend = Some(fe),
            Err(e) => self.setup_error = Some(format!("front end at {rate:.3} Hz: {e}")),
        }
    }

    /// Feeds one marker frame.
    ///
    /// # Errors
    /// A sink error.
    pub fn push_frame(&mut self, frame: Frame, sink: &mut impl Sink) -> anyhow::Result<()> {
        if self.frontend.is_none() && self.setup_error.is_none() {
            match self.first.take() {
                None => {
                    self.first = Some(frame);
                    return Ok(());
                }
                Some(first) => {
                    let dt = frame.t - first.t;
                    let rate = if dt.is_finite() && dt > 0.0 {
                        1.0 / dt
                    } else {
                        SINGLE_FRAME_RATE
                    };
                    self.build_frontend(rate, sink);
                    self.enter(first, sink)?;
                }
            }
        }
        self.enter(frame, sink)
    }

    fn enter(&mut self, frame: Frame, sink: &mut impl Sink) -> anyhow::Result<()> {
        let Some(fe) = self.frontend.as_mut() else {
            // No front end: the marker set cannot be read; say so for every frame.
            let v = Verdict::invalid(frame.t, Reason::NotFinite(Input::FootPoint));
            let note = frame.note.as_deref().or(self.setup_error.as_deref());
            return sink.verdict(frame.log_ns, frame.channel, &v, None, note);
        };
        self.queue.push_back(Pending {
            log_ns: frame.log_ns,
            channel: frame.channel,
            note: frame.note,
        });
        let out = fe.push(frame.t, &frame.markers, &frame.plates);
        for e in out.events.iter() {
            sink.event(e)?;
        }
        if let Some(s) = out.sample {
            self.emit(&s, sink)?;
        }
        Ok(())
    }

    fn emit(&mut self, s: &Sample, sink: &mut impl Sink) -> anyhow::Result<()> {
        let v = self.assessor.assess(s);
        match self.queue.pop_front() {
            Some(p) => sink.verdict(p.log_ns, p.channel, &v, Some(s), p.note.as_deref()),
            // More samples than frames cannot happen with a 1:1 front end; keep the verdict.
            None => sink.verdict(
                crate::schema::Time::from_seconds(s.t).to_nanos(),
                0,
                &v,
                Some(s),
                None,
            ),
        }
    }

    /// End of the log: the held frame and the front end's delay line.
    ///
    /// # Errors
    /// A sink error.
    pub fn finish(&mut self, sink: &mut impl Sink) -> anyhow::Result<()> {
        if let Some(first) = self.first.take() {
            self.build_frontend(SINGLE_FRAME_RATE, sink);
            self.enter(first, sink)?;
        }
        while let Some(s) = self.frontend.as_mut().and_then(MarkerFrontEnd::finish) {
            self.emit(&s, sink)?;
        }
        // Frames the front end never returned (should not happen): still one verdict each.
        while let Some(p) = self.queue.pop_front() {
            let v = Verdict::invalid(p.log_ns as f64 * 1e-9, Reason::NoVelocity);
            sink.verdict(
                p.log_ns,
                p.channel,
                &v,
                None,
                Some("frame not returned by the front end"),
            )?;
        }
        Ok(())
    }

    /// Assesses one body state (robots, exoskeletons); `note` when it did not decode.
    ///
    /// # Errors
    /// A sink error.
    pub fn push_body(
        &mut self,
        log_ns: u64,
        channel: u16,
        state: Option<&BodyState>,
        note: Option<&str>,
        sink: &mut impl Sink,
    ) -> anyhow::Result<()> {
        let t = state.map_or(log_ns as f64 * 1e-9, |b| b.timestamp.seconds());
        let Some(b) = state else {
            let v = Verdict::invalid(t, Reason::NotFinite(Input::ComPosition));
            return sink.verdict(log_ns, channel, &v, None, note);
        };
        let sample = body_sample(b);
        self.last_body_t = Some(t);
        let v = self.assessor.assess(&sample);
        sink.verdict(log_ns, channel, &v, Some(&sample), note)
    }
}

impl Engine {
    /// Assesses one `sensor_msgs/msg/JointState` (CDR) through poise-ik forward
    /// kinematics ([`crate::joints`]); a missing joint, a NaN angle or undecodable bytes
    /// give an invalid-input verdict whose note names the cause.
    ///
    /// # Errors
    /// A sink error.
    pub fn push_joints(
        &mut self,
        log_ns: u64,
        channel: u16,
        data: &[u8],
        topic: &str,
        sink: &mut impl Sink,
    ) -> anyhow::Result<()> {
        let s = &self.settings;
        let input = self
            .joints
            .get_or_insert_with(|| crate::joints::JointInput::new(&s.joints, &s.subject));
        match input.sample(data, log_ns) {
            Ok((sample, _)) => {
                self.last_body_t = Some(sample.t);
                let v = self.assessor.assess(&sample);
                sink.verdict(log_ns, channel, &v, Some(&sample), None)
            }
            Err(e) => {
                let v =
                    Verdict::invalid(log_ns as f64 * 1e-9, Reason::NotFinite(Input::ComPosition));
                let note = format!("topic {topic} (sensor_msgs/msg/JointState): {e}");
                sink.verdict(log_ns, channel, &v, None, Some(&note))
            }
        }
    }
}

/// A position, NaN where missing (the core reports it as invalid input).
/// The core's sample of a body state: its time (s), CoM (m) and CoM velocity (m/s, `None`
/// when absent), each foot's CoP (m, NaN when absent) and contact on/off.
#[must_use]
pub fn body_sample(b: &BodyState) -> Sample {
    let foot = |f: &crate::schema::FootState| {
        FootSample::from_cop(
            v3(f.cop),
            if f.contact { Contact::On } else { Contact::Off },
        )
    };
    Sample::new(
        b.timestamp.seconds(),
        v3(b.com),
        b.com_velocity.map(|v| v3(Some(v))),
        [foot(&b.left), foot(&b.right)],
    )
}

fn v3(p: Option<Vec3>) -> Vector3<f64> {
    p.map_or(Vector3::from_element(f64::NAN), |p| {
        Vector3::new(p.x, p.y, p.z)
    })
}

/// A force-plate message as the core's plate sample (NaN CoP when unloaded).
#[must_use]
pub fn plate(f: &ForceSample) -> PlateSample {
    let cop = f
        .cop
        .map_or(Vector2::from_element(f64::NAN), |c| Vector2::new(c.x, c.y));
    PlateSample {
        force: Vector3::new(f.force.x, f.force.y, f.force.z),
        cop,
    }
}
