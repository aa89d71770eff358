//! Evaluate one posture in the saddle space and print one JSON object.
//!
//! ```text
//! cargo run -p poise-saddle --example saddle -- \
//!     --left 0.0,0.1 --right 0.0,-0.1 --h-left 1.0 --h-right 1.0 \
//!     --com 0.02,0.0,0.99 --vel 1.0,0.0,0.0 --mass 80
//! ```
//!
//! Inputs (SI, task space: x forward, y left, z up, origin on the ground): `--left`,
//! `--right` extrapolated CoPs X,Y (m); `--h-left`, `--h-right` pendulum lengths (m);
//! `--com` X,Y,Z (m); `--vel` X,Y,Z (m/s); `--mass` (kg). Optional: `--heel-to-cop`
//! d_h (m, default 0.10) and `--gravity` (m/s², default 9.80665).
//!
//! Output fields (all SI):
//! - `saddle_point` [x, y] (m, TS): s0, Tiseo 2018 eq. A.5;
//! - `lambda` (rad): angle of x_SS in TS (eq. 1); `t`: s0 = p_R + t·(p_L − p_R);
//! - `cop_distance` (m): D = |p_L − p_R|;
//! - `com_ss` [x, y, z] (m): the CoM in SS; `side`: "left" or "right" of the saddle line;
//! - `xcom` [x, y] (m, TS) and `xcom_ss` [x, y] (m, SS): Hof's c + v/ω0; `omega0` (1/s);
//! - `h_com` (m), `potential_energy` U (J), `force` [Fx, Fy] (N, TS): eq. 2–4 on the
//!   supporting side — all three `null` when the CoM is out of that leg's reach, and
//!   `out_of_reach_by` (m) then says by how much (else `null`);
//! - `bos` {`heel_to_cop`, `r_left`, `r_right`} (m): the BoS of eq. 9;
//! - `com_margin`, `xcom_margin`: {`inside` (bool), `distance` (m, signed, positive
//!   inside), `nearest_ss` [x, y] (m), `nearest_ts` [x, y] (m)}: the MoS of eq. 9.
//!
//! Bad arguments print a message to stderr and exit with status 2; inputs the model
//! rejects (feet together, NaN, …) exit with status 1.

use std::process::ExitCode;

use nalgebra::{Vector2, Vector3};
use poise_saddle::{PotentialStatus, SaddleInput, SaddleSettings, SaddleSpace};
use serde_json::json;

const USAGE: &str = "usage: saddle --left X,Y --right X,Y --h-left H --h-right H \
--com X,Y,Z --vel X,Y,Z --mass M [--heel-to-cop D] [--gravity G]";

#[derive(Default)]
struct Args {
    left: Option<Vector2<f64>>,
    right: Option<Vector2<f64>>,
    h_left: Option<f64>,
    h_right: Option<f64>,
    com: Option<Vector3<f64>>,
    vel: Option<Vector3<f64>>,
    mass: Option<f64>,
    heel_to_cop: Option<f64>,
    gravity: Option<f64>,
}

fn numbers<const N: usize>(flag: &str, text: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != N {
        return Err(format!(
            "{flag} expects {N} comma-separated numbers, got `{text}`"
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p
            .trim()
            .parse()
            .map_err(|_| format!("{flag}: `{p}` is not a number"))?;
    }
    Ok(out)
}

fn parse(mut it: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut a = Args::default();
    while let Some(flag) = it.next() {
        if flag == "--help" || flag == "-h" {
            return Err(String::new());
        }
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--left" => a.left = Some(Vector2::from(numbers::<2>(&flag, &value)?)),
            "--right" => a.right = Some(Vector2::from(numbers::<2>(&flag, &value)?)),
            "--com" => a.com = Some(Vector3::from(numbers::<3>(&flag, &value)?)),
            "--vel" => a.vel = Some(Vector3::from(numbers::<3>(&flag, &value)?)),
            "--h-left" => a.h_left = Some(numbers::<1>(&flag, &value)?[0]),
            "--h-right" => a.h_right = Some(numbers::<1>(&flag, &value)?[0]),
            "--mass" => a.mass = Some(numbers::<1>(&flag, &value)?[0]),
            "--heel-to-cop" => a.heel_to_cop = Some(numbers::<1>(&flag, &value)?[0]),
            "--gravity" => a.gravity = Some(numbers::<1>(&flag, &value)?[0]),
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    Ok(a)
}

fn need<T>(v: Option<T>, flag: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("missing {flag}"))
}

fn main() -> ExitCode {
    let args = match parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(msg) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let input = (|| {
        Ok::<_, String>(SaddleInput {
            left: need(args.left, "--left")?,
            right: need(args.right, "--right")?,
            h_left: need(args.h_left, "--h-left")?,
            h_right: need(args.h_right, "--h-right")?,
            com: need(args.com, "--com")?,
            com_velocity: need(args.vel, "--vel")?,
            mass: need(args.mass, "--mass")?,
        })
    })();
    let input = match input {
        Ok(i) => i,
        Err(msg) => {
            eprintln!("error: {msg}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let defaults = SaddleSettings::default();
    let settings = SaddleSettings {
        heel_to_cop: args.heel_to_cop.unwrap_or(defaults.heel_to_cop),
        gravity: args.gravity.unwrap_or(defaults.gravity),
        ..defaults
    };
    let space = match SaddleSpace::new(settings) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let s = match space.evaluate(&input) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let (h_com, energy, force, out_of_reach_by) = match s.potential {
        PotentialStatus::Supported(p) => (
            json!(p.h_com),
            json!(p.energy),
            json!([p.force.x, p.force.y]),
            json!(null),
        ),
        PotentialStatus::OutOfReach { overshoot, .. } => {
            (json!(null), json!(null), json!(null), json!(overshoot))
        }
    };
    let margin = |m: &poise_saddle::Margin| {
        json!({
            "inside": m.inside,
            "distance": m.distance,
            "nearest_ss": [m.nearest_ss.x, m.nearest_ss.y],
            "nearest_ts": [m.nearest_ts.x, m.nearest_ts.y],
        })
    };
    let out = json!({
        "saddle_point": [s.frame.origin.x, s.frame.origin.y],
        "lambda": s.frame.lambda,
        "t": s.frame.t,
        "cop_distance": s.frame.cop_distance,
        "com_ss": [s.com_ss.x, s.com_ss.y, s.com_ss.z],
        "side": s.side.name(),
        "xcom": [s.xcom.x, s.xcom.y],
        "xcom_ss": [s.xcom_ss.x, s.xcom_ss.y],
        "omega0": s.omega0,
        "h_com": h_com,
        "potential_energy": energy,
        "force": force,
        "out_of_reach_by": out_of_reach_by,
        "bos": {"heel_to_cop": s.bos.heel_to_cop, "r_left": s.bos.r_left, "r_right": s.bos.r_right},
        "com_margin": margin(&s.com_margin),
        "xcom_margin": margin(&s.xcom_margin),
    });
    println!("{out}");
    ExitCode::SUCCESS
}
