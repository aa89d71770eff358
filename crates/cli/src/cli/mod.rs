//! The subcommands, as functions returning the process exit code.

mod assess;
mod generate;

use std::path::Path;

use anyhow::bail;

pub use assess::{AssessArgs, assess, engine_settings, output_settings, preset};
pub use generate::{GenerateArgs, PREVIEW, WALK_SCHEMA, generate};

use crate::mcap_io::Compression;

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: an error (I/O, unreadable file, bad settings).
pub const EXIT_ERROR: u8 = 1;
/// Exit code: nothing assessable in the input (unknown or wrong schemas only).
pub const EXIT_NOTHING_ASSESSABLE: u8 = 3;
/// Exit code: the input is damaged (truncated or corrupt); what could be read was
/// assessed and written.
pub const EXIT_DAMAGED: u8 = 4;

/// `poise schema [NAME]`: the JSON Schemas of the JSON messages and the `ros2msg` texts of
/// the CDR ones (the default verdict encoding and the ROS 2 inputs), and the Foxglove scene
/// update poise writes in either encoding.
///
/// # Errors
/// When `name` is not a schema poise defines.
pub fn schema(name: Option<&str>) -> anyhow::Result<u8> {
    use crate::schema as sc;
    // The JSON Schemas of poise's JSON messages, then the ros2msg texts of the CDR ones
    // (the default verdict encoding and the ROS 2 inputs).
    let mut all: Vec<(&str, &str)> = sc::all_schemas().to_vec();
    all.extend([
        (crate::verdict::VERDICT_CDR, crate::verdict::VERDICT_ROS2MSG),
        (
            crate::assess::scene::SCENE_UPDATE_CDR,
            crate::assess::scene::SCENE_UPDATE_ROS2MSG,
        ),
        (sc::SCENE_UPDATE, crate::assess::scene::SCENE_UPDATE_SCHEMA),
        (sc::ROS_BODY_STATE, sc::ROS_BODY_STATE_MSG),
        (sc::ROS_JOINT_STATE, sc::ROS_JOINT_STATE_MSG),
        (sc::ROS_POINT_STAMPED, sc::ROS_POINT_STAMPED_MSG),
    ]);
    match name {
        None => {
            for (n, s) in all {
                println!("# {n}\n{s}");
            }
        }
        Some(want) => match all.iter().find(|(n, _)| *n == want) {
            Some((_, s)) => print!("{s}"),
            None => {
                let names: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
                bail!("no schema `{want}`; poise defines {}", names.join(", "));
            }
        },
    }
    Ok(EXIT_OK)
}

/// `poise import IN -o OUT.mcap [--mot FILE] [--keep A,B,...]`.
///
/// # Errors
/// When the input cannot be read or parsed, or the output written.
pub fn import(
    input: &Path,
    output: &Path,
    mot: Option<&Path>,
    keep: &[String],
    compression: Compression,
) -> anyhow::Result<u8> {
    let ext = input
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let mut rec = match ext.as_str() {
        "c3d" => crate::import::read_c3d(input)?,
        "trc" => crate::import::read_trc(input, mot)?,
        _ => bail!(
            "{}: unknown input type `.{ext}` (poise imports .c3d and .trc [+ --mot])",
            input.display()
        ),
    };
    if !keep.is_empty() {
        rec.keep_markers(keep)?;
    }
    let n = rec.write_mcap(output, compression)?;
    let plates = rec.forces.len();
    eprintln!(
        "poise: {} → {}: {n} frames at {} Hz, {} markers, {plates} force plates, {} events; axes {}",
        input.display(),
        output.display(),
        rec.rate,
        rec.labels.len(),
        rec.events.len(),
        rec.axes
    );
    Ok(EXIT_OK)
}

/// `poise plot VERDICTS.mcap -o FIG.png|.svg`.
///
/// # Errors
/// When the log cannot be read or the figure written.
pub fn plot(input: &Path, output: &Path) -> anyhow::Result<u8> {
    crate::plot::plot_file(input, output)?;
    Ok(EXIT_OK)
}
