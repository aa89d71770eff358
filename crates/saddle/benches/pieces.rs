//! Where the time of `SaddleSpace::margins` goes: each piece on the same seeded postures
//! as `benches/saddle.rs`, as fastest / 10th-percentile / median batch times per sample
//! (a batch of 1024 samples mostly runs inside one time slice, so these are robust on a
//! loaded machine). Run twice: on 1024 different postures, where data-dependent branches
//! are mispredicted, and on one posture repeated, where they are not; the difference is
//! the cost of the branches. A third round runs the entry points on a real walking
//! stream (frames in order) when `../shared/data` is there.
//!
//! `cargo bench -p poise-saddle --bench pieces`

use core::hint::black_box;
use std::time::Instant;

use poise_saddle::{BaseOfSupport, SaddleFrame, SaddleInput, SaddleSpace};

mod common;
use common::postures;

fn batches<T>(what: &str, inputs: &[T], mut f: impl FnMut(&T)) {
    let mut per = Vec::with_capacity(3000);
    for _ in 0..3000 {
        let t0 = Instant::now();
        for p in inputs {
            f(black_box(p));
        }
        per.push(t0.elapsed().as_secs_f64() / inputs.len() as f64);
    }
    per.sort_by(f64::total_cmp);
    eprintln!(
        "{what:<40} fastest {:6.1} ns  p10 {:6.1} ns  median {:6.1} ns",
        per[0] * 1e9,
        per[per.len() / 10] * 1e9,
        per[per.len() / 2] * 1e9
    );
}

fn main() {
    let inputs = postures();
    let space = SaddleSpace::default();
    let frames: Vec<_> = inputs
        .iter()
        .map(|p| {
            let f = SaddleFrame::new(p.left, p.right, p.h_left, p.h_right, 1e-3).unwrap();
            let c = f.to_saddle(p.com.xy());
            let x = c + f.to_saddle_vector(p.com_velocity.xy()) * 0.3;
            (f, c, x)
        })
        .collect();
    let axes: Vec<_> = frames.iter().map(|f| f.0.x_axis).collect();
    // A third round on a real walking stream, when the data is there.
    let walk = common::walking(4096).filter(|w| w.len() > 1024);
    let rounds = if walk.is_some() { 3 } else { 2 };
    for round in 0..rounds {
        let inputs: Vec<SaddleInput> = match (round, &walk) {
            (0, _) => inputs.clone(),
            (2, Some(w)) => w.clone(),
            _ => vec![inputs[3]; 1024],
        };
        if round == 2 {
            // Only the whole entry points: the piece-wise rows below need bench postures.
            eprintln!("-- real walking stream ({} frames in order)", inputs.len());
            batches("SaddleSpace::margins", &inputs, |p| {
                black_box(probe_margins(&space, p)).ok();
            });
            batches("SaddleSpace::evaluate", &inputs, |p| {
                black_box(probe_evaluate(&space, p)).ok();
            });
            continue;
        }
        let frames: Vec<_> = if round == 0 {
            frames.clone()
        } else {
            vec![frames[3]; 1024]
        };
        let axes: Vec<_> = if round == 0 {
            axes.clone()
        } else {
            vec![axes[3]; 1024]
        };
        eprintln!(
            "-- {}",
            if round == 0 {
                "random postures"
            } else {
                "one posture repeated"
            }
        );
        batches("empty loop", &inputs, |p| {
            black_box(p);
        });
        batches("libm::atan2(x_axis)", &axes, |a| {
            black_box(libm::atan2(a.y, a.x));
        });
        batches("libm::sqrt", &axes, |a| {
            black_box(libm::sqrt(a.y + 2.0));
        });
        batches("SaddleFrame::new", &inputs, |p| {
            black_box(SaddleFrame::new(p.left, p.right, p.h_left, p.h_right, 1e-3)).ok();
        });
        batches("BoS::new + margins(2) given frame", &frames, |(f, c, x)| {
            let b = BaseOfSupport::new(f, 0.1);
            black_box(b.margins(f, *c, *x));
        });
        batches("BoS::margin (1) given frame", &frames, |(f, c, _)| {
            let b = BaseOfSupport::new(f, 0.1);
            black_box(b.margin(f, *c));
        });
        batches("SaddleSpace::margins", &inputs, |p| {
            black_box(probe_margins(&space, p)).ok();
        });
        batches("SaddleSpace::evaluate", &inputs, |p| {
            black_box(probe_evaluate(&space, p)).ok();
        });
    }
}

/// `evaluate` as one symbol: every round times the same machine code (inlined into
/// each closure, its speed moved by ±10% with the code around it).
#[inline(never)]
pub fn probe_evaluate(
    space: &SaddleSpace,
    p: &SaddleInput,
) -> Result<poise_saddle::SaddleState, poise_saddle::SaddleError> {
    space.evaluate(p)
}

/// The hot path as one symbol, to read its machine code (`objdump -d -l` of the bench).
#[inline(never)]
pub fn probe_margins(
    space: &SaddleSpace,
    p: &SaddleInput,
) -> Result<poise_saddle::Margins, poise_saddle::SaddleError> {
    space.margins(p)
}
