//! CDR scenes of the last few shapes, patched instead of encoded again.
//!
//! A scene's bytes are a function of its shape (the class, which spheres are drawn, the
//! point count of each line) and of a few numbers that change from update to update:
//! the entities' timestamps, the sphere centres and the line points. Everything else
//! (ids, frames, metadata, sizes, colours, orientations, thicknesses, sequence lengths
//! and the padding between them) repeats. So the first scene of a shape is encoded in
//! full, recording where each changing number lies, and the next scenes of that shape
//! are the cached message with those numbers written over: a few dozen 8-byte stores
//! instead of some 450 fields. The bytes are the full encoding's
//! (`scene::tests::cached_cdr_scenes_are_the_full_encoding` compares every update).

use super::SceneUpdate;
use super::cdr;
use crate::cdr::CdrWriter;
use crate::schema::Time;

/// Shapes remembered (round robin): the support polygon's vertex count follows the gait
/// phase, so a walk cycles through a few.
const WAYS: usize = 4;

/// What fixes every byte of a CDR scene but the changing numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Shape {
    /// The class name (the points' and the outline's colour, the metadata value).
    pub(super) class: &'static str,
    /// Bit `k`: the `k`-th sphere of the full set is drawn (its size and colour).
    pub(super) spheres: u16,
    /// Points of the feet line, the BoS outline and the support polygon.
    pub(super) points: [usize; 3],
}

/// One remembered shape: its message and the offsets of its changing 8-byte words, in
/// the order [`changing_words`] visits them.
#[derive(Debug, Default)]
struct Cached {
    shape: Option<Shape>,
    msg: CdrWriter,
    slots: Vec<usize>,
}

/// The cache of [`super::SceneWriter`]'s CDR scenes.
#[derive(Debug, Default)]
pub(super) struct CdrScenes {
    ways: [Cached; WAYS],
    next: usize,
}

impl CdrScenes {
    /// Appends the CDR encoding of `u` (of shape `shape`) to `out`.
    pub(super) fn write(&mut self, u: &SceneUpdate<'_>, shape: Shape, out: &mut Vec<u8>) {
        let hit = self.ways.iter().position(|c| c.shape == Some(shape));
        let i = hit.unwrap_or_else(|| {
            let k = self.next;
            self.next = (k + 1) % WAYS;
            k
        });
        let Some(c) = self.ways.get_mut(i) else {
            return;
        };
        if hit.is_none() || !patch(u, &c.slots, c.msg.bytes_mut()) {
            c.slots.clear();
            cdr::update_recording(u, &mut c.msg, Some(&mut c.slots));
            c.shape = Some(shape);
        }
        out.extend_from_slice(c.msg.bytes());
    }
}

/// A timestamp's two CDR fields (`int32` seconds, `uint32` nanoseconds) as one
/// little-endian word, as [`cdr::update_recording`] writes them.
fn time_word(t: Time) -> u64 {
    let sec = i32::try_from(t.sec).unwrap_or(i32::MAX);
    u64::from(sec.cast_unsigned()) | u64::from(t.nsec) << 32
}

/// Visits the changing words of `u` in message order: per entity its timestamp, its
/// sphere centres (x, y, z), its lines' points (x, y, z).
fn changing_words(u: &SceneUpdate<'_>, mut put: impl FnMut(u64)) {
    for e in &u.entities {
        put(time_word(e.timestamp));
        for s in e.spheres {
            let p = s.pose.position;
            put(p.x.to_bits());
            put(p.y.to_bits());
            put(p.z.to_bits());
        }
        for l in e.lines {
            for p in l.points {
                put(p.x.to_bits());
                put(p.y.to_bits());
                put(p.z.to_bits());
            }
        }
    }
}

/// Writes the changing words of `u` over `msg` at `slots`; false (and `msg` partly
/// written, to be encoded afresh) when they do not pair up.
fn patch(u: &SceneUpdate<'_>, slots: &[usize], msg: &mut [u8]) -> bool {
    let mut at = slots.iter();
    let mut ok = true;
    changing_words(u, |w| {
        match at
            .next()
            .and_then(|&o| msg.get_mut(o..)?.first_chunk_mut::<8>())
        {
            Some(slot) => *slot = w.to_le_bytes(),
            None => ok = false,
        }
    });
    ok && at.next().is_none()
}
