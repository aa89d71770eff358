//! Newington–Gage hip joint centres (eq. 8.1–8.4) on the Schreiber & Moissenet (2019)
//! recordings: the HJCs are rigid in the pelvis, so their separation must stay constant
//! over a walking trial (up to marker noise and skin motion) and be anatomically
//! plausible. Prints a table; skips (visibly) without the data.
#![allow(missing_docs)]

use std::path::Path;

use c3dio::c3d::C3d;
use nalgebra::Vector3;
use poise_ik::*;

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/schreiber_moissenet_2019"
);

fn marker(c: &C3d, name: &str) -> Option<Vec<Vector3<f64>>> {
    let col = c.points.labels.iter().position(|l| l.trim() == name)?;
    let scale = if c.points.units.iter().collect::<String>().trim() == "mm" {
        1e-3
    } else {
        1.0
    };
    (0..c.points.rows())
        .map(|f| {
            c.points
                .get(f, col)
                .map(|p| Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale)
        })
        .collect()
}

fn subject_value(c: &C3d, label: &str) -> Option<f64> {
    use c3dio::parameters::ParameterData;
    let labels = match &c.parameters.get("SUBJECT", "LABELS")?.data {
        ParameterData::Char(ch) => ch.clone(),
        _ => return None,
    };
    let values = match &c.parameters.get("SUBJECT", "VALUES")?.data {
        ParameterData::Float(v) => v.clone(),
        _ => return None,
    };
    let width = labels.len() / values.len().max(1);
    let i = labels
        .chunks(width.max(1))
        .position(|l| l.iter().collect::<String>().trim() == label)?;
    values.get(i).map(|v| *v as f64)
}

#[test]
fn hjc_separation_is_constant_and_plausible() {
    let dir = Path::new(DATA);
    let Ok(entries) = std::fs::read_dir(dir) else {
        println!("SKIPPED: {DATA} not found");
        return;
    };
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "c3d"))
        .collect();
    files.sort();
    println!(
        "| trial | H (m) | leg (m) | frames | HJC separation mean (m) | std (mm) | 2·l1 default (m) |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    let mut checked = 0;
    for path in files {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let Ok(c) = C3d::load_path(path.clone()) else {
            continue;
        };
        let (Some(lasi), Some(rasi), Some(lpsi), Some(rpsi)) = (
            marker(&c, "L_IAS"),
            marker(&c, "R_IAS"),
            marker(&c, "L_IPS"),
            marker(&c, "R_IPS"),
        ) else {
            continue;
        };
        // The files carry height but no leg length: ASIS → malleolus taken as the hip height
        // fraction 0.530 H of Winter 2009 (fig. 4.1).
        let height = subject_value(&c, "height")
            .map(|h| if h > 10.0 { h * 1e-3 } else { h })
            .unwrap_or(1.7);
        let leg = segments::winter::HIP_HEIGHT * height;
        let subject = HjcSubject {
            left_leg_length: leg,
            right_leg_length: leg,
            marker_radius: 0.007,
        };
        let d: Vec<f64> = (0..lasi.len())
            .filter_map(|f| {
                let m = PelvisMarkers {
                    lasi: lasi[f],
                    rasi: rasi[f],
                    sacrum: 0.5 * (lpsi[f] + rpsi[f]),
                };
                hip_joint_centres(&m, &subject)
                    .ok()
                    .map(|h| (h.left - h.right).norm())
            })
            .collect();
        assert!(d.len() == lasi.len(), "{name}: HJC failed on some frame");
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let std = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        let default = 2.0 * Segments::from_height(height).unwrap().l1;
        println!(
            "| {name} | {height:.3} | {leg:.3} | {} | {mean:.4} | {:.2} | {default:.3} |",
            d.len(),
            std * 1e3
        );
        // Adult HJC separations are ≈ 0.14–0.22 m; rigid-body consistency to 3 mm.
        assert!(
            (0.12..0.26).contains(&mean),
            "{name}: HJC separation {mean}"
        );
        assert!(std < 3e-3, "{name}: HJC separation varies by {std} m");
        // The height-scaled default (0.092 H) is within 15 % of every subject's measurement.
        assert!(
            (default - mean).abs() < 0.15 * mean,
            "{name}: default {default} vs {mean}"
        );
        checked += 1;
    }
    assert!(checked > 0, "no trial had the ISB pelvis markers");
}
