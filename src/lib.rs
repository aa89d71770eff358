//! poise: balance assessment from what a gait lab, a humanoid or an exoskeleton records.
#![no_std]
#![forbid(unsafe_code)]

pub use poise_saddle as saddle;
