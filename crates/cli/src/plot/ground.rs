//! The ground-plane panel: CoM and XCoM paths over the feet's extrapolated CoPs, with the
//! BoS outline and the support polygon at a few instants, the one at the minimum XCoM
//! margin drawn bold.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::text::Label;
use super::{Chart, Outlines, Res, Series, class_color, grid, range, ticks};

/// Evenly spaced instants whose outlines are drawn (besides the minimum-margin one).
const SNAPSHOTS: usize = 4;

/// The outlines drawn: up to [`SNAPSHOTS`] evenly spaced ones, and the one nearest in
/// time to the minimum XCoM margin.
fn snapshots(s: &Series) -> (Vec<&Outlines>, Option<&Outlines>) {
    let with: Vec<&Outlines> = s
        .outlines
        .iter()
        .filter(|o| !o.bos.is_empty() || !o.support.is_empty())
        .collect();
    let even = (0..SNAPSHOTS.min(with.len()))
        .filter_map(|k| {
            with.get(k * with.len() / SNAPSHOTS.min(with.len()))
                .copied()
        })
        .collect();
    let t_min =
        s.t.iter()
            .zip(&s.xcom_margin)
            .filter(|(_, m)| m.is_finite())
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(t, _)| *t);
    let worst = t_min.and_then(|t| {
        with.iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .copied()
    });
    (even, worst)
}

pub(super) fn ground_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Series,
) -> Res<Vec<Label>>
where
    DB::ErrorType: 'static,
{
    let (even, worst) = snapshots(s);
    let outline_pts = || {
        even.iter()
            .chain(&worst)
            .flat_map(|o| o.bos.iter().chain(&o.support))
    };
    let xs = s
        .com
        .iter()
        .chain(&s.xcom)
        .chain(&s.feet)
        .chain(outline_pts())
        .map(|p| p.0);
    let ys = s
        .com
        .iter()
        .chain(&s.xcom)
        .chain(&s.feet)
        .chain(outline_pts())
        .map(|p| p.1);
    let (xr, yr) = (range(xs, 0.05), range(ys, 0.05));
    // Equal scales on both axes: widen the narrower range.
    let (w, h) = area.dim_in_pixel();
    let per_px = ((xr.1 - xr.0) / f64::from(w)).max((yr.1 - yr.0) / f64::from(h));
    let cx = (xr.0 + xr.1) / 2.0;
    let cy = (yr.0 + yr.1) / 2.0;
    let xr = (
        cx - per_px * f64::from(w) / 2.0,
        cx + per_px * f64::from(w) / 2.0,
    );
    let yr = (
        cy - per_px * f64::from(h) / 2.0,
        cy + per_px * f64::from(h) / 2.0,
    );
    let mut chart = ChartBuilder::on(area).build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    grid(&mut chart, xr, yr)?;
    chart.draw_series(
        s.feet
            .iter()
            .filter(|p| p.0.is_finite())
            .map(|p| Circle::new(*p, 2, RGBColor(120, 120, 120).filled())),
    )?;
    let support_rgb = RGBColor(240, 115, 0);
    let outline = |chart: &mut Chart<'_, '_, DB>, o: &Outlines, bold: bool| -> Res<()> {
        let (w, a) = if bold { (3, 1.0) } else { (1, 0.6) };
        chart.draw_series(std::iter::once(PathElement::new(
            o.support.clone(),
            support_rgb.mix(a).stroke_width(w),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            o.bos.clone(),
            class_color(o.class).mix(a).stroke_width(w),
        )))?;
        Ok(())
    };
    for o in &even {
        outline(&mut chart, o, false)?;
    }
    let path = |pts: &[(f64, f64)]| {
        pts.iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect::<Vec<_>>()
    };
    chart.draw_series(LineSeries::new(
        path(&s.com),
        RGBColor(20, 20, 20).stroke_width(2),
    ))?;
    chart.draw_series(LineSeries::new(
        path(&s.xcom),
        RGBColor(140, 25, 150).stroke_width(2),
    ))?;
    // The ZMP and the plate CoP at each drawn instant, against its support polygon.
    for (o, bold) in even
        .iter()
        .map(|o| (*o, false))
        .chain(worst.map(|o| (o, true)))
    {
        let Some(i) = index_at(s, o.t) else { continue };
        let size = if bold { 8 } else { 5 };
        if let Some(p) = finite(s.zmp[i]) {
            chart.draw_series([Cross::new(p, size, support_rgb.stroke_width(2))])?;
        }
        if let Some(p) = finite(s.cop[i]) {
            chart.draw_series([TriangleMarker::new(p, size, RGBColor(20, 20, 20).filled())])?;
        }
    }
    // The worst instant on top: its outlines bold, its CoM and XCoM as dots.
    if let Some(o) = worst {
        outline(&mut chart, o, true)?;
        if let Some(i) = index_at(s, o.t) {
            for (p, c) in [
                (s.com[i], RGBColor(20, 20, 20)),
                (s.xcom[i], RGBColor(140, 25, 150)),
            ] {
                if let Some(p) = finite(p) {
                    chart.draw_series([
                        Circle::new(p, 6, WHITE.filled()),
                        Circle::new(p, 4, c.filled()),
                    ])?;
                }
            }
        }
    }
    let mut labels = ticks(&chart, xr, yr);
    let (px, py) = chart.backend_coord(&(xr.0, yr.1));
    labels.push(Label::new(
        px,
        py - 28,
        19.0,
        "Ground plane (m): CoM (black), XCoM (purple), foot CoPs (grey)".into(),
    ));
    if let Some(o) = worst {
        labels.push(Label::new(
            px,
            py - 8,
            14.0,
            format!(
                "BoS outline (class colour), support polygon (orange) at {} instants; bold, dots: {:.2} s, min XCoM margin",
                even.len() + 1,
                o.t
            ),
        ));
    }
    let (px, py) = chart.backend_coord(&(xr.1, yr.0));
    labels.push(Label::new(px - 160, py + 30, 16.0, "x forward (m)".into()));
    let (px, py) = chart.backend_coord(&(xr.0, yr.0));
    labels.push(Label::new(
        px,
        py + 30,
        14.0,
        "at those instants: ZMP \u{d7} (orange), plate CoP \u{25b2}".into(),
    ));
    Ok(labels)
}

/// The verdict drawn at a scene's log time `t` (s): scenes share their verdict's stamp.
fn index_at(s: &Series, t: f64) -> Option<usize> {
    s.t.iter().position(|v| (*v - t).abs() < 5e-4)
}

fn finite(p: (f64, f64)) -> Option<(f64, f64)> {
    (p.0.is_finite() && p.1.is_finite()).then_some(p)
}
