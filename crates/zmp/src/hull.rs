//! Convex hulls of small point sets without allocation: Andrew's monotone chain on
//! stack buffers for up to [`SMALL`] points, gift wrapping (no buffer) beyond.
//!
//! Both drop duplicate and collinear points with the same scale-aware tolerance
//! ([`Tolerance`]) and give the vertices counter-clockwise from the lowest-x (then
//! lowest-y) point; `tests/polygon_hull.rs` checks them against each other and against
//! a brute-force hull.

use nalgebra::Vector2;

use crate::error::ZmpError;
use crate::math;
use crate::polygon::{ConvexPolygon, orient};

/// Most points the monotone chain sorts on the stack (bigger inputs are gift-wrapped).
pub(crate) const SMALL: usize = 16;

/// "Collinear" and "same point" thresholds from the points' extent L (the diagonal of
/// their bounding box, m): area L²·10⁻¹² (m², of the parallelogram `orient` measures),
/// squared length L²·10⁻²⁴.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tolerance {
    pub(crate) area: f64,
    pub(crate) len2: f64,
}

/// The tolerance of `points` after checking them. Errors: `NonFinite` for NaN/∞,
/// `DegenerateGeometry` for no points or all in one place.
pub(crate) fn check(points: &[Vector2<f64>]) -> Result<Tolerance, ZmpError> {
    let Some(first) = points.first() else {
        return Err(ZmpError::DegenerateGeometry);
    };
    let (mut lo, mut hi) = (*first, *first);
    for p in points {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(ZmpError::NonFinite { what: "points" });
        }
        lo.x = if p.x < lo.x { p.x } else { lo.x };
        lo.y = if p.y < lo.y { p.y } else { lo.y };
        hi.x = if p.x > hi.x { p.x } else { hi.x };
        hi.y = if p.y > hi.y { p.y } else { hi.y };
    }
    tolerance((hi - lo).norm_squared())
}

/// The tolerance for a squared extent `extent2` (m²). Errors: `DegenerateGeometry`
/// for none.
fn tolerance(extent2: f64) -> Result<Tolerance, ZmpError> {
    // Finite as x − x = 0 (NaN for NaN and ±∞): a subtraction and two compares
    // (`is_finite`, or `< ∞`, compile to bit tests of twice the instructions).
    #[allow(clippy::eq_op)] // x − x is the finiteness test
    if extent2 > 0.0 && extent2 - extent2 == 0.0 {
        Ok(Tolerance {
            area: extent2 * 1e-12,
            len2: extent2 * 1e-24,
        })
    } else {
        Err(ZmpError::DegenerateGeometry)
    }
}

/// `a` before `b` in (x, y) lexicographic order.
#[inline]
pub(crate) fn before(a: &Vector2<f64>, b: &Vector2<f64>) -> bool {
    a.x < b.x || (a.x == b.x && a.y < b.y)
}

/// Monotone chain (Andrew 1979) of at most [`SMALL`] points: makes `poly` their hull,
/// counter-clockwise from the lowest-x (then lowest-y) point, edges cached. Errors as
/// [`check`] (checked while sorting), `TooManyVertices` (`poly` then holds the first
/// `N` vertices, no edges) and `DegenerateGeometry` for a hull without area (`poly`
/// then empty).
///
/// Insertion sort by (x, y), then the lower chain left to right and the upper chain
/// right to left, each popping while the last turn is not a strict left turn
/// (orient ≤ tolerance counts as collinear, which also drops near-duplicates).
pub(crate) fn monotone_chain<const N: usize>(
    points: &[Vector2<f64>],
    poly: &mut ConvexPolygon<N>,
) -> Result<(), ZmpError> {
    let mut s = [Vector2::zeros(); SMALL];
    let sorted = sort(points, &mut s);
    chain_into(&s, sorted, poly)
}

/// The sorted points' count, y extremes and finiteness (the order of non-finite points
/// is meaningless, but in bounds).
#[derive(Clone, Copy)]
struct Sorted {
    n: usize,
    y_lo: f64,
    y_hi: f64,
    finite: bool,
}

/// The hull of the sorted `s[..n]` into `poly`: the tolerance of [`check`] (the
/// bounding box is x from the first to the last sorted point, y from its extremes),
/// both chains into one stack array, then the vertices and edges in one pass.
fn chain_into<const N: usize>(
    s: &[Vector2<f64>; SMALL],
    sorted: Sorted,
    poly: &mut ConvexPolygon<N>,
) -> Result<(), ZmpError> {
    let Sorted {
        n,
        y_lo,
        y_hi,
        finite,
    } = sorted;
    if n == 0 {
        return Err(ZmpError::DegenerateGeometry);
    }
    if !finite {
        return Err(ZmpError::NonFinite { what: "points" });
    }
    let (x_lo, x_hi) = (s[0].x, s[(n - 1) & MASK].x);
    let tol = tolerance((x_hi - x_lo) * (x_hi - x_lo) + (y_hi - y_lo) * (y_hi - y_lo))?;
    // n ≥ 2 now: one point has no extent. The stack is filled with a point, not zeroed:
    // inline stores instead of a call to `memset` (only entries the chains wrote are
    // read).
    let mut h = [s[0]; 2 * SMALL];
    let m = chains(s, n, tol.area, &mut h);
    poly.set_hull(h.get(..m).unwrap_or(&[]), tol)
}

/// Index mask of the [`SMALL`]-point buffers (a power of two).
const MASK: usize = SMALL - 1;

/// Index mask of the chain stack (2·[`SMALL`], a power of two).
const STACK: usize = 2 * SMALL - 1;

/// Stable insertion sort of the first [`SMALL`] `points` by (x, y) into `s`; returns
/// how many, the least and greatest y (the first of equal ones) and whether every
/// coordinate is finite.
fn sort(points: &[Vector2<f64>], s: &mut [Vector2<f64>; SMALL]) -> Sorted {
    let mut n = 0usize;
    // ±0 while every coordinate is finite: x − x is NaN for NaN and ±∞.
    let mut probe = Vector2::new(0.0, 0.0);
    let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    // The greatest point so far (s[n − 1]), in registers: on nearly sorted input most
    // points go after it without a load.
    let mut last = Vector2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    // (The caller gives at most SMALL points; a plain slice walk has no counter.)
    for p in points.get(..SMALL).unwrap_or(points) {
        #[allow(clippy::eq_op)] // x − x is the finiteness test
        {
            probe += p - p;
        }
        y_lo = if p.y < y_lo { p.y } else { y_lo };
        y_hi = if p.y > y_hi { p.y } else { y_hi };
        let mut i = n;
        if before(p, &last) {
            // (Never for the first point: nothing is before (−∞, −∞).) Shift the greater
            // ones up; equal points keep their order.
            s[i & MASK] = last;
            i = i.wrapping_sub(1);
            while i > 0 {
                let q = s[(i - 1) & MASK];
                if !before(p, &q) {
                    break;
                }
                s[i & MASK] = q;
                i -= 1;
            }
        } else {
            last = *p;
        }
        s[i & MASK] = *p;
        n += 1;
    }
    Sorted {
        n,
        y_lo,
        y_hi,
        finite: probe.x == 0.0 && probe.y == 0.0,
    }
}

/// `orient(a, b, p) > area`: a strict left turn (as `polygon::orient`).
#[inline(always)]
fn left_turn(a: &Vector2<f64>, b: &Vector2<f64>, p: &Vector2<f64>, area: f64) -> bool {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) > area
}

/// The lower chain of the sorted `s[..n]` (2 ≤ n ≤ [`SMALL`]) left to right, then the
/// upper one right to left on top of it, in the stack `h` (at most 2n − 1 entries, the
/// last the first point again); returns the vertex count (entries but the last).
///
/// Each chain pops while its last turn is not a strict left turn; the upper one never
/// pops the lower one's last entry (its first). The top two entries live in registers
/// (a = h[k − 2], b = h[k − 1]); the points are walked as slices and every stack
/// index goes through a mask (in bounds by construction: no checks in the loops). The
/// first two points of each chain start it untested, as in the textbook loop (which
/// tests only from two entries on), so a test of the length is needed only after a pop.
fn chains(
    s: &[Vector2<f64>; SMALL],
    n: usize,
    area: f64,
    h: &mut [Vector2<f64>; 2 * SMALL],
) -> usize {
    // The sorted points as a slice walked by pointer (no index mask per load); n ≥ 2
    // from the caller (an empty chain is degenerate for `set_hull` anyway).
    let Some(&[first, second, ref rest @ ..]) = s.get(..n) else {
        return 0;
    };
    let (mut a, mut b) = (first, second);
    h[0] = a;
    h[1] = b;
    let mut k = 2usize;
    for &p in rest {
        while !left_turn(&a, &b, &p, area) {
            k -= 1;
            b = a;
            if k < 2 {
                break;
            }
            a = h[(k - 2) & STACK];
        }
        h[k & STACK] = p;
        k += 1;
        (a, b) = (b, p);
    }
    // The upper chain starts at the lower one's last entry (b, the last sorted point)
    // and the point before it, then takes the others right to left.
    let Some(&[ref others @ .., next_to_last, _]) = s.get(..n) else {
        return 0;
    };
    let floor = k - 1;
    (a, b) = (b, next_to_last);
    h[k & STACK] = b;
    k += 1;
    for &p in others.iter().rev() {
        while !left_turn(&a, &b, &p, area) {
            k -= 1;
            b = a;
            if k < floor + 2 {
                break;
            }
            a = h[(k - 2) & STACK];
        }
        h[k & STACK] = p;
        k += 1;
        (a, b) = (b, p);
    }
    // The last entry is the first sorted point again.
    k - 1
}

/// The hull of points given in convex counter-clockwise order, without sorting: writes
/// them into `poly` from the lowest-x (then lowest-y) one, as [`monotone_chain`] would,
/// and returns the same tolerance; `None` (no vertices set) when the order is not
/// confirmed: fewer than 3 or more than `N` points, a non-finite one, a turn
/// `orient(p[i-1], p[i], p[i+1]) <= 2·tol.area` at more than one vertex, or at one
/// vertex that is not clearly inside the others ([`clearly_inside`]; it is left out then,
/// e.g. a toe marker behind the line of the metatarsal heads), or a fan from the first
/// sorted point that does not turn clearly left ([`fan_turns_left`]: a star winding
/// twice).
///
/// Why the vertices are then the chain's: the computed orient of any three of these
/// points is within 8ε·L² of the exact value (differences of floats are correctly
/// rounded, relative to the difference), far below tol.area = L²·10⁻¹²; every exact
/// consecutive turn therefore exceeds tol.area by more than that error, the exact fan
/// triangles are positive, and so the vertices are a strictly convex polygon winding
/// once ([`fan_turns_left`] says why). Then the exact orient of any three vertices in
/// counter-clockwise order exceeds tol.area by more than the error too (the smallest
/// triangle on the vertices of a convex polygon has three consecutive ones: the
/// distance to a chord or an edge line is unimodal along the boundary). So each of the
/// chain's tests comes out as in exact arithmetic, where the chain keeps every vertex of
/// a strictly convex polygon, counter-clockwise from the sorted first. With one point p
/// left out (the others a strictly convex polygon as above, by [`clearly_inside`]'s
/// turns and the fan), every orient of p and two vertices is clearly away from zero
/// too (whatever the order of the three the chain takes, its computed value has the
/// sign of the exact one and exceeds tol.area in size), and p is clearly inside: each
/// test again comes out as in exact arithmetic, where the chain of points no three
/// collinear is the exact hull.
pub(crate) fn convex_ccw<const N: usize>(
    points: &[Vector2<f64>],
    poly: &mut ConvexPolygon<N>,
) -> Option<Tolerance> {
    let n = points.len();
    if n < 3 || n > N {
        return None;
    }
    let first = points.first()?;
    let (mut lo, mut hi) = (*first, *first);
    let (mut start, mut lowest) = (0, *first);
    // ±0 while every coordinate is finite: x − x is NaN for NaN and ±∞ (tested once,
    // after the loop; the extremes of non-finite points are not used).
    let mut probe = Vector2::new(0.0, 0.0);
    for (i, p) in points.iter().enumerate() {
        #[allow(clippy::eq_op)] // x − x is the finiteness test
        {
            probe += p - p;
        }
        lo.y = if p.y < lo.y { p.y } else { lo.y };
        hi.y = if p.y > hi.y { p.y } else { hi.y };
        hi.x = if p.x > hi.x { p.x } else { hi.x };
        if before(p, &lowest) {
            (start, lowest) = (i, *p);
        }
    }
    if !(probe.x == 0.0 && probe.y == 0.0) {
        return None;
    }
    lo.x = lowest.x;
    // The chain's tolerance: x from the first to the last sorted point, y from its
    // extremes, in the same expression (of all the points, a left-out one too).
    let tol = tolerance((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y)).ok()?;
    let limit = 2.0 * tol.area;
    // Counter-clockwise from the first sorted point, straight into the vertex slots
    // (the count is set only once the order is confirmed).
    let (head, tail) = points.split_at_checked(start)?;
    let (slots, len) = poly.slots();
    for (slot, p) in slots.iter_mut().zip(tail.iter().chain(head)) {
        *slot = *p;
    }
    let v = slots.get_mut(..n)?;
    // The one vertex whose turn is not clearly convex, if any.
    let mut dent = None;
    let (mut a, mut b) = (*v.get(n - 2)?, *v.get(n - 1)?);
    for (k, c) in v.iter().enumerate() {
        if orient(&a, &b, c) <= limit {
            if dent.is_some() {
                return None;
            }
            // Vertex b: the one before c.
            dent = Some(k.checked_sub(1).unwrap_or(n - 1));
        }
        (a, b) = (b, *c);
    }
    let m = match dent {
        None if fan_turns_left(v, limit) => {
            *len = n;
            return Some(tol);
        }
        None => return None,
        // The first sorted point is a hull vertex: never left out.
        Some(0) => return None,
        Some(j) => {
            // Move the dent to the end, the others down (in order).
            let p = *v.get(j)?;
            for i in j..n - 1 {
                *v.get_mut(i)? = *v.get(i + 1)?;
            }
            let (q, _) = v.split_at(n - 1);
            if !clearly_inside(q, &p, limit) {
                return None;
            }
            n - 1
        }
    };
    if !fan_turns_left(v.get(..m)?, limit) {
        return None;
    }
    *len = m;
    Some(tol)
}

/// `orient(v[0], v[k], v[k + 1]) > limit` (m²) for 2 ≤ k ≤ n − 3: with every turn of
/// the polygon `v` more than `limit` (the fan's other triangles, k = 1 and n − 2, are
/// the turns at v[1] and v[n − 1]), a simple convex polygon winding once (left turns
/// alone allow a star winding twice, from 5 vertices on). Three or four vertices need no
/// test.
///
/// Why: v[0] is the first sorted point, so every other vertex has a greater x, or the
/// same x and a greater y: the rays from v[0] to them lie in a half-turn, open below
/// (from −90° to +90°). Each positive fan triangle turns the ray counter-clockwise by
/// less than a half-turn, so the rays' angles rise strictly, the triangles do not
/// overlap and the polygon is simple; a simple polygon turning left at every vertex is
/// strictly convex. (Computed values above `limit` = 2·tol.area are positive exactly,
/// as in [`convex_ccw`].)
fn fan_turns_left(v: &[Vector2<f64>], limit: f64) -> bool {
    let [o, _, inner @ .., _] = v else {
        return false;
    };
    inner
        .windows(2)
        .all(|w| matches!(w, [b, c] if orient(o, b, c) > limit))
}

/// `p` clearly inside the polygon `q` (counter-clockwise, at least 3 vertices), clearly
/// convex itself: every turn of `q` and every orient of p to an edge of `q` is more
/// than `limit` (m²), and the orient of p and any two other vertices is more than
/// `limit` in size.
fn clearly_inside(q: &[Vector2<f64>], p: &Vector2<f64>, limit: f64) -> bool {
    let m = q.len();
    let (Some(&(mut a)), Some(&(mut b))) = (q.get(m.wrapping_sub(2)), q.last()) else {
        return false;
    };
    for c in q {
        if orient(&a, &b, c) <= limit || orient(&b, c, p) <= limit {
            return false;
        }
        (a, b) = (b, *c);
    }
    // The chords (vertex pairs not adjacent).
    for (i, x) in q.iter().enumerate() {
        let last = if i == 0 { m - 1 } else { m };
        for y in q.get(i + 2..last).unwrap_or(&[]) {
            if math::abs(orient(x, y, p)) <= limit {
                return false;
            }
        }
    }
    true
}

/// Gift wrapping (Jarvis march), O(n·h), no buffer, for any number of finite points:
/// pushes the hull vertices into `poly` (emptied first), counter-clockwise from the
/// lowest-x (then lowest-y) point. Errors: `TooManyVertices`, `DegenerateGeometry`.
pub(crate) fn gift_wrap<const N: usize>(
    points: &[Vector2<f64>],
    tol: Tolerance,
    poly: &mut ConvexPolygon<N>,
) -> Result<(), ZmpError> {
    let Some(first) = points.first() else {
        return Err(ZmpError::DegenerateGeometry);
    };
    // Start at the lowest-x (then lowest-y) point: certainly a hull vertex.
    let mut start = *first;
    for p in points {
        if before(p, &start) {
            start = *p;
        }
    }
    poly.clear();
    let mut current = start;
    for _ in 0..=points.len() {
        poly.push(current)?;
        let mut next: Option<Vector2<f64>> = None;
        for p in points {
            if (p - current).norm_squared() <= tol.len2 {
                continue;
            }
            match next {
                None => next = Some(*p),
                Some(n) => {
                    let turn = orient(&current, &n, p);
                    let farther = (p - current).norm_squared() > (n - current).norm_squared();
                    if turn < -tol.area || (math::abs(turn) <= tol.area && farther) {
                        next = Some(*p);
                    }
                }
            }
        }
        let Some(n) = next else {
            return Err(ZmpError::DegenerateGeometry);
        };
        if (n - start).norm_squared() <= tol.len2 {
            return Ok(());
        }
        current = n;
    }
    // Gift wrapping must close within n steps; not closing means numerical trouble.
    Err(ZmpError::DegenerateGeometry)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular `n`-gon (n ≤ 12) of radius `r` about `c`, counter-clockwise from angle
    /// `phase`, in the first `n` slots.
    fn regular(n: usize, r: f64, c: Vector2<f64>, phase: f64) -> [Vector2<f64>; 12] {
        let mut out = [Vector2::zeros(); 12];
        for (k, p) in out.iter_mut().enumerate().take(n) {
            let a = phase + core::f64::consts::TAU * k as f64 / n as f64;
            *p = c + Vector2::new(r * libm::cos(a), r * libm::sin(a));
        }
        out
    }

    /// The short cut is taken on clearly convex outlines and on those with one vertex
    /// clearly inside the others (the integration tests compare its vertices with the
    /// general hull's; here: that it is not always the fallback), and refused on the same
    /// outline clockwise or with a vertex on a chord.
    #[test]
    fn clearly_convex_outlines_take_the_short_cut() {
        for n in 3..=12 {
            for (r, c) in [
                (0.1, Vector2::new(0.0, 0.0)),
                (1e-4, Vector2::new(2473.0, -1.0)),
                (30.0, Vector2::new(-5.0, 7.0)),
            ] {
                let all = regular(n, r, c, 0.3);
                let pts = &all[..n];
                let mut fast = ConvexPolygon::<12>::default();
                let mut chain = ConvexPolygon::<12>::default();
                assert!(convex_ccw(pts, &mut fast).is_some(), "n = {n}, r = {r}");
                monotone_chain(pts, &mut chain).unwrap();
                assert_eq!(fast.vertices(), chain.vertices());
                let mut cw = all;
                cw[..n].reverse();
                assert!(convex_ccw(&cw[..n], &mut fast).is_none());
                if n >= 4 {
                    // Vertex 1 at the centre: on a chord through the centre of the others
                    // for even n (refused), clearly inside them for odd n (left out).
                    let mut dented = all;
                    dented[1] = c;
                    let got = convex_ccw(&dented[..n], &mut fast);
                    assert_eq!(got.is_some(), n % 2 == 1, "n = {n}, r = {r}");
                    if got.is_some() {
                        monotone_chain(&dented[..n], &mut chain).unwrap();
                        assert_eq!(fast.vertices(), chain.vertices());
                        assert_eq!(fast.vertices().len(), n - 1);
                    }
                }
            }
        }
        // A pentagram: left turns all round, but it winds twice.
        let five = regular(5, 1.0, Vector2::zeros(), 0.0);
        let star = [five[0], five[2], five[4], five[1], five[3]];
        assert!(convex_ccw::<12>(&star, &mut ConvexPolygon::default()).is_none());
    }
}
