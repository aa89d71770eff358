//! Prints the URDF of the poise biped: `cargo run -p poise-ik --example urdf -- [--height 1.75] [--mass 70] [--no-toes] > biped.urdf`.
#![allow(missing_docs)]

use poise_ik::{Biped, SegmentMasses, UrdfOptions, write_urdf};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut height = 1.75;
    let mut mass = 70.0;
    let mut toes = true;
    let mut i = 0;
    while i < args.len() {
        let value = |i: usize| args.get(i + 1).and_then(|v| v.parse::<f64>().ok());
        match args[i].as_str() {
            "--height" => {
                height = value(i).unwrap_or_else(|| usage());
                i += 1;
            }
            "--mass" => {
                mass = value(i).unwrap_or_else(|| usage());
                i += 1;
            }
            "--no-toes" => toes = false,
            _ => usage(),
        }
        i += 1;
    }
    let biped = Biped::from_height(height).unwrap_or_else(|e| fail(&e.to_string()));
    let masses = SegmentMasses::winter(height, mass).unwrap_or_else(|e| fail(&e.to_string()));
    let mut out = String::new();
    let options = UrdfOptions {
        masses: Some(masses),
        toe_joints: toes,
        ..UrdfOptions::default()
    };
    write_urdf(&mut out, &biped, &options).unwrap_or_else(|_| fail("formatting failed"));
    print!("{out}");
}

fn usage() -> ! {
    fail("usage: urdf [--height METRES] [--mass KG] [--no-toes]")
}

fn fail(msg: &str) -> ! {
    eprintln!("{msg}");
    std::process::exit(2)
}
