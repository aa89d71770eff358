//! The force-plate CoP against the support polygon during stance, on every C3D in
//! `../shared/data/` with plates (issue #6: "the force-plate CoP lies inside the BoS
//! during stance"). Run with `--nocapture` for the per-file table.
//!
//! Stance here: a valid verdict, a plate CoP, and at least 80 % of the body weight on
//! the plates. Two polygons:
//! - **both feet**: the hull of both feet's ground points (heel ± 0.3·foot width, MT1,
//!   MT5, toe), whatever the contact detector says. The plate CoP must lie inside it, up
//!   to [`TOLERANCE`]: the polygon is drawn from skin markers and the plate CoP has its
//!   own error (the worst seen: 1.5 cm outside, `gaitalytics/test_small`).
//! - **the assessor's**: the loaded feet's only (`Verdict::cop_margin`). A plate CoP more
//!   than [`TOLERANCE`] outside it must be inside the both-feet polygon: the contact
//!   detector called off a foot that was still (or already) on the ground, around foot
//!   off and foot strike. With every marker present, at least [`WITHIN`] of the stance
//!   samples are within [`TOLERANCE`] of it.
#![allow(missing_docs)]

mod common;

use nalgebra::Vector2;
use poise::{
    Assessor, AssessorSettings, Contact, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset,
    Sample, Subject, SupportPolygon, Verdict, VerdictClass, support_polygon,
};

/// How far outside a polygon from skin markers a plate CoP may lie (m).
const TOLERANCE: f64 = 0.02;

/// The share of stance samples within [`TOLERANCE`] of the assessor's polygon, in
/// files where no marker is missing.
const WITHIN: f64 = 0.90;

fn assess(t: &common::Trial) -> (Subject, Vec<(Sample, Verdict)>) {
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let (subject, _) = Subject::from_record(&t.subject);
    let mut front =
        MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).expect("front end");
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    let mut out = Vec::new();
    for (k, frame) in t.frames.iter().enumerate() {
        if let Some(s) = front.push(t.times[k], frame, &t.plates[k]).sample {
            out.push((s, a.assess(&s)));
        }
    }
    while let Some(s) = front.finish() {
        out.push((s, a.assess(&s)));
    }
    (subject, out)
}

/// The plate CoP's signed distance (m, + inside) to the hull of both feet.
fn both_feet_margin(s: &Sample, subject: &Subject, cop: Vector2<f64>) -> f64 {
    let mut both = *s;
    for f in &mut both.feet {
        f.contact = Contact::On;
    }
    let mut poly = SupportPolygon::default();
    support_polygon(&mut poly, &both, subject);
    poly.signed_distance(&cop)
}

#[test]
fn plate_cop_inside_the_support_polygon_during_stance() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    println!(
        "\n{:<44} {:>6} | {:>13} {:>9} | {:>11} {:>9} {:>8}",
        "file", "stance", "both: inside", "worst cm", "own: inside", "within 2cm", "contact"
    );
    let mut failures = Vec::new();
    let mut files = 0;
    for path in common::all_files() {
        let t = common::load(&path);
        let name = path.strip_prefix(&d).unwrap_or(&path).display().to_string();
        let weight = t.subject.mass.unwrap_or(70.0) * 9.81;
        let (subject, rows) = assess(&t);
        let complete = rows.iter().all(|(s, _)| s.missing.is_empty());
        let (mut stance, mut both_inside, mut own_inside, mut own_within, mut contact) =
            (0usize, 0usize, 0usize, 0usize, 0usize);
        let mut worst = f64::INFINITY;
        for (s, v) in &rows {
            let on_plates = common::plate_load(s);
            if v.class == VerdictClass::InvalidInput || on_plates < 0.8 * weight {
                continue;
            }
            let cop = Vector2::new(v.cop[0], v.cop[1]);
            if !(cop.x.is_finite() && cop.y.is_finite()) {
                continue;
            }
            stance += 1;
            let both = both_feet_margin(s, &subject, cop);
            worst = worst.min(both);
            both_inside += usize::from(both >= 0.0);
            if both < -TOLERANCE {
                failures.push(format!(
                    "{name} t = {:.3} s: plate CoP {:.3} m outside both feet",
                    v.t, -both
                ));
            }
            own_inside += usize::from(v.cop_margin >= 0.0);
            own_within += usize::from(v.cop_margin >= -TOLERANCE);
            if v.cop_margin < -TOLERANCE && both >= -TOLERANCE {
                // Under a foot the contact detector called off.
                contact += 1;
            }
        }
        if stance == 0 {
            continue;
        }
        files += 1;
        let within = own_within as f64 / stance as f64;
        println!(
            "{name:<44} {stance:>6} | {both_inside:>6} {:>5.1}% {:>+9.1} | {own_inside:>4} {:>5.1}% {:>8.1}% {contact:>8}{}",
            100.0 * both_inside as f64 / stance as f64,
            100.0 * worst,
            100.0 * own_inside as f64 / stance as f64,
            100.0 * within,
            if complete { "" } else { "  (markers missing)" }
        );
        if complete && within < WITHIN {
            failures.push(format!(
                "{name}: {:.1} % of stance within {TOLERANCE} m of the assessor's polygon",
                100.0 * within
            ));
        }
    }
    assert!(files >= 10, "only {files} files with plates");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
