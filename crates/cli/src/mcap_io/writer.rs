//! A streaming MCAP writer built for throughput: records are appended to one chunk
//! buffer, and each chunk gets one CRC-32 pass and one compression pass when it is full
//! (~1 MiB, a few thousand verdicts: it stays in cache while it is built). Behind the
//! chunks come their message indexes; the summary section repeats the schemas and
//! channels and holds statistics, chunk and metadata indexes and the summary offsets, so
//! indexed readers (the `mcap` crate, Python `mcap`, Foxglove) seek straight to the data.

use std::io::{self, Write};

use super::compress::ChunkCompressor;
use super::records::{
    self as rec, ChannelRecord, ChunkIndexRecord, MAGIC, MESSAGE_HEAD, SchemaRecord, op,
};
use super::write::Compression;

/// Default uncompressed chunk size, bytes: big enough that per-chunk costs vanish,
/// small enough to compress while still in cache.
pub const DEFAULT_CHUNK_SIZE: usize = 1 << 20;

/// Largest message data accepted, bytes (a record length must fit MCAP's `u32` fields
/// of the chunk and message index bookkeeping with room to spare).
const MESSAGE_LIMIT: usize = 1 << 30;

/// Per-channel state: the message index of the open chunk, the sequence counter and the
/// message count.
#[derive(Debug, Default)]
struct ChannelState {
    /// (log time, offset of the record in the uncompressed chunk) of the open chunk.
    index: Vec<(u64, u64)>,
    sequence: u32,
    count: u64,
}

/// Writes an MCAP file to `W` front to back (no seeking).
#[derive(Debug)]
pub struct McapWriter<W: Write> {
    out: W,
    /// Bytes written to `out` so far.
    pos: u64,
    chunk: Vec<u8>,
    chunk_size: usize,
    chunk_start_ns: u64,
    chunk_end_ns: u64,
    compressor: ChunkCompressor,
    schemas: Vec<SchemaRecord>,
    channels: Vec<ChannelRecord>,
    /// Indexed by channel id.
    state: Vec<ChannelState>,
    chunk_indexes: Vec<ChunkIndexRecord>,
    /// Every chunk's (channel, message index offset) pairs, back to back.
    index_offsets: Vec<(u16, u64)>,
    /// Metadata indexes: (record offset, record length, name).
    metadata: Vec<(u64, u64, String)>,
    /// Scratch for records written outside chunks.
    scratch: Vec<u8>,
    messages: u64,
    start_ns: u64,
    end_ns: u64,
}

impl<W: Write> McapWriter<W> {
    /// Starts a file: magic and header record (`profile` empty, `library` named).
    ///
    /// # Errors
    /// When writing fails or the zstd compressor cannot be made.
    pub fn new(out: W, compression: Compression, level: u32, library: &str) -> io::Result<Self> {
        let mut w = Self {
            out,
            pos: 0,
            chunk: Vec::with_capacity(DEFAULT_CHUNK_SIZE + (64 << 10)),
            chunk_size: DEFAULT_CHUNK_SIZE,
            chunk_start_ns: u64::MAX,
            chunk_end_ns: 0,
            compressor: ChunkCompressor::new(compression, level)?,
            schemas: Vec::new(),
            channels: Vec::new(),
            state: Vec::new(),
            chunk_indexes: Vec::new(),
            index_offsets: Vec::new(),
            metadata: Vec::new(),
            scratch: Vec::new(),
            messages: 0,
            start_ns: u64::MAX,
            end_ns: 0,
        };
        w.emit(MAGIC)?;
        let mut b = std::mem::take(&mut w.scratch);
        b.clear();
        let at = rec::begin(&mut b, op::HEADER);
        rec::put_bytes(&mut b, b""); // profile
        rec::put_bytes(&mut b, library.as_bytes());
        rec::end(&mut b, at);
        w.emit(&b)?;
        w.scratch = b;
        Ok(w)
    }

    /// Sets the uncompressed chunk size (at least 1 KiB), bytes.
    pub fn set_chunk_size(&mut self, bytes: usize) {
        self.chunk_size = bytes.max(1 << 10);
    }

    fn emit(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.out.write_all(bytes)?;
        self.pos += bytes.len() as u64;
        Ok(())
    }

    /// Adds a schema (an identical one is reused); returns its id (from 1).
    ///
    /// # Errors
    /// More than 65 535 schemas.
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> io::Result<u16> {
        if let Some(s) = self
            .schemas
            .iter()
            .find(|s| s.name == name && s.encoding == encoding && s.data == data)
        {
            return Ok(s.id);
        }
        let id = u16::try_from(self.schemas.len() + 1).map_err(|_| too_many("schemas"))?;
        let s = SchemaRecord {
            id,
            name: name.to_owned(),
            encoding: encoding.to_owned(),
            data: data.to_vec(),
        };
        // Into the open chunk, ahead of the messages that use it, as the reference
        // writers do: a linear reader meets it before them.
        rec::schema(&mut self.chunk, &s);
        self.schemas.push(s);
        Ok(id)
    }

    /// Adds a channel (an identical one is reused); returns its id (from 1).
    ///
    /// # Errors
    /// An unknown schema id, or more than 65 535 channels.
    pub fn add_channel(&mut self, schema_id: u16, topic: &str, encoding: &str) -> io::Result<u16> {
        if let Some(c) = self
            .channels
            .iter()
            .find(|c| c.schema_id == schema_id && c.topic == topic && c.encoding == encoding)
        {
            return Ok(c.id);
        }
        if schema_id != 0 && !self.schemas.iter().any(|s| s.id == schema_id) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("channel {topic}: unknown schema id {schema_id}"),
            ));
        }
        let id = u16::try_from(self.channels.len() + 1).map_err(|_| too_many("channels"))?;
        let c = ChannelRecord {
            id,
            schema_id,
            topic: topic.to_owned(),
            encoding: encoding.to_owned(),
        };
        rec::channel(&mut self.chunk, &c);
        self.channels.push(c);
        self.state
            .resize_with(usize::from(id) + 1, ChannelState::default);
        Ok(id)
    }

    /// Appends a message on `channel` (from [`McapWriter::add_channel`]); its sequence
    /// number counts the channel's messages from 1.
    ///
    /// # Errors
    /// An unknown channel, data over 1 GiB, or a failed write of a full chunk.
    pub fn write(
        &mut self,
        channel: u16,
        log_ns: u64,
        publish_ns: u64,
        data: &[u8],
    ) -> io::Result<()> {
        if data.len() > MESSAGE_LIMIT {
            return Err(over_limit());
        }
        self.write_with(channel, log_ns, publish_ns, |b| b.extend_from_slice(data))
    }

    /// [`McapWriter::write`] of the bytes `encode` appends to the buffer it is given (the
    /// open chunk itself: a message encoded this way is not copied). `encode` must only
    /// append.
    ///
    /// # Errors
    /// An unknown channel, data over 1 GiB (the message is then dropped), or a failed
    /// write of a full chunk.
    pub fn write_with(
        &mut self,
        channel: u16,
        log_ns: u64,
        publish_ns: u64,
        encode: impl FnOnce(&mut Vec<u8>),
    ) -> io::Result<()> {
        let Some(state) = self
            .state
            .get_mut(usize::from(channel))
            .filter(|_| channel != 0)
        else {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("message on unknown channel {channel}"),
            ));
        };
        let at = self.chunk.len();
        let sequence = state.sequence.wrapping_add(1);
        rec::message_head(&mut self.chunk, channel, sequence, log_ns, publish_ns, 0);
        encode(&mut self.chunk);
        if self.chunk.len() < at + MESSAGE_HEAD
            || self.chunk.len() - at - MESSAGE_HEAD > MESSAGE_LIMIT
        {
            self.chunk.truncate(at);
            return Err(over_limit());
        }
        rec::patch_message_len(&mut self.chunk, at);
        state.sequence = sequence;
        state.count += 1;
        state.index.push((log_ns, at as u64));
        self.chunk_start_ns = self.chunk_start_ns.min(log_ns);
        self.chunk_end_ns = self.chunk_end_ns.max(log_ns);
        self.messages += 1;
        if self.chunk.len() >= self.chunk_size {
            self.flush_chunk()?;
        }
        Ok(())
    }

    /// Bytes a message of `data_len` bytes adds to a chunk.
    #[must_use]
    pub const fn message_size(data_len: usize) -> usize {
        MESSAGE_HEAD + data_len
    }

    /// Writes a metadata record (outside chunks, as MCAP requires), indexed in the summary.
    ///
    /// # Errors
    /// When writing fails.
    pub fn metadata<'a>(
        &mut self,
        name: &str,
        pairs: impl Iterator<Item = (&'a str, &'a str)>,
    ) -> io::Result<()> {
        // Records already in the open chunk come first, so a linear reader keeps the
        // file's order.
        self.flush_chunk()?;
        let mut b = std::mem::take(&mut self.scratch);
        b.clear();
        rec::metadata(&mut b, name, pairs);
        let at = self.pos;
        let r = self.emit(&b);
        self.metadata.push((at, b.len() as u64, name.to_owned()));
        self.scratch = b;
        r
    }

    /// Writes the open chunk (if it holds anything) and its message indexes.
    fn flush_chunk(&mut self) -> io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let has_messages = self.chunk_start_ns <= self.chunk_end_ns;
        let (start_ns, end_ns) = if has_messages {
            (self.chunk_start_ns, self.chunk_end_ns)
        } else {
            (0, 0)
        };
        let crc = crc32fast::hash(&self.chunk);
        let uncompressed = self.chunk.len() as u64;
        let name = self.compressor.name();
        let stored = self.compressor.compress(&self.chunk)?;
        let chunk_offset = self.pos;
        let mut head = std::mem::take(&mut self.scratch);
        head.clear();
        // Chunk record: its fixed fields, then the stored records (written straight
        // from the compressor's buffer, not copied into a record first).
        head.push(op::CHUNK);
        let body = 8 + 8 + 8 + 4 + 4 + name.len() + 8 + stored.len();
        rec::put_u64(&mut head, body as u64);
        rec::put_u64(&mut head, start_ns);
        rec::put_u64(&mut head, end_ns);
        rec::put_u64(&mut head, uncompressed);
        rec::put_u32(&mut head, crc);
        rec::put_bytes(&mut head, name.as_bytes());
        rec::put_u64(&mut head, stored.len() as u64);
        let compressed_size = stored.len() as u64;
        self.out.write_all(&head)?;
        self.out.write_all(stored)?;
        self.pos += (head.len() + stored.len()) as u64;
        let chunk_length = self.pos - chunk_offset;
        // Message indexes, one per channel with messages in this chunk.
        let first_offset = self.index_offsets.len();
        let index_start = self.pos;
        head.clear();
        for (id, s) in self.state.iter_mut().enumerate() {
            if s.index.is_empty() {
                continue;
            }
            let channel = id as u16;
            self.index_offsets
                .push((channel, index_start + head.len() as u64));
            let at = rec::begin(&mut head, op::MESSAGE_INDEX);
            rec::put_u16(&mut head, channel);
            rec::put_u32(&mut head, (s.index.len() * 16) as u32);
            for &(t, off) in &s.index {
                rec::put_u64(&mut head, t);
                rec::put_u64(&mut head, off);
            }
            rec::end(&mut head, at);
            s.index.clear();
        }
        let r = self.emit(&head);
        let index_length = head.len() as u64;
        self.scratch = head;
        r?;
        self.chunk_indexes.push(ChunkIndexRecord {
            start_ns,
            end_ns,
            chunk_offset,
            chunk_length,
            index_offsets: first_offset..self.index_offsets.len(),
            index_length,
            compression: name,
            compressed_size,
            uncompressed_size: uncompressed,
        });
        if has_messages {
            self.start_ns = self.start_ns.min(start_ns);
            self.end_ns = self.end_ns.max(end_ns);
        }
        self.chunk.clear();
        self.chunk_start_ns = u64::MAX;
        self.chunk_end_ns = 0;
        Ok(())
    }

    /// Writes the last chunk, the data end, the summary section and the footer; returns
    /// the output.
    ///
    /// # Errors
    /// When writing fails.
    pub fn finish(mut self) -> io::Result<W> {
        self.flush_chunk()?;
        let mut b = std::mem::take(&mut self.scratch);
        b.clear();
        let at = rec::begin(&mut b, op::DATA_END);
        rec::put_u32(&mut b, 0); // data section CRC: not computed (each chunk has one)
        rec::end(&mut b, at);
        self.emit(&b)?;
        let summary_start = self.pos;
        b.clear();
        let mut groups: Vec<(u8, usize, usize)> = Vec::new();
        let mut group = |b: &mut Vec<u8>, opcode: u8, from: usize| {
            if b.len() > from {
                groups.push((opcode, from, b.len() - from));
            }
        };
        let from = b.len();
        for s in &self.schemas {
            rec::schema(&mut b, s);
        }
        group(&mut b, op::SCHEMA, from);
        let from = b.len();
        for c in &self.channels {
            rec::channel(&mut b, c);
        }
        group(&mut b, op::CHANNEL, from);
        let from = b.len();
        self.statistics(&mut b);
        group(&mut b, op::STATISTICS, from);
        let from = b.len();
        for c in &self.chunk_indexes {
            let offsets = self
                .index_offsets
                .get(c.index_offsets.clone())
                .unwrap_or_default();
            rec::chunk_index(&mut b, c, offsets);
        }
        group(&mut b, op::CHUNK_INDEX, from);
        let from = b.len();
        for (offset, length, name) in &self.metadata {
            let at = rec::begin(&mut b, op::METADATA_INDEX);
            rec::put_u64(&mut b, *offset);
            rec::put_u64(&mut b, *length);
            rec::put_bytes(&mut b, name.as_bytes());
            rec::end(&mut b, at);
        }
        group(&mut b, op::METADATA_INDEX, from);
        let offsets_start = b.len();
        for &(opcode, from, len) in &groups {
            let at = rec::begin(&mut b, op::SUMMARY_OFFSET);
            b.push(opcode);
            rec::put_u64(&mut b, summary_start + from as u64);
            rec::put_u64(&mut b, len as u64);
            rec::end(&mut b, at);
        }
        let at = rec::begin(&mut b, op::FOOTER);
        rec::put_u64(&mut b, summary_start);
        rec::put_u64(&mut b, summary_start + offsets_start as u64);
        // The summary CRC covers the summary section and the footer up to this field.
        let crc = crc32fast::hash(&b);
        rec::put_u32(&mut b, crc);
        rec::end(&mut b, at);
        b.extend_from_slice(MAGIC);
        self.emit(&b)?;
        self.out.flush()?;
        Ok(self.out)
    }

    /// The statistics record.
    fn statistics(&self, b: &mut Vec<u8>) {
        let at = rec::begin(b, op::STATISTICS);
        rec::put_u64(b, self.messages);
        rec::put_u16(b, self.schemas.len() as u16);
        rec::put_u32(b, self.channels.len() as u32);
        rec::put_u32(b, 0); // attachments
        rec::put_u32(b, self.metadata.len() as u32);
        rec::put_u32(b, self.chunk_indexes.len() as u32);
        let (start, end) = if self.messages > 0 {
            (self.start_ns, self.end_ns)
        } else {
            (0, 0)
        };
        rec::put_u64(b, start);
        rec::put_u64(b, end);
        let map = b.len();
        rec::put_u32(b, 0);
        for (id, s) in self.state.iter().enumerate() {
            if s.count > 0 {
                rec::put_u16(b, id as u16);
                rec::put_u64(b, s.count);
            }
        }
        rec::patch_u32(b, map);
        rec::end(b, at);
    }
}

fn over_limit() -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, "message over 1 GiB")
}

fn too_many(what: &str) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("more than 65 535 {what}"),
    )
}
