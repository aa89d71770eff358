//! Runs the reference scenario of issue 3 through the preview controller and prints CSV
//! `t,zmp_ref_x,zmp_ref_y,com_x,com_y,zmp_x,zmp_y` (s, m): 10 footsteps of 0.3 m, width
//! 0.2 m, SS 0.7 s, DS 0.1 s, 2 s stands, z_c 0.8 m, T 5 ms, N_L 320, Q_e 1, Q_x 0, R 1e-6.
//! `cargo run -p poise-zmp --example preview_walk > walk.csv`

use std::io::Write;

use nalgebra::Vector2;
use poise_zmp::{
    FootPose, FootstepPlan, GaitTiming, PreviewController, PreviewSettings, Side, straight_walk,
};

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut buf = [FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    let steps = straight_walk(10, 0.3, 0.2, Side::Right, &mut buf)?;
    let plan = FootstepPlan::new(steps, GaitTiming::default(), Vector2::zeros())?;
    let s = PreviewSettings::default();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, plan.zmp_at(0.0))?);
    let mut stream = plan.stream(s.dt);
    ctl.prime(&mut stream);
    let out = std::io::stdout();
    let mut w = std::io::BufWriter::new(out.lock());
    writeln!(w, "t,zmp_ref_x,zmp_ref_y,com_x,com_y,zmp_x,zmp_y")?;
    for k in 0..plan.sample_count(s.dt)? {
        let o = ctl.step(stream.next().unwrap_or_default())?;
        writeln!(
            w,
            "{:.3},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            k as f64 * s.dt,
            o.zmp_ref.x,
            o.zmp_ref.y,
            o.com.x,
            o.com.y,
            o.zmp.x,
            o.zmp.y
        )?;
    }
    Ok(())
}
