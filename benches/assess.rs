//! `assess` per sample (with the front end's events and filters) and a whole 12 s
//! treadmill trial from decoded markers.
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use core::hint::black_box;
use core::time::Duration;
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use poise::zmp::ConvexPolygon;
use poise::{
    Assessor, AssessorSettings, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Sample,
    Subject,
};

fn setup(t: &common::Trial) -> (MarkerFrontEnd, Assessor) {
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let (subject, _) = Subject::from_record(&t.subject);
    (
        MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).unwrap(),
        Assessor::new(AssessorSettings::default(), subject).unwrap(),
    )
}

fn bench(c: &mut Criterion) {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let t = common::load(&d.join("gaitalytics/treadmill_events.c3d"));
    let (mut front, a) = setup(&t);
    let mut samples: Vec<Sample> = Vec::new();
    for (k, f) in t.frames.iter().enumerate() {
        samples.extend(front.push(t.times[k], f, &t.plates[k]).sample);
    }
    while let Some(s) = front.finish() {
        samples.push(s);
    }
    report_cpu_time(&samples, a, &t);
    let mut g = c.benchmark_group("facade");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("assess_per_sample", |b| {
        let mut i = 0usize;
        let mut a = a;
        b.iter(|| {
            i = (i + 1) % samples.len();
            if i == 0 {
                a.reset();
            }
            black_box(a.assess(black_box(&samples[i])))
        })
    });
    g.bench_function("saddle_evaluate_only", |b| {
        let space =
            poise::saddle::SaddleSpace::new(poise::saddle::SaddleSettings::default()).unwrap();
        let s = samples[samples.len() / 2];
        let input = poise::saddle::SaddleInput {
            left: s.feet[0].cop.xy(),
            right: s.feet[1].cop.xy(),
            h_left: 0.98,
            h_right: 0.98,
            com: s.com,
            com_velocity: s.com_velocity.unwrap_or_default(),
            mass: 55.0,
        };
        b.iter(|| black_box(space.evaluate(black_box(&input))))
    });
    g.bench_function("assess_per_sample_capture_point_only", |b| {
        let mut i = 0usize;
        let subject = *a.subject();
        let settings = AssessorSettings {
            use_fpe: false,
            ..AssessorSettings::default()
        };
        let mut a = Assessor::new(settings, subject).unwrap();
        b.iter(|| {
            i = (i + 1) % samples.len();
            if i == 0 {
                a.reset();
            }
            black_box(a.assess(black_box(&samples[i])))
        })
    });
    g.bench_function("front_end_plus_assess_per_frame", |b| {
        let (mut front, mut a) = setup(&t);
        let mut k = 0usize;
        let mut t0 = 0.0;
        b.iter(|| {
            k = (k + 1) % t.frames.len();
            if k == 0 {
                t0 += 100.0;
                a.reset();
            }
            if let Some(s) = front
                .push(t0 + t.times[k], &t.frames[k], &t.plates[k])
                .sample
            {
                black_box(a.assess(&s));
            }
        })
    });
    g.bench_function("treadmill_trial_1206_frames", |b| {
        b.iter(|| {
            let (mut front, mut a) = setup(&t);
            let mut n = 0usize;
            for (k, f) in t.frames.iter().enumerate() {
                if let Some(s) = front.push(t.times[k], f, &t.plates[k]).sample {
                    n += usize::from(a.assess(&s).xcom_margin > 0.0);
                }
            }
            while let Some(s) = front.finish() {
                n += usize::from(a.assess(&s).xcom_margin > 0.0);
            }
            black_box(n)
        })
    });
    g.finish();
    polygon_benches(c, &samples, a.subject());
}

/// The support-polygon points of each sample as the assessor forms them (heel ± 0.3·foot
/// width across the foot axis, MT1, MT5, toe; loaded feet, both when none is known).
fn support_points(samples: &[Sample], subject: &Subject) -> Vec<Vec<Vector2<f64>>> {
    samples
        .iter()
        .map(|s| {
            let any_known = s.feet.iter().any(|f| f.contact.loaded().is_some());
            let mut pts = Vec::new();
            for f in &s.feet {
                if !f.contact.loaded().unwrap_or(!any_known) {
                    continue;
                }
                let (Some(h), Some(m1), Some(m5), Some(t)) = (f.heel, f.mt1, f.mt5, f.toe) else {
                    continue;
                };
                let (h, t) = (h.xy(), t.xy());
                let axis = if (t - h).norm() > 1e-3 {
                    (t - h).normalize()
                } else {
                    Vector2::x()
                };
                let lat = Vector2::new(-axis.y, axis.x) * (0.3 * subject.foot_width);
                pts.extend([h + lat, h - lat, m1.xy(), m5.xy(), t]);
            }
            pts
        })
        .filter(|p| p.len() >= 3)
        .collect()
}

/// The support polygon alone: hull returned by value, hull rebuilt in place, and the three
/// signed distances the verdict needs (one at a time, and in one pass over the edges as
/// the assessor asks them), cycling through the treadmill trial's samples.
fn polygon_benches(c: &mut Criterion, samples: &[Sample], subject: &Subject) {
    let pts = support_points(samples, subject);
    let mut g = c.benchmark_group("polygon");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("hull_per_sample", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % pts.len();
            black_box(ConvexPolygon::<12>::hull(black_box(&pts[i])).map(|p| p.vertices().len()))
        })
    });
    g.bench_function("update_hull_in_place_per_sample", |b| {
        let mut i = 0usize;
        let mut t = ConvexPolygon::<12>::default();
        b.iter(|| {
            i = (i + 1) % pts.len();
            black_box(
                t.update_hull(black_box(&pts[i]))
                    .map(|()| t.vertices().len()),
            )
        })
    });
    let polys: Vec<_> = pts
        .iter()
        .filter_map(|p| ConvexPolygon::<12>::hull(p).ok())
        .collect();
    g.bench_function("three_signed_distances", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % polys.len();
            let (p, s) = (&polys[i], &samples[i]);
            let c = s.com.xy();
            black_box(
                p.signed_distance(&c)
                    + p.signed_distance(&(c + Vector2::new(0.2, 0.0)))
                    + p.signed_distance(&s.feet[0].cop.xy()),
            )
        })
    });
    g.bench_function("three_signed_distances_one_pass", |b| {
        let mut i = 0usize;
        b.iter(|| {
            i = (i + 1) % polys.len();
            let (p, s) = (&polys[i], &samples[i]);
            let c = s.com.xy();
            let [a, b, f] =
                p.signed_distances(&[c, c + Vector2::new(0.2, 0.0), s.feet[0].cop.xy()]);
            black_box(a + b + f)
        })
    });
    g.finish();
}

/// On-CPU time of this thread (ns), from /proc/thread-self/schedstat: unlike wall time
/// it does not grow when other processes share the cores.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Prints the on-CPU time per sample of `assess` and per frame of front end + assess
/// over many passes of the trial (the machine is shared; wall-clock medians above
/// include waiting for a core).
fn report_cpu_time(samples: &[Sample], a: Assessor, t: &common::Trial) {
    let passes = 200u64;
    let (Some(c0), mut a) = (thread_cpu_ns(), a) else {
        return;
    };
    let mut n = 0u64;
    for _ in 0..passes {
        a.reset();
        for s in samples {
            black_box(a.assess(black_box(s)));
            n += 1;
        }
    }
    let Some(c1) = thread_cpu_ns() else { return };
    let mut frames = 0u64;
    for _ in 0..passes / 4 {
        let (mut front, mut a) = setup(t);
        for (k, f) in t.frames.iter().enumerate() {
            if let Some(s) = front.push(t.times[k], f, &t.plates[k]).sample {
                black_box(a.assess(&s));
            }
            frames += 1;
        }
    }
    let Some(c2) = thread_cpu_ns() else { return };
    let settings = AssessorSettings {
        use_fpe: false,
        ..AssessorSettings::default()
    };
    let mut b = Assessor::new(settings, *a.subject()).unwrap();
    for _ in 0..passes {
        b.reset();
        for s in samples {
            black_box(b.assess(black_box(s)));
        }
    }
    let Some(c3) = thread_cpu_ns() else { return };
    let space = poise::saddle::SaddleSpace::new(poise::saddle::SaddleSettings::default()).unwrap();
    for _ in 0..passes {
        for s in samples {
            let input = poise::saddle::SaddleInput {
                left: s.feet[0].cop.xy(),
                right: s.feet[1].cop.xy(),
                h_left: 0.98,
                h_right: 0.98,
                com: s.com,
                com_velocity: s.com_velocity.unwrap_or_default(),
                mass: 55.0,
            };
            let _ = black_box(space.evaluate(black_box(&input)));
        }
    }
    let Some(c4) = thread_cpu_ns() else { return };
    println!(
        "on-CPU time: assess without FPE {:.0} ns/sample; poise-saddle SaddleSpace::evaluate alone {:.0} ns/sample",
        (c3 - c2) as f64 / n as f64,
        (c4 - c3) as f64 / n as f64
    );
    println!(
        "on-CPU time: assess {:.0} ns/sample ({n} samples); front end + assess {:.0} ns/frame; whole treadmill trial {:.2} ms",
        (c1 - c0) as f64 / n as f64,
        (c2 - c1) as f64 / frames as f64,
        (c2 - c1) as f64 / frames as f64 * t.frames.len() as f64 / 1e6
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
