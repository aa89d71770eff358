//! Bad input never panics: NaN, ∞, missing markers, feet together, time going backwards
//! all give an invalid-input verdict whose reason names the problem.
#![allow(missing_docs)]

use nalgebra::Vector3;
use poise::{
    Assessor, AssessorSettings, Contact, FootSample, FrontEndSettings, Input, MAX_PLATES,
    MarkerFrontEnd, MarkerMap, Preset, Reason, Role, Sample, Subject, VerdictClass,
};
use proptest::prelude::*;

fn walking_sample(t: f64) -> Sample {
    let feet = [
        FootSample::from_cop(Vector3::new(0.3, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(-0.3, -0.1, 0.0), Contact::On),
    ];
    Sample::new(
        t,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::new(1.2, 0.0, 0.0)),
        feet,
    )
}

fn assessor() -> Assessor {
    Assessor::new(AssessorSettings::default(), Subject::default()).unwrap()
}

#[test]
fn named_reasons() {
    let mut a = assessor();
    assert_ne!(
        a.assess(&walking_sample(0.0)).class,
        VerdictClass::InvalidInput
    );
    let mut s = walking_sample(0.01);
    s.com.x = f64::NAN;
    assert_eq!(a.assess(&s).reason, Reason::NotFinite(Input::ComPosition));
    let mut s = walking_sample(0.02);
    s.feet[1].cop.y = f64::INFINITY;
    assert_eq!(a.assess(&s).reason, Reason::NotFinite(Input::RightCop));
    let mut s = walking_sample(0.03);
    s.feet[1].cop = s.feet[0].cop;
    let v = a.assess(&s);
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::InvalidInput, Reason::FeetTogether)
    );
    assert_eq!(
        a.assess(&walking_sample(0.025)).reason,
        Reason::TimeNotIncreasing
    );
    assert_eq!(
        a.assess(&walking_sample(0.03)).reason,
        Reason::TimeNotIncreasing
    );
    let mut s = walking_sample(0.04);
    s.com_velocity = None;
    a.reset();
    assert_eq!(a.assess(&s).reason, Reason::NoVelocity);
    assert_eq!(
        a.assess(&walking_sample(f64::NAN)).reason,
        Reason::NotFinite(Input::Time)
    );
}

#[test]
fn missing_marker_is_named() {
    let labels = [
        "LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE", "RHEE", "RTOE",
    ];
    let map = MarkerMap::resolve(Preset::PlugInGait, labels);
    let mut front = MarkerFrontEnd::new(FrontEndSettings::default(), map, 100.0).unwrap();
    let mut a = assessor();
    let mut frame = [
        [0.1, 0.12, 0.95],
        [0.1, -0.12, 0.95],
        [-0.1, 0.05, 1.0],
        [-0.1, -0.05, 1.0],
        [0.0, 0.1, 0.05],
        [0.2, 0.1, 0.03],
        [0.3, -0.1, 0.05],
        [0.5, -0.1, 0.03],
    ];
    let mut reasons = Vec::new();
    for k in 0..20 {
        frame[4][2] = if k == 10 { f64::NAN } else { 0.05 };
        if let Some(s) = front
            .push(f64::from(k) * 0.01, &frame, &[None; MAX_PLATES])
            .sample
        {
            reasons.push(a.assess(&s).reason);
        }
    }
    while let Some(s) = front.finish() {
        reasons.push(a.assess(&s).reason);
    }
    assert_eq!(reasons.len(), 20);
    assert_eq!(reasons[10], Reason::MissingMarker(Role::LeftHeel));
    assert!(
        reasons
            .iter()
            .filter(|r| matches!(r, Reason::MissingMarker(_)))
            .count()
            == 1
    );
}

fn num() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => -1e300..1e300f64,
    ]
}

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    (num(), num(), num()).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #[test]
    fn random_samples_never_panic(
        t in num(), com in v3(), vel in proptest::option::of(v3()), acc in proptest::option::of(v3()),
        l in v3(), r in v3(), lc in 0usize..5, rc in 0usize..5, cop in proptest::option::of((num(), num())),
    ) {
        let contacts = [Contact::Unknown, Contact::Off, Contact::On, Contact::Heel, Contact::Toe];
        let mut s = Sample::new(t, com, vel, [FootSample::from_cop(l, contacts[lc]), FootSample::from_cop(r, contacts[rc])]);
        s.com_acceleration = acc;
        s.cop = cop.map(|(x, y)| nalgebra::Vector2::new(x, y));
        let mut a = assessor();
        let v = a.assess(&s);
        let bad = !t.is_finite() || !com.iter().all(|x| x.is_finite()) || !l.iter().all(|x| x.is_finite()) || !r.iter().all(|x| x.is_finite());
        if bad {
            prop_assert_eq!(v.class, VerdictClass::InvalidInput);
        }
        if v.class == VerdictClass::InvalidInput {
            prop_assert!(v.reason != Reason::XcomInside);
        }
        // A second sample at the same time is always rejected.
        let v2 = a.assess(&s);
        if t.is_finite() {
            prop_assert_eq!(v2.reason, Reason::TimeNotIncreasing);
        }
    }

    #[test]
    fn random_marker_frames_never_panic(frame in proptest::collection::vec((num(), num(), num()), 8), t in num()) {
        let labels = ["LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE", "RHEE", "RTOE"];
        let map = MarkerMap::resolve(Preset::PlugInGait, labels);
        let mut front = MarkerFrontEnd::new(FrontEndSettings::default(), map, 100.0).unwrap();
        let f: Vec<[f64; 3]> = frame.iter().map(|p| [p.0, p.1, p.2]).collect();
        let mut a = assessor();
        for k in 0..6 {
            let tk = if k == 3 { t } else { f64::from(k) * 0.01 };
            if let Some(s) = front.push(tk, &f, &[None; MAX_PLATES]).sample { let _ = a.assess(&s); }
        }
        while let Some(s) = front.finish() { let _ = a.assess(&s); }
    }
}
