//! The single-pass hull (`update_hull`, `update_hull_ccw`) against the code it replaced
//! (`tests/oracle/`, kept verbatim): the same vertices to the bit, the same `Result`, and
//! the same edge cache, seen through the signed distances of random points (to the bit),
//! after success and after every error. Inputs: random point sets of 0–16 points with
//! duplicates, ±0, collinear runs, NaN/∞, subnormals, huge offsets with mm features; two
//! runs of grid points with ties between them; two rectangles; two 5-point feet; one
//! rectangle and one foot counter-clockwise (the `update_hull_ccw` cases, the foot's
//! often with one point inside); hulls with edges too short to square and deserialised
//! polygons with repeated vertices (edges left out of the cache).

mod oracle;

use nalgebra::Vector2;
use oracle::polygon::ConvexPolygon as Old;
use poise_zmp::ConvexPolygon;
use proptest::prelude::*;

/// Everything observable of a rebuilt polygon: the `Result` (as text), the vertices
/// and the signed distances of `probes`, all as bits.
type Seen = (Result<(), String>, Vec<[u64; 2]>, Vec<u64>);

fn bits(v: &[Vector2<f64>]) -> Vec<[u64; 2]> {
    v.iter().map(|p| [p.x.to_bits(), p.y.to_bits()]).collect()
}

/// Distances one at a time and four in one pass (the assessor's way), as bits.
fn distances(
    one: impl Fn(&Vector2<f64>) -> f64,
    four: [f64; 4],
    probes: &[Vector2<f64>],
) -> Vec<u64> {
    probes
        .iter()
        .map(|p| one(p).to_bits())
        .chain(four.iter().map(|d| d.to_bits()))
        .collect()
}

fn four(probes: &[Vector2<f64>]) -> [Vector2<f64>; 4] {
    core::array::from_fn(|i| probes.get(i).copied().unwrap_or_else(Vector2::zeros))
}

/// Which entry point of the new code.
#[derive(Clone, Copy, Debug)]
enum Entry {
    Hull,
    Ccw,
}

/// The new code and the oracle on `pts`, each into a polygon that held `before` first
/// (stale slots must not leak): general hull or the counter-clockwise short cut.
fn both<const N: usize>(
    pts: &[Vector2<f64>],
    before: &[Vector2<f64>],
    probes: &[Vector2<f64>],
    entry: Entry,
) -> (Seen, Seen) {
    let q = four(probes);
    let mut new = ConvexPolygon::<N>::default();
    let _ = new.update_hull(before);
    let r = match entry {
        Entry::Hull => new.update_hull(pts),
        Entry::Ccw => new.update_hull_ccw(pts),
    };
    let seen_new = (
        r.map_err(|e| e.to_string()),
        bits(new.vertices()),
        distances(|p| new.signed_distance(p), new.signed_distances(&q), probes),
    );
    let mut old = Old::<N>::default();
    let _ = old.update_hull(before);
    let r = match entry {
        Entry::Ccw => old.update_hull_ccw(pts),
        Entry::Hull => old.update_hull(pts),
    };
    let seen_old = (
        r.map_err(|e| e.to_string()),
        bits(old.vertices()),
        distances(|p| old.signed_distance(p), old.signed_distances(&q), probes),
    );
    (seen_new, seen_old)
}

/// Both capacities the workspace uses at the small end and the support polygon's 12,
/// general hull and short cut.
fn check_all(
    pts: &[Vector2<f64>],
    before: &[Vector2<f64>],
    probes: &[Vector2<f64>],
) -> Result<(), TestCaseError> {
    for entry in [Entry::Hull, Entry::Ccw] {
        let (a, b) = both::<12>(pts, before, probes, entry);
        prop_assert_eq!(a, b, "N = 12, {:?}", entry);
        let (a, b) = both::<4>(pts, before, probes, entry);
        prop_assert_eq!(a, b, "N = 4, {:?}", entry);
        let (a, b) = both::<16>(pts, before, probes, entry);
        prop_assert_eq!(a, b, "N = 16, {:?}", entry);
    }
    Ok(())
}

/// One coordinate: mostly ordinary, sometimes a special value, on a small grid (so that
/// duplicates and collinear runs are common), or a mm feature on a huge offset.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -1.0..1.0f64,
        3 => (-3i32..=3).prop_map(|k| f64::from(k) * 0.25),
        1 => prop_oneof![Just(0.0), Just(-0.0), Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(1e-310), Just(-2e-320), Just(f64::MIN_POSITIVE), Just(f64::MAX)],
        2 => (-1e-3..1e-3f64).prop_map(|d| 1e6 + d),
    ]
}

fn point() -> impl Strategy<Value = Vector2<f64>> {
    (coord(), coord()).prop_map(|(x, y)| Vector2::new(x, y))
}

/// 0–16 points; a few runs on one line (x = t, y = 2t + c) mixed in.
fn point_set() -> impl Strategy<Value = Vec<Vector2<f64>>> {
    (
        proptest::collection::vec(point(), 0..=16),
        proptest::collection::vec(-1.0..1.0f64, 0..6),
        -1.0..1.0f64,
        any::<bool>(),
    )
        .prop_map(|(mut v, run, c, offset)| {
            let o = if offset { 1e6 } else { 0.0 };
            for t in run {
                if v.len() < 16 {
                    v.push(Vector2::new(o + t * 1e-3, o + 2.0 * t * 1e-3 + c * 1e-3));
                }
            }
            v
        })
}

fn probes() -> impl Strategy<Value = Vec<Vector2<f64>>> {
    proptest::collection::vec((-1.5..1.5f64, -1.5..1.5f64), 1..6)
        .prop_map(|v| v.into_iter().map(|(x, y)| Vector2::new(x, y)).collect())
}

/// Probes about `centre` at the scale of the input (so huge offsets are probed too).
fn around(probes: &[Vector2<f64>], pts: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let c = pts
        .iter()
        .find(|p| p.x.is_finite() && p.y.is_finite())
        .copied()
        .unwrap_or_else(Vector2::zeros);
    probes
        .iter()
        .map(|p| c + p * 0.3)
        .chain(probes.iter().copied())
        .collect()
}

/// A rectangle's corners (back left, back right, front left, front right), as the facade
/// gives them for a foot without markers.
fn rectangle(c: Vector2<f64>, yaw: f64, back: f64, front: f64, half_w: f64) -> [Vector2<f64>; 4] {
    let axis = Vector2::new(yaw.cos(), yaw.sin());
    let lat = Vector2::new(-axis.y, axis.x);
    let (b, f) = (c - axis * back, c + axis * front);
    [
        b + lat * half_w,
        b - lat * half_w,
        f + lat * half_w,
        f - lat * half_w,
    ]
}

/// A foot with markers: heel ± 0.3 width, MT1, MT5, toe (heel to toe, as the facade).
fn foot(h: Vector2<f64>, yaw: f64, len: f64, w: f64, m1: f64, m5: f64) -> [Vector2<f64>; 5] {
    let axis = Vector2::new(yaw.cos(), yaw.sin());
    let lat = Vector2::new(-axis.y, axis.x);
    [
        h + lat * (0.3 * w),
        h - lat * (0.3 * w),
        h + axis * (m1 * len) + lat * (0.45 * w),
        h + axis * (m5 * len) - lat * (0.45 * w),
        h + axis * len,
    ]
}

fn pose() -> impl Strategy<Value = (Vector2<f64>, f64)> {
    (
        prop_oneof![Just(0.0), Just(1e3), Just(1e6)],
        -1.0..1.0f64,
        -1.0..1.0f64,
        -3.2..3.2f64,
    )
        .prop_map(|(o, x, y, yaw)| (Vector2::new(o + x, o + y), yaw))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn random_point_sets_match_the_oracle(
        pts in point_set(), before in point_set(), pr in probes(),
    ) {
        check_all(&pts, &before, &around(&pr, &pts))?;
    }

    #[test]
    fn two_rectangles_match_the_oracle(
        (c1, y1) in pose(), d in (-0.6..0.6f64, -0.4..0.4f64), y2 in -3.2..3.2f64,
        dims in (0.0..0.1f64, 0.0..0.2f64, 0.0..0.06f64), one in any::<bool>(), pr in probes(),
    ) {
        let (back, front, hw) = dims;
        let a = rectangle(c1, y1, back, front, hw);
        let b = rectangle(c1 + Vector2::new(d.0, d.1), y2, back, front, hw);
        let pts: Vec<_> = if one { a.to_vec() } else { a.iter().chain(&b).copied().collect() };
        // The facade's counter-clockwise order for one rectangle, too.
        let ccw = [a[1], a[3], a[2], a[0]];
        check_all(&pts, &[], &around(&pr, &pts))?;
        check_all(&ccw, &b, &around(&pr, &ccw))?;
    }

    #[test]
    fn two_feet_match_the_oracle(
        (h1, y1) in pose(), d in (-0.8..0.8f64, -0.4..0.4f64), y2 in -0.5..0.5f64,
        shape in (0.0..0.3f64, 0.0..0.12f64, 0.5..0.9f64, 0.4..0.8f64), one in any::<bool>(),
        pr in probes(),
    ) {
        let (len, w, m1, m5) = shape;
        let a = foot(h1, y1, len, w, m1, m5);
        let b = foot(h1 + Vector2::new(d.0, d.1), y1 + y2, len, w, m1, m5);
        let pts: Vec<_> = if one { a.to_vec() } else { a.iter().chain(&b).copied().collect() };
        check_all(&pts, &a, &around(&pr, &pts))?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6000))]

    /// One foot counter-clockwise (heel right, right MT head, toe, left MT head, heel
    /// left: the facade's `update_hull_ccw` order), the toe anywhere from behind the MT
    /// heads' line (inside: the short cut leaves it out) to ahead of it, or on that line,
    /// on a head, or a hair (1e-15..1e-6 of the foot) from either; the right head moved
    /// in, often inside too (two left out).
    #[test]
    fn one_foot_counter_clockwise_matches_the_oracle(
        (h, yaw) in pose(), shape in (0.0..0.3f64, 0.0..0.12f64, 0.5..0.9f64, 0.4..0.8f64),
        toe in (0.2..1.2f64, -0.5..0.5f64), kind in 0u8..5, hair in (-15.0..-6.0f64, -3.2..3.2f64),
        inward in prop_oneof![Just(0.0), 0.0..0.8f64], pr in probes(),
    ) {
        let (len, w, m1, m5) = shape;
        let [hl, hr, left, right, _] = foot(h, yaw, len, w, m1, m5);
        // The right MT head moved in towards the heel (inside the others when far enough).
        let right = right + (h - right) * inward;
        let axis = Vector2::new(yaw.cos(), yaw.sin());
        let lat = Vector2::new(-axis.y, axis.x);
        let off = Vector2::new(hair.1.cos(), hair.1.sin()) * (10f64.powf(hair.0) * len);
        let mid = (left + right) * 0.5;
        let t = match kind {
            0 => h + axis * (toe.0 * len) + lat * (toe.1 * w),
            1 => mid,
            2 => left,
            3 => left + off,
            _ => mid + off,
        };
        let pts = [hr, right, t, left, hl];
        check_all(&pts, &[], &around(&pr, &pts))?;
        // And turned round, so that another point comes first.
        let turned = [t, left, hl, hr, right];
        check_all(&turned, &pts, &around(&pr, &turned))?;
    }
}

/// A grid coordinate: equal values across the runs are common, ±0 among them.
fn grid() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-2i32..=2).prop_map(|k| f64::from(k) * 0.25),
        1 => Just(-0.0),
        1 => Just(f64::NAN),
    ]
}

/// Sorted by (x, y) (ties keep their order), as a foot's points nearly are.
fn sorted(mut v: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    v.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Two runs, each sorted or not, with ties between them (which run's point comes
    /// first decides the vertex bits for ±0).
    #[test]
    fn two_runs_with_ties_match_the_oracle(
        a in proptest::collection::vec((grid(), grid()), 0..=9),
        b in proptest::collection::vec((grid(), grid()), 0..=9),
        sort in (any::<bool>(), any::<bool>()), pr in probes(),
    ) {
        let run = |v: &[(f64, f64)], s: bool| {
            let v: Vec<_> = v.iter().map(|&(x, y)| Vector2::new(x, y)).collect();
            if s { sorted(v) } else { v }
        };
        let (a, b) = (run(&a, sort.0), run(&b, sort.1));
        let pts: Vec<_> = a.iter().chain(&b).copied().collect();
        check_all(&pts, &b, &around(&pr, &pts))?;
    }
}

/// Hand-picked edge cases: ±0 duplicates (equal under `==`, different bits: the stable
/// sort decides which is kept), everything on one point, more hull vertices than slots.
#[test]
fn corner_cases_match_the_oracle() {
    let z = Vector2::new(0.0, 0.0);
    let nz = Vector2::new(-0.0, -0.0);
    let cases: Vec<Vec<Vector2<f64>>> = vec![
        vec![],
        vec![z],
        vec![z, nz],
        vec![nz, Vector2::new(1.0, 0.0), z, Vector2::new(0.0, 1.0)],
        vec![
            z,
            Vector2::new(1.0, 0.0),
            nz,
            Vector2::new(0.0, 1.0),
            Vector2::new(-0.0, 1.0),
        ],
        (0..16)
            .map(|k| Vector2::new(f64::from(k).cos(), f64::from(k).sin()))
            .collect(),
        (0..16)
            .map(|k| Vector2::new(f64::from(k), f64::from(k * k)))
            .collect(),
        (0..16)
            .map(|k| Vector2::new(f64::from(-k), f64::from(k * k)))
            .collect(),
        vec![
            Vector2::new(f64::MAX, 0.0),
            Vector2::new(-f64::MAX, 0.0),
            Vector2::new(0.0, 1.0),
        ],
    ];
    let probes = [
        Vector2::new(0.1, 0.2),
        Vector2::new(-3.0, 0.5),
        Vector2::new(f64::NAN, 0.0),
    ];
    for pts in &cases {
        check_all(pts, &cases[5], &probes).unwrap();
        check_all(pts, &[], &probes).unwrap();
    }
}

/// Hulls with edges too short to square (1/len² = ∞: left out of the cache), one of
/// them or all, and deserialised polygons with repeated vertices (zero-length edges):
/// the same cache as the oracle's, seen through the signed distances. (The chain keeps
/// an edge of length d only when d·L exceeds L²·10⁻¹², so this takes an extent L
/// below ~10⁻¹⁴⁰ m.)
#[test]
fn edges_without_length_match_the_oracle() {
    let v = |x: f64, y: f64| Vector2::new(x, y);
    let (d, l) = (1e-160, 1e-150);
    let hulls: Vec<Vec<Vector2<f64>>> = vec![
        vec![v(0.0, 0.0), v(d, 0.0), v(0.0, l)],
        vec![v(0.0, 0.0), v(d, 0.0), v(l, l), v(0.0, l)],
        vec![v(l, l), v(0.0, l), v(0.0, 0.0), v(d, 0.0), v(l, 0.5 * l)],
        vec![v(0.0, 0.0), v(d, 0.0), v(0.0, d)],
    ];
    let probes = [
        v(0.3 * l, 0.3 * l),
        v(-l, 0.0),
        v(0.5 * d, -d),
        v(2.0 * l, 2.0 * l),
    ];
    for pts in &hulls {
        check_all(pts, &hulls[1], &probes).unwrap();
        check_all(pts, &[], &probes).unwrap();
    }
    // Deserialised: any vertices, repeats too (the cache rebuilt from them).
    let polygons = [
        "[[0.0,0.0],[1.0,0.0],[1.0,0.0],[1.0,1.0],[0.0,1.0]]",
        "[[0.0,0.0],[1.0,0.0],[1.0,1.0],[0.0,1.0],[0.0,0.0]]",
        "[[0.0,0.0],[0.0,0.0],[0.0,0.0]]",
        "[[0.0,0.0],[1e-160,0.0],[1e-150,1e-150],[0.0,1e-150]]",
    ];
    let far = [v(0.5, 0.5), v(-1.0, 0.25), v(2.0, 3.0), v(0.3 * l, 0.3 * l)];
    for json in polygons {
        let json = format!("{{\"vertices\":{json}}}");
        let new: ConvexPolygon<12> = serde_json::from_str(&json).unwrap();
        let old: Old<12> = serde_json::from_str(&json).unwrap();
        let seen = |one: &dyn Fn(&Vector2<f64>) -> f64, four: [f64; 4]| distances(one, four, &far);
        assert_eq!(
            seen(&|p| new.signed_distance(p), new.signed_distances(&far)),
            seen(&|p| old.signed_distance(p), old.signed_distances(&far)),
            "{json}"
        );
    }
}
