//! The convex hull and polygon code before the single-pass rewrite: the oracle the new
//! code must match bit for bit (`tests/hull_oracle.rs`).
#![allow(dead_code, unreachable_pub, missing_docs)]

pub mod hull;
pub mod polygon;

/// The crate's `math` module, the part the old code used.
mod math {
    pub(super) fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    pub(super) fn abs(x: f64) -> f64 {
        libm::fabs(x)
    }
}
