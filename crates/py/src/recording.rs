//! A marker recording through the front end and the assessor (`assess_markers`).
//!
//! Serial: each frame's sample is assessed as the front end hands it over, so no sample
//! is stored (a sample is ~700 bytes). In chunks: one worker thread first runs the front
//! end alone over the recording, collecting the gait events and leaving a copy of its
//! state where each chunk's stream (its warm-up included) begins; each chunk's worker
//! waits for that copy, runs the front end on from it, which gives exactly the serial
//! run's samples, and assesses them ([`crate::chunked`] makes the assessor's seams exact).
//! So the verdicts are the serial run's, bit for bit, and no sample is stored either.

use std::cell::Cell;
use std::sync::OnceLock;

use nalgebra::{Vector2, Vector3};
use poise::{Assessor, FrameOutput, MAX_PLATES, MarkerFrontEnd, PlateSample, Sample};

use crate::assess::Events;
use crate::chunked::{self, Plan, Seams};
use crate::verdicts::VerdictColumns;

/// A recording's frames, read in place.
#[derive(Clone, Copy)]
pub(crate) struct Frames<'a> {
    /// Markers, frame-major: `count` per frame (m, TS, NaN = missing).
    pub(crate) markers: &'a [[f64; 3]],
    /// Markers per frame.
    pub(crate) count: usize,
    /// Force plates, frame-major: (number per frame, fx fy fz cop_x cop_y per plate).
    pub(crate) plates: Option<(usize, &'a [f64])>,
    /// Time of the first frame (s).
    pub(crate) t0: f64,
    /// Frame rate (Hz).
    pub(crate) rate: f64,
    /// Number of frames.
    pub(crate) len: usize,
}

impl Frames<'_> {
    /// Feeds frame `f` to the front end, its output into `out`.
    fn push(&self, front: &mut MarkerFrontEnd, f: usize, out: &mut FrameOutput) {
        let markers = self
            .markers
            .get(f * self.count..(f + 1) * self.count)
            .unwrap_or(&[]);
        let mut ps: [Option<PlateSample>; MAX_PLATES] = [None; MAX_PLATES];
        if let Some((np, pd)) = self.plates {
            for (j, slot) in ps.iter_mut().enumerate().take(np) {
                let k = (f * np + j) * 5;
                if let Some(p) = pd.get(k..k + 5) {
                    *slot = Some(PlateSample {
                        force: Vector3::new(p[0], p[1], p[2]),
                        cop: Vector2::new(p[3], p[4]),
                    });
                }
            }
        }
        front.push_into(self.t0 + f as f64 / self.rate, markers, &ps, out);
    }

    /// Every sample of the recording, in order, to `take` (the front end's delay line
    /// drained at the end); the events into `ev`. `before(front, frame)` sees the front
    /// end before each frame is pushed and before each drain (`frame` = the length).
    fn run_front_end(
        &self,
        front: &mut MarkerFrontEnd,
        ev: &mut Events,
        mut before: impl FnMut(&MarkerFrontEnd, usize),
        mut take: impl FnMut(&Sample),
    ) {
        let mut o = FrameOutput::default();
        for f in 0..self.len {
            before(front, f);
            self.push(front, f, &mut o);
            ev.take(&o);
            if let Some(s) = &o.sample {
                take(s);
            }
        }
        loop {
            before(front, self.len);
            let Some(s) = front.finish() else { break };
            take(&s);
        }
    }
}

/// The verdicts of every sample of `frames` (one per frame), their seams and the gait
/// events, from copies of `front` and `proto`, as `plan` says. Call with the GIL
/// released.
pub(crate) fn assess(
    frames: Frames<'_>,
    front: &MarkerFrontEnd,
    proto: &Assessor,
    plan: Plan,
) -> (VerdictColumns, Seams, Events) {
    if plan.is_serial(frames.len) {
        return serial(frames, front, proto);
    }
    // Where chunk streams begin: each chunk's warm-up (the chunks' starts themselves are
    // reached from there, when a chunk is re-run from the true state).
    let bounds = plan.bounds(frames.len);
    let starts: Vec<usize> = bounds
        .iter()
        .take(bounds.len().saturating_sub(1))
        .map(|b| b.saturating_sub(plan.warmup))
        .collect();
    let resumes = Resumes::new(starts);
    let mut ev = Events::default();
    let mut total = 0usize;
    let pass = || {
        // Every resume point is set when this returns or unwinds: no worker waits forever.
        let _close = Close(&resumes);
        let count = Cell::new(0usize);
        let mut fe = front.clone();
        let mut next = 0usize;
        let mark = |fe: &MarkerFrontEnd, frame: usize| {
            while resumes.at.get(next) == Some(&count.get()) {
                resumes.set(next, fe, count.get(), frame);
                next += 1;
            }
        };
        frames.run_front_end(&mut fe, &mut ev, mark, |_| count.set(count.get() + 1));
        total = count.get();
    };
    let each = |from: usize, to: usize, take: &mut dyn FnMut(&Sample)| {
        if let Some(r) = resumes.before(from) {
            r.stream(&frames, from, to, take);
        }
    };
    let (cols, seams) = chunked::run_after(proto, frames.len, each, plan, pass);
    if total == frames.len {
        (cols, seams, ev)
    } else {
        // The front end gives one sample per frame; should it not, assess what it gave
        // (the serial run's answer) rather than verdicts of the wrong samples.
        serial(frames, front, proto)
    }
}

/// The serial run: each sample assessed as the front end hands it over.
fn serial(
    frames: Frames<'_>,
    front: &MarkerFrontEnd,
    proto: &Assessor,
) -> (VerdictColumns, Seams, Events) {
    let mut ev = Events::default();
    let mut fe = front.clone();
    let mut a = *proto;
    let mut cols = VerdictColumns::with_capacity(frames.len);
    frames.run_front_end(
        &mut fe,
        &mut ev,
        |_, _| {},
        |s| {
            cols.push_noted(&a.assess(s), None);
        },
    );
    let n = cols.len();
    (cols, Seams::serial(n), ev)
}

/// The front end's state just before it hands over sample `index`, with `frame` the next
/// frame it is fed (the recording's length: only its delay line is left to drain).
#[derive(Clone)]
struct Resume {
    front: MarkerFrontEnd,
    index: usize,
    frame: usize,
}

impl Resume {
    /// Hands samples `from..to` (`from >= self.index`) to `take`, in order, running a
    /// copy of the front end on from here (fewer at the end of the recording).
    fn stream(&self, frames: &Frames<'_>, from: usize, to: usize, take: &mut dyn FnMut(&Sample)) {
        let mut fe = self.front.clone();
        let (mut i, mut f) = (self.index, self.frame);
        let mut o = FrameOutput::default();
        while i < to {
            let draining = f >= frames.len;
            if draining {
                o.sample = fe.finish();
            } else {
                frames.push(&mut fe, f, &mut o);
                f += 1;
            }
            let Some(s) = &o.sample else {
                if draining {
                    return;
                }
                continue;
            };
            if i >= from {
                take(s);
            }
            i += 1;
        }
    }
}

/// The resume points the front end's pass leaves, at ascending sample indices `at`.
struct Resumes {
    at: Vec<usize>,
    states: Vec<OnceLock<Option<Box<Resume>>>>,
}

impl Resumes {
    fn new(at: Vec<usize>) -> Self {
        let states = at.iter().map(|_| OnceLock::new()).collect();
        Self { at, states }
    }

    /// Leaves a copy of `front` as resume point `k`.
    fn set(&self, k: usize, front: &MarkerFrontEnd, index: usize, frame: usize) {
        if let Some(slot) = self.states.get(k) {
            let r = Resume {
                front: front.clone(),
                index,
                frame,
            };
            let _ = slot.set(Some(Box::new(r)));
        }
    }

    /// The last resume point at or before sample `i`, waiting until the pass has left it;
    /// `None` when the pass ended without reaching it.
    fn before(&self, i: usize) -> Option<&Resume> {
        let k = self.at.iter().rposition(|&a| a <= i)?;
        self.states.get(k)?.wait().as_deref()
    }
}

/// Leaves every resume point not yet set empty when dropped.
struct Close<'a>(&'a Resumes);

impl Drop for Close<'_> {
    fn drop(&mut self) {
        for s in &self.0.states {
            let _ = s.set(None);
        }
    }
}
