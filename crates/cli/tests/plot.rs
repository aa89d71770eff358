//! `poise plot` draws PNG and SVG figures from a verdict log.

mod common;

use common::*;

#[test]
fn plots_png_and_svg_from_verdicts() {
    let dir = tmp("plot");
    let v = dir.join("v.mcap");
    let ex = repo().join("examples/treadmill_events.mcap");
    let o = run(&[
        "assess",
        ex.to_str().unwrap(),
        "-o",
        v.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The figure's outlines come from the scene: CDR (the default) and JSON give the same.
    let vj = dir.join("vj.mcap");
    let o = run(&[
        "assess",
        ex.to_str().unwrap(),
        "-o",
        vj.to_str().unwrap(),
        "-q",
        "--verdict-encoding",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cdr = poise_cli::plot::read_series(&v).expect("CDR log");
    let json = poise_cli::plot::read_series(&vj).expect("JSON log");
    assert_eq!(cdr.outlines.len(), json.outlines.len());
    assert!(
        cdr.outlines
            .iter()
            .filter(|o| !o.bos.is_empty() && !o.support.is_empty())
            .count()
            > cdr.outlines.len() / 2,
        "outlines drawn"
    );
    for (c, j) in cdr.outlines.iter().zip(&json.outlines) {
        assert_eq!((c.t, c.class), (j.t, j.class));
        assert_eq!(c.bos, j.bos, "BoS at {}", c.t);
        assert_eq!(c.support, j.support, "support at {}", c.t);
    }
    for ext in ["png", "svg"] {
        let fig = dir.join(format!("fig.{ext}"));
        let o = run(&["plot", v.to_str().unwrap(), "-o", fig.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let bytes = std::fs::read(&fig).expect("figure");
        assert!(bytes.len() > 20_000, "{ext}: {} bytes", bytes.len());
        if ext == "png" {
            assert_eq!(&bytes[1..4], b"PNG");
        } else {
            let text = String::from_utf8_lossy(&bytes);
            assert!(text.contains("<svg") && text.contains("BoS margin"));
        }
    }
    // A log without verdicts is refused with a message.
    let o = run(&[
        "plot",
        ex.to_str().unwrap(),
        "-o",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("no poise.Verdict messages"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("x.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
