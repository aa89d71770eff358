//! Smoke run of the fuzz entry points on stable Rust: seeded random bytes and mutations
//! of valid inputs (the shipped MCAP, CDR and JSON messages, a C3D file, a TRC text).
//! Passing means no panic escaped.

mod common;

use common::*;
use poise_cli::cdr::CdrWriter;
use poise_cli::synth::{Scenario, body_state, encode_cdr};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A mutation of `seed`: byte flips, truncation, duplication, random splices.
fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..=rng.below(8) {
        match rng.below(5) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = rng.next() as u8;
            }
            2 => v.truncate(rng.below(v.len() + 1)),
            3 if !v.is_empty() => {
                let (a, b) = (rng.below(v.len()), rng.below(v.len()));
                let chunk: Vec<u8> = v[a.min(b)..a.max(b)].to_vec();
                let at = rng.below(v.len());
                v.splice(at..at, chunk);
            }
            _ => {
                let at = rng.below(v.len() + 1);
                let n = rng.below(16);
                let junk: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                v.splice(at..at, junk);
            }
        }
    }
    v
}

fn run_target(name: &str, target: fn(&[u8]), seeds: &[Vec<u8>], n: usize) {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ name.len() as u64);
    for s in seeds {
        target(s);
    }
    for i in 0..n {
        let input = if seeds.is_empty() || i % 4 == 0 {
            (0..rng.below(256)).map(|_| rng.next() as u8).collect()
        } else {
            mutate(&mut rng, &seeds[i % seeds.len()])
        };
        target(&input);
    }
}

#[test]
fn cdr_decoders_survive_random_input() {
    let mut w = CdrWriter::default();
    encode_cdr(&body_state(7, 1000.0, Scenario::Treadmill), &mut w);
    let body = w.bytes().to_vec();
    w.start().header(5, "world").vec3([1.0, 2.0, 3.0]);
    let point = w.bytes().to_vec();
    w.start()
        .header(5, "")
        .u32(2)
        .string("hip")
        .string("knee")
        .u32(2)
        .f64(0.1)
        .f64(0.2)
        .u32(0)
        .u32(0);
    let joints = w.bytes().to_vec();
    run_target("cdr", poise_cli::fuzz::cdr, &[body, point, joints], 20_000);
}

#[test]
fn joint_state_path_survives_random_input() {
    let mut w = CdrWriter::default();
    let q = [
        0.1, 0.0, -0.2, 0.4, -0.2, 0.0, 0.0, 0.0, -0.6, 1.0, -0.3, 0.0,
    ];
    poise_cli::cdr::encode_joint_state(&mut w, 5, "", &poise_cli::joints::JOINT_NAMES, &q, &q, &[]);
    let seed = w.bytes().to_vec();
    run_target("joint_state", poise_cli::fuzz::joint_state, &[seed], 3_000);
}

#[test]
fn json_decoders_survive_random_input() {
    let (msgs, _, _) = read_all(&repo().join("examples/treadmill_events.mcap"));
    let mut seeds: Vec<Vec<u8>> = msgs
        .iter()
        .step_by(97)
        .map(|m| m.data.clone())
        .take(20)
        .collect();
    // BodyState seeds, for the hand-written decoder (checked against serde_json there).
    for i in [0, 1, 250, 777] {
        let b = poise_cli::synth::body_state(i, 1000.0, poise_cli::synth::Scenario::Overground);
        seeds.push(serde_json::to_vec(&b).expect("json"));
    }
    run_target("json", poise_cli::fuzz::json, &seeds, 5_000);
}

#[test]
fn assess_pipeline_survives_damaged_mcap() {
    let bytes = std::fs::read(repo().join("examples/treadmill_events.mcap")).expect("example");
    // Small seeds keep the run short: the head of the file (magic, schemas, channels,
    // first chunk) and a synthetic CDR log.
    let dir = tmp("fuzz");
    let cdr = dir.join("cdr.mcap");
    poise_cli::synth::write_log(
        &cdr,
        300,
        1000.0,
        Scenario::Treadmill,
        poise_cli::synth::Encoding::Cdr,
        poise_cli::mcap_io::Compression::None,
    )
    .expect("log");
    let seeds = vec![
        bytes[..bytes.len().min(40_000)].to_vec(),
        std::fs::read(&cdr).expect("cdr log"),
    ];
    run_target("mcap", poise_cli::fuzz::mcap, &seeds, 300);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn c3d_import_survives_damaged_files() {
    let Some(data) = data_dir() else {
        println!("SKIPPED: ../shared/data not found (random input only)");
        run_target("c3d", poise_cli::fuzz::c3d, &[], 2_000);
        return;
    };
    let seed = std::fs::read(data.join("schreiber_moissenet_2019/2014001_ST.c3d")).expect("c3d");
    // c3dio panics on some malformed files; poise catches it. Keep the test output quiet.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    run_target("c3d", poise_cli::fuzz::c3d, &[seed], 2_000);
    std::panic::set_hook(hook);
}

#[test]
fn trc_import_survives_damaged_text() {
    let trc = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t2\tmm\nFrame#\tTime\tLASI\t\t\tLHEE\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n1\t0.00\t10\t900\t20\t0\t50\t100\n2\t0.01\t20\t900\t20\t\t\t\n";
    let mot = "name x\nversion=1\nnRows=2\nnColumns=7\ninDegrees=yes\nendheader\ntime\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\tground_force_pz\n0\t1\t700\t2\t0.1\t0\t0.2\n0.01\t1\t710\t2\t0.1\t0\t0.2\n";
    run_target(
        "trc",
        poise_cli::fuzz::trc,
        &[trc.as_bytes().to_vec(), mot.as_bytes().to_vec()],
        5_000,
    );
}
