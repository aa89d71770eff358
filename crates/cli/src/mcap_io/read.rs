//! Streaming MCAP reading over `mcap::sans_io::LinearReader`: never the whole file in
//! memory, message data borrowed, damaged chunks skipped and reported, and a truncated
//! file read up to the cut.
//!
//! Chunks are taken whole from the reader (`emit_chunks`) and opened here, so that one bad
//! chunk (CRC mismatch, undecodable compression, garbled records) is skipped and the
//! records after it are still read.

use std::io::Read;

use mcap::records::{Channel, MessageHeader, Record, SchemaHeader};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::chunk::{ChunkError, open_chunk};

/// What the reader hands to its visitor.
pub trait Visitor {
    /// A schema record.
    fn schema(&mut self, header: &SchemaHeader, data: &[u8]);
    /// A channel record.
    fn channel(&mut self, channel: &Channel);
    /// A message; `data` is borrowed from the read buffer.
    ///
    /// # Errors
    /// An error stops the read and is returned from [`read_mcap`].
    fn message(&mut self, header: &MessageHeader, data: &[u8]) -> anyhow::Result<()>;
    /// A chunk that could not be read was skipped.
    fn chunk_skipped(&mut self, skipped: &SkippedChunk);
    /// Progress: bytes of the file consumed so far.
    fn progress(&mut self, _bytes: u64) {}
}

/// A chunk skipped because it is damaged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SkippedChunk {
    /// Byte offset of the chunk record in the file.
    pub offset: u64,
    /// Log-time range the chunk header claims, ns.
    pub start_ns: u64,
    /// End of that range, ns.
    pub end_ns: u64,
    /// What is wrong with it.
    pub reason: ChunkError,
}

/// How a read ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadEnd {
    /// The file was read to its end magic.
    Complete,
    /// The file stops in the middle of a record, at byte `offset`.
    Truncated {
        /// Bytes read before the cut.
        offset: u64,
    },
    /// The record structure is broken at byte `offset`; nothing after it can be read.
    Corrupt {
        /// Byte offset of the unreadable record (approximate when a length is garbled).
        offset: u64,
        /// What the MCAP reader said.
        reason: String,
    },
}

impl ReadEnd {
    /// Whether the whole file was read.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        matches!(self, Self::Complete)
    }
}

/// Largest record or chunk accepted (so a garbled length cannot exhaust memory), bytes.
pub const RECORD_LIMIT: usize = 1 << 30;

/// Reads an MCAP stream from start to end, handing records to `visitor`.
///
/// # Errors
/// An I/O error of `input`, or an error returned by the visitor. Damage in the file is
/// not an error: it is the returned [`ReadEnd`] and [`Visitor::chunk_skipped`].
pub fn read_mcap<R: Read, V: Visitor>(mut input: R, visitor: &mut V) -> anyhow::Result<ReadEnd> {
    let options = LinearReaderOptions::default()
        .with_emit_chunks(true)
        .with_record_length_limit(RECORD_LIMIT);
    let mut reader = LinearReader::new_with_options(options);
    let mut chunk_buf = Vec::new();
    // Offset of the next record: 8 bytes of magic, then 1 opcode + 8 length + body each.
    let mut offset: u64 = 8;
    let mut fed: u64 = 0;
    let mut reported: u64 = 0;
    while let Some(event) = reader.next_event() {
        let event = match event {
            Ok(e) => e,
            Err(mcap::McapError::UnexpectedEof) => return Ok(ReadEnd::Truncated { offset: fed }),
            Err(e) => {
                return Ok(ReadEnd::Corrupt {
                    offset,
                    reason: e.to_string(),
                });
            }
        };
        match event {
            LinearReadEvent::ReadRequest(need) => {
                let n = read_some(&mut input, reader.insert(need.max(64 * 1024)))?;
                reader.notify_read(n);
                fed += n as u64;
                if fed - reported >= 1 << 20 {
                    reported = fed;
                    visitor.progress(fed);
                }
            }
            LinearReadEvent::Record { opcode, data } => {
                let here = offset;
                offset += 9 + data.len() as u64;
                if opcode == mcap::records::op::MESSAGE {
                    dispatch_message(data, visitor)?;
                    continue;
                }
                let record = match mcap::parse_record(opcode, data) {
                    Ok(r) => r,
                    Err(e) => {
                        return Ok(ReadEnd::Corrupt {
                            offset: here,
                            reason: e.to_string(),
                        });
                    }
                };
                match record {
                    Record::Schema { header, data } => visitor.schema(&header, &data),
                    Record::Channel(ch) => visitor.channel(&ch),
                    Record::Chunk { header, data } => {
                        let skipped = |reason| SkippedChunk {
                            offset: here,
                            start_ns: header.message_start_time,
                            end_ns: header.message_end_time,
                            reason,
                        };
                        match open_chunk(&header, &data, &mut chunk_buf) {
                            Ok(()) => {
                                if let Err(reason) = visit_chunk_records(&chunk_buf, visitor)? {
                                    visitor.chunk_skipped(&skipped(reason));
                                }
                            }
                            Err(reason) => visitor.chunk_skipped(&skipped(reason)),
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    visitor.progress(fed);
    Ok(ReadEnd::Complete)
}

/// Fills as much of `buf` as the input gives (retrying on interrupts); 0 means EOF.
fn read_some<R: Read>(input: &mut R, buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match input.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            other => return other,
        }
    }
}

/// Parses a message record's fixed header by hand (the hot path) and visits it.
fn dispatch_message<V: Visitor>(body: &[u8], visitor: &mut V) -> anyhow::Result<()> {
    let Some((head, data)) = body.split_at_checked(22) else {
        // Too short to be a message: nothing to hand on; the log goes on.
        return Ok(());
    };
    let u16_at = |i: usize| u16::from_le_bytes([head[i], head[i + 1]]);
    let u32_at = |i: usize| u32::from_le_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
    let u64_at = |i: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&head[i..i + 8]);
        u64::from_le_bytes(b)
    };
    let header = MessageHeader {
        channel_id: u16_at(0),
        sequence: u32_at(2),
        log_time: u64_at(6),
        publish_time: u64_at(14),
    };
    visitor.message(&header, data)
}

/// Visits the records of an opened chunk. `Ok(Err(_))` when the records are garbled
/// (the records before the damage have been visited).
fn visit_chunk_records<V: Visitor>(
    mut bytes: &[u8],
    visitor: &mut V,
) -> anyhow::Result<Result<(), ChunkError>> {
    while !bytes.is_empty() {
        let Some((&opcode, rest)) = bytes.split_first() else {
            break;
        };
        let Some((len, rest)) = rest.split_at_checked(8) else {
            return Ok(Err(ChunkError::GarbledRecords));
        };
        let mut l = [0u8; 8];
        l.copy_from_slice(len);
        let Some((body, rest)) = usize::try_from(u64::from_le_bytes(l))
            .ok()
            .and_then(|n| rest.split_at_checked(n))
        else {
            return Ok(Err(ChunkError::GarbledRecords));
        };
        bytes = rest;
        match opcode {
            mcap::records::op::MESSAGE => dispatch_message(body, visitor)?,
            mcap::records::op::SCHEMA | mcap::records::op::CHANNEL => {
                match mcap::parse_record(opcode, body) {
                    Ok(Record::Schema { header, data }) => visitor.schema(&header, &data),
                    Ok(Record::Channel(ch)) => visitor.channel(&ch),
                    _ => return Ok(Err(ChunkError::GarbledRecords)),
                }
            }
            _ => {}
        }
    }
    Ok(Ok(()))
}
