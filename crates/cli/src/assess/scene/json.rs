//! The scene update as JSON, written by hand: the bytes serde_json writes for the same
//! structs (checked in the tests), at a fraction of the cost, without allocating.
//!
//! Every scene number is a multiple of 0.1 mm (coordinates are rounded to it, sizes and
//! colours are short literals), so it is written as a fixed-point integer instead of by
//! the shortest-digits search: the same text, a few times cheaper.

use super::{Entity, LinePrim, Pose, Rgba, SceneUpdate, SpherePrim, Xyz};
use crate::schema::Time;
use crate::verdict::json::Json;

/// The texts of the constant tails of spheres (size and colour) and of line colours, by
/// the bits of their numbers: a scene draws the same few styles over and over, so each
/// is formatted once and then copied.
#[derive(Default)]
pub(super) struct Styles {
    entries: Vec<([u64; 8], core::ops::Range<usize>)>,
    text: Vec<u8>,
}

/// Styles kept at most (a scene has ~10 sphere kinds times 5 class colours, 3 lines).
const MAX_STYLES: usize = 64;

impl Styles {
    /// Writes the text of `key`: the cached copy, or what `fresh` writes (then cached).
    fn write(&mut self, j: &mut Json<'_>, key: [u64; 8], fresh: impl FnOnce(&mut Json<'_>)) {
        if let Some((_, r)) = self.entries.iter().find(|(k, _)| *k == key) {
            j.raw(self.text.get(r.clone()).unwrap_or_default());
            return;
        }
        let from = j.out.len();
        fresh(j);
        if self.entries.len() < MAX_STYLES {
            let start = self.text.len();
            self.text
                .extend_from_slice(j.out.get(from..).unwrap_or_default());
            self.entries.push((key, start..self.text.len()));
        }
    }
}

/// Appends `u` to `out`.
pub(super) fn update(u: &SceneUpdate<'_>, out: &mut Vec<u8>, styles: &mut Styles) {
    let mut j = Json::new(out);
    j.raw(b"{\"deletions\":[],\"entities\":[");
    for (i, e) in u.entities.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        entity(&mut j, e, styles);
    }
    j.raw(b"]}");
}

fn time(j: &mut Json<'_>, t: Time) {
    j.raw(b"{\"sec\":");
    j.uint(t.sec);
    j.raw(b",\"nsec\":");
    j.uint(t.nsec);
    j.raw(b"}");
}

fn xyz(j: &mut Json<'_>, p: Xyz) {
    j.raw(b"{\"x\":");
    num(j, p.x);
    j.raw(b",\"y\":");
    num(j, p.y);
    if p.z.to_bits() == 0 {
        // On the ground: most points of a scene.
        j.raw(b",\"z\":0.0}");
    } else {
        j.raw(b",\"z\":");
        num(j, p.z);
        j.raw(b"}");
    }
}

fn pose(j: &mut Json<'_>, p: Pose) {
    j.raw(b"{\"position\":");
    xyz(j, p.position);
    let o = p.orientation;
    if [o.x, o.y, o.z].iter().all(|c| c.to_bits() == 0) && o.w == 1.0 {
        // The identity: every pose of a scene.
        j.raw(b",\"orientation\":{\"x\":0.0,\"y\":0.0,\"z\":0.0,\"w\":1.0}}");
        return;
    }
    j.raw(b",\"orientation\":{\"x\":");
    num(j, p.orientation.x);
    j.raw(b",\"y\":");
    num(j, p.orientation.y);
    j.raw(b",\"z\":");
    num(j, p.orientation.z);
    j.raw(b",\"w\":");
    num(j, p.orientation.w);
    j.raw(b"}}");
}

fn color(j: &mut Json<'_>, c: Rgba) {
    j.raw(b"{\"r\":");
    num(j, c.r);
    j.raw(b",\"g\":");
    num(j, c.g);
    j.raw(b",\"b\":");
    num(j, c.b);
    j.raw(b",\"a\":");
    num(j, c.a);
    j.raw(b"}");
}

fn sphere(j: &mut Json<'_>, s: &SpherePrim, styles: &mut Styles) {
    j.raw(b"{\"pose\":");
    pose(j, s.pose);
    let (z, c) = (s.size, s.color);
    let key = [0.0, z.x, z.y, z.z, c.r, c.g, c.b, c.a].map(f64::to_bits);
    styles.write(j, key, |j| {
        j.raw(b",\"size\":");
        xyz(j, z);
        j.raw(b",\"color\":");
        color(j, c);
        j.raw(b"}");
    });
}

fn line(j: &mut Json<'_>, l: &LinePrim<'_>, styles: &mut Styles) {
    j.raw(b"{\"type\":");
    j.uint(u32::from(l.kind));
    j.raw(b",\"pose\":");
    pose(j, l.pose);
    j.raw(b",\"thickness\":");
    num(j, l.thickness);
    j.raw(if l.scale_invariant {
        b",\"scale_invariant\":true,\"points\":["
    } else {
        b",\"scale_invariant\":false,\"points\":["
    });
    for (i, p) in l.points.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        xyz(j, *p);
    }
    let c = l.color;
    // First word 1 for lines, 0 for spheres: a line colour never takes a sphere's text.
    let key = [f64::from_bits(1), c.r, c.g, c.b, c.a, 0.0, 0.0, 0.0].map(f64::to_bits);
    styles.write(j, key, |j| {
        j.raw(b"],\"color\":");
        color(j, c);
        j.raw(b",\"colors\":[],\"indices\":[]}");
    });
}

fn entity(j: &mut Json<'_>, e: &Entity<'_>, styles: &mut Styles) {
    j.raw(b"{\"timestamp\":");
    time(j, e.timestamp);
    j.raw(b",\"frame_id\":");
    j.string(e.frame_id);
    j.raw(b",\"id\":");
    j.string(e.id);
    j.raw(b",\"lifetime\":");
    time(j, e.lifetime);
    j.raw(if e.frame_locked {
        b",\"frame_locked\":true,\"metadata\":["
    } else {
        b",\"frame_locked\":false,\"metadata\":["
    });
    for (i, kv) in e.metadata.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        j.raw(b"{\"key\":");
        j.string(kv.key);
        j.raw(b",\"value\":");
        j.string(kv.value);
        j.raw(b"}");
    }
    j.raw(b"],\"arrows\":[],\"cubes\":[],\"cylinders\":[],\"triangles\":[],\"texts\":[],\"models\":[],\"spheres\":[");
    for (i, s) in e.spheres.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        sphere(j, s, styles);
    }
    j.raw(b"],\"lines\":[");
    for (i, l) in e.lines.iter().enumerate() {
        if i > 0 {
            j.raw(b",");
        }
        line(j, l, styles);
    }
    j.raw(b"]}");
}

/// Two-digit strings "00" … "99".
const PAIRS: [[u8; 2]; 100] = {
    let mut t = [[0u8; 2]; 100];
    let mut i = 0;
    while i < 100 {
        t[i] = [b'0' + (i / 10) as u8, b'0' + (i % 10) as u8];
        i += 1;
    }
    t
};

/// 2⁵²·1.5: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// Writes `x` as serde_json does (shortest round-trip digits). Multiples of 10⁻⁴ below
/// 10¹¹ in magnitude (every coordinate, size and colour of a scene) take the fixed-point
/// path: k = 10⁴·x rounded is exact there, `k / 10⁴ == x` proves x is the double nearest
/// to the decimal k·10⁻⁴, and a decimal of at most 15 significant digits is the unique
/// shortest text of its nearest double, so writing k's digits with the point four places
/// in, trailing zeros trimmed (but one kept after the point), is that same text. Any
/// other x (the check fails) goes through the shortest-digits search.
pub(super) fn num(j: &mut Json<'_>, x: f64) {
    let t = x * 1e4;
    let k = (t + ROUNDER) - ROUNDER;
    if !(k.abs() < 1e15 && k / 1e4 == x) {
        j.num(Some(x));
        return;
    }
    // Exact: |k| < 10¹⁵ < 2⁶³.
    let n = (k as i64).unsigned_abs();
    let (int, frac) = (n / 10_000, (n % 10_000) as usize);
    // Built left-aligned in a fixed-size buffer and appended whole, then cut to length:
    // a fixed-size copy, no call into memcpy. Sign, integer digits, point, fraction
    // digits with the trailing zeros dropped (one kept: "1.0").
    let mut text = [0u8; 24];
    let neg = usize::from(x.is_sign_negative());
    text[0] = b'-';
    let int_digits = match int {
        0..10 => 1,
        10..100 => 2,
        100..1000 => 3,
        _ => int.ilog10() as usize + 1,
    };
    let mut at = neg + int_digits;
    let mut rest = int;
    while rest >= 10 {
        at -= 2;
        text[at..at + 2].copy_from_slice(&PAIRS[(rest % 100) as usize]);
        rest /= 100;
    }
    if at > neg {
        text[neg] = b'0' + rest as u8;
    }
    let point = neg + int_digits;
    text[point] = b'.';
    text[point + 1..point + 3].copy_from_slice(&PAIRS[frac / 100]);
    text[point + 3..point + 5].copy_from_slice(&PAIRS[frac % 100]);
    let len = point + 1 + 4 - frac_zeros(frac);
    let old = j.out.len();
    j.out.extend_from_slice(&text);
    j.out.truncate(old + len);
}

/// Trailing decimal zeros of a fraction 0 ‥ 9999 written as four digits, at most three
/// (one digit stays).
fn frac_zeros(frac: usize) -> usize {
    match frac {
        f if f % 1000 == 0 => 3,
        f if f % 100 == 0 => 2,
        f if f % 10 == 0 => 1,
        _ => 0,
    }
}
