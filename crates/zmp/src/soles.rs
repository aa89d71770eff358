//! The support polygon of one or two foot soles without the general hull's sort and
//! chain: each sole's hull from its known shape by a fixed set of orientation tests,
//! then the two soles joined by their two bridges. Every test is independent of the
//! others' outcomes (no stack to pop), so frame-to-frame changes such as a marker
//! moving inside the outline cost no branch mispredictions.
//!
//! # Speed (measured, session 6)
//!
//! On the treadmill trial's feet callgrind counts 1,446 instructions and 2.4 simulated
//! branch mispredictions per support polygon against the general hull's 1,567 and 13.2,
//! but on the x86-64 machine at hand the wall time was not better (`assess` A/B within
//! ±2 %; the synthetic `soles/*` benches of crates/zmp/benches/zmp.rs slower: two
//! rectangles 188 → 235 ns, two marker feet 237 → 431 ns), probably stalls that
//! callgrind does not model (stores and loads at computed ring indices). So the
//! facade does not use it yet; it is kept, tested, for the next attempt.
//!
//! # Why the vertices are the general hull's
//!
//! Each decision here is the sign of an orientation `orient(a, b, c)` of three input
//! points and is accepted only when it is clear: |computed| > 2·tol.area, with tol the
//! general hull's `Tolerance` (area L²·10⁻¹², L the points' extent). The computed
//! value is within 8ε·L² ≈ 1.8·10⁻¹⁵·L² of the exact one (each difference of
//! coordinates is correctly rounded, each product and the final difference add one
//! rounding), so every accepted sign is the exact sign, and a positive one exceeds
//! tol.area by far more than that error. Any unclear test, a NaN (which fails every
//! comparison), an infinite or zero extent, or a shape this module does not handle
//! hands the points to [`ConvexPolygon::update_hull`] unchanged. So a result from here
//! is the exact strict hull: every vertex a strict turn, counter-clockwise from the
//! lowest (x, y) one.
//!
//! The monotone chain gives the same exact strict hull whenever none of the triples it
//! tests has an exact orientation in (0, tol.area + 8ε·L²]: then each of its tests
//! "computed > tol.area" equals the exact sign test "> 0" of Andrew's algorithm, which
//! keeps exactly the strict vertices. Triples inside that band (a turn of 10⁻¹² of the
//! extent squared, i.e. three points collinear to within ~10⁻¹² L) are the one case
//! where the two can differ; `tests/soles_hull.rs` compares both over random and
//! near-degenerate feet and the facade's `tests/support_polygon.rs` over every real
//! trial.
//!
//! # The shapes
//!
//! - [`Sole::Fan`]: a back edge `back_left → back_right` (the heel widened across the
//!   foot axis) and three points ahead of it. When all three are clearly ahead, both
//!   back points are hull vertices and the rest of the hull is the front chain from
//!   `back_right` to `back_left`: the front points sorted by angle about `back_right`
//!   (three independent tests give each point's rank), the first always a vertex, the
//!   second a vertex iff it turns left between the first and each later point, the
//!   third iff it turns left between each earlier point and `back_left` (a point
//!   between two others in angle about a hull vertex is inside the hull exactly when it
//!   is inside the triangle they make with that vertex). Ten orientations.
//! - [`Sole::Quad`]: four corners counter-clockwise; four clear left turns make a
//!   strictly convex quadrilateral (turning angles in (0, π) summing to 2π: it winds
//!   once).
//! - Two soles A and B, each strictly convex: an edge of A is a hull edge iff every
//!   vertex of B is clearly to its left. When A's hull edges form one run and B's one
//!   run, the candidate is A's run, a bridge, B's run, a bridge; each bridge is checked
//!   as a supporting line of both soles (a line through a vertex of a convex polygon
//!   with both neighbours strictly on one side has the whole polygon there). Every
//!   candidate edge then has all points strictly to its left, so the candidate is the
//!   strict hull. Feet that overlap so that the hull alternates more often, or a sole
//!   inside the other, fail a check and take the general hull.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::hull::{self, Tolerance, before};
use crate::polygon::{ConvexPolygon, orient};

/// The ground points of one foot sole (m, ground plane), for
/// [`ConvexPolygon::update_hull_of_soles`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Sole {
    /// A back edge and three points normally ahead of it: the heel widened to either
    /// side of the foot axis (`back_left` to the left of the walking direction,
    /// `back_right` to its right) and three front points in any order (e.g. the MT1
    /// and MT5 heads and the toe).
    Fan {
        /// Back point left of the foot axis (m).
        back_left: Vector2<f64>,
        /// Back point right of the foot axis (m).
        back_right: Vector2<f64>,
        /// Points ahead of the back edge, any order (m).
        front: [Vector2<f64>; 3],
    },
    /// Four corners counter-clockwise (m), e.g. a sole rectangle's back right, front
    /// right, front left and back left corners.
    Quad([Vector2<f64>; 4]),
}

impl Sole {
    /// The sole's points and how many there are (5 for a fan — back left, back right,
    /// the front points — 4 for a quad, in the order given), as the general hull gets
    /// them.
    #[must_use]
    pub fn points(&self) -> ([Vector2<f64>; 5], usize) {
        match *self {
            Self::Fan {
                back_left,
                back_right,
                front: [f0, f1, f2],
            } => ([back_left, back_right, f0, f1, f2], 5),
            Self::Quad([c0, c1, c2, c3]) => ([c0, c1, c2, c3, Vector2::zeros()], 4),
        }
    }
}

/// A sole's hull: its `m` (3 to 5) vertices counter-clockwise (any start), written on
/// around the ring (slot `m + j` holds slot `j`, up to slot 9), so that cyclic
/// neighbours and runs need no modulo. Indices are clamped to the buffer (no panic
/// path; every index used is below `m + 5` by construction).
struct Ring {
    p: [Vector2<f64>; 10],
    m: usize,
}

impl Ring {
    #[inline]
    fn at(&self, i: usize) -> Vector2<f64> {
        self.p[i.min(9)]
    }

    /// An empty ring to write into.
    #[inline]
    fn new() -> Self {
        Self {
            p: [Vector2::zeros(); 10],
            m: 0,
        }
    }

    /// Makes the first `m` slots the ring, continued around.
    #[inline]
    fn close(&mut self, m: usize) {
        for j in 0..5 {
            self.p[(m + j).min(9)] = self.p[j];
        }
        self.m = m;
    }
}

/// The clear-decision test of this module: the sign is certain (|o| > t2 = 2·tol.area;
/// false for NaN).
#[inline]
fn clear(o: f64, t2: f64) -> bool {
    crate::math::abs(o) > t2
}

/// Makes `r` the hull of a fan sole, counter-clockwise from `back_right`; `false` when a
/// test is unclear or a front point is not clearly ahead of the back edge.
#[inline]
fn fan(bl: Vector2<f64>, br: Vector2<f64>, f: [Vector2<f64>; 3], t2: f64, r: &mut Ring) -> bool {
    let [f0, f1, f2] = f;
    // Everything clearly ahead of the back edge bl → br (to its left).
    let mut ok =
        (orient(&bl, &br, &f0) > t2) & (orient(&bl, &br, &f1) > t2) & (orient(&bl, &br, &f2) > t2);
    // Angles about br: cij > 0 when fj comes after fi counter-clockwise.
    let (c01, c02, c12) = (
        orient(&br, &f0, &f1),
        orient(&br, &f0, &f2),
        orient(&br, &f1, &f2),
    );
    ok &= clear(c01, t2) & clear(c02, t2) & clear(c12, t2);
    let rank = [
        usize::from(c01 < 0.0) + usize::from(c02 < 0.0),
        usize::from(c01 > 0.0) + usize::from(c12 < 0.0),
        usize::from(c02 > 0.0) + usize::from(c12 > 0.0),
    ];
    let mut q = [Vector2::zeros(); 4];
    for (p, r) in f.iter().zip(rank) {
        q[r & 3] = *p;
    }
    let [q1, q2, q3, _] = q;
    let (t123, t12l, t13l, t23l) = (
        orient(&q1, &q2, &q3),
        orient(&q1, &q2, &bl),
        orient(&q1, &q3, &bl),
        orient(&q2, &q3, &bl),
    );
    ok &= clear(t123, t2) & clear(t12l, t2) & clear(t13l, t2) & clear(t23l, t2);
    let keep2 = (t123 > 0.0) & (t12l > 0.0);
    let keep3 = (t13l > 0.0) & (t23l > 0.0);
    // Written unconditionally, the count advanced by the decisions (no branch).
    r.p[0] = br;
    r.p[1] = q1;
    r.p[2] = q2;
    let mut k = 2 + usize::from(keep2);
    r.p[k & 7] = q3;
    k += usize::from(keep3);
    r.p[k & 7] = bl;
    r.close(k + 1);
    ok
}

/// Makes `r` the hull of a quad sole (its corners); `false` unless all four turns are
/// clearly left.
#[inline]
fn quad(c: [Vector2<f64>; 4], t2: f64, r: &mut Ring) -> bool {
    let [c0, c1, c2, c3] = c;
    r.p = [c0, c1, c2, c3, c0, c1, c2, c3, c0, c1];
    r.m = 4;
    (orient(&c3, &c0, &c1) > t2)
        & (orient(&c0, &c1, &c2) > t2)
        & (orient(&c1, &c2, &c3) > t2)
        & (orient(&c2, &c3, &c0) > t2)
}

/// Makes `r` the hull of sole `s`; `false` when the general hull must decide.
#[inline]
fn ring(s: &Sole, t2: f64, r: &mut Ring) -> bool {
    match *s {
        Sole::Fan {
            back_left,
            back_right,
            front,
        } => fan(back_left, back_right, front, t2, r),
        Sole::Quad(c) => quad(c, t2, r),
    }
}

/// Bit i (i < m) set when edge i → i+1 of `a` has every vertex of `b` clearly to its
/// left; `None` when one of the deciding tests (the smallest orientation per edge) is
/// unclear. Fixed trip counts (5 edges, 5 vertices: repeated around the rings when a
/// ring has fewer), so the loops unroll and the ring sizes cost no branch.
fn hull_edges(a: &Ring, b: &Ring, t2: f64) -> Option<u32> {
    let v = [b.at(0), b.at(1), b.at(2), b.at(3), b.at(4)];
    let mut bits = 0u32;
    let mut ok = true;
    for i in 0..5 {
        let (s, e) = (a.at(i), a.at(i + 1));
        let (ex, ey) = (e.x - s.x, e.y - s.y);
        let mut lowest = f64::INFINITY;
        for p in &v {
            // orient(s, e, p), as in `polygon::orient`.
            let o = ex * (p.y - s.y) - ey * (p.x - s.x);
            lowest = if o < lowest { o } else { lowest };
        }
        ok &= clear(lowest, t2);
        bits |= u32::from(lowest > 0.0) << i;
    }
    let full = (1u32 << (a.m & 7)) - 1;
    ok.then_some(bits & full)
}

/// The one run of set bits of a cyclic `m`-bit mask: (first edge, number of edges);
/// `None` for no run, all bits, or several runs.
fn one_run(bits: u32, m: usize) -> Option<(usize, usize)> {
    let m = u32::try_from(m).ok()?;
    let full = (1u32 << (m & 7)) - 1;
    // Bit i of `prev` is bit i − 1 (cyclically).
    let prev = ((bits << 1) | (bits >> (m.saturating_sub(1) & 7))) & full;
    let starts = bits & !prev;
    (starts.count_ones() == 1)
        .then(|| (starts.trailing_zeros() as usize, bits.count_ones() as usize))
}

/// Line `from → to` has both neighbours `p`, `n` clearly to its left.
#[inline]
fn supports(
    from: &Vector2<f64>,
    to: &Vector2<f64>,
    p: &Vector2<f64>,
    n: &Vector2<f64>,
    t2: f64,
) -> bool {
    (orient(from, to, p) > t2) & (orient(from, to, n) > t2)
}

/// The joint hull of two strictly convex rings, counter-clockwise (any start), into
/// `out[..n]`; `None` when a check fails (see the module docs).
fn join(a: &Ring, b: &Ring, t2: f64, out: &mut [Vector2<f64>; 20]) -> Option<usize> {
    let (sa, ra) = one_run(hull_edges(a, b, t2)?, a.m)?;
    let (sb, rb) = one_run(hull_edges(b, a, t2)?, b.m)?;
    let (m, k) = (a.m, b.m);
    // A's run a[sa..=ea], B's run b[sb..=eb] (around the rings); bridges ea → sb and
    // eb → sa.
    let (ea, eb) = (sa + ra, sb + rb);
    let (a_s, a_e, b_s, b_e) = (a.at(sa), a.at(ea), b.at(sb), b.at(eb));
    let ok = supports(&a_e, &b_s, &a.at(ea.saturating_sub(1)), &a.at(ea + 1), t2)
        & supports(&a_e, &b_s, &b.at(sb + k - 1), &b.at(sb + 1), t2)
        & supports(&b_e, &a_s, &b.at(eb.saturating_sub(1)), &b.at(eb + 1), t2)
        & supports(&b_e, &a_s, &a.at(sa + m - 1), &a.at(sa + 1), t2);
    if !ok {
        return None;
    }
    // Five from each run (fixed counts; B's overwrite what is past A's run).
    for (j, o) in out.iter_mut().enumerate().take(5) {
        *o = a.at(sa + j);
    }
    for j in 0..5 {
        out[(ra + 1 + j).min(19)] = b.at(sb + j);
    }
    Some(ra + rb + 2)
}

/// The tolerance of the soles' points, as the general hull computes it.
fn tolerance(soles: &[Sole]) -> Option<Tolerance> {
    let (mut lo, mut hi) = (
        Vector2::new(f64::INFINITY, f64::INFINITY),
        Vector2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for s in soles {
        let (pts, n) = s.points();
        for p in pts.iter().take(n) {
            lo.x = if p.x < lo.x { p.x } else { lo.x };
            lo.y = if p.y < lo.y { p.y } else { lo.y };
            hi.x = if p.x > hi.x { p.x } else { hi.x };
            hi.y = if p.y > hi.y { p.y } else { hi.y };
        }
    }
    hull::tolerance_of_box(lo, hi).ok()
}

/// The index of the lowest (x, y) of the first `n` points of `out`, scanned over a
/// fixed `S` slots (unrolled: no loop branch).
#[inline]
fn lowest<const S: usize>(out: &[Vector2<f64>; 20], n: usize) -> usize {
    let mut start = 0;
    let mut low = out[0];
    for (i, p) in out.iter().enumerate().take(S) {
        let lower = before(p, &low) & (i < n);
        start = if lower { i } else { start };
        low = if lower { *p } else { low };
    }
    start
}

/// The hull of one or two soles, counter-clockwise from the lowest (x, y) vertex, into
/// `poly`; `None` (nothing written) when the general hull must decide.
pub(crate) fn soles_hull<const N: usize>(
    soles: &[Sole],
    poly: &mut ConvexPolygon<N>,
) -> Option<Tolerance> {
    let tol = tolerance(soles)?;
    let t2 = 2.0 * tol.area;
    let mut out = [Vector2::zeros(); 20];
    let (n, start) = match soles {
        [one] => {
            let mut r = Ring::new();
            if !ring(one, t2, &mut r) {
                return None;
            }
            out.get_mut(..10)?.copy_from_slice(&r.p);
            (r.m, lowest::<5>(&out, r.m))
        }
        [a, b] => {
            let (mut ra, mut rb) = (Ring::new(), Ring::new());
            if !(ring(a, t2, &mut ra) & ring(b, t2, &mut rb)) {
                return None;
            }
            let n = join(&ra, &rb, t2, &mut out)?;
            // The cycle written twice (a lone ring already is, up to its slot 9).
            for j in 0..10 {
                out[(n + j).min(19)] = out[j];
            }
            (n, lowest::<10>(&out, n))
        }
        _ => return None,
    };
    if n > N {
        return None;
    }
    // Start at the lowest (x, y) vertex, as the chain does: read from the cycle written
    // twice.
    poly.set_vertices(out.get(start..start + n)?).ok()?;
    Some(tol)
}

/// Whether [`ConvexPolygon::update_hull_of_soles`] builds the hull of `soles` from
/// their shapes (`true`) or hands their points to the general hull (`false`): for tests
/// and diagnostics, e.g. how often recorded feet take the short cut.
#[must_use]
pub fn decided_directly(soles: &[Sole]) -> bool {
    soles_hull(soles, &mut ConvexPolygon::<{ 2 * 5 }>::default()).is_some()
}
