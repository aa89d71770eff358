//! MCAP record encoding (spec: <https://mcap.dev/spec>): little-endian integers,
//! `u32`-length-prefixed strings and byte arrays, and the records poise writes, appended
//! to a caller's buffer so that a whole chunk is built in one `Vec` with no per-record
//! writes or hashing.

/// The MCAP magic, at the start and the end of a file.
pub(super) const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Record opcodes (MCAP spec, "Records").
pub(super) mod op {
    pub(crate) const HEADER: u8 = 0x01;
    pub(crate) const FOOTER: u8 = 0x02;
    pub(crate) const SCHEMA: u8 = 0x03;
    pub(crate) const CHANNEL: u8 = 0x04;
    pub(crate) const MESSAGE: u8 = 0x05;
    pub(crate) const CHUNK: u8 = 0x06;
    pub(crate) const MESSAGE_INDEX: u8 = 0x07;
    pub(crate) const CHUNK_INDEX: u8 = 0x08;
    pub(crate) const STATISTICS: u8 = 0x0B;
    pub(crate) const METADATA: u8 = 0x0C;
    pub(crate) const METADATA_INDEX: u8 = 0x0D;
    pub(crate) const SUMMARY_OFFSET: u8 = 0x0E;
    pub(crate) const DATA_END: u8 = 0x0F;
}

/// Bytes of a message record before its data: opcode, length, channel id, sequence,
/// log time, publish time.
pub(super) const MESSAGE_HEAD: usize = 1 + 8 + 2 + 4 + 8 + 8;

pub(super) fn put_u16(b: &mut Vec<u8>, x: u16) {
    b.extend_from_slice(&x.to_le_bytes());
}

pub(super) fn put_u32(b: &mut Vec<u8>, x: u32) {
    b.extend_from_slice(&x.to_le_bytes());
}

pub(super) fn put_u64(b: &mut Vec<u8>, x: u64) {
    b.extend_from_slice(&x.to_le_bytes());
}

/// Length of a prefixed field: lengths are `u32` in MCAP; longer is a caller bug that
/// [`super::writer::McapWriter`] rules out before encoding (records are < 4 GiB).
fn len32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// A `u32`-length-prefixed string or byte array.
pub(super) fn put_bytes(b: &mut Vec<u8>, s: &[u8]) {
    put_u32(b, len32(s.len()));
    b.extend_from_slice(s);
}

/// Starts a record: opcode and a length placeholder; returns where the body starts.
pub(super) fn begin(b: &mut Vec<u8>, opcode: u8) -> usize {
    b.push(opcode);
    put_u64(b, 0);
    b.len()
}

/// Patches the length of the record whose body starts at `body` (from [`begin`]).
pub(super) fn end(b: &mut [u8], body: usize) {
    let len = (b.len() - body) as u64;
    if let Some(slot) = b.get_mut(body - 8..body) {
        slot.copy_from_slice(&len.to_le_bytes());
    }
}

/// A message record's header fields, its length counting `data_len` bytes of data to
/// follow.
pub(super) fn message_head(
    b: &mut Vec<u8>,
    channel: u16,
    sequence: u32,
    log_ns: u64,
    publish_ns: u64,
    data_len: usize,
) {
    let mut head = [0u8; MESSAGE_HEAD];
    head[0] = op::MESSAGE;
    head[1..9].copy_from_slice(&((MESSAGE_HEAD - 9 + data_len) as u64).to_le_bytes());
    head[9..11].copy_from_slice(&channel.to_le_bytes());
    head[11..15].copy_from_slice(&sequence.to_le_bytes());
    head[15..23].copy_from_slice(&log_ns.to_le_bytes());
    head[23..31].copy_from_slice(&publish_ns.to_le_bytes());
    b.extend_from_slice(&head);
}

/// Sets the length of the message record at `at` (from [`message_head`]) to the bytes
/// that follow it in `b`.
pub(super) fn patch_message_len(b: &mut [u8], at: usize) {
    let len = (b.len() - at - 9) as u64;
    if let Some(slot) = b.get_mut(at + 1..at + 9) {
        slot.copy_from_slice(&len.to_le_bytes());
    }
}

/// A schema record.
pub(super) fn schema(b: &mut Vec<u8>, s: &SchemaRecord) {
    let at = begin(b, op::SCHEMA);
    put_u16(b, s.id);
    put_bytes(b, s.name.as_bytes());
    put_bytes(b, s.encoding.as_bytes());
    put_bytes(b, &s.data);
    end(b, at);
}

/// A channel record (no channel metadata).
pub(super) fn channel(b: &mut Vec<u8>, c: &ChannelRecord) {
    let at = begin(b, op::CHANNEL);
    put_u16(b, c.id);
    put_u16(b, c.schema_id);
    put_bytes(b, c.topic.as_bytes());
    put_bytes(b, c.encoding.as_bytes());
    put_u32(b, 0); // metadata: an empty map
    end(b, at);
}

/// A metadata record: `name` and its key–value pairs (a `u32`-byte-length map).
pub(super) fn metadata<'a>(
    b: &mut Vec<u8>,
    name: &str,
    pairs: impl Iterator<Item = (&'a str, &'a str)>,
) {
    let at = begin(b, op::METADATA);
    put_bytes(b, name.as_bytes());
    let map = b.len();
    put_u32(b, 0);
    for (k, v) in pairs {
        put_bytes(b, k.as_bytes());
        put_bytes(b, v.as_bytes());
    }
    patch_u32(b, map);
    end(b, at);
}

/// Writes, at `at`, the number of bytes after the `u32` there (a map's byte length).
pub(super) fn patch_u32(b: &mut [u8], at: usize) {
    let len = len32(b.len() - at - 4);
    if let Some(slot) = b.get_mut(at..at + 4) {
        slot.copy_from_slice(&len.to_le_bytes());
    }
}

/// A schema as written: its id, name, encoding and text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct SchemaRecord {
    pub(super) id: u16,
    pub(super) name: String,
    pub(super) encoding: String,
    pub(super) data: Vec<u8>,
}

/// A channel as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct ChannelRecord {
    pub(super) id: u16,
    pub(super) schema_id: u16,
    pub(super) topic: String,
    pub(super) encoding: String,
}

/// A chunk index (summary section): where a chunk and its message indexes are.
#[derive(Clone, Debug, Default)]
pub(super) struct ChunkIndexRecord {
    pub(super) start_ns: u64,
    pub(super) end_ns: u64,
    pub(super) chunk_offset: u64,
    pub(super) chunk_length: u64,
    /// Into [`super::writer::McapWriter`]'s flat list of (channel, message index offset).
    pub(super) index_offsets: core::ops::Range<usize>,
    pub(super) index_length: u64,
    pub(super) compression: &'static str,
    pub(super) compressed_size: u64,
    pub(super) uncompressed_size: u64,
}

/// A chunk index record; `offsets` are its (channel, message index offset) pairs.
pub(super) fn chunk_index(b: &mut Vec<u8>, c: &ChunkIndexRecord, offsets: &[(u16, u64)]) {
    let at = begin(b, op::CHUNK_INDEX);
    put_u64(b, c.start_ns);
    put_u64(b, c.end_ns);
    put_u64(b, c.chunk_offset);
    put_u64(b, c.chunk_length);
    put_u32(b, len32(offsets.len() * 10));
    for &(ch, off) in offsets {
        put_u16(b, ch);
        put_u64(b, off);
    }
    put_u64(b, c.index_length);
    put_bytes(b, c.compression.as_bytes());
    put_u64(b, c.compressed_size);
    put_u64(b, c.uncompressed_size);
    end(b, at);
}
