//! One recording assessed in chunks on several threads, with exact seams.
//!
//! The [`Assessor`] carries a little state from sample to sample
//! ([`poise::StreamState`]: previous time and CoM, last measured step width), so chunk
//! `j >= 1` cannot simply start fresh. It starts with a fresh assessor warmed up over the
//! `warmup` samples before its start (their verdicts discarded). Once every chunk is done,
//! the warm-up's state at the chunk start is compared with the previous chunk's final
//! state — the serial run's state there, because the previous chunk is exact by then.
//! Equal: an assessor resumed from that state gives the serial run's verdicts (the
//! facade's `tests/stream_state.rs`), so the chunk is exact. Different (e.g. the only
//! double support that measured the step width lies before the warm-up): the chunk is
//! re-run from the true state, after the previous one. Either way the verdicts are the
//! serial run's, bit for bit.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use numpy::IntoPyArray;
use poise::{Assessor, Sample, StreamState};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{Error, Result};
use crate::verdicts::{Part, VerdictColumns};

/// Chunks per thread: a few, so a thread slowed by other load takes fewer of them.
const CHUNKS_PER_THREAD: usize = 4;

/// How to split a run (`threads=`, and the private `min_chunk=`, `warmup=` of
/// `poise._poise.assess`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plan {
    /// Worker threads (1: serial).
    pub(crate) threads: usize,
    /// Fewest samples per chunk: below `2 * min_chunk` samples the run is serial.
    pub(crate) min_chunk: usize,
    /// Samples before a chunk's start that warm its assessor up.
    pub(crate) warmup: usize,
}

impl Plan {
    /// Default chunk floor (samples): a chunk's warm-up then costs at most ~10 %.
    pub(crate) const MIN_CHUNK: usize = 20_000;
    /// Default warm-up (samples): 20 s at 100 Hz, several strides of walking.
    pub(crate) const WARMUP: usize = 2048;

    /// `threads` (None: every core), checked.
    pub(crate) fn new(threads: Option<usize>, min_chunk: usize, warmup: usize) -> Result<Self> {
        let threads = match threads {
            None => std::thread::available_parallelism().map_or(1, usize::from),
            Some(0) => {
                return Err(Error::input(
                    "threads",
                    "must be at least 1 (1: serial; None: every core)",
                ));
            }
            Some(k) => k,
        };
        if min_chunk == 0 {
            return Err(Error::input("min_chunk", "must be at least 1"));
        }
        Ok(Self {
            threads,
            min_chunk,
            warmup,
        })
    }

    /// Whether `n` samples make one chunk (a serial run).
    pub(crate) fn is_serial(&self, n: usize) -> bool {
        self.bounds(n).len() <= 2
    }

    /// Chunk boundaries `0 = b_0 < b_1 < ... < b_k = n` (one chunk when serial).
    pub(crate) fn bounds(&self, n: usize) -> Vec<usize> {
        let k = if self.threads <= 1 {
            1
        } else {
            (n / self.min_chunk).clamp(1, self.threads * CHUNKS_PER_THREAD)
        };
        (0..=k).map(|j| j * n / k).collect()
    }
}

/// What happened at the seams: for each chunk `j >= 1`, whether it had to be re-run from
/// the true state (the warm-up state differed).
#[derive(Debug, Default)]
pub(crate) struct Seams {
    /// Chunk boundaries (sample indices, first 0, last N).
    pub(crate) bounds: Vec<usize>,
    /// Per seam `j = 1..k`: true when chunk `j` was re-run.
    pub(crate) rerun: Vec<bool>,
}

impl Seams {
    /// The seams of a serial run of `n` samples: one chunk, none re-run.
    pub(crate) fn serial(n: usize) -> Self {
        Self {
            bounds: vec![0, n],
            rerun: Vec::new(),
        }
    }

    /// Adds `_bounds` (int64 chunk boundaries) and `_rerun` (bool per seam) to a result
    /// dict (private: `poise.assess` drops them; the seam tests read them).
    pub(crate) fn put(self, d: &Bound<'_, PyDict>) -> Result<()> {
        let py = d.py();
        let bounds: Vec<i64> = self.bounds.iter().map(|b| *b as i64).collect();
        d.set_item("_bounds", bounds.into_pyarray(py))?;
        d.set_item("_rerun", self.rerun.into_pyarray(py))?;
        Ok(())
    }
}

/// A chunk's work: its rows, and the warm-up and final states.
struct Slot<'a> {
    part: Part<'a>,
    warm: Option<StreamState>,
    last: Option<StreamState>,
}

/// Assesses samples `0..n` (`sample(i)`) with copies of `proto` as planned; the verdicts
/// are the serial run's, in order. Call with the GIL released.
pub(crate) fn run<F>(proto: &Assessor, n: usize, sample: F, plan: Plan) -> (VerdictColumns, Seams)
where
    F: Fn(usize) -> Sample + Sync,
{
    let each = |from: usize, to: usize, take: &mut dyn FnMut(&Sample)| {
        for i in from..to {
            take(&sample(i));
        }
    };
    run_after(proto, n, each, plan, || {})
}

/// [`run`] over samples that come as a stream: `each(from, to, take)` hands samples
/// `from..to` to `take` in order (fewer at the end of the stream). `first` runs on one of
/// the worker threads before it takes its first chunk (the marker front end's pass, which
/// tells the other workers where their streams start).
pub(crate) fn run_after<E, P>(
    proto: &Assessor,
    n: usize,
    each: E,
    plan: Plan,
    first: P,
) -> (VerdictColumns, Seams)
where
    E: Fn(usize, usize, &mut dyn FnMut(&Sample)) + Sync,
    P: FnOnce() + Send,
{
    let bounds = plan.bounds(n);
    let lens: Vec<usize> = bounds.windows(2).map(|w| w[1] - w[0]).collect();
    let mut cols = VerdictColumns::zeroed(n);
    let mut rerun = Vec::new();
    let parts = cols.parts(&lens);
    let slots: Vec<Mutex<Slot<'_>>> = parts
        .into_iter()
        .map(|part| {
            Mutex::new(Slot {
                part,
                warm: None,
                last: None,
            })
        })
        .collect();
    let chunk = |j: usize, slot: &mut Slot<'_>, from: Option<StreamState>| {
        let (start, end) = (bounds[j], bounds[j + 1]);
        let mut a = *proto;
        // A chunk after the first starts from the true state, or warms up.
        let warm_up = from.is_none() && j > 0;
        let lead = match from {
            Some(state) => {
                a.resume(state);
                start
            }
            None if warm_up => start.saturating_sub(plan.warmup),
            None => start,
        };
        let mut i = lead;
        each(lead, end, &mut |s| {
            if i < start {
                let _ = a.assess(s);
            } else {
                if i == start && warm_up {
                    slot.warm = Some(a.stream_state());
                }
                slot.part.push(&a.assess(s));
            }
            i += 1;
        });
        if warm_up && slot.warm.is_none() {
            slot.warm = Some(a.stream_state());
        }
        slot.last = Some(a.stream_state());
    };
    let k = slots.len();
    let next = AtomicUsize::new(0);
    // Takes the next chunk until none is left. Each slot is locked by one worker only:
    // never contended, and never poisoned since the engine does not panic.
    let worker = || {
        loop {
            let j = next.fetch_add(1, Ordering::Relaxed);
            let Some(m) = slots.get(j) else { break };
            if let Ok(mut slot) = m.lock() {
                chunk(j, &mut slot, None);
            }
        }
    };
    let threads = plan.threads.min(k);
    if threads <= 1 {
        first();
        worker();
    } else {
        std::thread::scope(|s| {
            s.spawn(move || {
                first();
                worker();
            });
            for _ in 1..threads {
                s.spawn(worker);
            }
        });
    }
    let mut slots: Vec<Slot<'_>> = slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
        })
        .collect();
    for j in 1..k {
        let truth = slots[j - 1].last;
        let slot = &mut slots[j];
        let redo = slot.warm != truth;
        if redo {
            slot.part.rewind();
            chunk(j, slot, truth);
        }
        rerun.push(redo);
    }
    let codes = VerdictColumns::merge(slots.into_iter().map(|s| s.part).collect());
    cols.set_codes(codes);
    (cols, Seams { bounds, rerun })
}
