//! The drawn borders are the ones the core measures to: outline points lie on the BoS
//! border by poise-saddle's own margin function; the rebuilt frame and polygon give the
//! verdict's own margins back.

use nalgebra::{Vector2, Vector3};
use poise::saddle::{BaseOfSupport, SaddleFrame};
use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject};
use proptest::prelude::*;

use super::*;

fn outline_of(
    left: Vector2<f64>,
    right: Vector2<f64>,
    hl: f64,
    hr: f64,
    dh: f64,
) -> Option<(SaddleFrame, BaseOfSupport, Vec<Vector2<f64>>)> {
    let frame = SaddleFrame::new(left, right, hl, hr, 1e-3).ok()?;
    let bos = BaseOfSupport::new(&frame, dh);
    let mut pts = Vec::new();
    bos_outline(&frame, &bos, &mut pts);
    Some((frame, bos, pts))
}

proptest! {
    #[test]
    fn outline_points_lie_on_the_border(
        lx in -1.0..1.0f64, ly in -1.0..1.0f64,
        rx in -1.0..1.0f64, ry in -1.0..1.0f64,
        hl in 0.6..1.1f64, hr in 0.6..1.1f64,
        dh in 0.02..0.25f64,
    ) {
        let (l, r) = (Vector2::new(lx, ly), Vector2::new(rx, ry));
        prop_assume!((l - r).norm() > 0.01);
        let Some((frame, bos, pts)) = outline_of(l, r, hl, hr, dh) else {
            return Ok(());
        };
        prop_assert!(pts.len() > 2 * (ARC_POINTS + 1));
        prop_assert_eq!(pts.first(), pts.last());
        for p in &pts {
            let m = bos.margin(&frame, frame.to_saddle(*p));
            prop_assert!(m.distance.abs() < 1e-9, "{:?}: signed distance {}", p, m.distance);
        }
    }
}

#[test]
fn outline_of_feet_side_by_side_by_hand() {
    // Feet at y = ±0.1, equal legs: s0 = origin, r_L = r_R = 0.1 = d_h, so the BoS is the
    // disc of radius 0.1 (|x| ≤ d_h adds nothing): every point 0.1 m from the origin.
    let (_, _, pts) = outline_of(
        Vector2::new(0.0, 0.1),
        Vector2::new(0.0, -0.1),
        0.9,
        0.9,
        0.1,
    )
    .expect("frame");
    for p in &pts {
        assert!((p.norm() - 0.1).abs() < 1e-12, "{p:?}");
    }
    // Feet 0.6 m apart: r = 0.3 > d_h = 0.1, so |x| ≤ 0.1 cuts the disc; the rim meets
    // x = ±0.1 at |y| = sqrt(0.3² − 0.1²) = 0.28284; the arc peaks at (0, ±0.3).
    let (_, _, pts) = outline_of(
        Vector2::new(0.0, 0.3),
        Vector2::new(0.0, -0.3),
        0.9,
        0.9,
        0.1,
    )
    .expect("frame");
    let max_x = pts.iter().map(|p| p.x.abs()).fold(0.0, f64::max);
    let max_y = pts.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
    assert!((max_x - 0.1).abs() < 1e-12, "{max_x}");
    assert!((max_y - 0.3).abs() < 1e-12, "{max_y}");
    assert!(
        pts.iter()
            .any(|p| (p.x - 0.1).abs() < 1e-12 && (p.y - 0.08f64.sqrt()).abs() < 1e-12)
    );
}

fn walking_sample(i: u64) -> Sample {
    let b = crate::synth::body_state(i, 100.0, crate::synth::Scenario::Overground);
    let v = |p: Option<crate::schema::Vec3>| {
        let p = p.expect("synthetic");
        Vector3::new(p.x, p.y, p.z)
    };
    let foot = |f: &crate::schema::FootState| {
        FootSample::from_cop(v(f.cop), if f.contact { Contact::On } else { Contact::Off })
    };
    let mut s = Sample::new(
        b.timestamp.seconds(),
        v(b.com),
        Some(v(b.com_velocity)),
        [foot(&b.left), foot(&b.right)],
    );
    // A measured CoP between the feet, so the core reports a CoP margin to its polygon.
    s.cop = Some((s.feet[0].cop.xy() + s.feet[1].cop.xy()) / 2.0 + Vector2::new(0.05, 0.0));
    s
}

#[test]
fn rebuilt_frame_and_polygon_give_the_verdicts_own_margins() {
    let subject = Subject::default();
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    let mut checked = (0, 0);
    for i in 0..200 {
        let s = walking_sample(i);
        let v = a.assess(&s);
        if let Some(frame) = saddle_frame(&v, &s) {
            let bos = BaseOfSupport::new(&frame, subject.heel_to_cop);
            let xcom = Vector2::new(v.xcom[0], v.xcom[1]);
            let com = s.com.xy();
            let mx = bos.margin(&frame, frame.to_saddle(xcom)).distance;
            let mc = bos.margin(&frame, frame.to_saddle(com)).distance;
            assert!(
                (mx - v.xcom_margin).abs() < 1e-9,
                "sample {i}: {mx} vs {}",
                v.xcom_margin
            );
            assert!(
                (mc - v.com_margin).abs() < 1e-9,
                "sample {i}: {mc} vs {}",
                v.com_margin
            );
            checked.0 += 1;
        }
        if v.cop_margin.is_finite() {
            let poly = support_polygon(&s, &subject).expect("polygon");
            let cop = Vector2::new(v.cop[0], v.cop[1]);
            let d = poly.signed_distance(&cop);
            assert!(
                (d - v.cop_margin).abs() < 1e-9,
                "sample {i}: {d} vs {}",
                v.cop_margin
            );
            checked.1 += 1;
        }
    }
    assert!(checked.0 > 150 && checked.1 > 150, "checked {checked:?}");
}
