//! Writing outputs: to a temporary file beside the target, renamed over it only when
//! complete, so a failure never leaves a half-written file under the final name.
//!
//! # Writeback during the run
//! A finished output is synced before the rename, so a file under its final name is
//! also durable. The kernel starts writing dirty pages back on its own only beyond
//! `vm.dirty_background_ratio` (GBs on a machine with RAM to spare) or after
//! `vm.dirty_expire_centisecs` (30 s), so a run's whole output would still be dirty at
//! that sync, which then waits for all of it: for 10^6 CDR verdicts (234 MB, lz4) the
//! final `fsync` took 0.12-0.15 s of a ~0.85 s run (strace -T, ext4 on virtio; on tmpfs
//! it is free). So each [`AtomicFile`] has a thread ([`Writeback`]) that reads the
//! temporary file's length every [`WRITEBACK_POLL`] and, once [`WRITEBACK_BYTES`] more
//! have reached the kernel since its last sync, `sync_data`s its own `try_clone` of the
//! file: the disk writes while the run computes. Measured on that run: the final sync
//! 0.001-0.015 s, last write to rename 0.003-0.03 s, from 13 background syncs (8 MiB:
//! 25 syncs, a little less left at the end; 32-64 MiB: ~0.02 s left). Whole run, best of
//! 5 interleaved on a shared machine: 1.03 -> 0.88 s wall, 0.64 s CPU both; with
//! `--compression none --csv` (483 + 276 MB) the final syncs went from 0.45-0.63 s to
//! ~0.05 s.
//!
//! Why it is sound:
//! - The thread counts and syncs only what reached the kernel (the file's length), not
//!   what a `BufWriter` still holds; [`AtomicFile::commit`] flushes that, stops and
//!   joins the thread (waiting for a sync in flight, which the final one would wait for
//!   anyway), then makes the final `sync_all` as before. That sync still decides
//!   durability; the background ones only leave it less to do, and their errors are
//!   ignored as its are. (The clone shares the open file description, so a writeback
//!   error the thread's sync reports is not reported again to the final one: harmless
//!   while the final sync's result is ignored, but should it ever fail the commit, the
//!   thread's results must count too.)
//! - At most one sync is in flight (the thread makes them one after another), and the
//!   writing thread never waits for one except at the end.
//! - Names are untouched: the rename comes after the join, and a dropped
//!   [`AtomicFile`] (any error path, or a panic) joins the thread before removing the
//!   temporary file. The thread holds its own clone, so stopping it does not depend on
//!   the caller's writer having been dropped.
//! - The bytes written are the same: the thread only reads the length and syncs.
//! - Small outputs (a plot, a short run) finish before the threshold: the thread only
//!   starts, polls and stops (tens of µs). CSV and every other [`AtomicFile`] output
//!   get the same writeback; `--compression none` (~2x the bytes) just syncs more often.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::thread::{self, JoinHandle};
use std::time::Duration;

use anyhow::Context;

use super::writer::McapWriter;

/// A guard for a file written under a temporary name and renamed into place by
/// [`AtomicFile::commit`]. Dropped without commit, the temporary file is removed.
#[derive(Debug)]
pub struct AtomicFile {
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
    /// The background writeback of the temporary file (`None`: it could not start).
    writeback: Option<Writeback>,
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
        Self::create_with_writeback(target, capacity, WRITEBACK_BYTES)
    }

    /// [`AtomicFile::create_buffered`] whose background writeback syncs the file every
    /// `writeback_bytes` bytes that reached it.
    fn create_with_writeback(
        target: &Path,
        capacity: usize,
        writeback_bytes: u64,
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
            writeback: Writeback::start(&file, writeback_bytes),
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
        // Waits for a background sync in flight (the final one would wait for it anyway).
        drop(self.writeback.take());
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
        // The thread is stopped and joined before the file goes, on every path.
        drop(self.writeback.take());
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Bytes that reach an output between background syncs: 16 MiB left about as little
/// to the final sync as 8 MiB (~0.005 s of 234 MB) with half the syncs (each also a
/// journal commit and a device cache flush that the rest of the machine feels).
const WRITEBACK_BYTES: u64 = 16 << 20;

/// How often the writeback thread reads the output's length.
const WRITEBACK_POLL: Duration = Duration::from_millis(10);

/// A thread that syncs a clone of an output while it is being written, so that the
/// final sync finds little left to write.
#[derive(Debug)]
struct Writeback {
    /// Dropping it stops the thread.
    stop: Option<Sender<()>>,
    /// Returns the number of syncs it made.
    thread: Option<JoinHandle<u64>>,
}

impl Writeback {
    /// Starts the thread on a clone of `file`; `None` when it cannot be cloned or the
    /// thread cannot start (the output is then written as without it).
    fn start(file: &File, every: u64) -> Option<Self> {
        let clone = file.try_clone().ok()?;
        let (stop, stopped) = mpsc::channel();
        let thread = thread::Builder::new()
            .name("poise-writeback".into())
            .spawn(move || write_back(&clone, &stopped, every))
            .ok()?;
        Some(Self {
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// Stops the thread and waits for it (and for a sync in flight); returns the number
    /// of syncs it made.
    fn stop(&mut self) -> u64 {
        drop(self.stop.take());
        self.thread.take().map_or(0, |t| t.join().unwrap_or(0))
    }
}

impl Drop for Writeback {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Syncs `file` whenever `every` bytes reached it since the last sync, until `stop`
/// disconnects. Its errors are ignored as the final sync's are.
fn write_back(file: &File, stop: &Receiver<()>, every: u64) -> u64 {
    let mut synced = 0u64;
    let mut syncs = 0;
    while let Err(RecvTimeoutError::Timeout) = stop.recv_timeout(WRITEBACK_POLL) {
        let Ok(meta) = file.metadata() else {
            break;
        };
        let len = meta.len();
        if len.saturating_sub(synced) >= every {
            let _ = file.sync_data();
            synced = len;
            syncs += 1;
        }
    }
    syncs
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

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    /// A fresh directory for one test.
    fn scratch(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("poise-write-{test}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Test bytes that are not all alike (a shifted block would show).
    fn pattern(len: usize) -> Vec<u8> {
        (0..len).map(|i| (i * 7 + i / 251) as u8).collect()
    }

    /// The directory's entries (the final file only, once committed).
    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        v.sort();
        v
    }

    /// Writes `data` in 256 KiB pieces, pausing so the thread sees the file grow.
    fn write_slowly(w: &mut BufWriter<File>, data: &[u8]) {
        for piece in data.chunks(256 << 10) {
            w.write_all(piece).unwrap();
            w.flush().unwrap();
            thread::sleep(WRITEBACK_POLL * 3);
        }
    }

    #[test]
    fn writeback_syncs_while_writing_and_commits_the_same_bytes() {
        let dir = scratch("syncs");
        let target = dir.join("out.bin");
        let data = pattern(4 << 20);
        let (mut guard, mut w) =
            AtomicFile::create_with_writeback(&target, 64 << 10, 512 << 10).unwrap();
        write_slowly(&mut w, &data);
        // At least one sync per 512 KiB cannot be promised on a loaded machine; some can.
        let syncs = guard.writeback.as_mut().unwrap().stop();
        assert!(syncs >= 1, "{syncs} background syncs");
        guard.commit(w).unwrap();
        assert_eq!(fs::read(&target).unwrap(), data);
        assert_eq!(entries(&dir), ["out.bin"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn small_output_commits_with_the_thread_running() {
        let dir = scratch("small");
        let target = dir.join("out.bin");
        let (guard, mut w) = AtomicFile::create(&target).unwrap();
        assert!(guard.writeback.is_some());
        w.write_all(b"poise").unwrap();
        guard.commit(w).unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"poise");
        assert_eq!(entries(&dir), ["out.bin"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_output_leaves_no_file_after_background_syncs() {
        let dir = scratch("failed");
        let target = dir.join("out.bin");
        let (guard, mut w) =
            AtomicFile::create_with_writeback(&target, 64 << 10, 512 << 10).unwrap();
        write_slowly(&mut w, &pattern(2 << 20));
        // The guard goes first (as when `?` leaves a caller whose writer outlives it):
        // its thread holds its own clone, so stopping it does not wait for the writer.
        drop(guard);
        assert_eq!(entries(&dir), Vec::<String>::new());
        drop(w);
        assert_eq!(entries(&dir), Vec::<String>::new());
        fs::remove_dir_all(&dir).unwrap();
    }
}
