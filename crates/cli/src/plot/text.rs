//! Text on PNG figures: glyphs rasterised with `ab_glyph` from a system TrueType font.

use ab_glyph::{Font, FontVec, PxScale, ScaleFont, point};

/// A label at a pixel position (top-left of the text), size in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// Left, px.
    pub x: i32,
    /// Top, px.
    pub y: i32,
    /// Height, px.
    pub size: f64,
    /// The text.
    pub text: String,
}

impl Label {
    /// A label.
    #[must_use]
    pub fn new(x: i32, y: i32, size: f64, text: String) -> Self {
        Self { x, y, size, text }
    }
}

/// Fonts tried, in order.
const FONTS: [&str; 4] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/Library/Fonts/Arial.ttf",
];

fn font() -> Option<FontVec> {
    FONTS.iter().find_map(|p| {
        std::fs::read(p)
            .ok()
            .and_then(|b| FontVec::try_from_vec(b).ok())
    })
}

/// Draws `labels` in black onto an RGB buffer of `size` pixels; nothing without a font.
pub fn overlay(buf: &mut [u8], size: (u32, u32), labels: &[Label]) {
    let Some(font) = font() else { return };
    let (w, h) = (i64::from(size.0), i64::from(size.1));
    for l in labels {
        let scaled = font.as_scaled(PxScale::from(l.size as f32));
        let mut caret = point(l.x as f32, l.y as f32 + scaled.ascent());
        for ch in l.text.chars() {
            let mut g = scaled.scaled_glyph(ch);
            g.position = caret;
            caret.x += scaled.h_advance(g.id);
            let Some(outline) = font.outline_glyph(g) else {
                continue;
            };
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                let (x, y) = (
                    i64::from(gx) + b.min.x as i64,
                    i64::from(gy) + b.min.y as i64,
                );
                if (0..w).contains(&x) && (0..h).contains(&y) {
                    let i = ((y * w + x) * 3) as usize;
                    if let Some(px) = buf.get_mut(i..i + 3) {
                        for c in px {
                            *c = (f32::from(*c) * (1.0 - cov)) as u8;
                        }
                    }
                }
            });
        }
    }
}
