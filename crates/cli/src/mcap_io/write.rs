//! Writing outputs: to a temporary file beside the target, renamed over it only when
//! complete, so a failure never leaves a half-written file under the final name.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use anyhow::Context;
use mcap::records::MessageHeader;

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
        Ok((guard, BufWriter::with_capacity(1 << 20, file)))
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

/// An MCAP output file with JSON channels, written atomically.
pub struct McapOut {
    writer: mcap::Writer<BufWriter<File>>,
    file: AtomicFile,
    seq: BTreeMap<u16, u32>,
}

impl std::fmt::Debug for McapOut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapOut")
            .field("file", &self.file)
            .finish_non_exhaustive()
    }
}

impl McapOut {
    /// Opens `target` (through a temporary file).
    ///
    /// # Errors
    /// When the file cannot be created.
    pub fn create(target: &Path, compression: Compression) -> anyhow::Result<Self> {
        Self::create_with_level(target, compression, 0)
    }

    /// [`McapOut::create`] with a compression level (0: the library's default; zstd 1–22,
    /// LZ4 3–12 for its high-compression mode, slower).
    ///
    /// # Errors
    /// When the file cannot be created.
    pub fn create_with_level(
        target: &Path,
        compression: Compression,
        level: u32,
    ) -> anyhow::Result<Self> {
        let (file, w) = AtomicFile::create(target)?;
        let compression = match compression {
            Compression::None => None,
            Compression::Lz4 => Some(mcap::Compression::Lz4),
            Compression::Zstd => Some(mcap::Compression::Zstd),
        };
        let writer = mcap::WriteOptions::new()
            .compression(compression)
            .compression_level(level)
            // Each chunk carries its own CRC (checked by readers); a second pass over the
            // whole data section for one more CRC costs ~3 % of `poise assess` and guards
            // nothing a chunk CRC does not.
            .calculate_data_section_crc(false)
            .profile("")
            .library(concat!("poise-cli ", env!("CARGO_PKG_VERSION")))
            .create(w)
            .context("cannot start the MCAP file")?;
        Ok(Self {
            writer,
            file,
            seq: BTreeMap::new(),
        })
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
        Ok(self
            .writer
            .add_channel(schema_id, topic, encoding, &BTreeMap::new())?)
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
        let seq = self.seq.entry(channel_id).or_insert(0);
        *seq = seq.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: *seq,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        self.writer.write_to_known_channel(&header, data)?;
        Ok(())
    }

    /// Adds a metadata record.
    ///
    /// # Errors
    /// When the MCAP writer fails.
    pub fn metadata(&mut self, name: &str, pairs: BTreeMap<String, String>) -> anyhow::Result<()> {
        self.writer.write_metadata(&mcap::records::Metadata {
            name: name.to_owned(),
            metadata: pairs,
        })?;
        Ok(())
    }

    /// Finishes the MCAP file (summary, footer) and renames it into place.
    ///
    /// # Errors
    /// When writing the summary, flushing or renaming fails.
    pub fn finish(mut self) -> anyhow::Result<()> {
        self.writer
            .finish()
            .context("cannot finish the MCAP file")?;
        let inner = self.writer.into_inner();
        self.file.commit(inner)
    }
}
