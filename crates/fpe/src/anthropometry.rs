//! Whole-body COG and central inertia of a standing adult from de Leva (1996) Table 4
//! (male) and Winter (2009) fig. 4.1 joint heights (see [`crate::Body`]).

use nalgebra::{Matrix3, Vector3};

/// One segment of de Leva (1996) Table 4, male: mass (% of body mass), COG position (% of
/// segment length from the proximal end), radii of gyration (% of length) about the
/// sagittal (x), transverse (y) and longitudinal (segment) axes, and the length of the
/// 1741 mm reference subject (mm).
struct Segment {
    mass: f64,
    com: f64,
    r_sag: f64,
    r_trans: f64,
    r_long: f64,
    length_mm: f64,
}

const fn seg(
    mass: f64,
    com: f64,
    r_sag: f64,
    r_trans: f64,
    r_long: f64,
    length_mm: f64,
) -> Segment {
    Segment {
        mass,
        com,
        r_sag,
        r_trans,
        r_long,
        length_mm,
    }
}

const HEAD: Segment = seg(6.94, 50.02, 30.3, 31.5, 26.1, 242.9); // vertex → C7
const TRUNK: Segment = seg(43.46, 51.38, 32.8, 30.6, 16.9, 603.3); // C7 → mid-hip
const UPPER_ARM: Segment = seg(2.71, 57.72, 28.5, 26.9, 15.8, 281.7);
const FOREARM: Segment = seg(1.62, 45.74, 27.6, 26.5, 12.1, 268.9);
const HAND: Segment = seg(0.61, 79.00, 62.8, 51.3, 40.1, 86.2);
const THIGH: Segment = seg(14.16, 40.95, 32.9, 32.9, 14.9, 422.2);
const SHANK: Segment = seg(4.33, 44.59, 25.5, 24.9, 10.3, 434.0);
const FOOT: Segment = seg(1.37, 44.15, 25.7, 24.5, 12.4, 258.1); // heel → toe tip
const REFERENCE_STATURE_MM: f64 = 1741.0;

/// x².
fn sq(x: f64) -> f64 {
    x * x
}

/// Accumulates Σ m, Σ m p and Σ (I_i + m p pᵀ-terms) about the origin.
struct Sum {
    m: f64,
    mp: Vector3<f64>,
    i_origin: Matrix3<f64>,
}

impl Sum {
    /// Adds a segment of mass `m` at `p` with central inertia `diag`.
    fn add(&mut self, m: f64, p: Vector3<f64>, diag: Vector3<f64>) {
        self.m += m;
        self.mp += p * m;
        // Parallel-axis theorem: I_O = I_G + m (|p|² E − p pᵀ).
        self.i_origin += Matrix3::from_diagonal(&diag)
            + (Matrix3::identity() * p.norm_squared() - p * p.transpose()) * m;
    }
}

/// Whole-body COG (m, ground frame: x forward, y left, z up, origin between the ankles
/// on the ground) and central inertia (kg m², body frame) of a standing adult.
pub(crate) fn whole_body(mass: f64, height: f64) -> (Vector3<f64>, Matrix3<f64>) {
    let s = height / REFERENCE_STATURE_MM; // metres per reference millimetre
    let ankle = 0.039 * height;
    // The four stacked segments are scaled so that the vertex lands at `height`.
    let stack = SHANK.length_mm + THIGH.length_mm + TRUNK.length_mm + HEAD.length_mm;
    let k = (height - ankle) / stack;
    let mut sum = Sum {
        m: 0.0,
        mp: Vector3::zeros(),
        i_origin: Matrix3::zeros(),
    };
    let vertical = |sum: &mut Sum, seg: &Segment, top: f64, y: f64, len: f64| {
        let m = mass * seg.mass / 100.0;
        let p = Vector3::new(0.0, y, top - len * seg.com / 100.0);
        let r = |pct: f64| len * pct / 100.0;
        sum.add(
            m,
            p,
            Vector3::new(
                m * sq(r(seg.r_sag)),
                m * sq(r(seg.r_trans)),
                m * sq(r(seg.r_long)),
            ),
        );
    };
    let knee = ankle + k * SHANK.length_mm;
    let hip = knee + k * THIGH.length_mm;
    let c7 = hip + k * TRUNK.length_mm;
    let hip_y = 0.05 * height; // hip joint centres ≈ 0.1 H apart
    for y in [hip_y, -hip_y] {
        vertical(&mut sum, &SHANK, knee, y, k * SHANK.length_mm);
        vertical(&mut sum, &THIGH, hip, y, k * THIGH.length_mm);
    }
    vertical(&mut sum, &TRUNK, c7, 0.0, k * TRUNK.length_mm);
    // de Leva measures the head COG from the vertex (the top end).
    let head_len = k * HEAD.length_mm;
    vertical(&mut sum, &HEAD, c7 + head_len, 0.0, head_len);
    let shoulder = 0.818 * height;
    let shoulder_y = 0.259 * height / 2.0;
    for y in [shoulder_y, -shoulder_y] {
        let ua = s * UPPER_ARM.length_mm;
        let fa = s * FOREARM.length_mm;
        vertical(&mut sum, &UPPER_ARM, shoulder, y, ua);
        vertical(&mut sum, &FOREARM, shoulder - ua, y, fa);
        vertical(&mut sum, &HAND, shoulder - ua - fa, y, s * HAND.length_mm);
        // Feet: horizontal along x, heel 25 % of the foot length behind the ankle.
        let fl = s * FOOT.length_mm;
        let m = mass * FOOT.mass / 100.0;
        let x = fl * (FOOT.com / 100.0 - 0.25);
        let r = |pct: f64| fl * pct / 100.0;
        let yf = y * hip_y / shoulder_y;
        sum.add(
            m,
            Vector3::new(x, yf, ankle / 2.0),
            Vector3::new(
                m * sq(r(FOOT.r_long)),
                m * sq(r(FOOT.r_trans)),
                m * sq(r(FOOT.r_sag)),
            ),
        );
    }
    let com = sum.mp / sum.m;
    let central =
        sum.i_origin - (Matrix3::identity() * com.norm_squared() - com * com.transpose()) * sum.m;
    (com, (central + central.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masses_sum_to_the_whole_body() {
        // de Leva's male fractions sum to 100 %: 6.94 + 43.46 + 2·(2.71 + 1.62 + 0.61
        // + 14.16 + 4.33 + 1.37) = 100.00.
        let total = HEAD.mass
            + TRUNK.mass
            + 2.0
                * (UPPER_ARM.mass + FOREARM.mass + HAND.mass + THIGH.mass + SHANK.mass + FOOT.mass);
        assert!((total - 100.0).abs() < 1e-9);
    }

    #[test]
    fn inertia_scales_as_mass_times_height_squared() {
        // Doubling the mass doubles I; scaling the height by 2 scales I by 4.
        let (c1, i1) = whole_body(70.0, 1.7);
        let (c2, i2) = whole_body(140.0, 3.4);
        assert!((c2.z - 2.0 * c1.z).abs() < 1e-12);
        assert!((i2 - i1 * 8.0).norm() < 1e-9 * i1.norm());
    }
}
