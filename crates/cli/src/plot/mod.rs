//! `poise plot VERDICTS.mcap -o FIG.png|.svg`: three panels drawn from the verdicts —
//! CoM and XCoM over the feet's extrapolated CoPs in the ground plane, with the BoS
//! outline and the support polygon of a few instants (from the log's Foxglove scene);
//! XCoM and CoM margins over time on a band coloured by class; ZMP and measured-CoP
//! margins to the support polygon over time. Nothing is computed here: every value is a
//! verdict field or a scene outline. Verdicts are read in either encoding (CDR or JSON).
//!
//! SVG text is left to the viewer; PNG text is rasterised with `ab_glyph` from a system
//! TrueType font (DejaVu Sans or Liberation Sans), drawn without text if none is found.

mod ground;
mod read;
pub mod text;

use std::path::Path;

use anyhow::{Context, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

use ground::ground_panel;
pub use read::{Outlines, Series, read_series};
use text::Label;

/// Figure size, pixels.
pub const SIZE: (u32, u32) = (1400, 1000);

/// Draws `input`'s verdicts into `output` (.png or .svg).
///
/// # Errors
/// When reading or drawing fails, or the extension is neither png nor svg.
pub fn plot_file(input: &Path, output: &Path) -> anyhow::Result<()> {
    let s = read_series(input)?;
    let title = input
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("verdicts")
        .to_owned();
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (guard, mut w) = crate::mcap_io::AtomicFile::create(output)?;
    match ext.as_str() {
        "svg" => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                let labels =
                    draw(&root, &s, &title).map_err(|e| anyhow::anyhow!("drawing: {e}"))?;
                for l in &labels {
                    let style = ("sans-serif", l.size).into_font().color(&BLACK);
                    root.draw_text(&l.text, &style, (l.x, l.y))
                        .map_err(|e| anyhow::anyhow!("drawing: {e}"))?;
                }
                root.present()
                    .map_err(|e| anyhow::anyhow!("drawing: {e}"))?;
            }
            std::io::Write::write_all(&mut w, svg.as_bytes())?;
        }
        "png" => {
            let mut buf = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
            let labels = {
                let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
                let labels =
                    draw(&root, &s, &title).map_err(|e| anyhow::anyhow!("drawing: {e}"))?;
                root.present()
                    .map_err(|e| anyhow::anyhow!("drawing: {e}"))?;
                labels
            };
            text::overlay(&mut buf, SIZE, &labels);
            image::codecs::png::PngEncoder::new(&mut w)
                .write_image(&buf, SIZE.0, SIZE.1, image::ColorType::Rgb8)
                .context("encoding the PNG")?;
        }
        _ => bail!("{}: the figure must be .png or .svg", output.display()),
    }
    guard.commit(w)
}

use image::ImageEncoder as _;

pub(crate) type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

pub(crate) fn class_color(i: usize) -> RGBColor {
    let c = crate::assess::scene::class_rgb(crate::verdict::CLASSES[i.min(4)]);
    RGBColor(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

pub(crate) fn range(vals: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let p = ((hi - lo) * pad).max(1e-3);
    (lo - p, hi + p)
}

/// Draws the panels (no text: plotters is built without a font engine); returns the
/// labels to put on top.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Series,
    title: &str,
) -> Res<Vec<Label>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let mut labels = vec![Label::new(
        40,
        12,
        26.0,
        format!("poise verdicts: {title} ({} samples)", s.t.len()),
    )];
    let body = root.margin(50, 10, 10, 10);
    let (left, right) = body.split_horizontally(SIZE.0 / 2 - 20);
    let (top, bottom) = right.split_vertically((SIZE.1 - 60) / 2);
    labels.extend(ground_panel(&left.margin(30, 60, 70, 20), s)?);
    labels.extend(margin_panel(&top.margin(30, 60, 80, 20), s)?);
    labels.extend(zmp_panel(&bottom.margin(30, 60, 80, 20), s)?);
    Ok(labels)
}

/// A panel's chart: f64 data coordinates on both axes.
pub(crate) type Chart<'a, 'b, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// At most this many steps between an axis's first and last tick.
const MAX_STEPS: usize = 10;

/// Round tick positions on an axis from `lo` to `hi`: the multiples of the step that
/// fall in the range, the step the smallest of 1, 2 or 5 × 10^k that gives at most
/// `max_steps` steps across it; and the decimals that print the step exactly. No ticks
/// for an empty or non-finite range.
pub(crate) fn nice_ticks(lo: f64, hi: f64, max_steps: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) || max_steps == 0 {
        return (Vec::new(), 0);
    }
    let steps = max_steps as f64;
    let magnitude = 10f64.powf((span / steps).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|step| span / step <= steps)
        .unwrap_or(10.0 * magnitude);
    // Each tick an integer times the step: no accumulated rounding, and 0 exactly.
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    // (The small offset keeps a step of exactly 10^-k, whose logarithm may round just
    // below -k, at k decimals.)
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    (ticks, decimals)
}

/// Light grid lines at the round ticks of both axes ([`nice_ticks`]), the positions
/// [`ticks`] labels.
pub(crate) fn grid<DB: DrawingBackend>(
    chart: &mut Chart<'_, '_, DB>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Res<()>
where
    DB::ErrorType: 'static,
{
    let style = RGBColor(120, 120, 120).mix(0.45);
    let (xs, _) = nice_ticks(x0, x1, MAX_STEPS);
    let (ys, _) = nice_ticks(y0, y1, MAX_STEPS);
    chart.draw_series(
        xs.iter()
            .map(|&x| PathElement::new(vec![(x, y0), (x, y1)], style)),
    )?;
    chart.draw_series(
        ys.iter()
            .map(|&y| PathElement::new(vec![(x0, y), (x1, y)], style)),
    )?;
    Ok(())
}

/// Labels at the round ticks of both axes ([`nice_ticks`]): x under the plot area, y
/// (signed) left of it.
pub(crate) fn ticks<DB: DrawingBackend>(
    chart: &Chart<'_, '_, DB>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<Label> {
    let mut out = Vec::new();
    let (xs, dx) = nice_ticks(x0, x1, MAX_STEPS);
    for x in xs {
        let (px, py) = chart.backend_coord(&(x, y0));
        out.push(Label::new(px - 18, py + 8, 15.0, format!("{x:.dx$}")));
    }
    let (ys, dy) = nice_ticks(y0, y1, MAX_STEPS);
    for y in ys {
        let (px, py) = chart.backend_coord(&(x0, y));
        out.push(Label::new(px - 58, py - 8, 15.0, format!("{y:+.dy$}")));
    }
    out
}

fn class_band<DB: DrawingBackend>(
    chart: &mut Chart<'_, '_, DB>,
    s: &Series,
    y: (f64, f64),
) -> Res<()>
where
    DB::ErrorType: 'static,
{
    let n = s.t.len();
    chart.draw_series((0..n.saturating_sub(1)).map(|i| {
        Rectangle::new(
            [(s.t[i], y.0), (s.t[i + 1], y.1)],
            class_color(s.class[i]).mix(0.25).filled(),
        )
    }))?;
    Ok(())
}

/// A margins-over-time panel as drawn: its labels so far and the backend coordinates
/// of its top-left corner, centre and bottom-right corner, for the labels a caller adds.
struct MarginPanel {
    labels: Vec<Label>,
    top_left: (i32, i32),
    centre: (i32, i32),
    bottom_right: (i32, i32),
}

/// Two margins over time as dots on the class band, with a zero line, ticks and a
/// title: the frame the BoS and the support-polygon panels share.
fn margin_dots<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Series,
    series: [(&[f64], RGBColor); 2],
    title: &str,
) -> Res<MarginPanel>
where
    DB::ErrorType: 'static,
{
    let tr = range(s.t.iter().copied(), 0.0);
    let yr = range(series[0].0.iter().chain(series[1].0).copied(), 0.1);
    let mut chart = ChartBuilder::on(area).build_cartesian_2d(tr.0..tr.1, yr.0..yr.1)?;
    class_band(&mut chart, s, yr)?;
    grid(&mut chart, tr, yr)?;
    chart.draw_series(LineSeries::new([(tr.0, 0.0), (tr.1, 0.0)], BLACK.mix(0.6)))?;
    for (values, colour) in series {
        // Dots: plotters' bitmap polylines overshoot the plot area on a margin's jumps.
        chart.draw_series(
            s.t.iter()
                .copied()
                .zip(values.iter().copied())
                .filter(|p| p.1.is_finite())
                .map(|p| Circle::new(p, 1, colour.filled())),
        )?;
    }
    let mut labels = ticks(&chart, tr, yr);
    let (px, py) = chart.backend_coord(&(tr.0, yr.1));
    labels.push(Label::new(px, py - 28, 19.0, title.into()));
    Ok(MarginPanel {
        labels,
        top_left: (px, py),
        centre: chart.backend_coord(&((tr.0 + tr.1) / 2.0, (yr.0 + yr.1) / 2.0)),
        bottom_right: chart.backend_coord(&(tr.1, yr.0)),
    })
}

fn margin_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, s: &Series) -> Res<Vec<Label>>
where
    DB::ErrorType: 'static,
{
    let panel = margin_dots(
        area,
        s,
        [
            (&s.com_margin, RGBColor(20, 20, 20)),
            (&s.xcom_margin, RGBColor(140, 25, 150)),
        ],
        "BoS margin (m, + inside): XCoM (purple), CoM (black)",
    )?;
    let mut labels = panel.labels;
    let (px, py) = panel.top_left;
    labels.push(Label::new(
        px,
        py - 8,
        14.0,
        "band: stable green, marginal orange, step-required blue, unrecoverable red, invalid grey"
            .into(),
    ));
    Ok(labels)
}

fn zmp_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, s: &Series) -> Res<Vec<Label>>
where
    DB::ErrorType: 'static,
{
    let panel = margin_dots(
        area,
        s,
        [
            (&s.zmp_margin, RGBColor(240, 115, 0)),
            (&s.cop_margin, RGBColor(0, 0, 0)),
        ],
        "Support-polygon margin (m, + inside): measured CoP (black), ZMP (orange)",
    )?;
    let mut labels = panel.labels;
    if !s
        .zmp_margin
        .iter()
        .chain(&s.cop_margin)
        .any(|v| v.is_finite())
    {
        let (cx, cy) = panel.centre;
        labels.push(Label::new(
            cx - 230,
            cy - 30,
            17.0,
            "no ZMP / CoP margin in these verdicts".into(),
        ));
        labels.push(Label::new(
            cx - 230,
            cy - 8,
            14.0,
            "(the core reported none: no acceleration, plates or support polygon)".into(),
        ));
    }
    let (px, py) = panel.bottom_right;
    labels.push(Label::new(px - 110, py + 30, 16.0, "log time (s)".into()));
    Ok(labels)
}

#[cfg(test)]
mod tests {
    use super::nice_ticks;

    /// Worked by hand: the step is the smallest of 1, 2, 5 × 10^k with at most 10 steps.
    #[test]
    fn ticks_are_round_and_cover_the_range() {
        // 12.05 s: 1.205 per step -> 2 (a step of 1 gives 12 steps).
        assert_eq!(
            nice_ticks(0.44, 12.49, 10),
            (vec![2.0, 4.0, 6.0, 8.0, 10.0, 12.0], 0)
        );
        // 0.129 m: 0.0129 -> 0.02 (0.01 gives 12.9); -0.018 rounds up to 0 (printed +0.00).
        let (t, d) = nice_ticks(-0.018, 0.111, 10);
        assert_eq!(d, 2);
        let want = [0.0, 0.02, 0.04, 0.06, 0.08, 0.1];
        assert_eq!(t.len(), want.len(), "{t:?}");
        for (a, b) in t.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{t:?}");
        }
        // 0.93 m: 0.093 -> 0.1; ticks -0.3 .. 0.5, one decimal.
        let (t, d) = nice_ticks(-0.36, 0.57, 10);
        assert_eq!((t.len(), d), (9, 1), "{t:?}");
        assert!((t[0] + 0.3).abs() < 1e-15 && (t[8] - 0.5).abs() < 1e-15);
        // Fewer steps allowed: 0.2.
        let (t, d) = nice_ticks(-0.36, 0.57, 7);
        assert_eq!((t.len(), d), (4, 1), "{t:?}");
        // A step of exactly 0.1 prints with one decimal.
        assert_eq!(nice_ticks(0.0, 0.7, 10).1, 1);
        // Nothing to tick.
        assert_eq!(nice_ticks(1.0, 1.0, 10), (vec![], 0));
        assert_eq!(nice_ticks(0.0, f64::NAN, 10), (vec![], 0));
        assert_eq!(nice_ticks(f64::NEG_INFINITY, 0.0, 10), (vec![], 0));
    }
}
