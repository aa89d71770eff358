//! `poise assess`: stream an MCAP log through the core, one verdict per input sample.
//!
//! ```text
//! read_mcap (sans-IO) ─▶ Run (Visitor: classify channels, decode, group, join plates)
//!   ─▶ Engine (MarkerFrontEnd + Assessor, delay queue) ─▶ Outputs (MCAP, CSV, summary)
//!                                  verdict CDR/JSON, scene (geometry: BoS, support polygon)
//! ```

pub mod body_json;
pub mod decode;
pub mod engine;
pub mod geometry;
pub mod ids;
mod json_scan;
pub mod output;
pub mod run;
pub mod scene;
pub mod summary;

use std::io::Read;

pub use engine::{Engine, EngineSettings, Sink};
pub use output::{
    CSV_HEADER, DEFAULT_SCENE_RATE, EVENT_TOPIC, OutputSettings, OutputSettingsError, Outputs,
    SCENE_TOPIC, VERDICT_TOPIC,
};
pub use run::Run;
pub use summary::Summary;

use crate::mcap_io::{ReadEnd, read_mcap};

/// What a run produced.
#[derive(Debug)]
pub struct Report {
    /// Counts and extremes.
    pub summary: Summary,
    /// How reading ended.
    pub end: ReadEnd,
    /// Last message read before a cut: (topic, log time ns).
    pub last: Option<(String, u64)>,
    /// Channels that carried nothing poise could read: (topic, why).
    pub unsupported: Vec<(String, String)>,
    /// Whether any channel carried samples.
    pub had_samples: bool,
    /// The marker set could not be read: why.
    pub setup_error: Option<String>,
    /// Topic of each channel.
    pub topics: std::collections::HashMap<u16, String>,
}

/// Assesses an MCAP stream into `outputs` (which the caller finishes or drops).
///
/// # Errors
/// An I/O error of the input or an output error. Damage in the input is reported in
/// [`Report::end`], not as an error.
pub fn assess_stream<R: Read>(
    input: R,
    engine: Engine,
    outputs: Outputs,
    progress: Option<Box<dyn FnMut(u64)>>,
    subject_from_log: bool,
) -> anyhow::Result<(Report, Outputs)> {
    let mut run = Run::new(engine, outputs);
    run.on_progress = progress;
    run.subject_from_log = subject_from_log;
    let end = read_mcap(input, &mut run)?;
    run.finish()?;
    let mut summary = std::mem::take(&mut run.summary);
    summary.merge_verdicts(&run.sink.summary);
    let last = run.last.map(|(ch, ns)| (run.topic(ch).to_owned(), ns));
    let mut unsupported: Vec<(String, String)> = run
        .channels
        .values()
        .filter_map(|c| match &c.kind {
            decode::ChannelKind::Unsupported(why) => Some((c.topic.clone(), why.clone())),
            _ => None,
        })
        .collect();
    unsupported.sort();
    let had_samples = run.channels.values().any(|c| c.kind.is_sample());
    let setup_error = run.engine.setup_error.clone();
    let topics = run
        .channels
        .iter()
        .map(|(id, c)| (*id, format!("{} ({})", c.topic, c.schema)))
        .collect();
    Ok((
        Report {
            summary,
            end,
            last,
            unsupported,
            had_samples,
            setup_error,
            topics,
        },
        run.sink,
    ))
}
