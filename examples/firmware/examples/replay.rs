//! The host twin as a program, for instruction counting: replays the recording through
//! the firmware tick at 1 kHz (`tick` mode, the default), or only prepares the samples
//! (`prepare` mode: the baseline to subtract), or runs the FK front of the firmware tick
//! on a synthetic walking sweep of joint angles (`fk` mode).
//!
//! `scripts/tick-instructions.sh` runs it under callgrind with `--toggle-collect` on
//! `poise_host_tick` / `poise_host_fk` and `--dump-after` the same function, so each
//! call gets its own cost dump: the per-tick instruction counts, whose maximum is the
//! worst case over the whole recording.

#![allow(clippy::std_instead_of_alloc, clippy::std_instead_of_core)]

#[path = "../tests/support/mod.rs"]
mod support;

use std::hint::black_box;

use poise_firmware::tick::{TickInput, TickOutput};
use poise_firmware::{Controller, FootKinematics, JointReading, RECORD_WORDS, encode};

/// What the firmware's SysTick does after reading its sensors: one tick and the record.
#[inline(never)]
#[unsafe(no_mangle)]
pub fn poise_host_tick(c: &mut Controller, input: &TickInput) -> (TickOutput, [u32; RECORD_WORDS]) {
    let out = c.tick(input);
    let rec = encode(&out);
    (out, rec)
}

/// The FK front of the firmware tick: sensor reading → sample.
#[inline(never)]
#[unsafe(no_mangle)]
pub fn poise_host_fk(k: &mut FootKinematics, r: &JointReading) -> poise::Sample {
    k.sample(r)
}

/// A walking-like sweep of the 14 joints (rad) and alternating foot switches, 1 kHz.
fn synthetic_reading(i: usize) -> JointReading {
    let t = i as f64 * 0.001;
    let ph = 2.0 * std::f64::consts::PI * t / 1.1;
    let leg = |p: f64| {
        [
            (0.05 * p.sin()) as f32,
            (0.04 * p.cos()) as f32,
            (-0.35 * p.sin() - 0.1) as f32,
            (0.6 * (0.5 + 0.5 * p.cos())) as f32,
            (-0.2 * p.sin()) as f32,
            (0.03 * p.cos()) as f32,
            0.0,
        ]
    };
    let s = ph.sin();
    JointReading {
        t,
        left: leg(ph),
        right: leg(ph + std::f64::consts::PI),
        pelvis_ypr: [0.0, (0.05 * s) as f32, (0.03 * ph.cos()) as f32],
        heel: [s > -0.2, s < 0.2],
        toe: [s > -0.6, s < 0.6],
    }
}

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_else(|| "tick".into());
    if mode == "fk" {
        let mut k = FootKinematics::new(1.75, 75.0, 0.096).expect("kinematics");
        let mut acc = 0.0;
        for i in 0..12_000 {
            acc += poise_host_fk(&mut k, &synthetic_reading(i)).com.z;
        }
        println!(
            "fk: 12000 readings, mean CoM height {:.3} m",
            acc / 12_000.0
        );
        return;
    }
    let Some(r) = support::replay() else { return };
    let (mut controller, _) = support::pair(&r);
    let inputs: Vec<TickInput> = (0..r.samples.len())
        .map(|k| TickInput {
            sample: r.samples[k],
            zmp_ahead: support::zmp_ahead(&r.samples, k),
        })
        .collect();
    if mode == "prepare" {
        println!("prepared {} inputs", black_box(&inputs).len());
        return;
    }
    let mut worst_class = 0u32;
    for input in &inputs {
        let (_, rec) = poise_host_tick(&mut controller, black_box(input));
        worst_class = worst_class.max(rec[1] & 0xff);
    }
    println!(
        "ticked {} samples (max class code {worst_class})",
        inputs.len()
    );
}
