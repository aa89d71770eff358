//! Convex polygons of fixed capacity: convex hull without allocation, signed distance
//! to the border (positive inside).

use heapless::Vec as HVec;
use nalgebra::{Isometry2, Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::ZmpError;
use crate::math;

/// A convex polygon with at most `N` vertices, stored counter-clockwise (seen from +z),
/// no three consecutive vertices collinear. Coordinates in metres, ground plane (TS x, y).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConvexPolygon<const N: usize> {
    vertices: HVec<Vector2<f64>, N>,
}

/// 2-D cross product `(b - a) × (c - a)`: positive when `a → b → c` turns left.
#[inline]
pub(crate) fn orient(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

impl<const N: usize> ConvexPolygon<N> {
    /// Convex hull of `points` (gift wrapping, O(n·h), no allocation).
    ///
    /// Collinear and duplicate points are dropped. Errors: `NonFinite` for NaN/∞,
    /// `DegenerateGeometry` when the points span no area, `TooManyVertices` when the
    /// hull has more than `N` vertices.
    pub fn hull(points: &[Vector2<f64>]) -> Result<Self, ZmpError> {
        if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(ZmpError::NonFinite { what: "points" });
        }
        let Some(first) = points.first() else {
            return Err(ZmpError::DegenerateGeometry);
        };
        // Scale-aware tolerance for "collinear" and "same point".
        let (mut lo, mut hi) = (*first, *first);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let extent = (hi - lo).norm();
        if extent <= 0.0 {
            return Err(ZmpError::DegenerateGeometry);
        }
        let eps_area = extent * extent * 1e-12;
        let eps_len2 = extent * extent * 1e-24;
        // Start at the lowest-x (then lowest-y) point: certainly a hull vertex.
        let mut start = *first;
        for p in points {
            if p.x < start.x || (p.x == start.x && p.y < start.y) {
                start = *p;
            }
        }
        let mut vertices = HVec::new();
        let mut current = start;
        for _ in 0..=points.len() {
            vertices
                .push(current)
                .map_err(|_| ZmpError::TooManyVertices { capacity: N })?;
            let mut next: Option<Vector2<f64>> = None;
            for p in points {
                if (p - current).norm_squared() <= eps_len2 {
                    continue;
                }
                match next {
                    None => next = Some(*p),
                    Some(n) => {
                        let turn = orient(&current, &n, p);
                        let farther = (p - current).norm_squared() > (n - current).norm_squared();
                        if turn < -eps_area || (math::abs(turn) <= eps_area && farther) {
                            next = Some(*p);
                        }
                    }
                }
            }
            let Some(n) = next else {
                return Err(ZmpError::DegenerateGeometry);
            };
            if (n - start).norm_squared() <= eps_len2 {
                let poly = Self { vertices };
                return if poly.vertices.len() >= 3 && poly.area() > eps_area {
                    Ok(poly)
                } else {
                    Err(ZmpError::DegenerateGeometry)
                };
            }
            current = n;
        }
        // Gift wrapping must close within n steps; not closing means numerical trouble.
        Err(ZmpError::DegenerateGeometry)
    }

    /// Vertices, counter-clockwise, metres.
    #[must_use]
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices
    }

    /// Edges as `(start, end)` pairs, counter-clockwise, the last closing the polygon.
    pub fn edges(&self) -> impl Iterator<Item = (Vector2<f64>, Vector2<f64>)> + '_ {
        let v = &self.vertices;
        v.iter()
            .zip(v.iter().skip(1).chain(v.iter().take(1)))
            .map(|(a, b)| (*a, *b))
    }

    /// Area, m² (shoelace formula; positive for the stored CCW order).
    #[must_use]
    pub fn area(&self) -> f64 {
        0.5 * self
            .edges()
            .map(|(a, b)| a.x * b.y - b.x * a.y)
            .sum::<f64>()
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
    /// outside, zero on the border, continuous everywhere. NaN in, NaN out.
    ///
    /// Inside a convex polygon the nearest border point lies on the supporting line of
    /// the nearest edge, so the distance is the smallest edge-line distance; outside it
    /// is the smallest distance to an edge segment.
    #[must_use]
    pub fn signed_distance(&self, p: &Vector2<f64>) -> f64 {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return f64::NAN;
        }
        let mut min_line = f64::INFINITY;
        let mut min_seg = f64::INFINITY;
        for (a, b) in self.edges() {
            let e = b - a;
            let len2 = e.norm_squared();
            if len2 <= 0.0 {
                continue;
            }
            let len = math::sqrt(len2);
            let d = p - a;
            let line = (e.x * d.y - e.y * d.x) / len;
            min_line = min_line.min(line);
            let t = (d.dot(&e) / len2).clamp(0.0, 1.0);
            min_seg = min_seg.min((d - e * t).norm());
        }
        if min_line >= 0.0 { min_line } else { -min_seg }
    }

    /// `true` when `p` is inside or on the border.
    #[must_use]
    pub fn contains(&self, p: &Vector2<f64>) -> bool {
        self.signed_distance(p) >= 0.0
    }

    /// The same polygon moved by a rigid motion of the ground plane.
    #[must_use]
    pub fn transformed(&self, iso: &Isometry2<f64>) -> Self {
        let mut vertices = HVec::new();
        for v in &self.vertices {
            // Same count as before: cannot exceed N.
            let _ = vertices.push((iso * Point2::from(*v)).coords);
        }
        Self { vertices }
    }

    /// Half-planes `n·p ≤ d` (outward unit normal `n`, offset `d`, m) whose intersection
    /// is the polygon; written into `out`, returns how many.
    pub fn half_planes(&self, out: &mut [(Vector2<f64>, f64)]) -> Result<usize, ZmpError> {
        let n = self.vertices.len();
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
