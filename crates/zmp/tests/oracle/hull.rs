//! The hull code as it was before the single-pass rewrite (verbatim but for paths), kept as
//! the oracle of `tests/hull_oracle.rs`.
//!
//! Convex hulls of small point sets without allocation: Andrew's monotone chain on
//! stack buffers for up to [`SMALL`] points, gift wrapping (no buffer) beyond.
//!
//! Both drop duplicate and collinear points with the same scale-aware tolerance
//! ([`Tolerance`]) and give the vertices counter-clockwise from the lowest-x (then
//! lowest-y) point; `tests/polygon_hull.rs` checks them against each other and against
//! a brute-force hull.

use nalgebra::Vector2;

use poise_zmp::ZmpError;

use super::math;
use super::polygon::{ConvexPolygon, orient};

/// Most points the monotone chain sorts on the stack (bigger inputs are gift-wrapped).
pub(super) const SMALL: usize = 16;

/// "Collinear" and "same point" thresholds from the points' extent L (the diagonal of
/// their bounding box, m): area L²·10⁻¹² (m², of the parallelogram `orient` measures),
/// squared length L²·10⁻²⁴.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tolerance {
    pub(super) area: f64,
    pub(super) len2: f64,
}

/// The tolerance of `points` after checking them. Errors: `NonFinite` for NaN/∞,
/// `DegenerateGeometry` for no points or all in one place.
pub(super) fn check(points: &[Vector2<f64>]) -> Result<Tolerance, ZmpError> {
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
pub(super) fn before(a: &Vector2<f64>, b: &Vector2<f64>) -> bool {
    a.x < b.x || (a.x == b.x && a.y < b.y)
}

/// Monotone chain (Andrew 1979) of at most [`SMALL`] points: pushes the hull vertices
/// into `poly` (emptied first), counter-clockwise from the lowest-x (then lowest-y)
/// point, and returns the tolerance used. Errors as [`check`] (checked while sorting),
/// and `TooManyVertices`.
///
/// Insertion sort by (x, y), then the lower chain left to right and the upper chain
/// right to left, each popping while the last turn is not a strict left turn
/// (orient ≤ tolerance counts as collinear, which also drops near-duplicates). The
/// buffers are coordinate arrays of power-of-two length indexed through a mask, so
/// every access is in bounds by construction (no bounds checks in the loops).
pub(super) fn monotone_chain<const N: usize>(
    points: &[Vector2<f64>],
    poly: &mut ConvexPolygon<N>,
) -> Result<Tolerance, ZmpError> {
    const S: usize = SMALL - 1;
    const C: usize = 2 * SMALL - 1;
    let mut xs = [0.0; SMALL];
    let mut ys = [0.0; SMALL];
    let mut n = 0usize;
    let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points.iter().take(SMALL) {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(ZmpError::NonFinite { what: "points" });
        }
        y_lo = if p.y < y_lo { p.y } else { y_lo };
        y_hi = if p.y > y_hi { p.y } else { y_hi };
        // Insert p keeping the first n ordered (stable: equal points keep their order).
        let mut i = n;
        while i > 0 {
            let (x, y) = (xs[(i - 1) & S], ys[(i - 1) & S]);
            if !(p.x < x || (p.x == x && p.y < y)) {
                break;
            }
            xs[i & S] = x;
            ys[i & S] = y;
            i -= 1;
        }
        xs[i & S] = p.x;
        ys[i & S] = p.y;
        n += 1;
    }
    // The same tolerance as `check`: the bounding box is x from the first to the last
    // sorted point, y from y_lo to y_hi.
    let (Some(x_lo), Some(x_hi)) = (xs.first(), n.checked_sub(1).map(|i| xs[i & S])) else {
        return Err(ZmpError::DegenerateGeometry);
    };
    let tol = tolerance((x_hi - x_lo) * (x_hi - x_lo) + (y_hi - y_lo) * (y_hi - y_lo))?;
    // Lower chain then upper chain: at most 2n − 1 ≤ 31 entries.
    let mut cx = [0.0; 2 * SMALL];
    let mut cy = [0.0; 2 * SMALL];
    let mut k = 0usize;
    // The two top entries of the chain, kept in registers: a = chain[k − 2],
    // b = chain[k − 1] (meaningless while k is smaller).
    let (mut ax, mut ay, mut bx, mut by) = (0.0, 0.0, 0.0, 0.0);
    let mut add = |k: &mut usize, floor: usize, px: f64, py: f64| {
        while *k >= floor + 2 {
            // orient(a, b, p), as in `polygon::orient`.
            if (bx - ax) * (py - ay) - (by - ay) * (px - ax) > tol.area {
                break;
            }
            *k -= 1;
            (bx, by) = (ax, ay);
            let below = (*k).wrapping_sub(2) & C;
            (ax, ay) = (cx[below], cy[below]);
        }
        cx[*k & C] = px;
        cy[*k & C] = py;
        *k += 1;
        (ax, ay, bx, by) = (bx, by, px, py);
    };
    for i in 0..n {
        add(&mut k, 0, xs[i & S], ys[i & S]);
    }
    // The upper chain may not pop into the lower one: it starts from its last point.
    let floor = k.saturating_sub(1);
    for i in (0..n.saturating_sub(1)).rev() {
        add(&mut k, floor, xs[i & S], ys[i & S]);
    }
    // The last entry is the first point again.
    poly.clear();
    for i in 0..k.saturating_sub(1) {
        poly.push(Vector2::new(cx[i & C], cy[i & C]))?;
    }
    Ok(tol)
}

/// The hull of points given in strictly convex counter-clockwise order, without sorting:
/// pushes them into `poly` (emptied first) from the lowest-x (then lowest-y) one, as
/// [`monotone_chain`] would, and returns the same tolerance; `None` (nothing pushed) when
/// the order is not confirmed: fewer than 3 or more than `N` points, a non-finite one,
/// or a turn `orient(p[i-1], p[i], p[i+1]) <= 2·tol.area` anywhere around the polygon.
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
pub(super) fn convex_ccw<const N: usize>(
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
    for (i, p) in points.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        lo.y = if p.y < lo.y { p.y } else { lo.y };
        hi.y = if p.y > hi.y { p.y } else { hi.y };
        hi.x = if p.x > hi.x { p.x } else { hi.x };
        if before(p, &lowest) {
            (start, lowest) = (i, *p);
        }
    }
    lo.x = lowest.x;
    // The chain's tolerance: x from the first to the last sorted point, y from its
    // extremes, in the same expression.
    let tol = tolerance((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y)).ok()?;
    // Counter-clockwise from the first sorted point.
    let (head, tail) = points.split_at_checked(start)?;
    let ccw = || tail.iter().chain(head);
    // Left turns all round, and (x, y) rising from the first sorted point to the last
    // and falling back: a simple convex polygon turning once (left turns alone allow a
    // star that winds twice).
    let wrap = |i: usize| if i >= n { i - n } else { i };
    let (mut a, mut b) = (
        *points.get(wrap(start + n - 2))?,
        *points.get(wrap(start + n - 1))?,
    );
    let mut rising = true;
    for (k, c) in ccw().enumerate() {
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
    poly.clear();
    for p in ccw() {
        poly.push(*p).ok()?;
    }
    Some(tol)
}

/// Gift wrapping (Jarvis march), O(n·h), no buffer, for any number of finite points:
/// pushes the hull vertices into `poly` (emptied first), counter-clockwise from the
/// lowest-x (then lowest-y) point. Errors: `TooManyVertices`, `DegenerateGeometry`.
pub(super) fn gift_wrap<const N: usize>(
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
