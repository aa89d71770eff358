//! The peer-benchmark scenario, printed as JSON: start and goal postures of the 12-joint
//! biped, the goal frames (pelvis = CoG frame, both metas), poise's iterations to
//! converge and µs per iteration (median over repeats), and FK samples of the 14-DOF
//! biped for the URDF check. `cargo run --release -p poise-ik --example ik_scenario`.
#![allow(missing_docs)]

use poise_ik::*;
use serde_json::{Value, json};
use std::time::Instant;

const TOL: f64 = 1e-6;
const DT: f64 = 0.01;

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// Nanoseconds this thread has spent on a CPU: clock_gettime(CLOCK_THREAD_CPUTIME_ID),
/// what Python's time.thread_time_ns() reads (Linux x86-64).
fn cpu_ns() -> u64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; the call has no other effect.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        (ts.sec as u64) * 1_000_000_000 + ts.nsec as u64
    } else {
        0
    }
}

fn pose_json(p: &Pose) -> Value {
    let r = &p.rotation;
    json!({
        "R": [[r[(0, 0)], r[(0, 1)], r[(0, 2)]], [r[(1, 0)], r[(1, 1)], r[(1, 2)]], [r[(2, 0)], r[(2, 1)], r[(2, 2)]]],
        "p": [p.translation.x, p.translation.y, p.translation.z],
    })
}

const NAMES: [&str; 7] = [
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
    "toe",
];

fn joints_json(j: &BipedJoints, with_toes: bool) -> Value {
    let mut m = serde_json::Map::new();
    for (side, leg) in [("left", &j.left), ("right", &j.right)] {
        for (n, v) in NAMES.iter().zip(leg.to_array()) {
            if with_toes || *n != "toe" {
                m.insert(format!("{side}_{n}"), json!(v));
            }
        }
    }
    Value::Object(m)
}

fn frames_json(f: &BipedFrames) -> Value {
    let mut m = serde_json::Map::new();
    m.insert("pelvis".into(), pose_json(&f.pelvis));
    const LINKS: [&str; 6] = [
        "hip_yaw_link",
        "hip_roll_link",
        "thigh",
        "shank",
        "ankle_pitch_link",
        "foot",
    ];
    for (side, leg) in [("left", &f.left), ("right", &f.right)] {
        for (n, p) in LINKS.iter().zip(leg.joints.iter()) {
            m.insert(format!("{side}_{n}"), pose_json(p));
        }
        m.insert(format!("{side}_meta"), pose_json(&leg.meta));
        m.insert(format!("{side}_heel"), pose_json(&leg.heel));
        m.insert(format!("{side}_toe_link"), pose_json(&leg.toe));
    }
    Value::Object(m)
}

/// Max position (m) and orientation (rad) error of the CoG frame and both metas.
fn frame_error(b: &Biped, s: &FloatingState, goal: &Kinematics) -> f64 {
    let k = s.kinematics(b);
    let mut worst: f64 = 0.0;
    for (a, g) in [(k.cog, goal.cog), (k.f1, goal.f1), (k.f2, goal.f2)] {
        worst = worst.max((a.translation - g.translation).amax());
        let r = g.rotation.transpose() * a.rotation;
        let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
        worst = worst.max(c.acos());
    }
    worst
}

fn main() {
    let biped = Biped::from_height(1.75).expect("height");
    let start = FloatingState::standing(&biped, Support::LEFT_HEEL, 0.3);
    // Goal: swing hip flexed and knee bent (step forward, foot lifted), stance leg
    // crouched and leaning, pelvis turned a little — all inside the joint limits.
    let mut goal = start;
    let delta = [
        0.05, 0.0, 0.02, 0.03, -0.08, 0.25, -0.2, 0.05, 0.04, -0.05, -0.03, -0.45, 0.5, 0.05, 0.02,
    ];
    for (i, d) in delta.iter().enumerate() {
        goal.theta[i] += d;
    }
    let goal_k = goal.kinematics(&biped);
    let target = forward(&biped, &goal);
    let settings = IkSettings::newton(DT);
    // poise's run: iterations until every frame error ≤ TOL, then time the same run.
    let (iterations, final_error) = {
        let mut s = start;
        let mut ik = IkSolver::new(settings).expect("settings");
        let reference = TaskReference::hold(target);
        let mut n = 0u32;
        while n < 100 && frame_error(&biped, &s, &goal_k) > TOL {
            let _ = ik.step(&biped, &mut s, &reference, DT);
            n += 1;
        }
        (n, frame_error(&biped, &s, &goal_k))
    };
    // Time the bare iterations (without the convergence check) over many repeats.
    let mut per_iter = Vec::new();
    let mut per_iter_cpu = Vec::new();
    for _ in 0..200 {
        let t0 = Instant::now();
        let c0 = cpu_ns();
        for _ in 0..50 {
            let mut s = start;
            let mut ik = IkSolver::new(settings).expect("settings");
            let reference = TaskReference::hold(target);
            for _ in 0..iterations {
                let r = ik.step(&biped, &mut s, &reference, DT);
                core::hint::black_box(r);
            }
        }
        let n = 50.0 * f64::from(iterations.max(1));
        per_iter_cpu.push((cpu_ns() - c0) as f64 / 1e3 / n);
        per_iter.push(t0.elapsed().as_secs_f64() * 1e6 / n);
    }
    per_iter.sort_by(f64::total_cmp);
    per_iter_cpu.sort_by(f64::total_cmp);
    let median = per_iter[per_iter.len() / 2];
    let median_cpu = per_iter_cpu[per_iter_cpu.len() / 2];
    // FK samples of the 14-DOF biped (toes included) for the URDF check.
    let mut samples = Vec::new();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..20 {
        let mut j = BipedJoints::default();
        for side in [Side::Left, Side::Right] {
            let mut a = [0.0; 7];
            for v in &mut a {
                *v = 0.8 * rnd();
            }
            *j.leg_mut(side) = LegJoints::from_array(a);
        }
        let pelvis = Pose {
            rotation: rotation_zyx(rnd() * 3.0, rnd() * 1.2, rnd() * 3.0),
            translation: nalgebra::Vector3::new(rnd(), rnd(), 1.0 + rnd()),
        };
        let f = biped.fk(&pelvis, &j);
        samples.push(json!({ "pelvis": pose_json(&pelvis), "joints": joints_json(&j, true), "frames": frames_json(&f) }));
    }
    let out = json!({
        "dt": DT,
        "tolerance": TOL,
        "start": { "pelvis": pose_json(&start.kinematics(&biped).cog), "joints": joints_json(&start.joints(), false) },
        "goal": {
            "joints": joints_json(&goal.joints(), false),
            "pelvis": pose_json(&goal_k.cog),
            "left_meta": pose_json(&goal_k.f1),
            "right_meta": pose_json(&goal_k.f2),
        },
        "poise": { "iterations": iterations, "us_per_iteration": median, "cpu_us_per_iteration": median_cpu, "final_error": final_error },
        "fk_samples": samples,
    });
    println!("{out}");
}
