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
    if extent2 > 0.0 && extent2.is_finite() {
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

/// Monotone chain (Andrew 1979) of at most [`SMALL`] points: writes the hull vertices
/// into `poly` (emptied first), counter-clockwise from the lowest-x (then lowest-y)
/// point, and returns the tolerance used. Errors as [`check`] (checked while sorting),
/// and `TooManyVertices` (`poly` then holds the first `N` vertices, no edges).
///
/// Insertion sort by (x, y), then the lower chain left to right and the upper chain
/// right to left, each popping while the last turn is not a strict left turn
/// (orient ≤ tolerance counts as collinear, which also drops near-duplicates).
///
/// Where things live, so that nothing is initialised or copied twice: the sorted points
/// in one stack array (indexed through a mask: in bounds by construction); the lower
/// chain straight in `poly`'s vertex slots when the n points fit there (its stack never
/// holds more than n), else in a second array; the upper chain in place over the sorted
/// points it has passed (its stack is never longer than the points it has read, so it
/// only overwrites those); the top two chain entries in registers.
pub(crate) fn monotone_chain<const N: usize>(
    points: &[Vector2<f64>],
    poly: &mut ConvexPolygon<N>,
) -> Result<Tolerance, ZmpError> {
    let mut s = [Vector2::zeros(); SMALL];
    let (n, y_lo, y_hi, finite) = sort(points, &mut s);
    if n == 0 {
        return Err(ZmpError::DegenerateGeometry);
    }
    if !finite {
        return Err(ZmpError::NonFinite { what: "points" });
    }
    // The same tolerance as `check`: the bounding box is x from the first to the last
    // sorted point, y from y_lo to y_hi.
    let (x_lo, x_hi) = (s[0].x, s[(n - 1) & MASK].x);
    let tol = tolerance((x_hi - x_lo) * (x_hi - x_lo) + (y_hi - y_lo) * (y_hi - y_lo))?;
    if n < 2 {
        // Not reached: one point has no extent.
        return Err(ZmpError::DegenerateGeometry);
    }
    let (slots, len) = poly.slots();
    let lower = if n <= N {
        let lower = lower_chain(&s, n, tol.area, slots);
        if let Some(k) = upper_into(&s, n, tol.area, slots, lower) {
            *len = k;
            return Ok(tol);
        }
        lower
    } else {
        let mut spare = [Vector2::zeros(); SMALL];
        let k = lower_chain(&s, n, tol.area, &mut spare);
        for (slot, v) in slots.iter_mut().zip(spare.iter().take(k)) {
            *slot = *v;
        }
        if k > N {
            *len = N;
            return Err(ZmpError::TooManyVertices { capacity: N });
        }
        k
    };
    let upper = upper_chain(&mut s, n, tol.area);
    // The vertices: the lower chain, then the upper chain between its first entry (the
    // lower chain's last) and its last (the first sorted point again).
    let mut k = lower;
    for j in 1..upper.saturating_sub(1) {
        let Some(slot) = slots.get_mut(k) else {
            *len = N;
            return Err(ZmpError::TooManyVertices { capacity: N });
        };
        *slot = s[n.wrapping_sub(1 + j) & MASK];
        k += 1;
    }
    *len = k;
    Ok(tol)
}

/// Index mask of the [`SMALL`]-point buffers (a power of two).
const MASK: usize = SMALL - 1;

/// Stable insertion sort of the first [`SMALL`] `points` by (x, y) into `s`; returns
/// how many, the least and greatest y, and whether every coordinate is finite (the
/// order of non-finite points is meaningless, but in bounds).
fn sort(points: &[Vector2<f64>], s: &mut [Vector2<f64>; SMALL]) -> (usize, f64, f64, bool) {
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
    (n, y_lo, y_hi, probe.x == 0.0 && probe.y == 0.0)
}

/// `orient(a, b, p) > area`: a strict left turn (as `polygon::orient`).
#[inline(always)]
fn left_turn(a: &Vector2<f64>, b: &Vector2<f64>, p: &Vector2<f64>, area: f64) -> bool {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) > area
}

/// The lower chain of the sorted `s[..n]` (n ≥ 2) into `out` (at least `n` long);
/// returns its length. The first two points start it untested, as in the textbook loop
/// (which tests only from two entries on), so the loop tests the length only on a pop.
fn lower_chain(s: &[Vector2<f64>; SMALL], n: usize, area: f64, out: &mut [Vector2<f64>]) -> usize {
    let (mut a, mut b) = (s[0], s[1]);
    for (slot, p) in out.iter_mut().zip([a, b]) {
        *slot = p;
    }
    // a = out[k − 2], b = out[k − 1].
    let mut k = 2usize;
    for p in s.get(2..n).unwrap_or(&[]) {
        while !left_turn(&a, &b, p, area) {
            k -= 1;
            b = a;
            if k < 2 {
                break;
            }
            a = out.get(k - 2).copied().unwrap_or(a);
        }
        if let Some(slot) = out.get_mut(k) {
            *slot = *p;
        }
        k += 1;
        (a, b) = (b, *p);
    }
    k
}

/// The upper chain of the sorted `s[..n]` (n ≥ 2) straight into `slots` after the lower
/// chain's `lower` entries (entry m at `slots[lower − 1 + m]`: entry 0, the last sorted
/// point, is the lower chain's last already); returns the vertex count (the lower chain
/// and the upper one without its ends). `None` when the stack would outgrow the slots
/// (then [`upper_chain`] does it over again in place): the same tests as
/// [`upper_chain`], in the same order.
fn upper_into(
    s: &[Vector2<f64>; SMALL],
    n: usize,
    area: f64,
    slots: &mut [Vector2<f64>],
    lower: usize,
) -> Option<usize> {
    let base = lower.checked_sub(1)?;
    let (mut a, mut b) = (*slots.get(base)?, s[n.wrapping_sub(2) & MASK]);
    *slots.get_mut(lower)? = b;
    // The next free slot: base + the chain's length.
    let mut top = lower + 1;
    for p in s.get(..n.checked_sub(2)?)?.iter().rev() {
        while !left_turn(&a, &b, p, area) {
            top -= 1;
            b = a;
            if top < base + 2 {
                break;
            }
            a = *slots.get(top - 2)?;
        }
        *slots.get_mut(top)? = *p;
        top += 1;
        (a, b) = (b, *p);
    }
    // The last entry is the first sorted point again.
    Some(top - 1)
}

/// The upper chain of the sorted `s[..n]` (n ≥ 2), from the last point back to the first,
/// in place: entry m at `s[n − 1 − m]`; returns its length. Reading point i, the chain
/// has at most n − 1 − i entries, so its next one goes to index i or above, over points
/// already read. The last two points start it untested (they are entries 0 and 1 in
/// place already).
fn upper_chain(s: &mut [Vector2<f64>; SMALL], n: usize, area: f64) -> usize {
    let mut u = 2usize;
    let (mut a, mut b) = (s[n.wrapping_sub(1) & MASK], s[n.wrapping_sub(2) & MASK]);
    for i in (0..n.saturating_sub(2)).rev() {
        let p = s[i & MASK];
        while !left_turn(&a, &b, &p, area) {
            u -= 1;
            b = a;
            if u < 2 {
                break;
            }
            // Entry u − 2.
            a = s[(n + 1 - u) & MASK];
        }
        s[n.wrapping_sub(1 + u) & MASK] = p;
        u += 1;
        (a, b) = (b, p);
    }
    u
}

/// The hull of points given in strictly convex counter-clockwise order, without sorting:
/// writes them into `poly` from the lowest-x (then lowest-y) one, as [`monotone_chain`]
/// would, and returns the same tolerance; `None` (no vertices set) when the order is
/// not confirmed: fewer than 3 or more than `N` points, a non-finite one, or a turn
/// `orient(p[i-1], p[i], p[i+1]) <= 2·tol.area` anywhere around the polygon.
///
/// Why the vertices are then the chain's: the computed orient of any three of these
/// points is within 8ε·L² of the exact value (differences of floats are correctly
/// rounded, relative to the difference), far below tol.area = L²·10⁻¹²; every exact
/// consecutive turn therefore exceeds tol.area by more than that error, and so does the
/// exact orient of any three vertices in counter-clockwise order (the smallest triangle
/// on the vertices of a convex polygon has three consecutive ones: the distance to a
/// chord or an edge line is unimodal along the boundary). So each of the chain's tests
/// comes out as in exact arithmetic, where the chain keeps every vertex of a strictly
/// convex polygon, counter-clockwise from the sorted first.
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
    // extremes, in the same expression.
    let tol = tolerance((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y)).ok()?;
    // Counter-clockwise from the first sorted point, straight into the vertex slots
    // (the count is set only once the order is confirmed).
    let (head, tail) = points.split_at_checked(start)?;
    let (slots, len) = poly.slots();
    for (slot, p) in slots.iter_mut().zip(tail.iter().chain(head)) {
        *slot = *p;
    }
    let v = slots.get(..n)?;
    // Left turns all round, and (x, y) rising from the first sorted point to the last
    // and falling back: a simple convex polygon turning once (left turns alone allow a
    // star that winds twice).
    let (mut a, mut b) = (*v.get(n - 2)?, *v.get(n - 1)?);
    let mut rising = true;
    for (k, c) in v.iter().enumerate() {
        if orient(&a, &b, c) <= 2.0 * tol.area {
            return None;
        }
        // Step b → c (the first closes the polygon onto the first sorted point).
        if k > 0 {
            if before(&b, c) {
                if !rising {
                    return None;
                }
            } else {
                rising = false;
                if !before(c, &b) {
                    return None;
                }
            }
        }
        (a, b) = (b, *c);
    }
    *len = n;
    Some(tol)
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

    /// The short cut is taken on clearly convex outlines (the integration tests compare
    /// its vertices with the general hull's; here: that it is not always the fallback),
    /// and refused on the same outline clockwise or with a reflex vertex.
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
                    // Vertex 1 at the centre: on the chord 0–2 (n = 4) or inside it.
                    let mut dented = all;
                    dented[1] = c;
                    assert!(convex_ccw(&dented[..n], &mut fast).is_none());
                }
            }
        }
        // A pentagram: left turns all round, but it winds twice.
        let five = regular(5, 1.0, Vector2::zeros(), 0.0);
        let star = [five[0], five[2], five[4], five[1], five[3]];
        assert!(convex_ccw::<12>(&star, &mut ConvexPolygon::default()).is_none());
    }
}
