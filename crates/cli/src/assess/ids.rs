//! Maps keyed by MCAP channel ids, hashed in one multiplication: the per-message lookups
//! of `poise assess` (channel kind, marker column) without SipHash's ~50 instructions.
//! Channel ids come from the file, not from an adversary who could profit from
//! collisions: a collision costs a probe, never a wrong answer.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A map from channel id.
pub type ChannelMap<V> = HashMap<u16, V, BuildHasherDefault<IdHasher>>;

/// Fibonacci hashing of a small integer key (Knuth, TAOCP vol. 3 §6.4): the key times
/// 2⁶⁴/φ, so that consecutive ids spread over the high bits the table reads.
#[derive(Clone, Copy, Debug, Default)]
pub struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        // Not used by integer keys; any byte string still hashes (FNV-1a step).
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3);
        }
    }

    fn write_u16(&mut self, i: u16) {
        self.0 = (self.0 ^ u64::from(i)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

#[cfg(test)]
mod tests {
    use super::ChannelMap;

    #[test]
    fn every_id_is_found() {
        let mut m = ChannelMap::default();
        for id in 0..=u16::MAX {
            m.insert(id, u32::from(id) * 3);
        }
        assert!((0..=u16::MAX).all(|id| m.get(&id) == Some(&(u32::from(id) * 3))));
    }
}
