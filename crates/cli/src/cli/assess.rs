//! `poise assess IN.mcap [-o OUT.mcap] [--csv OUT.csv] [--subject FILE.toml] [--markers PRESET|FILE]`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use poise::{AssessorSettings, FrontEndSettings, Preset, Role, Subject, SubjectRecord};
use serde::Deserialize;

use super::{EXIT_DAMAGED, EXIT_NOTHING_ASSESSABLE, EXIT_OK};
use crate::assess::{
    DEFAULT_SCENE_RATE, Engine, EngineSettings, OutputSettings, Outputs, assess_stream,
};
use crate::mcap_io::{Compression, ReadEnd};
use crate::schema::Time;
use crate::verdict::VerdictEncoding;

/// Arguments of `poise assess`.
#[derive(clap::Args, Debug, Clone)]
pub struct AssessArgs {
    /// Input MCAP log (`-` for standard input).
    pub input: PathBuf,
    /// Verdict MCAP output: one verdict per sample (poise/msg/Verdict CDR, or poise.Verdict
    /// JSON with --verdict-encoding json), the Foxglove scene in the same encoding
    /// (foxglove_msgs/msg/SceneUpdate CDR, or foxglove.SceneUpdate JSON), detected gait
    /// events.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Verdict CSV output.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Subject (TOML: mass kg, height m, leg_length_left/right m, foot_length m;
    /// optional [assessor], [frontend] and [joints] tables — [joints] maps JointState
    /// names and sets the biped's segments). Default: the log's /subject message.
    #[arg(long)]
    pub subject: Option<PathBuf>,
    /// Marker set: a preset (any, plug-in-gait, isb, hbm2, opensim, fullbody2009) or a
    /// TOML file (`preset = "..."` and a [roles] table, e.g. `left_heel = "LHEE"` or
    /// `"left heel" = "LHEE"`).
    #[arg(long, default_value = "any")]
    pub markers: String,
    /// Verdict (and scene) encoding in the output MCAP: cdr (ROS 2 poise/msg/Verdict, ~400
    /// bytes, and foxglove_msgs/msg/SceneUpdate: what Foxglove and mcap-ros2-support
    /// decode) or json (poise.Verdict, ~1 KB, and foxglove.SceneUpdate).
    #[arg(long, value_enum, default_value_t = VerdictEncoding::Cdr)]
    pub verdict_encoding: VerdictEncoding,
    /// Foxglove scene updates (CoM, XCoM, ZMP, BoS outline, support polygon) per second of
    /// log time, Hz; 0 = one with every verdict. Verdicts are always one per sample.
    #[arg(long, value_name = "HZ", default_value_t = DEFAULT_SCENE_RATE)]
    pub scene_rate: f64,
    /// No Foxglove scene channel at all.
    #[arg(long)]
    pub no_scene: bool,
    /// Chunk compression of the output MCAP. Per 10^6 CDR verdicts with the 30 Hz scene:
    /// lz4 ~234 MB; zstd ~108 MB, ~2.2x the CPU time of lz4; none ~483 MB, ~0.8x.
    #[arg(long, value_enum, default_value_t = Compression::Lz4)]
    pub compression: Compression,
    /// Compression level (0: the default, for lz4 poise's record-aware encoder; zstd 1-22;
    /// lz4 1-2 = liblz4 at acceleration 1, ~4% smaller for ~1.25x the total CPU time; lz4
    /// 3-12 = high-compression mode).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub compression_level: u32,
    /// No progress bar and no summary table.
    #[arg(short, long)]
    pub quiet: bool,
}

/// A `--subject` file.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct SubjectFile {
    #[serde(flatten)]
    record: SubjectRecord,
    assessor: Option<AssessorSettings>,
    frontend: Option<FrontEndSettings>,
    joints: Option<crate::joints::JointSettings>,
}

/// A `--markers` file.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct MarkersFile {
    preset: Option<String>,
    #[serde(default)]
    roles: std::collections::BTreeMap<String, String>,
}

/// A marker role by its name (`left heel`, `right MT1`, …), any case, `_` for a space.
fn role_by_name(name: &str) -> Option<Role> {
    let name = name.replace('_', " ");
    Role::ALL
        .into_iter()
        .find(|r| r.name().eq_ignore_ascii_case(&name))
}

/// A preset by name.
///
/// # Errors
/// When the name is not a preset, listing them.
pub fn preset(name: &str) -> anyhow::Result<Preset> {
    Ok(
        match name.to_ascii_lowercase().replace(['-', '_'], "").as_str() {
            "any" => Preset::Any,
            "plugingait" | "pig" => Preset::PlugInGait,
            "isb" => Preset::Isb,
            "hbm2" => Preset::Hbm2,
            "opensim" => Preset::OpenSim,
            "fullbody2009" | "fullbody" => Preset::FullBody2009,
            _ => bail!(
                "unknown marker preset `{name}`: any, plug-in-gait, isb, hbm2, opensim, fullbody2009, or a .toml file"
            ),
        },
    )
}

fn markers(arg: &str) -> anyhow::Result<(Preset, Vec<(Role, String)>)> {
    if !Path::new(arg)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        return Ok((preset(arg)?, Vec::new()));
    }
    let text =
        std::fs::read_to_string(arg).with_context(|| format!("cannot read --markers {arg}"))?;
    let file: MarkersFile = toml::from_str(&text).with_context(|| format!("--markers {arg}"))?;
    let p = preset(file.preset.as_deref().unwrap_or("any"))?;
    let mut roles = Vec::new();
    for (name, label) in file.roles {
        let role = role_by_name(&name).with_context(|| {
            let names: Vec<&str> = Role::ALL.iter().map(|r| r.name()).collect();
            format!(
                "--markers {arg}: unknown role `{name}`; roles are {}",
                names.join(", ")
            )
        })?;
        roles.push((role, label));
    }
    Ok((p, roles))
}

/// Engine settings from the arguments; `true` when the subject came from a file.
///
/// # Errors
/// When a settings file is unreadable or invalid.
pub fn engine_settings(args: &AssessArgs) -> anyhow::Result<(EngineSettings, bool)> {
    let (preset, roles) = markers(&args.markers)?;
    let file = match &args.subject {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("cannot read --subject {}", p.display()))?;
            toml::from_str::<SubjectFile>(&text)
                .with_context(|| format!("--subject {}", p.display()))?
        }
        None => SubjectFile::default(),
    };
    let (subject, _) = Subject::from_record(&file.record);
    subject
        .validate()
        .map_err(|e| anyhow::anyhow!("--subject: {e}"))?;
    let settings = EngineSettings {
        preset,
        roles,
        subject,
        frontend: file.frontend.unwrap_or_default(),
        assessor: file.assessor.unwrap_or_default(),
        joints: file.joints.unwrap_or_default(),
    };
    settings
        .joints
        .validate()
        .map_err(|e| anyhow::anyhow!("--subject: {e}"))?;
    Ok((settings, args.subject.is_some()))
}

/// Output settings from the arguments.
#[must_use]
pub fn output_settings(args: &AssessArgs) -> OutputSettings {
    OutputSettings {
        compression: args.compression,
        compression_level: args.compression_level,
        verdict_encoding: args.verdict_encoding,
        scene_rate: (!args.no_scene).then_some(args.scene_rate),
    }
}

/// Runs `poise assess`; returns the exit code.
///
/// # Errors
/// I/O errors and invalid settings. Damaged input is exit code 4, not an error.
pub fn assess(args: &AssessArgs) -> anyhow::Result<u8> {
    let (settings, subject_given) = engine_settings(args)?;
    let engine = Engine::new(settings)?;
    let out_settings = output_settings(args);
    out_settings
        .validate()
        .map_err(|e| anyhow::anyhow!("--scene-rate {}: {e}", args.scene_rate))?;
    let outputs = Outputs::create(args.output.as_deref(), args.csv.as_deref(), &out_settings)?;
    let name = args.input.display().to_string();
    let (input, len): (Box<dyn std::io::Read>, u64) = if name == "-" {
        (Box::new(std::io::stdin().lock()), 0)
    } else {
        let f = std::fs::File::open(&args.input).with_context(|| format!("cannot open {name}"))?;
        let len = f.metadata().map(|m| m.len()).unwrap_or(0);
        (Box::new(f), len)
    };
    let bar = (!args.quiet && std::io::stderr().is_terminal() && len > 0).then(|| {
        let b = indicatif::ProgressBar::new(len);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} assessing [{bar:40}] {bytes}/{total_bytes} {bytes_per_sec} eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    });
    let progress: Option<Box<dyn FnMut(u64)>> = bar
        .clone()
        .map(|b| Box::new(move |n| b.set_position(n)) as Box<dyn FnMut(u64)>);
    let (report, outputs) = assess_stream(input, engine, outputs, progress, !subject_given)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    // Outputs are complete for what was read: rename them into place even when the
    // input was damaged, so nothing that could be assessed is lost.
    outputs.finish()?;
    if !args.quiet {
        let topics = |id: u16| report.topics.get(&id).cloned().unwrap_or_default();
        eprint!("{}", report.summary.table(&topics, &report.end));
    }
    for (topic, why) in &report.unsupported {
        eprintln!("poise: topic {topic}: {why}");
    }
    if let Some(e) = &report.setup_error {
        eprintln!("poise: {name}: {e}: every frame is reported as invalid input");
    }
    let at = || {
        report
            .last
            .as_ref()
            .map_or_else(String::new, |(topic, ns)| {
                format!(
                    ", after the message on {topic} at log time {:.6} s",
                    Time::from_nanos(*ns).seconds()
                )
            })
    };
    match &report.end {
        ReadEnd::Complete => {}
        ReadEnd::Truncated { offset } => {
            eprintln!(
                "poise: {name}: file truncated at byte {offset}{}: assessed {} samples up to the cut",
                at(),
                report.summary.verdicts
            );
            return Ok(EXIT_DAMAGED);
        }
        ReadEnd::Corrupt { offset, reason } => {
            eprintln!(
                "poise: {name}: corrupt record at byte {offset} ({reason}){}: assessed {} samples up to it",
                at(),
                report.summary.verdicts
            );
            return Ok(EXIT_DAMAGED);
        }
    }
    if !report.summary.skipped_chunks.is_empty() {
        eprintln!(
            "poise: {name}: {} damaged chunk(s) skipped (see above)",
            report.summary.skipped_chunks.len()
        );
        return Ok(EXIT_DAMAGED);
    }
    if !report.had_samples {
        eprintln!(
            "poise: {name}: no topic with samples poise can assess (poise.MarkerFrame, poise.BodyState, poise/msg/BodyState, geometry_msgs/msg/PointStamped, sensor_msgs/msg/JointState)"
        );
        return Ok(EXIT_NOTHING_ASSESSABLE);
    }
    Ok(EXIT_OK)
}

#[cfg(test)]
mod tests {
    use super::{Role, role_by_name};

    #[test]
    fn roles_by_name_with_spaces_or_underscores() {
        assert_eq!(role_by_name("left heel"), Some(Role::LeftHeel));
        assert_eq!(role_by_name("left_heel"), Some(Role::LeftHeel));
        assert_eq!(role_by_name("RIGHT_mt1"), Some(Role::RightMt1));
        assert_eq!(role_by_name("sacrum"), Some(Role::Sacrum));
        assert_eq!(role_by_name("left knee"), None);
    }
}
