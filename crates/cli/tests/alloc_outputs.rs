//! After set-up, encoding a verdict (CDR and JSON), its Foxglove scene (with the BoS
//! outline and the support polygon) and its reason allocates nothing; the whole output
//! path (`Outputs` writing MCAP and CSV) allocates only for the rare gait-event message
//! and the growth of the MCAP writer's per-chunk index lists (its chunk buffer and
//! message indexes are reused from chunk to chunk): under one allocation per 100 samples.
//!
//! A counting global allocator (poise-alloc-count): this file is its own test binary;
//! only the test's own thread is counted (the harness allocates on its main thread
//! meanwhile).
use poise::{Assessor, AssessorSettings, Sample, Subject, Verdict};
use poise_cli::assess::scene::SceneWriter;
use poise_cli::assess::{OutputSettings, Outputs, Sink};
use poise_cli::cdr::CdrWriter;
use poise_cli::mcap_io::Compression;
use poise_cli::synth::{Scenario, body_state};
use poise_cli::verdict::{
    VerdictEncoding, VerdictMsg, encode_cdr, encode_verdict_cdr, write_json, write_reason,
};

#[global_allocator]
static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;

/// Allocations made by this thread while `f` runs.
fn allocs_in(f: impl FnOnce()) -> u64 {
    poise_alloc_count::allocations_in(f).1
}

/// Walking samples (a step-required mix: the FPE runs) and their verdicts.
fn verdicts(n: u64) -> Vec<(u64, Sample, Verdict)> {
    let subject = Subject::default();
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    (0..n)
        .map(|i| {
            let b = body_state(i, 1000.0, Scenario::Overground);
            let mut s = poise_cli::assess::engine::body_sample(&b);
            if i % 7 == 0 {
                s.com.x = f64::NAN; // invalid input: a reason with detail text
            }
            let v = a.assess(&s);
            (b.timestamp.to_nanos(), s, v)
        })
        .collect()
}

#[test]
fn encoding_a_verdict_and_its_scene_allocates_nothing() {
    let vs = verdicts(3000);
    let subject = Subject::default();
    let (mut cdr, mut json, mut scene_buf) = (CdrWriter::default(), Vec::new(), Vec::new());
    let mut reason = String::new();
    // Both scene encodings (CDR, the default, and JSON).
    let mut scenes = [VerdictEncoding::Cdr, VerdictEncoding::Json].map(SceneWriter::new);
    let mut encode = |(ns, s, v): &(u64, Sample, Verdict)| {
        write_reason(v.reason, &mut reason);
        let m = VerdictMsg::new(*ns, "/body", v, Some(s), Some(&reason));
        encode_cdr(&m, &mut cdr);
        let n = cdr.bytes().len();
        encode_verdict_cdr(*ns, "/body", v, Some(s), &reason, &mut cdr);
        assert_eq!(cdr.bytes().len(), n);
        json.clear();
        write_json(&m, &mut json);
        scene_buf.clear();
        for scene in &mut scenes {
            scene
                .write(*ns, v, Some(s), &subject, &mut scene_buf)
                .expect("scene");
        }
        cdr.bytes().len() + json.len() + scene_buf.len()
    };
    // Set-up: the buffers grow to their largest message.
    let mut bytes = 0;
    for x in &vs[..1000] {
        bytes += encode(x);
    }
    let n = allocs_in(|| {
        for x in &vs[1000..] {
            bytes += encode(x);
        }
    });
    assert!(bytes > 0);
    assert_eq!(n, 0, "{n} allocations in 2000 samples");
}

#[test]
fn the_output_path_allocates_far_less_than_once_per_sample() {
    let vs = verdicts(12_000);
    let dir = std::env::temp_dir().join(format!("poise-alloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for encoding in [VerdictEncoding::Cdr, VerdictEncoding::Json] {
        let settings = OutputSettings {
            compression: Compression::None,
            verdict_encoding: encoding,
            ..OutputSettings::default()
        };
        let mut out = Outputs::create(
            Some(&dir.join("v.mcap")),
            Some(&dir.join("v.csv")),
            &settings,
        )
        .expect("outputs");
        out.channel(1, "/body");
        for (ns, s, v) in &vs[..2000] {
            out.verdict(*ns, 1, v, Some(s), None).expect("verdict");
        }
        let n = allocs_in(|| {
            for (ns, s, v) in &vs[2000..] {
                out.verdict(*ns, 1, v, Some(s), None).expect("verdict");
            }
        });
        // 10 000 samples at 1 kHz of ~0.4 KB (CDR) or ~1 KB (JSON), plus a 30 Hz scene:
        // 5 to 10 chunks of 1 MiB (measured: 17 and 6 allocations; the `mcap` crate's
        // writer made 306 and 556).
        assert!(
            n < 10_000 / 100,
            "{encoding:?}: {n} allocations in 10 000 samples"
        );
        println!("{encoding:?}: {n} allocations in 10 000 samples (events, index growth)");
        out.finish().expect("finish");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
