//! Walking workloads for the SFPE benches and the `sfpe_walk` example: a synthetic walk
//! (poise-saddle's eq. 5–7 CoM trajectory, 10 ms apart, the pivot on the foot nearest
//! the XCoM as the Assessor picks it when it knows no contacts) or inputs from a CSV
//! (`index, pivot xyz, com xyz, velocity xyz, heading[, trial, t, mass, height]`).
#![allow(dead_code, unreachable_pub)]

use nalgebra::Vector3;
use poise_fpe::{Body, StepAdvisor, StepInput, StepSettings};

/// One walking sample and the subject it belongs to.
#[derive(Clone, Copy, Debug)]
pub struct WalkInput {
    /// The advisor's input.
    pub input: StepInput,
    /// Trial index (a new trial breaks the chain of consecutive samples).
    pub trial: u32,
    /// Subject mass (kg) and height (m).
    pub mass: f64,
    /// Subject height (m).
    pub height: f64,
}

/// `n` samples of the synthetic walk, `dt` seconds apart (70 kg, 1.70 m).
pub fn synthetic(n: usize, dt: f64) -> Vec<WalkInput> {
    let gs = poise_saddle::GaitSettings::default();
    let traj = poise_saddle::ComTrajectory::new(gs).expect("gait settings");
    (0..n)
        .filter_map(|i| {
            let g = traj.sample(i as f64 * dt).ok()?;
            let w0 = (9.80665 / g.com.z).sqrt();
            let xcom = g.com.xy() + g.com_velocity.xy() / w0;
            let foot = if (g.left - xcom).norm() <= (g.right - xcom).norm() {
                g.left
            } else {
                g.right
            };
            let v = g.com_velocity;
            Some(on_foot(&g, foot, v.y.atan2(v.x)))
        })
        .collect()
}

/// The advisor's input for gait sample `g` pivoting on `foot` with `heading` (rad), as
/// one trial of the 70 kg, 1.70 m subject.
fn on_foot(g: &poise_saddle::GaitSample, foot: nalgebra::Vector2<f64>, heading: f64) -> WalkInput {
    WalkInput {
        input: StepInput {
            pivot: Vector3::new(foot.x, foot.y, 0.0),
            com: g.com,
            com_velocity: g.com_velocity,
            heading,
        },
        trial: 0,
        mass: 70.0,
        height: 1.70,
    }
}

/// The synthetic walk as the Assessor asks the advisor on it (the wheel's 10⁶-sample #8
/// benchmark, `benches/walk.rs` of the facade): contacts unknown, so it is asked exactly
/// when the XCoM is outside the saddle-space BoS (default settings, both legs the gait's
/// leg length, 70 kg, 1.70 m), with the pivot on the foot nearer the XCoM and the heading
/// of the horizontal CoM velocity — mostly real one-step solves, unlike [`synthetic`],
/// which asks on every sample.
pub fn synthetic_as_the_facade_asks(n: usize, dt: f64) -> Vec<WalkInput> {
    let gs = poise_saddle::GaitSettings::default();
    let traj = poise_saddle::ComTrajectory::new(gs).expect("gait settings");
    let space = poise_saddle::SaddleSpace::new(poise_saddle::SaddleSettings::default())
        .expect("saddle settings");
    (0..n)
        .filter_map(|i| {
            let g = traj.sample(i as f64 * dt).ok()?;
            let st = space
                .evaluate(&poise_saddle::SaddleInput {
                    left: g.left,
                    right: g.right,
                    h_left: gs.leg_length,
                    h_right: gs.leg_length,
                    com: g.com,
                    com_velocity: g.com_velocity,
                    mass: 70.0,
                })
                .ok()?;
            if st.xcom_margin.distance >= 0.0 {
                return None;
            }
            let (dl, dr) = (
                (g.left - st.xcom).norm_squared(),
                (g.right - st.xcom).norm_squared(),
            );
            let foot = if dl <= dr { g.left } else { g.right };
            let v = g.com_velocity;
            let heading = if v.x * v.x + v.y * v.y > 1e-6 {
                libm::atan2(v.y, v.x)
            } else {
                0.0
            };
            Some(on_foot(&g, foot, heading))
        })
        .collect()
}

/// A seeded uniform generator on [0, 1): a 64-bit LCG (Knuth's MMIX constants), the top
/// 53 bits as the fraction. The same sequence for the same seed on every machine.
pub fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Seeded random CoM states about a pivot at the origin (70 kg, 1.70 m): offset ≤ 0.3 m
/// in any direction at 0.8–1.0 m height, velocity ≤ 1.5 m/s in any horizontal direction,
/// |v_z| ≤ 0.1 m/s.
pub fn random_states(n: usize) -> Vec<WalkInput> {
    let mut next = uniform(0x5eed_f00d);
    (0..n)
        .map(|_| {
            let (a, b, off, v) = (next() * 6.3, next() * 6.3, 0.3 * next(), 1.5 * next());
            let z = 0.8 + 0.2 * next();
            let vz = 0.2 * next() - 0.1;
            WalkInput {
                input: StepInput {
                    pivot: nalgebra::Vector3::zeros(),
                    com: nalgebra::Vector3::new(off * a.cos(), off * a.sin(), z),
                    com_velocity: nalgebra::Vector3::new(v * b.cos(), v * b.sin(), vz),
                    heading: 6.3 * next() - 3.15,
                },
                trial: 0,
                mass: 70.0,
                height: 1.70,
            }
        })
        .collect()
}

/// Inputs from a CSV written by a local run of the Assessor (see the module docs).
pub fn from_csv(text: &str) -> Vec<WalkInput> {
    text.lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() >= 11).then(|| WalkInput {
                input: StepInput {
                    pivot: Vector3::new(v[1], v[2], v[3]),
                    com: Vector3::new(v[4], v[5], v[6]),
                    com_velocity: Vector3::new(v[7], v[8], v[9]),
                    heading: v[10],
                },
                trial: v.get(11).map_or(0, |&t| t as u32),
                mass: v.get(13).copied().unwrap_or(70.0),
                height: v.get(14).copied().unwrap_or(1.70),
            })
        })
        .collect()
}

/// The Assessor's advisor for a subject (max step 0.8 H, as its defaults).
pub fn advisor(mass: f64, height: f64) -> StepAdvisor {
    let mut s = StepSettings::default();
    s.capture.max_step_length = 0.8 * height;
    StepAdvisor::new(Body::anthropometric(mass, height).expect("body"), s).expect("advisor")
}
