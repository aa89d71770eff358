//! The output record: one tick's verdict class, reason and margins as `u32` words, the
//! layout of the firmware's static output buffer (read by a debugger, a CAN/UART
//! telemetry task, or the safety supervisor of the exoskeleton).
//!
//! ```text
//!  word  content
//!   0    tick counter
//!   1    class (bits 0–7) | reason (8–15) | reason detail (16–23) | phase (24–27)
//!        | preview status (28–29) | preview output valid (30)
//!   2…   f32 bit patterns, in the order of [`Field`] (NaN = not computed)
//! ```
//!
//! Margins are metres, positive inside (Tiseo 2018 eq. 9; support polygon and capture
//! point, DESIGN §7). f32 keeps 0.1 µm resolution at 1 m, far below what the models
//! resolve, and halves the record.

use poise::{Input, Reason, SupportPhase, VerdictClass};

use crate::tick::{PreviewStatus, TickOutput};

/// The f32 fields of the record, in word order from word 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Field {
    /// Signed distance of the XCoM to the BoS border (m), eq. 9.
    XcomMargin = 0,
    /// Signed distance of the CoM to the BoS border (m), eq. 9.
    ComMargin,
    /// Mediolateral MoS of the left foot (m), Hof 2007.
    MosLeft,
    /// Mediolateral MoS of the right foot (m).
    MosRight,
    /// Cart-table ZMP to the support polygon (m).
    ZmpMargin,
    /// Measured CoP to the support polygon (m).
    CopMargin,
    /// Capture point to the support polygon (m).
    CaptureMargin,
    /// XCoM margin the step under way would make (m).
    LandingMargin,
    /// Step length required (m).
    StepRequired,
    /// XCoM x in TS (m).
    XcomX,
    /// XCoM y in TS (m).
    XcomY,
    /// Preview CoM x (m).
    PreviewComX,
    /// Preview CoM y (m).
    PreviewComY,
    /// Preview model ZMP x (m).
    PreviewZmpX,
    /// Preview model ZMP y (m).
    PreviewZmpY,
    /// Preview jerk command x (m/s³).
    PreviewJerkX,
    /// Preview jerk command y (m/s³).
    PreviewJerkY,
}

/// Number of f32 fields.
pub const FIELDS: usize = 17;

/// Words in one record.
pub const RECORD_WORDS: usize = 2 + FIELDS;

/// Class code: 0 stable, 1 marginal, 2 step-required, 3 unrecoverable, 4 invalid-input.
#[must_use]
pub const fn class_code(c: VerdictClass) -> u32 {
    match c {
        VerdictClass::Stable => 0,
        VerdictClass::Marginal => 1,
        VerdictClass::StepRequired => 2,
        VerdictClass::Unrecoverable => 3,
        VerdictClass::InvalidInput => 4,
    }
}

const fn input_code(i: Input) -> u32 {
    match i {
        Input::Time => 0,
        Input::ComPosition => 1,
        Input::ComVelocity => 2,
        Input::ComAcceleration => 3,
        Input::LeftCop => 4,
        Input::RightCop => 5,
        Input::MeasuredCop => 6,
        Input::FootPoint => 7,
    }
}

/// Reason code and detail (the role index or the input code).
#[must_use]
pub const fn reason_code(r: Reason) -> (u32, u32) {
    match r {
        Reason::XcomInside => (0, 0),
        Reason::XcomNearBorder => (1, 0),
        Reason::ZmpOutsidePolygon => (2, 0),
        Reason::StepUnderWayCovers => (3, 0),
        Reason::StepNeeded => (4, 0),
        Reason::StepTooLong => (5, 0),
        Reason::NoSingleStep => (6, 0),
        Reason::MissingMarker(role) => (7, role as u32),
        Reason::NotFinite(i) => (8, input_code(i)),
        Reason::TimeNotIncreasing => (9, 0),
        Reason::FeetTogether => (10, 0),
        Reason::NoVelocity => (11, 0),
        Reason::OutOfRange(i) => (12, input_code(i)),
    }
}

const fn phase_code(p: SupportPhase) -> u32 {
    match p {
        SupportPhase::Unknown => 0,
        SupportPhase::Double => 1,
        SupportPhase::LeftSingle => 2,
        SupportPhase::RightSingle => 3,
        SupportPhase::Flight => 4,
    }
}

const fn preview_code(s: PreviewStatus) -> u32 {
    match s {
        PreviewStatus::Held => 0,
        PreviewStatus::Stepped => 1,
        PreviewStatus::Refused(_) => 2,
    }
}

/// Packs one tick's output into a record. Pure bit manipulation: no panic path.
#[must_use]
pub fn encode(out: &TickOutput) -> [u32; RECORD_WORDS] {
    let v = &out.verdict;
    let (reason, detail) = reason_code(v.reason);
    let mut w = [0u32; RECORD_WORDS];
    let head = class_code(v.class)
        | (reason & 0xff) << 8
        | (detail & 0xff) << 16
        | (phase_code(v.phase) & 0xf) << 24
        | preview_code(out.preview_status) << 28
        | u32::from(out.preview.is_some()) << 30;
    let nan = f64::NAN;
    let p = out.preview;
    let pv = |f: fn(&poise_zmp::PreviewOutput) -> f64| p.as_ref().map_or(nan, f);
    let fields: [f64; FIELDS] = [
        v.xcom_margin,
        v.com_margin,
        v.mos_ml[0],
        v.mos_ml[1],
        v.zmp_margin,
        v.cop_margin,
        v.capture_margin,
        v.landing_margin,
        v.step_length_required,
        v.xcom[0],
        v.xcom[1],
        pv(|o| o.com.x),
        pv(|o| o.com.y),
        pv(|o| o.zmp.x),
        pv(|o| o.zmp.y),
        pv(|o| o.jerk.x),
        pv(|o| o.jerk.y),
    ];
    let [tick, flags, rest @ ..] = &mut w;
    *tick = out.tick;
    *flags = head;
    for (slot, x) in rest.iter_mut().zip(fields) {
        // `as f32` rounds to nearest and maps NaN/±∞ to NaN/±∞: no panic path.
        *slot = (x as f32).to_bits();
    }
    w
}

/// A record read back (host side, telemetry decoders, tests).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decoded {
    /// Tick counter.
    pub tick: u32,
    /// Class code ([`class_code`]).
    pub class: u32,
    /// Reason code and detail ([`reason_code`]).
    pub reason: (u32, u32),
    /// Phase code.
    pub phase: u32,
    /// Preview status code: 0 held, 1 stepped, 2 refused.
    pub preview_status: u32,
    /// Whether the preview fields hold an output.
    pub preview_valid: bool,
    /// The f32 fields, in [`Field`] order.
    pub fields: [f32; FIELDS],
}

impl Decoded {
    /// One f32 field.
    #[must_use]
    pub fn get(&self, f: Field) -> f32 {
        self.fields.get(f as usize).copied().unwrap_or(f32::NAN)
    }
}

/// Unpacks a record written by [`encode`].
#[must_use]
pub fn decode(w: &[u32; RECORD_WORDS]) -> Decoded {
    let [tick, head, rest @ ..] = w;
    let mut fields = [f32::NAN; FIELDS];
    for (f, x) in fields.iter_mut().zip(rest) {
        *f = f32::from_bits(*x);
    }
    Decoded {
        tick: *tick,
        class: head & 0xff,
        reason: ((head >> 8) & 0xff, (head >> 16) & 0xff),
        phase: (head >> 24) & 0xf,
        preview_status: (head >> 28) & 0x3,
        preview_valid: (head >> 30) & 1 == 1,
        fields,
    }
}
