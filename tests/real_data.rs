//! Every C3D in `../shared/data/` end to end: one verdict per frame, gait events against
//! the annotated ones, appendix-B CoM against Vicon's, cart-table ZMP against the plates'
//! CoP, MoS at heel strike. Run with `--nocapture` for the per-file table.
#![allow(missing_docs)]

mod common;

use poise::{
    Assessor, AssessorSettings, Detector, EventKind, FrontEndSettings, MarkerFrontEnd, MarkerMap,
    Preset, Reason, Sample, Side, Subject, Verdict, VerdictClass,
};

struct Run {
    samples: Vec<Sample>,
    verdicts: Vec<Verdict>,
    events: Vec<poise::GaitEvent>,
}

fn run(t: &common::Trial) -> Run {
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let (subject, _) = Subject::from_record(&t.subject);
    let mut front =
        MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).expect("front end");
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    let mut out = Run {
        samples: Vec::new(),
        verdicts: Vec::new(),
        events: Vec::new(),
    };
    for (k, frame) in t.frames.iter().enumerate() {
        let o = front.push(t.times[k], frame, &t.plates[k]);
        out.events.extend(o.events.iter().copied());
        if let Some(s) = o.sample {
            out.verdicts.push(a.assess(&s));
            out.samples.push(s);
        }
    }
    while let Some(s) = front.finish() {
        out.verdicts.push(a.assess(&s));
        out.samples.push(s);
    }
    out
}

thread_local! {
    static DELAYS: core::cell::RefCell<Vec<(Detector, f64)>> = const { core::cell::RefCell::new(Vec::new()) };
    static SIGNED: core::cell::RefCell<Vec<(Detector, EventKind, f64)>> = const { core::cell::RefCell::new(Vec::new()) };
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// How near (s) a detection must be to an annotated event of its kind and side to match
/// it. Same-side events of one kind are a stride (~1 s) apart, so no detection can match
/// two annotations.
const WINDOW: f64 = 0.2;

/// Force on plates (N) above which a plate is loaded: the force detector's default.
const LOADED: f64 = 20.0;

/// Annotations this near the first frame (s) are out of reach: the Schreiber-Moissenet
/// trials start 0.05 s before an annotated foot strike (test_small 0.01 s before a foot
/// off), and Zeni's heel maximum comes ~33 ms before the annotation (its median signed
/// error), in the first two frames: the signal starts at or just past it, so it is no
/// local maximum the picker can confirm. (Before d126bef the picker took the first
/// frame for a maximum: these 5 foot strikes were "hit" 50 ms early at t = 0, and the
/// other foot got a strike at t = 0 too, outside the annotated span.)
const EDGE_START: f64 = 0.1;

/// Annotations this near the last frame (s) are out of reach: a causal detector confirms
/// them up to its bound later (Zeni's `max_delay` 0.15 s), after the recording ends
/// (2015043_C4_04 ends 0.02 s after its last annotated foot strike).
const EDGE_END: f64 = 0.15;

/// One detector's events of one kind against the annotated ones of a file.
struct Match {
    /// |detected − annotated| (ms) of each matched annotation.
    errs: Vec<f64>,
    /// Annotated events.
    total: usize,
    /// Annotated events the detector can see: for the marker detectors those at least
    /// `EDGE_START` after the first frame and `EDGE_END` before the last; for the force
    /// detector those with a plate crossing `LOADED` the right way, between two frames of
    /// the recording, within `WINDOW` (the plates lie under some steps only).
    reachable: usize,
    /// Detections in the annotated span of their kind and side (first − `WINDOW` to
    /// last + `WINDOW`: the annotations cover part of each trial only) that match no
    /// annotation.
    false_pos: usize,
    /// Detections in the annotated span.
    in_span: usize,
}

impl Match {
    fn hits(&self) -> usize {
        self.errs.len()
    }

    /// Hits over reachable annotations (1 when none is reachable). Hits on annotations
    /// out of reach count too, so this can exceed 1.
    fn hit_rate(&self) -> f64 {
        if self.reachable == 0 {
            1.0
        } else {
            self.hits() as f64 / self.reachable as f64
        }
    }

    /// Median |error| (ms); NaN without hits.
    fn median(&self) -> f64 {
        median(&mut self.errs.clone())
    }

    /// Quartiles and maximum of |error| (ms), nearest rank.
    fn quartiles(&self) -> [f64; 4] {
        let mut v = self.errs.clone();
        v.sort_by(|a, b| a.total_cmp(b));
        let at = |q: f64| {
            if v.is_empty() {
                f64::NAN
            } else {
                v[((v.len() - 1) as f64 * q).round() as usize]
            }
        };
        [at(0.25), at(0.5), at(0.75), at(1.0)]
    }
}

/// `det`'s events of `kind` against the annotated ones.
fn event_match(t: &common::Trial, r: &Run, det: Detector, kind: EventKind) -> Match {
    let label = if kind == EventKind::FootStrike {
        "Foot Strike"
    } else {
        "Foot Off"
    };
    let mut m = Match {
        errs: Vec::new(),
        total: 0,
        reachable: 0,
        false_pos: 0,
        in_span: 0,
    };
    // A plate crossing `LOADED` upwards (strike) or downwards (off) within the window.
    let crossing_near = |te: f64| {
        (1..t.times.len()).any(|k| {
            (t.times[k] - te).abs() <= WINDOW
                && (0..t.n_plates).any(|i| {
                    let fz = |k: usize| t.plates[k][i].map_or(0.0, |p| p.force.z);
                    let (a, b) = (fz(k - 1), fz(k));
                    if kind == EventKind::FootStrike {
                        a <= LOADED && b > LOADED
                    } else {
                        a >= LOADED && b < LOADED
                    }
                })
        })
    };
    for side in [Side::Left, Side::Right] {
        let annotated: Vec<f64> = t
            .events
            .iter()
            .filter(|(ctx, lab, _)| {
                lab.starts_with(label) && ctx.starts_with('L') == (side == Side::Left)
            })
            .map(|e| e.2)
            .collect();
        let detected: Vec<f64> = r
            .events
            .iter()
            .filter(|e| e.detector == det && e.kind == kind && e.side == side)
            .map(|e| e.t)
            .collect();
        let (start, end) = (
            t.times.first().copied().unwrap_or(f64::NAN),
            t.times.last().copied().unwrap_or(f64::NAN),
        );
        for &te in &annotated {
            m.total += 1;
            let reachable = if det == Detector::Force {
                crossing_near(te)
            } else {
                te >= start + EDGE_START && te <= end - EDGE_END
            };
            m.reachable += usize::from(reachable);
            let best = detected
                .iter()
                .map(|d| d - te)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()));
            if let Some(e) = best.filter(|e| e.abs() <= WINDOW) {
                m.errs.push(e.abs() * 1000.0);
                SIGNED.with(|v| v.borrow_mut().push((det, kind, e * 1000.0)));
            }
        }
        let (Some(first), Some(last)) = (
            annotated.iter().copied().reduce(f64::min),
            annotated.iter().copied().reduce(f64::max),
        ) else {
            continue;
        };
        for d in detected
            .iter()
            .filter(|d| **d >= first - WINDOW && **d <= last + WINDOW)
        {
            m.in_span += 1;
            if !annotated.iter().any(|a| (d - a).abs() <= WINDOW) {
                m.false_pos += 1;
            }
        }
    }
    m
}

#[test]
fn every_recording_end_to_end() {
    let files = common::all_files();
    if files.is_empty() {
        return;
    }
    SIGNED.with(|v| v.borrow_mut().clear());
    let mut event_rows = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    println!(
        "\n{:<38} {:>5} {:>4} {:>5} | FS ms HT/Zeni/Force (hits/n)        | FO ms HT/Zeni/Force (hits/n)        | {:>13} | {:>17} | {:>6} | {:>12}",
        "file",
        "n",
        "inv",
        "unrec",
        "ZMP-CoP RMS x,y",
        "CoP in polygon/BoS",
        "stance",
        "ML MoS HS cm"
    );
    for path in &files {
        let t = common::load(path);
        let r = run(&t);
        // One verdict per frame.
        assert_eq!(r.verdicts.len(), t.frames.len(), "{}", t.name);
        let invalid: Vec<&Verdict> = r
            .verdicts
            .iter()
            .filter(|v| v.class == VerdictClass::InvalidInput)
            .collect();
        for v in &invalid {
            let ok = matches!(v.reason, Reason::MissingMarker(_))
                || (t.frames.len() == 1 && v.reason == Reason::NoVelocity);
            assert!(ok, "{}: invalid for {:?} at t={}", t.name, v.reason, v.t);
        }
        // Each detector's documented delay bound, checked at every frame: heel/toe
        // confirm_time plus one frame, Zeni max_delay, force max_delay plus one frame.
        let st = FrontEndSettings::default();
        let frame = 1.0 / t.rate;
        for e in &r.events {
            let delay = e.detected_at - e.t;
            DELAYS.with(|d| d.borrow_mut().push((e.detector, delay)));
            let bound = match e.detector {
                Detector::HeelToe => st.heel_toe.confirm_time + frame,
                Detector::Zeni => st.zeni.max_delay,
                Detector::Force => st.force.max_delay + frame,
            };
            if !(0.0..=bound + 1e-9).contains(&delay) {
                failures.push(format!("{}: {e:?}: delay {delay} s > {bound} s", t.name));
            }
        }
        let unrec = r
            .verdicts
            .iter()
            .filter(|v| v.class == VerdictClass::Unrecoverable)
            .count();
        assert_eq!(unrec, 0, "{}: normal walking called unrecoverable", t.name);
        // CoP in the saddle BoS during stance (whole body on the plates).
        let mut cells = Vec::new();
        for (kind, bound) in [(EventKind::FootStrike, 20.0), (EventKind::FootOff, 30.0)] {
            let dets = [Detector::HeelToe, Detector::Zeni, Detector::Force];
            let ms = dets.map(|det| event_match(&t, &r, det, kind));
            let mut s = String::new();
            for m in &ms {
                s += &format!("{:>5.0}({}/{}) ", m.median(), m.hits(), m.total);
            }
            cells.push(s);
            if t.events.is_empty() {
                continue;
            }
            // The best detector: the lowest median |error| of those that find every
            // annotated event they can see (HeelToe, with 1-3 of 4 foot strikes on the
            // Schreiber-Moissenet trials, would otherwise win on one lucky hit).
            let Some((det, m)) = dets
                .iter()
                .zip(&ms)
                .filter(|(_, m)| m.median().is_finite() && m.hit_rate() >= 1.0)
                .min_by(|a, b| a.1.median().total_cmp(&b.1.median()))
            else {
                failures.push(format!("{}: {kind:?}: no detector finds them all", t.name));
                continue;
            };
            let q = m.quartiles();
            event_rows.push(format!(
                "{:<42} {:<10} {:<7} {:>2}/{:<2} of {:>2} {:>4.0}/{:>4.0}/{:>4.0}/{:>4.0}  {:>2} of {:>2}",
                t.name,
                format!("{kind:?}"),
                format!("{det:?}"),
                m.hits(),
                m.reachable,
                m.total,
                q[0],
                q[1],
                q[2],
                q[3],
                m.false_pos,
                m.in_span
            ));
            // Stated exception: in 2015032_C4_03 (slowest walker, 3 annotated foot offs)
            // the best foot-off detector (Zeni) is 32 ms off, one frame over the bound.
            let excepted = kind == EventKind::FootOff && t.name.ends_with("2015032_C4_03.c3d");
            // Failures are gathered, so that the tables print whole before the test fails.
            let mut check = |ok: bool, what: String| {
                if !ok {
                    failures.push(format!("{}: {kind:?}: {what}", t.name));
                }
            };
            check(
                excepted || m.median() <= bound,
                format!("best ({det:?}) median {:.0} ms > {bound} ms", m.median()),
            );
            // The best detector (complete by choice) reports no event where the
            // annotations say there is none.
            check(
                m.false_pos == 0,
                format!("best ({det:?}) {} false detections", m.false_pos),
            );
            // Zeni, the marker detector that sees every step, finds every reachable one
            // and nothing else, whichever detector is best.
            let z = &ms[1];
            check(
                z.hit_rate() >= 1.0 && z.false_pos == 0,
                format!(
                    "Zeni {}/{} reachable hit, {} false",
                    z.hits(),
                    z.reachable,
                    z.false_pos
                ),
            );
        }
        // ZMP vs plate CoP in single support with the whole body on the plates.
        let weight = t.subject.mass.unwrap_or(70.0) * 9.81;
        let space =
            poise::saddle::SaddleSpace::new(poise::saddle::SaddleSettings::default()).unwrap();
        let (mut ex, mut ey, mut inside_poly, mut inside_bos, mut stance) =
            (Vec::new(), Vec::new(), 0, 0, 0);
        for (s, v) in r.samples.iter().zip(&r.verdicts) {
            let fz = common::plate_load(s);
            if v.class == VerdictClass::InvalidInput || fz < 0.8 * weight || !v.cop[0].is_finite() {
                continue;
            }
            stance += 1;
            if v.cop_margin >= 0.0 {
                inside_poly += 1;
            }
            if v.phase.stance().is_some() && v.zmp[0].is_finite() {
                ex.push(v.zmp[0] - v.cop[0]);
                ey.push(v.zmp[1] - v.cop[1]);
            }
            // The saddle BoS (eq. 9) of this posture, evaluated at the plate CoP.
            let (l, r) = (s.feet[0].cop.xy(), s.feet[1].cop.xy());
            if let Ok(frame) = space.frame(l, r, 0.9, 0.9) {
                let bos = poise::saddle::BaseOfSupport::new(&frame, 0.10);
                let c = nalgebra::Vector2::new(v.cop[0], v.cop[1]);
                if bos.margin(&frame, frame.to_saddle(c)).distance >= 0.0 {
                    inside_bos += 1;
                }
            }
        }
        // ML MoS at the annotated heel strikes (striking foot).
        let mut mos = Vec::new();
        for (ctx, lab, te) in &t.events {
            if !lab.starts_with("Foot Strike") {
                continue;
            }
            let i = usize::from(!ctx.starts_with('L'));
            if let Some(v) = r
                .verdicts
                .iter()
                .min_by(|a, b| (a.t - te).abs().total_cmp(&(b.t - te).abs()))
                && v.mos_ml[i].is_finite()
            {
                mos.push(v.mos_ml[i] * 100.0);
            }
        }
        let mm = mos.iter().sum::<f64>() / mos.len().max(1) as f64;
        let sd =
            (mos.iter().map(|x| (x - mm).powi(2)).sum::<f64>() / mos.len().max(1) as f64).sqrt();
        println!(
            "{:<38} {:>5} {:>4} {:>5} | {} | {} | {:>5.3},{:>5.3} m | {:>5}/{:<5} of {:>5} | {:>6} | {:>5.1}±{:<4.1}",
            t.name,
            r.verdicts.len(),
            invalid.len(),
            unrec,
            cells[0],
            cells[1],
            rms(&ex),
            rms(&ey),
            inside_poly,
            inside_bos,
            stance,
            stance,
            mm,
            sd
        );
    }
    println!(
        "\nbest detector per file and kind (lowest median of those finding every reachable one): hits/reachable of annotated within {:.0} ms, |error| quartiles/max ms, false detections of detections in the annotated span:",
        WINDOW * 1000.0
    );
    println!(
        "{:<42} {:<10} {:<7} {:<11} {:<23} false",
        "file", "kind", "best", "hits", "|err| q1/med/q3/max"
    );
    for row in &event_rows {
        println!("{row}");
    }
    println!("\nsigned event error (detected − annotated), median over all files, ms:");
    SIGNED.with(|v| {
        for det in [Detector::HeelToe, Detector::Zeni, Detector::Force] {
            for kind in [EventKind::FootStrike, EventKind::FootOff] {
                let mut e: Vec<f64> = v
                    .borrow()
                    .iter()
                    .filter(|x| x.0 == det && x.1 == kind)
                    .map(|x| x.2)
                    .collect();
                let n = e.len();
                println!("  {det:?} {kind:?}: {:+.0} ms (n = {n})", median(&mut e));
            }
        }
    });
    println!("detection delay (detected_at − t), median / max over all files, ms:");
    DELAYS.with(|v| {
        for det in [Detector::HeelToe, Detector::Zeni, Detector::Force] {
            let mut d: Vec<f64> = v
                .borrow()
                .iter()
                .filter(|x| x.0 == det)
                .map(|x| x.1 * 1000.0)
                .collect();
            let max = d.iter().copied().fold(0.0, f64::max);
            println!(
                "  {det:?}: {:.0} / {:.0} ms (n = {})",
                median(&mut d),
                max,
                d.len()
            );
        }
    });
    assert!(failures.is_empty(), "gait events:\n{}", failures.join("\n"));
}

#[test]
fn appendix_b_com_against_vicon_centre_of_mass() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let t = common::load(&d.join("gaitalytics/test_small.c3d"));
    let col = t
        .labels
        .iter()
        .position(|l| l == "CentreOfMass")
        .expect("CentreOfMass");
    let r = run(&t);
    let mut e = [Vec::new(), Vec::new(), Vec::new()];
    for (k, s) in r.samples.iter().enumerate() {
        let v = t.frames[k][col];
        if s.missing.is_empty() && v.iter().all(|x| x.is_finite()) {
            for a in 0..3 {
                e[a].push(s.com[a] - v[a]);
            }
        }
    }
    let mean: Vec<f64> = e
        .iter()
        .map(|x| x.iter().sum::<f64>() / x.len() as f64)
        .collect();
    let r3: Vec<f64> = e.iter().map(|x| rms(x)).collect();
    println!(
        "\nappendix-B CoM − Vicon CentreOfMass, test_small ({} frames): RMS x {:.3} y {:.3} z {:.3} m; mean x {:.3} y {:.3} z {:.3} m",
        e[0].len(),
        r3[0],
        r3[1],
        r3[2],
        mean[0],
        mean[1],
        mean[2]
    );
    // Pelvis-marker CoM vs Nexus's segmental CoM: this Plug-in Gait file has SACR, not
    // PSIS, so eq. B.1 runs with the sacrum substitution, which sits behind the PSIS
    // midpoint, and the trunk leans forward: the AP difference is a ~8 cm bias, the
    // rest within 1-2 cm.
    assert!(r3[0] < 0.10 && r3[1] < 0.03 && r3[2] < 0.05, "{r3:?}");
}

#[test]
fn ground_level_static_trial_vs_heel_minima() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    println!(
        "\nz_CoPg (eq. B.2) from the static trial vs the running minima of the walking trial (mm):"
    );
    for path in common::all_files() {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.contains("_C") {
            continue;
        }
        let id = &name[..7];
        let st = common::load(&d.join(format!("schreiber_moissenet_2019/{id}_ST.c3d")));
        let map = MarkerMap::resolve(Preset::Any, st.labels.iter().map(String::as_str));
        let fm = map.read(&st.frames[0]);
        let (Some(l), Some(r)) = (fm.feet[0], fm.feet[1]) else {
            panic!("{id}: static feet missing")
        };
        let fixed = poise::appendix_b::GroundLevel::from_static(&l, &r);
        let t = common::load(&path);
        let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
        let mut front = MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).unwrap();
        for (k, f) in t.frames.iter().enumerate() {
            let _ = front.push(t.times[k], f, &t.plates[k]);
        }
        let g = front.ground().z_copg;
        let dl = (g[0] - fixed.z_copg[0]) * 1000.0;
        let dr = (g[1] - fixed.z_copg[1]) * 1000.0;
        println!(
            "  {name}: static L {:.1} R {:.1}; minima − static L {dl:+.1} R {dr:+.1}",
            fixed.z_copg[0] * 1000.0,
            fixed.z_copg[1] * 1000.0
        );
        // Both see a flat foot on the floor: within a centimetre.
        assert!(dl.abs() < 10.0 && dr.abs() < 10.0, "{name}");
    }
}
