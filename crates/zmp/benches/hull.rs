//! The support-polygon hull per sample (issues 6 and 7): `update_hull` of two feet with
//! markers (10 points) and one (5), `update_hull` of two marker-less rectangles (8) and
//! `update_hull_ccw` of one (4), each over 64 walking poses, and the signed distances
//! of three points in one pass. The code before the single-pass rewrite
//! (`tests/oracle/`) runs beside it as `old_*`, for an A/B in the same minute.
#![allow(missing_docs)]

#[path = "../tests/oracle/mod.rs"]
mod oracle;

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, criterion_group};
use nalgebra::Vector2;
use poise_zmp::ConvexPolygon;

/// Heel ± 0.3·width, MT1, MT5, toe of a 0.26 m × 0.1 m foot at `h`, heading `yaw` (rad).
fn foot(h: Vector2<f64>, yaw: f64) -> [Vector2<f64>; 5] {
    let axis = Vector2::new(yaw.cos(), yaw.sin());
    let lat = Vector2::new(-axis.y, axis.x);
    [
        h + lat * 0.03,
        h - lat * 0.03,
        h + axis * 0.19 + lat * 0.045,
        h + axis * 0.17 - lat * 0.045,
        h + axis * 0.26,
    ]
}

/// Corners (back left, back right, front left, front right) of the rectangle about `c`.
fn rectangle(c: Vector2<f64>, yaw: f64) -> [Vector2<f64>; 4] {
    let axis = Vector2::new(yaw.cos(), yaw.sin());
    let lat = Vector2::new(-axis.y, axis.x);
    let (b, f) = (c - axis * 0.06, c + axis * 0.14);
    [
        b + lat * 0.05,
        b - lat * 0.05,
        f + lat * 0.05,
        f - lat * 0.05,
    ]
}

/// 64 double-support poses: feet 0.2 m apart, one up to 0.6 m ahead, slight yaws,
/// on a treadmill-like offset.
fn poses() -> Vec<(Vector2<f64>, Vector2<f64>, f64, f64)> {
    (0..64)
        .map(|k| {
            let t = f64::from(k) / 64.0;
            let o = Vector2::new(0.4, 0.7);
            let ahead = 0.6 * (t * core::f64::consts::TAU).sin();
            let (yl, yr) = (0.1 * (3.0 * t).sin(), -0.08 * (5.0 * t).cos());
            (o, o + Vector2::new(ahead, -0.2), yl, yr)
        })
        .collect()
}

/// The four input sets over the 64 poses: two feet (10 points), one foot (5), two
/// rectangles (8), one rectangle counter-clockwise (4).
struct Inputs {
    two_feet: Vec<Vec<Vector2<f64>>>,
    one_foot: Vec<[Vector2<f64>; 5]>,
    two_rects: Vec<Vec<Vector2<f64>>>,
    one_rect_ccw: Vec<[Vector2<f64>; 4]>,
    /// One foot counter-clockwise, as the facade gives it to `update_hull_ccw`.
    one_foot_ccw: Vec<[Vector2<f64>; 5]>,
}

fn inputs() -> Inputs {
    let poses = poses();
    let two_feet: Vec<Vec<Vector2<f64>>> = poses
        .iter()
        .map(|&(l, r, yl, yr)| foot(l, yl).iter().chain(&foot(r, yr)).copied().collect())
        .collect();
    let one_foot: Vec<[Vector2<f64>; 5]> = poses.iter().map(|&(l, _, yl, _)| foot(l, yl)).collect();
    let two_rects: Vec<Vec<Vector2<f64>>> = poses
        .iter()
        .map(|&(l, r, yl, yr)| {
            rectangle(l, yl)
                .iter()
                .chain(&rectangle(r, yr))
                .copied()
                .collect()
        })
        .collect();
    let one_rect_ccw: Vec<[Vector2<f64>; 4]> = poses
        .iter()
        .map(|&(l, _, yl, _)| {
            let [bl, br, fl, fr] = rectangle(l, yl);
            [br, fr, fl, bl]
        })
        .collect();
    let one_foot_ccw = one_foot
        .iter()
        .map(|&[hl, hr, m1, m5, toe]| [hr, m5, toe, m1, hl])
        .collect();
    Inputs {
        two_feet,
        one_foot,
        two_rects,
        one_rect_ccw,
        one_foot_ccw,
    }
}

fn bench_hull(c: &mut Criterion) {
    let Inputs {
        two_feet,
        one_foot,
        two_rects,
        one_rect_ccw,
        one_foot_ccw,
    } = inputs();
    let mut g = c.benchmark_group("hull");
    let mut poly = ConvexPolygon::<12>::default();
    let mut old = oracle::polygon::ConvexPolygon::<12>::default();
    let mut i = 0usize;
    macro_rules! both {
        ($name:literal, $set:expr, $method:ident) => {
            g.bench_function($name, |b| {
                b.iter(|| {
                    i = (i + 1) % 64;
                    black_box(poly.$method(black_box(&$set[i])))
                })
            });
            g.bench_function(concat!("old_", $name), |b| {
                b.iter(|| {
                    i = (i + 1) % 64;
                    black_box(old.$method(black_box(&$set[i])))
                })
            });
        };
    }
    both!("update_hull_two_feet_10", two_feet, update_hull);
    both!("update_hull_one_foot_5", one_foot, update_hull);
    both!("update_hull_two_rectangles_8", two_rects, update_hull);
    both!("update_hull_ccw_rectangle_4", one_rect_ccw, update_hull_ccw);
    both!("update_hull_ccw_one_foot_5", one_foot_ccw, update_hull_ccw);
    let _ = poly.update_hull(&two_feet[5]);
    let q = [
        Vector2::new(0.5, 0.6),
        Vector2::new(0.7, 0.6),
        Vector2::new(0.45, 0.72),
    ];
    g.bench_function("signed_distances_3", |b| {
        b.iter(|| black_box(black_box(&poly).signed_distances(black_box(&q))))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = bench_hull
}
/// `HULL_COUNT=1 valgrind --tool=callgrind --toggle-collect='*count_*' <bench binary>`:
/// each case 64 000 times through a function of its own, new and old code, for
/// instructions per call that do not depend on how long criterion runs.
macro_rules! counter {
    ($name:ident, $polygon:ty) => {
        #[inline(never)]
        fn $name(set: &[impl AsRef<[Vector2<f64>]>], ccw: bool) -> usize {
            let mut poly = <$polygon>::default();
            let mut ok = 0;
            for _ in 0..1000 {
                for pts in set {
                    let pts = black_box(pts.as_ref());
                    let r = if ccw {
                        poly.update_hull_ccw(pts)
                    } else {
                        poly.update_hull(pts)
                    };
                    ok += usize::from(r.is_ok());
                }
            }
            ok
        }
    };
}
counter!(count_new, ConvexPolygon::<12>);
counter!(count_old, oracle::polygon::ConvexPolygon::<12>);

fn main() {
    if std::env::var_os("HULL_COUNT").is_some() {
        let i = inputs();
        let which = std::env::var("HULL_COUNT").unwrap_or_default();
        let n = match which.as_str() {
            "two_feet" => count_new(&i.two_feet, false) + count_old(&i.two_feet, false),
            "one_foot" => count_new(&i.one_foot, false) + count_old(&i.one_foot, false),
            "two_rects" => count_new(&i.two_rects, false) + count_old(&i.two_rects, false),
            "one_foot_ccw" => count_new(&i.one_foot_ccw, true) + count_old(&i.one_foot_ccw, true),
            _ => count_new(&i.one_rect_ccw, true) + count_old(&i.one_rect_ccw, true),
        };
        println!("{which}: {n} hulls");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
