//! The host twin: the firmware's tick (the same `poise_firmware::Controller::tick` the
//! Cortex-M4F runs) replays a real recording at 1 kHz, and every verdict must equal the
//! Assessor's on the same sample, bit for bit; the output record must carry it.

#![allow(clippy::std_instead_of_alloc, clippy::std_instead_of_core)]

mod support;

use std::collections::BTreeMap;

use poise::{Reason, VerdictClass};
use poise_firmware::record::{Field, class_code, decode, encode, reason_code};
use poise_firmware::tick::{PREVIEW_DECIMATION, PreviewStatus, TickInput};

/// Bitwise equality of two verdicts (NaN fields included): `Debug` of f64 round-trips.
fn same<T: core::fmt::Debug>(a: &T, b: &T) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

#[test]
fn tick_matches_the_assessor_sample_for_sample_at_1khz() {
    let Some(r) = support::replay() else { return };
    let (mut controller, mut reference) = support::pair(&r);
    assert!(r.samples.len() > 9 * r.native, "interpolated to 1 kHz");
    let mut classes: BTreeMap<String, usize> = BTreeMap::new();
    let mut stepped = 0;
    for (k, sample) in r.samples.iter().enumerate() {
        let input = TickInput {
            sample: *sample,
            zmp_ahead: support::zmp_ahead(&r.samples, k),
        };
        let out = controller.tick(&input);
        let want = reference.assess(sample);
        assert!(
            same(&out.verdict, &want),
            "tick {k} (t = {} s): {:?} != {:?}",
            sample.t,
            out.verdict,
            want
        );
        // The record carries the class, the reason and the margins (as f32).
        let d = decode(&encode(&out));
        assert_eq!(d.tick, k as u32);
        assert_eq!(d.class, class_code(want.class));
        assert_eq!(d.reason, reason_code(want.reason));
        let xm = d.get(Field::XcomMargin);
        assert!(
            xm.to_bits() == (want.xcom_margin as f32).to_bits(),
            "record margin"
        );
        // One preview step every PREVIEW_DECIMATION ticks, on finite references.
        if (k as u32).is_multiple_of(PREVIEW_DECIMATION) {
            assert_eq!(out.preview_status, PreviewStatus::Stepped, "tick {k}");
            stepped += 1;
        } else {
            assert_eq!(out.preview_status, PreviewStatus::Held);
        }
        let p = out.preview.expect("preview output after the first tick");
        assert!(p.com.x.is_finite() && p.jerk.y.is_finite());
        *classes.entry(format!("{:?}", want.class)).or_default() += 1;
    }
    println!(
        "host twin: {} samples at 1 kHz from {} ({} samples at 100 Hz), {stepped} preview steps; verdicts identical",
        r.samples.len(),
        support::RECORDING,
        r.native
    );
    for (c, n) in &classes {
        println!("  {c:>14}: {n}");
    }
    assert!(
        classes.get("StepRequired").copied().unwrap_or(0) > 0,
        "walking has single support"
    );
}

#[test]
fn non_finite_inputs_give_invalid_verdicts_not_panics() {
    let Some(r) = support::replay() else { return };
    let (mut controller, _) = support::pair(&r);
    let base = r.samples[r.samples.len() / 2];
    let mut t = base.t;
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308] {
        let mut cases = Vec::new();
        let mut s = base;
        s.com.x = bad;
        cases.push(s);
        let mut s = base;
        s.com_velocity = Some(nalgebra::Vector3::new(0.0, bad, 0.0));
        cases.push(s);
        let mut s = base;
        s.feet[0].cop.y = bad;
        cases.push(s);
        let mut s = base;
        s.feet[1].heel = Some(nalgebra::Vector3::new(bad, 0.0, 0.0));
        cases.push(s);
        for mut s in cases {
            t += 0.001;
            s.t = t;
            let out = controller.tick(&TickInput {
                sample: s,
                zmp_ahead: nalgebra::Vector2::new(bad, 0.0),
            });
            if !bad.is_finite() {
                assert_eq!(
                    out.verdict.class,
                    VerdictClass::InvalidInput,
                    "{bad}: {:?}",
                    out.verdict.reason
                );
                assert!(matches!(
                    out.verdict.reason,
                    Reason::NotFinite(_) | Reason::OutOfRange(_)
                ));
            }
            if !bad.is_finite() && out.preview_status != PreviewStatus::Held {
                assert!(matches!(out.preview_status, PreviewStatus::Refused(_)));
            }
        }
    }
    // A NaN time, then the stream goes on.
    let mut s = base;
    s.t = f64::NAN;
    assert_eq!(
        controller
            .tick(&TickInput {
                sample: s,
                zmp_ahead: base.com.xy()
            })
            .verdict
            .class,
        VerdictClass::InvalidInput
    );
    let mut s = base;
    s.t = t + 0.001;
    let v = controller
        .tick(&TickInput {
            sample: s,
            zmp_ahead: base.com.xy(),
        })
        .verdict;
    assert_ne!(v.class, VerdictClass::InvalidInput, "{:?}", v.reason);
}
