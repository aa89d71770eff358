//! Writing outputs: to a temporary file beside the target, renamed over it only when
//! complete, so a failure never leaves a half-written file under the final name.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use anyhow::Context;

use super::writer::McapWriter;

/// A guard for a file written under a temporary name and renamed into place by
/// [`AtomicFile::commit`]. Dropped without commit, the temporary file is removed.
#[derive(Debug)]
pub struct AtomicFile {
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl AtomicFile {
    /// Creates `.<name>.tmp-<pid>` beside `target`; returns the guard and a writer to it.
    ///
    /// # Errors
    /// When the temporary file cannot be created.
    pub fn create(target: &Path) -> anyhow::Result<(Self, BufWriter<File>)> {
        Self::create_buffered(target, 1 << 20)
    }

    /// [`AtomicFile::create`] with a write buffer of `capacity` bytes: writes at least
    /// that long skip the buffer (go straight to the file, after what it holds).
    ///
    /// # Errors
    /// When the temporary file cannot be created.
    pub fn create_buffered(
        target: &Path,
        capacity: usize,
    ) -> anyhow::Result<(Self, BufWriter<File>)> {
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("poise-out");
        let tmp = target.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let file =
            File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        let guard = Self {
            tmp,
            target: target.to_path_buf(),
            committed: false,
        };
        Ok((guard, BufWriter::with_capacity(capacity, file)))
    }

    /// The final path.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes and syncs `w`, then renames the temporary file into place.
    ///
    /// # Errors
    /// When flushing or renaming fails (the temporary file is then removed).
    pub fn commit(mut self, w: BufWriter<File>) -> anyhow::Result<()> {
        let f = w
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error)
            .with_context(|| format!("cannot write {}", self.tmp.display()))?;
        // A failed sync on an exotic file system is not worth losing the output for.
        let _ = f.sync_all();
        drop(f);
        fs::rename(&self.tmp, &self.target).with_context(|| {
            format!(
                "cannot rename {} to {}",
                self.tmp.display(),
                self.target.display()
            )
        })?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Chunk compression of written MCAP files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Compression {
    /// No compression (fastest to write and read).
    None,
    /// LZ4 (fast).
    Lz4,
    /// Zstandard (smallest).
    #[default]
    Zstd,
}

/// Write buffer of an MCAP output, bytes: below a chunk's stored size, so chunks skip
/// it.
const MCAP_WRITE_BUFFER: usize = 64 << 10;

/// An MCAP output file, written atomically through [`McapWriter`].
#[derive(Debug)]
pub struct McapOut {
    writer: McapWriter<BufWriter<File>>,
    file: AtomicFile,
}

impl McapOut {
    /// Opens `target` (through a temporary file).
    ///
    /// # Errors
    /// When the file cannot be created.
    pub fn create(target: &Path, compression: Compression) -> anyhow::Result<Self> {
        Self::create_with_level(target, compression, 0)
    }

    /// [`McapOut::create`] with a compression level (0: the codec's default; zstd 1–22,
    /// LZ4 3–12 for its high-compression mode, slower).
    ///
    /// # Errors
    /// When the file cannot be created.
    pub fn create_with_level(
        target: &Path,
        compression: Compression,
        level: u32,
    ) -> anyhow::Result<Self> {
        // A chunk (~1 MiB) is written in one piece from the compressor's buffer: with a
        // smaller write buffer it goes straight to the file instead of being copied into
        // the buffer first; the small records (headers, indexes, summary) are buffered.
        let (file, w) = AtomicFile::create_buffered(target, MCAP_WRITE_BUFFER)?;
        let writer = McapWriter::new(
            w,
            compression,
            level,
            concat!("poise-cli ", env!("CARGO_PKG_VERSION")),
        )
        .context("cannot start the MCAP file")?;
        Ok(Self { writer, file })
    }

    /// Adds a channel with its schema; returns the channel id.
    ///
    /// # Errors
    /// When the MCAP writer fails.
    pub fn channel(
        &mut self,
        topic: &str,
        schema: &str,
        schema_encoding: &str,
        schema_data: &[u8],
        encoding: &str,
    ) -> anyhow::Result<u16> {
        let schema_id = self
            .writer
            .add_schema(schema, schema_encoding, schema_data)?;
        Ok(self.writer.add_channel(schema_id, topic, encoding)?)
    }

    /// Adds a JSON channel with a JSON Schema.
    ///
    /// # Errors
    /// When the MCAP writer fails.
    pub fn json_channel(
        &mut self,
        topic: &str,
        schema: &str,
        json_schema: &str,
    ) -> anyhow::Result<u16> {
        self.channel(topic, schema, "jsonschema", json_schema.as_bytes(), "json")
    }

    /// Writes one message at `log_time_ns` (also its publish time).
    ///
    /// # Errors
    /// When the MCAP writer fails.
    pub fn write(&mut self, channel_id: u16, log_time_ns: u64, data: &[u8]) -> anyhow::Result<()> {
        self.writer
            .write(channel_id, log_time_ns, log_time_ns, data)
            .with_context(|| format!("cannot write {}", self.file.tmp.display()))
    }

    /// [`McapOut::write`] of the bytes `encode` appends (straight into the open chunk).
    ///
    /// # Errors
    /// As [`McapWriter::write_with`].
    pub fn write_with(
        &mut self,
        channel_id: u16,
        log_time_ns: u64,
        encode: impl FnOnce(&mut Vec<u8>),
    ) -> anyhow::Result<()> {
        self.writer
            .write_with(channel_id, log_time_ns, log_time_ns, encode)
            .with_context(|| format!("cannot write {}", self.file.tmp.display()))
    }

    /// Adds a metadata record.
    ///
    /// # Errors
    /// When the MCAP writer fails.
    pub fn metadata(&mut self, name: &str, pairs: BTreeMap<String, String>) -> anyhow::Result<()> {
        self.writer
            .metadata(name, pairs.iter().map(|(k, v)| (k.as_str(), v.as_str())))?;
        Ok(())
    }

    /// Finishes the MCAP file (summary, footer) and renames it into place.
    ///
    /// # Errors
    /// When writing the summary, flushing or renaming fails.
    pub fn finish(self) -> anyhow::Result<()> {
        let inner = self
            .writer
            .finish()
            .context("cannot finish the MCAP file")?;
        self.file.commit(inner)
    }
}
