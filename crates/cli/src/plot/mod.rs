//! Plots.
/// Plot.
///
/// # Errors
/// Not yet.
pub fn plot_file(_i: &std::path::Path, _o: &std::path::Path) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
