//! Instruction-count harness for `valgrind --tool=callgrind`: runs `SaddleSpace::evaluate`
//! and `SaddleSpace::margins` on the bench postures, each behind an `#[inline(never)]`
//! probe so callgrind can attribute the cost (`--toggle-collect=count::probe_evaluate`).
//!
//! ```text
//! cargo build --release -p poise-saddle --example count
//! valgrind --tool=callgrind --toggle-collect='count::probe_evaluate' \
//!     target/release/examples/count 100
//! ```
//! Divide the collected instructions by `rounds × 1024` (printed) for a per-sample count.

use core::hint::black_box;

use poise_saddle::{Margins, SaddleError, SaddleInput, SaddleSpace, SaddleState};

#[path = "../benches/common/mod.rs"]
mod common;

/// One evaluate call, as its own symbol.
#[inline(never)]
fn probe_evaluate(space: &SaddleSpace, p: &SaddleInput) -> Result<SaddleState, SaddleError> {
    space.evaluate(p)
}

/// One margins call, as its own symbol.
#[inline(never)]
fn probe_margins(space: &SaddleSpace, p: &SaddleInput) -> Result<Margins, SaddleError> {
    space.margins(p)
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let inputs = common::postures();
    let space = SaddleSpace::default();
    for _ in 0..rounds {
        for p in &inputs {
            let _ = black_box(probe_evaluate(&space, black_box(p)));
            let _ = black_box(probe_margins(&space, black_box(p)));
        }
    }
    println!("samples per probe: {}", rounds * inputs.len());
}
