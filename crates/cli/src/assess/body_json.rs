//! A hand-written decoder of JSON `poise.BodyState`, the hot path of JSON logs (several
//! times faster than `serde_json` with `float_roundtrip`). It reads the common forms
//! (the compact layout in field order, at its fastest; or plain keys and known fields in
//! any order and spacing) itself and gives the same `BodyState`
//! `serde_json` gives, bit for bit; anything else — escapes, unknown or duplicate or
//! missing fields, bad syntax, out-of-range numbers — goes to `serde_json`, so results
//! and error messages are exactly those of the serde decoder.

use super::json_scan::Scan;
use crate::schema::{BodyState, FootState, Time, Vec3};

/// Decodes a JSON `poise.BodyState`.
///
/// # Errors
/// `serde_json`'s error, as text.
pub fn decode_body_state_json(data: &[u8]) -> Result<BodyState, String> {
    match fast(data) {
        Some(b) => Ok(b),
        None => serde_json::from_slice(data).map_err(|e| e.to_string()),
    }
}

/// The fast paths alone: `None` where they defer to `serde_json`.
#[must_use]
pub fn fast(data: &[u8]) -> Option<BodyState> {
    compact(data).or_else(|| general(data))
}

/// The compact layout in the schema's field order (what serde_json, poise and most
/// writers produce): fixed text between the values, matched as it stands.
fn compact(data: &[u8]) -> Option<BodyState> {
    let mut s = Scan::new(data);
    let mut b = BodyState::default();
    s.lit(br#"{"timestamp":{"sec":"#)?;
    b.timestamp.sec = s.u32()?;
    s.lit(br#","nsec":"#)?;
    b.timestamp.nsec = s.u32()?;
    s.lit(br#"},"frame_id":"#)?;
    s.string()?.clone_into(&mut b.frame_id);
    s.lit(br#","com":"#)?;
    b.com = compact_vec3(&mut s)?;
    s.lit(br#","com_velocity":"#)?;
    b.com_velocity = compact_vec3(&mut s)?;
    s.lit(br#","left":{"cop":"#)?;
    b.left.cop = compact_vec3(&mut s)?;
    s.lit(br#","contact":"#)?;
    b.left.contact = s.bool()?;
    s.lit(br#"},"right":{"cop":"#)?;
    b.right.cop = compact_vec3(&mut s)?;
    s.lit(br#","contact":"#)?;
    b.right.contact = s.bool()?;
    s.lit(b"}}")?;
    s.at_end().then_some(b)
}

/// `null` or `{"x":X,"y":Y,"z":Z}`.
fn compact_vec3(s: &mut Scan<'_>) -> Option<Option<Vec3>> {
    if s.lit(b"null").is_some() {
        return Some(None);
    }
    s.lit(br#"{"x":"#)?;
    let x = s.f64()?;
    s.lit(br#","y":"#)?;
    let y = s.f64()?;
    s.lit(br#","z":"#)?;
    let z = s.f64()?;
    s.lit(b"}")?;
    Some(Some(Vec3::new(x, y, z)))
}

/// Any member order, whitespace, missing options; known fields only.
fn general(data: &[u8]) -> Option<BodyState> {
    let mut s = Scan::new(data);
    let mut b = BodyState::default();
    let seen = s.object(|s, key| {
        Some(match key {
            "timestamp" => {
                b.timestamp = time(s)?;
                1
            }
            "frame_id" => {
                let f = s.string()?;
                f.clone_into(&mut b.frame_id);
                2
            }
            "com" => {
                b.com = s.nullable(vec3)?;
                4
            }
            "com_velocity" => {
                b.com_velocity = s.nullable(vec3)?;
                8
            }
            "left" => {
                b.left = foot(s)?;
                16
            }
            "right" => {
                b.right = foot(s)?;
                32
            }
            _ => return None,
        })
    })?;
    // timestamp, frame_id, left and right are required; com and com_velocity are options.
    (seen & (1 | 2 | 16 | 32) == 1 | 2 | 16 | 32 && s.at_end()).then_some(b)
}

fn time(s: &mut Scan<'_>) -> Option<Time> {
    let mut t = Time::default();
    let seen = s.object(|s, key| {
        Some(match key {
            "sec" => {
                t.sec = s.u32()?;
                1
            }
            "nsec" => {
                t.nsec = s.u32()?;
                2
            }
            _ => return None,
        })
    })?;
    (seen == 3).then_some(t)
}

fn vec3(s: &mut Scan<'_>) -> Option<Vec3> {
    let mut v = Vec3::default();
    let seen = s.object(|s, key| {
        Some(match key {
            "x" => {
                v.x = s.f64()?;
                1
            }
            "y" => {
                v.y = s.f64()?;
                2
            }
            "z" => {
                v.z = s.f64()?;
                4
            }
            _ => return None,
        })
    })?;
    (seen == 7).then_some(v)
}

fn foot(s: &mut Scan<'_>) -> Option<FootState> {
    let mut f = FootState::default();
    let seen = s.object(|s, key| {
        Some(match key {
            "cop" => {
                f.cop = s.nullable(vec3)?;
                1
            }
            "contact" => {
                f.contact = s.bool()?;
                2
            }
            _ => return None,
        })
    })?;
    (seen & 2 == 2).then_some(f)
}

#[cfg(test)]
mod tests;
