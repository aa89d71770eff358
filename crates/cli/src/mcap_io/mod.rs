//! MCAP in and out: a streaming reader that survives damage, and a writer that only
//! ever leaves a complete file under the final name.

mod chunk;
mod read;
mod write;

pub use chunk::{ChunkError, open_chunk};
pub use read::{RECORD_LIMIT, ReadEnd, SkippedChunk, Visitor, read_mcap};
pub use write::{AtomicFile, Compression, McapOut};
