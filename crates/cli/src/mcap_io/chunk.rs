//! Opening one MCAP chunk: decompression and CRC check into a reused buffer.

use std::fmt;
use std::io::Read;

use mcap::records::ChunkHeader;

use super::read::RECORD_LIMIT;

/// Why a chunk was skipped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ChunkError {
    /// The chunk names a compression poise cannot decode.
    UnknownCompression,
    /// The compressed bytes do not decode.
    Decompression,
    /// The decompressed size differs from the header's.
    SizeMismatch,
    /// The uncompressed CRC-32 differs from the header's.
    CrcMismatch,
    /// The records inside the chunk are garbled.
    GarbledRecords,
    /// The chunk claims more than [`RECORD_LIMIT`] bytes.
    TooLarge,
}

impl fmt::Display for ChunkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::UnknownCompression => "unknown compression",
            Self::Decompression => "compressed data does not decode",
            Self::SizeMismatch => "decompressed size differs from the chunk header",
            Self::CrcMismatch => "CRC-32 mismatch",
            Self::GarbledRecords => "records inside the chunk are garbled",
            Self::TooLarge => "chunk is larger than 1 GiB",
        })
    }
}

impl std::error::Error for ChunkError {}

/// Decompresses `data` into `out` (cleared first) and checks size and CRC.
///
/// # Errors
/// A [`ChunkError`] saying what is wrong; `out` then holds nothing usable.
pub fn open_chunk(header: &ChunkHeader, data: &[u8], out: &mut Vec<u8>) -> Result<(), ChunkError> {
    out.clear();
    let size = usize::try_from(header.uncompressed_size).map_err(|_| ChunkError::TooLarge)?;
    if size > RECORD_LIMIT {
        return Err(ChunkError::TooLarge);
    }
    match header.compression.as_str() {
        "" => out.extend_from_slice(data),
        "zstd" => {
            // One call into a buffer of the header's size (no streaming copies); a frame
            // that decodes to more than that fails here, one that decodes to less is
            // caught by the size check below.
            out.reserve(size);
            zstd::bulk::Decompressor::new()
                .and_then(|mut d| d.decompress_to_buffer(data, out))
                .map_err(|_| ChunkError::Decompression)?;
        }
        "lz4" => {
            out.reserve(size);
            let mut decoder = lz4::Decoder::new(data).map_err(|_| ChunkError::Decompression)?;
            read_at_most(&mut decoder, out, size)?;
        }
        _ => return Err(ChunkError::UnknownCompression),
    }
    if out.len() != size {
        return Err(ChunkError::SizeMismatch);
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(out) != header.uncompressed_crc {
        return Err(ChunkError::CrcMismatch);
    }
    Ok(())
}

/// Reads up to `size` + 1 bytes (one more reveals a size mismatch without reading on).
fn read_at_most<R: Read>(
    decoder: &mut R,
    out: &mut Vec<u8>,
    size: usize,
) -> Result<(), ChunkError> {
    decoder
        .take(size as u64 + 1)
        .read_to_end(out)
        .map(|_| ())
        .map_err(|_| ChunkError::Decompression)
}
