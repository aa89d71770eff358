//! MCAP in and out: a streaming reader that survives damage, and a writer that only
//! ever leaves a complete file under the final name.

mod chunk;
mod compress;
mod lz4_delta;
mod lz4_seq;
#[cfg(test)]
mod lz4_tests;
mod read;
mod records;
mod write;
mod writer;

pub use chunk::{ChunkError, open_chunk};
pub use compress::ChunkCompressor;
pub use read::{RECORD_LIMIT, ReadEnd, SkippedChunk, Visitor, read_mcap};
pub use write::{AtomicFile, Compression, McapOut};
pub use writer::{DEFAULT_CHUNK_SIZE, McapWriter};
