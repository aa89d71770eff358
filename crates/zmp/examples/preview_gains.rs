//! Prints Kajita preview gains as JSON for any sample time, CoM height and weights:
//! `cargo run -p poise-zmp --example preview_gains -- --dt 0.005 --zc 0.8 --g 9.81
//! --qe 1 --qx 0 --r 1e-6 --horizon 1.6` → `{"gi": …, "gx": [3], "gp": [N_L]}`.
//! `--qx` is a scalar multiple of the 3×3 identity; N_L = round(horizon / dt).

use nalgebra::Matrix3;
use poise_zmp::{PreviewSettings, solve_gains};

fn main() {
    if let Err(msg) = run() {
        eprintln!("preview_gains: {msg}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let mut s = PreviewSettings::default();
    let mut horizon = 1.6;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        let v: f64 = value
            .parse()
            .map_err(|_| format!("{flag}: not a number: {value}"))?;
        match flag.as_str() {
            "--dt" => s.dt = v,
            "--zc" => s.z_c = v,
            "--g" => s.g = v,
            "--qe" => s.q_e = v,
            "--qx" => s.q_x = Matrix3::identity() * v,
            "--r" => s.r = v,
            "--horizon" => horizon = v,
            _ => return Err(format!("unknown flag {flag}")),
        }
    }
    let n = (horizon / s.dt).round();
    if !(1.0..=1e7).contains(&n) {
        return Err(format!(
            "horizon {horizon} s with dt {} s gives no preview samples",
            s.dt
        ));
    }
    let mut gp = vec![0.0; n as usize];
    let fb = solve_gains(&s, &mut gp).map_err(|e| e.to_string())?;
    let json = serde_json::json!({ "gi": fb.gi, "gx": [fb.gx[0], fb.gx[1], fb.gx[2]], "gp": gp });
    println!("{json}");
    Ok(())
}
