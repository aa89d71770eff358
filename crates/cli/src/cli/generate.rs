//! `poise generate PLAN.toml -o walk.mcap`.

use std::path::PathBuf;

/// Arguments of `poise generate`.
#[derive(clap::Args, Debug, Clone)]
pub struct GenerateArgs {
    /// Footstep plan (TOML).
    pub plan: PathBuf,
    /// Output MCAP.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the trajectories as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// Runs `poise generate`.
///
/// # Errors
/// Always, until the ZMP crate's API is reachable through the facade.
pub fn generate(_args: &GenerateArgs) -> anyhow::Result<u8> {
    anyhow::bail!("`poise generate` needs poise-zmp through the facade, which has not landed yet")
}
