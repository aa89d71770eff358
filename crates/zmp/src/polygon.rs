//! Convex polygons of fixed capacity: convex hull without allocation, signed distance
//! to the border (positive inside).

use core::fmt;

use heapless::Vec as HVec;
use nalgebra::{Isometry2, Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::ZmpError;
use crate::hull::{self, Tolerance};
use crate::math;

/// A convex polygon with at most `N` vertices, stored counter-clockwise (seen from +z),
/// no three consecutive vertices collinear. Coordinates in metres, ground plane (TS x, y).
///
/// Fixed capacity, no heap. Each edge's vector and inverse squared length are computed
/// once at construction (no square root), so [`ConvexPolygon::signed_distance`] is
/// products and one square root. Serialised as its vertices only (the edges are rebuilt on
/// deserialising); equal when the vertices are.
///
/// The storage is plain arrays with counts (the hull writes its vertices straight into
/// them, one bounds test per write, no `Result` per push); slots past the counts are
/// stale and never read.
#[derive(Clone, Copy, Serialize, Deserialize)]
#[serde(from = "Vertices<N>", into = "Vertices<N>")]
pub struct ConvexPolygon<const N: usize> {
    vertices: [Vector2<f64>; N],
    /// How many of `vertices` are the polygon's (at most `N`).
    len: usize,
    /// The edges of non-zero length (any order: the queries take minima).
    edges: [Edge; N],
    /// How many of `edges` are cached (at most `len`).
    edge_count: usize,
}

/// One edge `start → start + along`, with what the distance queries need.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Edge {
    /// Start vertex (m).
    start: Vector2<f64>,
    /// End minus start (m).
    along: Vector2<f64>,
    /// 1/|along|² (1/m², finite and > 0): squared distances by products, without a
    /// square root per edge.
    inv_len2: f64,
}

impl Edge {
    /// A placeholder for unused slots.
    const NONE: Self = Self {
        start: Vector2::new(0.0, 0.0),
        along: Vector2::new(0.0, 0.0),
        inv_len2: 0.0,
    };
}

/// The serialised form of a [`ConvexPolygon`]: its vertices.
#[derive(Serialize, Deserialize)]
#[serde(rename = "ConvexPolygon")]
struct Vertices<const N: usize> {
    vertices: HVec<Vector2<f64>, N>,
}

impl<const N: usize> From<Vertices<N>> for ConvexPolygon<N> {
    fn from(v: Vertices<N>) -> Self {
        let mut p = Self::empty();
        for (slot, x) in p.vertices.iter_mut().zip(&v.vertices) {
            *slot = *x;
        }
        p.len = v.vertices.len();
        let _ = p.cache_edges();
        p
    }
}

impl<const N: usize> From<ConvexPolygon<N>> for Vertices<N> {
    fn from(p: ConvexPolygon<N>) -> Self {
        Self {
            // At most N vertices: always fits.
            vertices: HVec::from_slice(p.vertices()).unwrap_or_default(),
        }
    }
}

impl<const N: usize> Default for ConvexPolygon<N> {
    /// No vertices (not a polygon: a buffer for [`ConvexPolygon::update_hull`]).
    fn default() -> Self {
        Self::empty()
    }
}

impl<const N: usize> PartialEq for ConvexPolygon<N> {
    fn eq(&self, other: &Self) -> bool {
        self.vertices() == other.vertices()
    }
}

impl<const N: usize> fmt::Debug for ConvexPolygon<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ConvexPolygon")
            .field("vertices", &self.vertices())
            .finish()
    }
}

/// 2-D cross product `(b - a) × (c - a)`: positive when `a → b → c` turns left.
#[inline]
pub(crate) fn orient(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Consecutive vertex pairs, the last closing the polygon.
fn pairs(v: &[Vector2<f64>]) -> impl Iterator<Item = (Vector2<f64>, Vector2<f64>)> + '_ {
    v.iter()
        .zip(v.iter().skip(1))
        .map(|(a, b)| (*a, *b))
        .chain(v.last().copied().zip(v.first().copied()))
}

impl<const N: usize> ConvexPolygon<N> {
    /// No vertices (not a polygon: a buffer for [`ConvexPolygon::update_hull`]).
    fn empty() -> Self {
        Self {
            vertices: [Vector2::zeros(); N],
            len: 0,
            edges: [Edge::NONE; N],
            edge_count: 0,
        }
    }

    /// Convex hull of `points`, no allocation: Andrew's monotone chain for up to 16
    /// points (O(n²) insertion sort, then O(n)), gift wrapping (O(n·h)) beyond.
    ///
    /// Collinear and duplicate points are dropped (tolerances scaled by the points'
    /// extent). Errors: `NonFinite` for NaN/∞, `DegenerateGeometry` when the points
    /// span no area, `TooManyVertices` when the hull has more than `N` vertices.
    pub fn hull(points: &[Vector2<f64>]) -> Result<Self, ZmpError> {
        let mut p = Self::default();
        p.update_hull(points)?;
        Ok(p)
    }

    /// Makes `self` the convex hull of `points` in place, as [`ConvexPolygon::hull`]
    /// does (same vertices, same errors) but without moving a polygon: for a support
    /// polygon rebuilt every sample. After an error `self` has no edges (its signed
    /// distances are NaN) and no vertices — except after `TooManyVertices`, which leaves
    /// the first `N` hull vertices (as it always has: `tests/hull_oracle.rs`).
    pub fn update_hull(&mut self, points: &[Vector2<f64>]) -> Result<(), ZmpError> {
        self.clear();
        if points.len() <= hull::SMALL {
            hull::monotone_chain(points, self)
        } else {
            let tol = hull::check(points)?;
            hull::gift_wrap(points, tol, self)?;
            self.close_checked(tol)
        }
    }

    /// Makes `self` the convex hull of `points` that the caller has in counter-clockwise
    /// convex order (a foot's sole outline): the same vertices and errors as
    /// [`ConvexPolygon::update_hull`], without its sort and chain when every turn of
    /// the outline is clearly convex (more than twice the collinearity tolerance), or
    /// all but one, and that one vertex is clearly inside the others (it is left out:
    /// e.g. a toe marker behind the line of the metatarsal heads) — anything less
    /// clear takes the general hull.
    pub fn update_hull_ccw(&mut self, points: &[Vector2<f64>]) -> Result<(), ZmpError> {
        match hull::convex_ccw(points, self) {
            Some(tol) => self.close_checked(tol),
            None => self.update_hull(points),
        }
    }

    /// Forgets the vertices.
    pub(crate) fn clear(&mut self) {
        self.len = 0;
        self.edge_count = 0;
    }

    /// Appends a vertex. Errors: `TooManyVertices` beyond `N`.
    pub(crate) fn push(&mut self, v: Vector2<f64>) -> Result<(), ZmpError> {
        let slot = self
            .vertices
            .get_mut(self.len)
            .ok_or(ZmpError::TooManyVertices { capacity: N })?;
        *slot = v;
        self.len += 1;
        Ok(())
    }

    /// The vertex slots and the vertex count, for a hull that writes its vertices in
    /// place (it keeps `len <= N` and the first `len` slots its vertices).
    pub(crate) fn slots(&mut self) -> (&mut [Vector2<f64>; N], &mut usize) {
        (&mut self.vertices, &mut self.len)
    }

    /// Caches the edges, then checks that the vertices span an area (at least 3,
    /// area > `tol.area`); empties the polygon when not.
    pub(crate) fn close_checked(&mut self, tol: Tolerance) -> Result<(), ZmpError> {
        let twice_area = self.cache_edges();
        self.area_checked(twice_area, tol)
    }

    /// `Ok` when the vertices span an area (at least 3, twice the area
    /// `twice_area` > 2·`tol.area`); else empties the polygon.
    fn area_checked(&mut self, twice_area: f64, tol: Tolerance) -> Result<(), ZmpError> {
        if self.len >= 3 && twice_area > 2.0 * tol.area {
            Ok(())
        } else {
            self.clear();
            Err(ZmpError::DegenerateGeometry)
        }
    }

    /// Makes the hull vertices `chain` (counter-clockwise) the polygon's, with their
    /// edges cached in the same pass (as [`ConvexPolygon::close_checked`] would cache
    /// them), then checks the area as it does. Errors: `TooManyVertices` beyond `N`
    /// (the first `N` vertices kept, no edges), `DegenerateGeometry`.
    pub(crate) fn set_hull(
        &mut self,
        chain: &[Vector2<f64>],
        tol: Tolerance,
    ) -> Result<(), ZmpError> {
        if chain.len() > N {
            for (slot, v) in self.vertices.iter_mut().zip(chain) {
                *slot = *v;
            }
            self.len = N;
            self.edge_count = 0;
            return Err(ZmpError::TooManyVertices { capacity: N });
        }
        let Some(mut a) = chain.last().copied() else {
            self.clear();
            return Err(ZmpError::DegenerateGeometry);
        };
        // As `cache_edges`: from the closing edge on, every edge into the slot of its
        // end vertex, then the ones without a length dropped.
        let mut twice_area = 0.0;
        let mut inv_sum = 0.0;
        for ((slot, e), &b) in self.vertices.iter_mut().zip(&mut self.edges).zip(chain) {
            *slot = b;
            twice_area += cache_edge(e, &mut inv_sum, a, b);
            a = b;
        }
        self.len = chain.len();
        self.edge_count = chain.len();
        self.drop_empty_edges(inv_sum);
        self.area_checked(twice_area, tol)
    }

    /// Edge vectors and their inverse squared lengths of the vertices as they are
    /// (edges of zero length left out); returns twice the signed area (shoelace, m²)
    /// on the way, summed from the closing edge (last → first) on.
    fn cache_edges(&mut self) -> f64 {
        let Some(v) = self.vertices.get(..self.len) else {
            self.edge_count = 0;
            return 0.0;
        };
        let Some(mut a) = v.last().copied() else {
            self.edge_count = 0;
            return 0.0;
        };
        let mut twice_area = 0.0;
        let mut inv_sum = 0.0;
        for (e, &b) in self.edges.iter_mut().zip(v) {
            twice_area += cache_edge(e, &mut inv_sum, a, b);
            a = b;
        }
        self.edge_count = v.len();
        self.drop_empty_edges(inv_sum);
        twice_area
    }

    /// Drops the cached edges without a length (`inv_len2` not below ∞), keeping the
    /// others in order, unless `inv_sum` (the sum of their `inv_len2`) is below ∞:
    /// then every one is (each is > 0, +∞ or NaN), and the test is one compare per
    /// polygon instead of a conditional slot per edge. (An overflowing sum of finite
    /// ones only takes the loop, which keeps them all.)
    #[inline(always)]
    fn drop_empty_edges(&mut self, inv_sum: f64) {
        if inv_sum < f64::INFINITY {
            return;
        }
        let mut m = 0;
        for i in 0..self.edge_count {
            if let Some(&e) = self.edges.get(i)
                && e.inv_len2 < f64::INFINITY
            {
                if let Some(slot) = self.edges.get_mut(m) {
                    *slot = e;
                }
                m += 1;
            }
        }
        self.edge_count = m;
    }

    /// Vertices, counter-clockwise, metres.
    #[must_use]
    pub fn vertices(&self) -> &[Vector2<f64>] {
        self.vertices.get(..self.len).unwrap_or(&[])
    }

    fn cached_edges(&self) -> &[Edge] {
        self.edges.get(..self.edge_count).unwrap_or(&[])
    }

    /// Edges as `(start, end)` pairs, counter-clockwise, the last closing the polygon.
    pub fn edges(&self) -> impl Iterator<Item = (Vector2<f64>, Vector2<f64>)> + '_ {
        pairs(self.vertices())
    }

    /// Area, m² (shoelace formula; positive for the stored CCW order).
    #[must_use]
    pub fn area(&self) -> f64 {
        0.5 * shoelace2(self.vertices())
    }

    /// Area centroid, m.
    #[must_use]
    pub fn centroid(&self) -> Vector2<f64> {
        let mut c = Vector2::zeros();
        let mut a2 = 0.0;
        for (a, b) in self.edges() {
            let w = a.x * b.y - b.x * a.y;
            a2 += w;
            c += (a + b) * w;
        }
        if a2 == 0.0 { c } else { c / (3.0 * a2) }
    }

    /// Signed distance from `p` to the polygon border, m: positive inside, negative
    /// outside, zero on the border, continuous everywhere. NaN in (or no vertices), NaN
    /// out.
    ///
    /// Inside a convex polygon the nearest border point lies on the supporting line of
    /// the nearest edge, so the distance is the smallest edge-line distance
    /// `(e × d)/|e|` with `d = p − a`, `e = b − a` (all crosses ≥ 0 inside): minimised
    /// squared, `(e × d)²/|e|²`, with the cached `1/|e|²`, one square root at the end.
    /// Outside (some cross < 0) it is the smallest distance to an edge segment,
    /// `|d − e·clamp(d·e/|e|², 0, 1)|`, minimised squared, one square root at the end.
    #[must_use]
    pub fn signed_distance(&self, p: &Vector2<f64>) -> f64 {
        let [d] = self.signed_distances(&[*p]);
        d
    }

    /// [`ConvexPolygon::signed_distance`] of several points (m), in one pass over the
    /// edges (each edge loaded once for all of them): the same values.
    #[must_use]
    #[inline]
    pub fn signed_distances<const M: usize>(&self, points: &[Vector2<f64>; M]) -> [f64; M] {
        // Plain `<` minima (one instruction each): the values are finite for a hull
        // of finite points, and a NaN (a deserialised NaN vertex) is skipped, as
        // `f64::min` would. A non-finite point only makes numbers that are not read.
        let mut min_cross = [f64::INFINITY; M];
        let mut min_line2 = [f64::INFINITY; M];
        for e in self.cached_edges() {
            for ((p, mc), ml) in points.iter().zip(&mut min_cross).zip(&mut min_line2) {
                let d = p - e.start;
                let cross = e.along.x * d.y - e.along.y * d.x;
                let line2 = cross * cross * e.inv_len2;
                *mc = if cross < *mc { cross } else { *mc };
                *ml = if line2 < *ml { line2 } else { *ml };
            }
        }
        let mut out = [f64::NAN; M];
        for (((o, p), mc), ml) in out.iter_mut().zip(points).zip(min_cross).zip(min_line2) {
            if !(p.x.is_finite() && p.y.is_finite()) || self.edge_count == 0 {
                continue;
            }
            *o = if mc >= 0.0 {
                math::sqrt(ml)
            } else {
                -math::sqrt(self.segment_distance2(p))
            };
        }
        out
    }

    /// Squared distance (m²) from `p` to the nearest edge segment.
    fn segment_distance2(&self, p: &Vector2<f64>) -> f64 {
        let mut min_seg2 = f64::INFINITY;
        for e in self.cached_edges() {
            let d = p - e.start;
            let t = d.dot(&e.along) * e.inv_len2;
            let t = if t > 0.0 { t } else { 0.0 };
            let t = if t < 1.0 { t } else { 1.0 };
            let seg2 = (d - e.along * t).norm_squared();
            min_seg2 = if seg2 < min_seg2 { seg2 } else { min_seg2 };
        }
        min_seg2
    }

    /// `true` when `p` is inside or on the border.
    #[must_use]
    pub fn contains(&self, p: &Vector2<f64>) -> bool {
        self.signed_distance(p) >= 0.0
    }

    /// The same polygon moved by a rigid motion of the ground plane.
    #[must_use]
    pub fn transformed(&self, iso: &Isometry2<f64>) -> Self {
        let mut moved = *self;
        for v in moved.vertices.iter_mut().take(moved.len) {
            *v = (iso * Point2::from(*v)).coords;
        }
        let _ = moved.cache_edges();
        moved
    }

    /// Half-planes `n·p ≤ d` (outward unit normal `n`, offset `d`, m) whose intersection
    /// is the polygon; written into `out`, returns how many.
    pub fn half_planes(&self, out: &mut [(Vector2<f64>, f64)]) -> Result<usize, ZmpError> {
        let n = self.len;
        if out.len() < n {
            return Err(ZmpError::BufferTooSmall {
                needed: n,
                got: out.len(),
            });
        }
        for ((a, b), slot) in self.edges().zip(out.iter_mut()) {
            let e = b - a;
            let len = e.norm();
            let normal = if len > 0.0 {
                Vector2::new(e.y, -e.x) / len
            } else {
                Vector2::zeros()
            };
            *slot = (normal, normal.dot(&a));
        }
        Ok(n)
    }
}

/// Caches the edge `a → b` in `e`, adds its `inv_len2` to `*inv_sum` (for
/// [`ConvexPolygon::drop_empty_edges`]); returns its shoelace term `a × b` (m²).
#[inline(always)]
fn cache_edge(e: &mut Edge, inv_sum: &mut f64, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let along = b - a;
    // 1/len2 = ∞ for a length too small to square (subnormal): dropped too. (A sum of
    // squares is +0 or more, or NaN, whose inverse is NaN.)
    let inv_len2 = 1.0 / along.norm_squared();
    *e = Edge {
        start: a,
        along,
        inv_len2,
    };
    *inv_sum += inv_len2;
    a.x * b.y - b.x * a.y
}

/// Twice the signed area of the polygon `v` (m², shoelace; positive counter-clockwise).
fn shoelace2(v: &[Vector2<f64>]) -> f64 {
    pairs(v).map(|(a, b)| a.x * b.y - b.x * a.y).sum()
}
