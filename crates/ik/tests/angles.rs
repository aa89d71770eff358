//! Segment angles (eq. 8.5–8.9) and Algorithm 1 against known rotations.
#![allow(missing_docs)]

use core::f64::consts::{FRAC_PI_2, PI};
use nalgebra::{Matrix3, Vector3};
use poise_ik::angles::{skew, zyx_rate_matrix};
use poise_ik::*;
use proptest::prelude::*;

fn close(a: &Matrix3<f64>, b: &Matrix3<f64>, tol: f64) {
    assert!((a - b).amax() <= tol, "{a} vs {b}");
}

#[test]
fn x_onto_y_is_a_quarter_turn_about_z() {
    // By hand: v = x × y = z, s = 1, c = 0 → R = I + [z]ₓ + [z]ₓ² = Rz(90°).
    let r = rotation_between(&Vector3::x(), &Vector3::y()).unwrap();
    close(
        &r,
        &Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        1e-15,
    );
}

#[test]
fn thigh_to_shank_at_knee_flexion() {
    // A thigh pointing down and a shank rotated backward by 60° about y: the rotation
    // between them is Ry(60°) (lengths do not matter).
    let a = Vector3::new(0.0, 0.0, -0.4);
    let t = 60f64.to_radians();
    let b = Vector3::new(-t.sin(), 0.0, -t.cos()) * 0.37;
    let r = rotation_between(&a, &b).unwrap();
    close(&r, &Axis::Y.rotation(t), 1e-14);
}

#[test]
fn parallel_antiparallel_and_degenerate() {
    close(
        &rotation_between(&Vector3::z(), &(Vector3::z() * 3.0)).unwrap(),
        &Matrix3::identity(),
        1e-15,
    );
    let r = rotation_between(&Vector3::z(), &-Vector3::z()).unwrap();
    assert!((r * Vector3::z() + Vector3::z()).amax() < 1e-15);
    assert!((r.determinant() - 1.0).abs() < 1e-14);
    assert_eq!(
        rotation_between(&Vector3::zeros(), &Vector3::z()),
        Err(IkError::InvalidInput("segment vector"))
    );
    assert!(rotation_between(&Vector3::new(f64::NAN, 0.0, 1.0), &Vector3::z()).is_err());
}

#[test]
fn skew_is_the_cross_product() {
    let (a, b) = (Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, 0.7, -1.1));
    assert!((skew(&a) * b - a.cross(&b)).amax() < 1e-15);
}

#[test]
fn algorithm1_known_rotations() {
    // Rz(0.4) Ry(−0.3) Rx(0.2) has R31 = sin 0.3, so ψ1 = −asin R31 = −0.3.
    let z = zyx_from_rotation(&rotation_zyx(0.4, -0.3, 0.2));
    assert!(
        (z.yaw - 0.4).abs() < 1e-14
            && (z.pitch + 0.3).abs() < 1e-14
            && (z.roll - 0.2).abs() < 1e-14
    );
    // The second branch (π − ψ1) describes the same rotation.
    let b = zyx_branches(&rotation_zyx(0.4, -0.3, 0.2));
    assert!(
        (b.other.pitch - (PI + 0.3 - 2.0 * PI)).abs() < 1e-14
            || (b.other.pitch - (PI + 0.3)).abs() < 1e-14
    );
    close(&b.other.to_rotation(), &rotation_zyx(0.4, -0.3, 0.2), 1e-14);
}

#[test]
fn algorithm1_at_plus_and_minus_90_pitch() {
    // Pitch +90°: R31 = −1, R12 = sin(roll − yaw), R13 = cos(roll − yaw); Algorithm 1
    // sets yaw 0 and roll = atan2(R12, R13) = roll − yaw.
    let r = rotation_zyx(0.3, FRAC_PI_2, 0.5);
    let z = zyx_branches(&r);
    assert!(z.gimbal_lock);
    assert!(z.principal.yaw == 0.0 && (z.principal.pitch - FRAC_PI_2).abs() < 1e-15);
    assert!((z.principal.roll - 0.2).abs() < 1e-12);
    close(&z.principal.to_rotation(), &r, 1e-12);
    // Pitch −90°: R31 = +1, roll = atan2(−R12, −R13) = roll + yaw.
    let r = rotation_zyx(0.3, -FRAC_PI_2, 0.5);
    let z = zyx_branches(&r);
    assert!(z.gimbal_lock && (z.principal.pitch + FRAC_PI_2).abs() < 1e-15);
    assert!((z.principal.roll - 0.8).abs() < 1e-12);
    close(&z.principal.to_rotation(), &r, 1e-12);
}

#[test]
fn printed_componentwise_min_would_mix_branches() {
    // R = Rx(0.3): φ1 = 0.3, φ2 = 0.3 − π; min gives 0.3 − π with ψ = ψ1 = 0, which is
    // Rx(0.3 − π) ≠ Rx(0.3). poise returns the principal branch whole.
    let r = Axis::X.rotation(0.3);
    let b = zyx_branches(&r);
    let mixed = rotation_zyx(
        b.principal.yaw.min(b.other.yaw),
        b.principal.pitch.min(b.other.pitch),
        b.principal.roll.min(b.other.roll),
    );
    assert!((mixed - r).amax() > 0.5);
    close(&b.principal.to_rotation(), &r, 1e-15);
}

#[test]
fn rate_matrix_inverts_the_euler_map() {
    // ω = ψ̇ ẑ + θ̇ Rz ŷ + φ̇ Rz Ry x̂, by hand for rates (0.1, −0.2, 0.3).
    let a = Zyx {
        yaw: 0.7,
        pitch: -0.4,
        roll: 1.1,
    };
    let rates = Vector3::new(0.1, -0.2, 0.3);
    let rz = Axis::Z.rotation(a.yaw);
    let w = rates.x * Vector3::z()
        + rates.y * (rz * Vector3::y())
        + rates.z * (rz * Axis::Y.rotation(a.pitch) * Vector3::x());
    assert!((zyx_rate_matrix(&a, 1e-9) * w - rates).amax() < 1e-14);
}

proptest! {
    #[test]
    fn algorithm1_roundtrip(y in -3.1f64..3.1, p in -1.5f64..1.5, r in -3.1f64..3.1) {
        let m = rotation_zyx(y, p, r);
        let z = zyx_from_rotation(&m);
        prop_assert!((z.to_rotation() - m).amax() < 1e-12);
        prop_assert!((z.pitch - p).abs() < 1e-12);
    }

    #[test]
    fn rotation_between_maps_a_onto_b(a in prop::array::uniform3(-1.0f64..1.0), b in prop::array::uniform3(-1.0f64..1.0)) {
        let (a, b) = (Vector3::from(a), Vector3::from(b));
        prop_assume!(a.norm() > 1e-3 && b.norm() > 1e-3);
        let r = rotation_between(&a, &b).unwrap();
        prop_assert!((r * a.normalize() - b.normalize()).amax() < 1e-9);
        prop_assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-9);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-9);
    }
}
