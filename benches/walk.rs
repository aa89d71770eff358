//! `assess` on the synthetic walk of the wheel's 10⁶-sample benchmark
//! (`benches/peers/py/bench.py`): the eq. 5–7 gait generator at 100 Hz, CoM velocity
//! given, contacts unknown (so both feet support and the foot placement estimator is
//! asked whenever the XCoM leaves the BoS, 60.6 % of the samples). The engine's share of
//! that benchmark without the wheel's array handling; callgrind-friendly
//! (`--toggle-collect='*Assessor*assess*'`).
#![allow(missing_docs)]

use core::hint::black_box;
use core::time::Duration;
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use poise::saddle::{ComTrajectory, GaitSettings};
use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject};

/// `n` samples of the walk, 10 ms apart, as the wheel builds them from its arrays.
fn walk(n: usize) -> Vec<Sample> {
    let traj = ComTrajectory::new(GaitSettings::default()).unwrap();
    (0..n)
        .map(|i| {
            let g = traj.sample(i as f64 * 0.01).unwrap();
            let foot = |p: nalgebra::Vector2<f64>| {
                FootSample::from_cop(Vector3::new(p.x, p.y, 0.0), Contact::Unknown)
            };
            Sample::new(
                g.t,
                g.com,
                Some(g.com_velocity),
                [foot(g.left), foot(g.right)],
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let h = GaitSettings::default().leg_length;
    let subject = Subject {
        leg_length_left: h,
        leg_length_right: h,
        ..Subject::default()
    };
    let a = Assessor::new(AssessorSettings::default(), subject).unwrap();
    // 20 s of walking: ~17 strides, long enough that the branch predictor cannot learn
    // the sequence, small enough to stay in L2.
    let samples = walk(2000);
    let mut g = c.benchmark_group("walk");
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
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
