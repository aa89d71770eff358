//! `assess` per sample (with the front end's events and filters) and a whole 12 s
//! treadmill trial from decoded markers.
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use core::hint::black_box;
use core::time::Duration;
use criterion::{Criterion, criterion_group, criterion_main};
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
