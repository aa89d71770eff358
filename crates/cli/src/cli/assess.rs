//! `poise assess IN.mcap`.

use std::path::PathBuf;

/// Arguments of `poise assess`.
#[derive(clap::Args, Debug, Clone)]
pub struct AssessArgs {
    /// Input MCAP log.
    pub input: PathBuf,
}

/// Runs `poise assess`.
///
/// # Errors
/// Not yet.
pub fn assess(_args: &AssessArgs) -> anyhow::Result<u8> {
    anyhow::bail!("not yet")
}
