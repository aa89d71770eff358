//! Shared helpers of the integration tests: the binary, the data folder, reading MCAP.
#![allow(dead_code, unreachable_pub)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use mcap::records::{Channel, MessageHeader, SchemaHeader};
use poise_cli::mcap_io::{ReadEnd, SkippedChunk, Visitor, read_mcap};

/// The `poise` binary under test.
pub fn poise() -> Command {
    Command::new(env!("CARGO_BIN_EXE_poise"))
}

/// Runs `poise` with `args`; returns the output.
pub fn run(args: &[&str]) -> Output {
    poise().args(args).output().expect("poise runs")
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `../shared/data` beside the repository, or `None` (the caller prints SKIPPED).
pub fn data_dir() -> Option<PathBuf> {
    let d = repo().join("../shared/data");
    d.is_dir().then_some(d)
}

/// Every `.c3d` file under the data folder, sorted.
pub fn c3d_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        for f in std::fs::read_dir(sub.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            if f.path().extension().is_some_and(|e| e == "c3d") {
                out.push(f.path());
            }
        }
    }
    out.sort();
    out
}

/// A fresh temporary directory for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("poise-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// One message of an MCAP file.
#[derive(Clone, Debug)]
pub struct Msg {
    pub topic: String,
    pub schema: String,
    pub log_time: u64,
    pub data: Vec<u8>,
}

#[derive(Default)]
struct Collect {
    schemas: HashMap<u16, String>,
    channels: HashMap<u16, (String, String)>,
    msgs: Vec<Msg>,
    skipped: Vec<SkippedChunk>,
}

impl Visitor for Collect {
    fn schema(&mut self, h: &SchemaHeader, _: &[u8]) {
        self.schemas.insert(h.id, h.name.clone());
    }
    fn channel(&mut self, c: &Channel) {
        let s = self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
        self.channels.insert(c.id, (c.topic.clone(), s));
    }
    fn message(&mut self, h: &MessageHeader, data: &[u8]) -> anyhow::Result<()> {
        let (topic, schema) = self
            .channels
            .get(&h.channel_id)
            .cloned()
            .unwrap_or_default();
        self.msgs.push(Msg {
            topic,
            schema,
            log_time: h.log_time,
            data: data.to_vec(),
        });
        Ok(())
    }
    fn chunk_skipped(&mut self, s: &SkippedChunk) {
        self.skipped.push(s.clone());
    }
}

/// Reads every message of an MCAP file with poise's own reader.
pub fn read_all(path: &Path) -> (Vec<Msg>, ReadEnd, Vec<SkippedChunk>) {
    let f = std::fs::File::open(path).expect("open mcap");
    let mut c = Collect::default();
    let end = read_mcap(f, &mut c).expect("read mcap");
    (c.msgs, end, c.skipped)
}

/// Messages on `topic`.
pub fn on<'a>(msgs: &'a [Msg], topic: &str) -> Vec<&'a Msg> {
    msgs.iter().filter(|m| m.topic == topic).collect()
}

/// Whether `python3 -c "import mcap"` works.
pub fn python_mcap() -> Option<String> {
    for py in [
        std::env::var("POISE_PYTHON").unwrap_or_default(),
        "python3".to_owned(),
    ] {
        if py.is_empty() {
            continue;
        }
        if Command::new(&py)
            .args(["-c", "import mcap"])
            .output()
            .is_ok_and(|o| o.status.success())
        {
            return Some(py);
        }
    }
    None
}
