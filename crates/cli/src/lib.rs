//! # poise-cli
//!
//! The `poise` command line and the library under it. Data flow of `poise assess`:
//!
//! ```text
//! IN.mcap ──LinearReader (sans-IO, streamed)──▶ decode (JSON / CDR, per topic)
//!        ──▶ poise::Assessor::assess (the core: every number)──▶ verdict JSON
//!        ──▶ OUT.mcap (temp file + rename) · OUT.csv · summary table on stderr
//! ```
//!
//! The adapters here own I/O, file formats, progress and reporting; they contain no model
//! arithmetic. `poise import` turns C3D and OpenSim TRC/MOT recordings into MCAP logs of
//! `poise.MarkerFrame` messages, `poise plot` draws what a verdict log says.

pub mod assess;
pub mod cdr;
pub mod cli;
pub mod fuzz;
pub mod import;
pub mod joints;
pub mod mcap_io;
pub mod plot;
pub mod schema;
pub mod synth;
pub mod verdict;
