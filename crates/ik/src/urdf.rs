//! URDF export of a configured biped, so Pinocchio, MuJoCo-based tools (mink), PlaCo and
//! Foxglove load the very model poise uses. Written over [`core::fmt::Write`] (no_std, no
//! allocation of its own).
//!
//! Links: `pelvis` (the CoG frame, the URDF root — floating in Pinocchio with a
//! free-flyer root joint), then per side `s` ∈ {left, right}: revolute joints
//! `s_hip_yaw`, `s_hip_roll`, `s_hip_pitch`, `s_knee`, `s_ankle_pitch`, `s_ankle_roll`
//! (links `s_hip_yaw_link`, `s_hip_roll_link`, `s_thigh`, `s_shank`,
//! `s_ankle_pitch_link`, `s_foot`), fixed frames `s_meta` (F1/F2 of §8.3) and `s_heel`,
//! and `s_toe_link` after the toe joint `s_toe` (revolute, or fixed when
//! [`UrdfOptions::toe_joints`] is false). Joint limits are written from
//! [`crate::JointLimits`]; unbounded joints become `continuous`.

use core::fmt::{self, Write};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::biped::{LEG_AXES, Side};
use crate::com::SegmentMasses;
use crate::limits::JointLimit;
use crate::pose::Axis;
use crate::{Biped, SupportPoint};

/// What to write.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct UrdfOptions<'a> {
    /// `<robot name=…>`.
    pub robot_name: &'a str,
    /// Segment masses for the `<inertial>` elements (cylinder/box inertia
    /// approximations); None writes [`UrdfOptions::tiny_mass`] everywhere.
    pub masses: Option<SegmentMasses>,
    /// Mass given to the massless intermediate links (hip yaw/roll, ankle pitch, toe), kg
    /// — MuJoCo refuses moving bodies without mass.
    pub tiny_mass: f64,
    /// Write the toe joints as revolute (the 14-DOF biped); false makes them fixed (the
    /// 12 joints of the floating-support model).
    pub toe_joints: bool,
    /// `effort` of every joint limit, N·m.
    pub effort: f64,
}

impl Default for UrdfOptions<'_> {
    /// Robot "poise_biped", Winter masses for 1.75 m / 70 kg, tiny mass 1 g, toe joints,
    /// effort 300 N·m.
    fn default() -> Self {
        Self {
            robot_name: "poise_biped",
            masses: SegmentMasses::winter(1.75, 70.0).ok(),
            tiny_mass: 1e-3,
            toe_joints: true,
            effort: 300.0,
        }
    }
}

const JOINT_NAMES: [&str; 6] = [
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
];
const LINK_NAMES: [&str; 6] = [
    "hip_yaw_link",
    "hip_roll_link",
    "thigh",
    "shank",
    "ankle_pitch_link",
    "foot",
];

fn side_name(s: Side) -> &'static str {
    match s {
        Side::Left => "left",
        Side::Right => "right",
    }
}

fn axis_xyz(a: Axis) -> &'static str {
    match a {
        Axis::X => "1 0 0",
        Axis::Y => "0 1 0",
        Axis::Z => "0 0 1",
    }
}

fn v3(w: &mut impl Write, v: &Vector3<f64>) -> fmt::Result {
    write!(w, "{} {} {}", v.x, v.y, v.z)
}

/// `<inertial>` of a mass `m` at `com` with a diagonal inertia (kg·m²).
fn inertial(w: &mut impl Write, m: f64, com: &Vector3<f64>, i: [f64; 3]) -> fmt::Result {
    write!(w, "    <inertial><origin xyz=\"")?;
    v3(w, com)?;
    writeln!(
        w,
        "\" rpy=\"0 0 0\"/><mass value=\"{m}\"/><inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial>",
        i[0], i[1], i[2]
    )
}

/// Inertia of a solid vertical cylinder (length `l`, radius `r`) of mass `m`.
fn cylinder_inertia(m: f64, l: f64, r: f64) -> [f64; 3] {
    let t = m * (3.0 * r * r + l * l) / 12.0;
    [t, t, 0.5 * m * r * r]
}

fn link(
    w: &mut impl Write,
    name: &str,
    body: impl FnOnce(&mut dyn Write) -> fmt::Result,
) -> fmt::Result {
    writeln!(w, "  <link name=\"{name}\">")?;
    body(w)?;
    writeln!(w, "  </link>")
}

fn joint(
    w: &mut impl Write,
    name: &str,
    parent: &str,
    child: &str,
    origin: &Vector3<f64>,
    axis: Option<(Axis, JointLimit, f64)>,
) -> fmt::Result {
    let kind = match axis {
        None => "fixed",
        Some((_, l, _)) if l.lower.is_finite() && l.upper.is_finite() => "revolute",
        Some(_) => "continuous",
    };
    writeln!(w, "  <joint name=\"{name}\" type=\"{kind}\">")?;
    writeln!(
        w,
        "    <parent link=\"{parent}\"/><child link=\"{child}\"/>"
    )?;
    write!(w, "    <origin xyz=\"")?;
    v3(w, origin)?;
    writeln!(w, "\" rpy=\"0 0 0\"/>")?;
    if let Some((a, l, effort)) = axis {
        writeln!(w, "    <axis xyz=\"{}\"/>", axis_xyz(a))?;
        if kind == "revolute" {
            writeln!(
                w,
                "    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"{effort}\"/>",
                l.lower, l.upper, l.max_velocity
            )?;
        } else {
            writeln!(
                w,
                "    <limit velocity=\"{}\" effort=\"{effort}\"/>",
                l.max_velocity
            )?;
        }
    }
    writeln!(w, "  </joint>")
}

/// Writes the URDF of `biped` to `w` (see the module docs for names).
pub fn write_urdf(w: &mut impl Write, biped: &Biped, options: &UrdfOptions<'_>) -> fmt::Result {
    let s = &biped.segments;
    let tiny = options.tiny_mass;
    // Radius of gyration ~3 cm.
    let tiny_i = [tiny * 1e-3; 3];
    let zero = Vector3::zeros();
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<!-- poise-ik biped: segments l1..l8 = {} {} {} {} {} {} {} {}, heel {} (m) -->",
        s.l1, s.l2, s.l3, s.l4, s.l5, s.l6, s.l7, s.l8, s.heel
    )?;
    writeln!(w, "<robot name=\"{}\">", options.robot_name)?;
    let masses = options.masses.map(|m| (m, m.masses()));
    link(w, "pelvis", |w| {
        let hip_w = 2.0 * s.l1;
        let mut ww = Adapter(w);
        writeln!(
            ww,
            "    <visual><origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/><geometry><box size=\"0.12 {} {}\"/></geometry></visual>",
            -0.5 * s.l2,
            hip_w,
            s.l2.max(0.02)
        )?;
        match masses {
            Some((sm, (m_hat, ..))) => {
                let c = sm.local_coms(biped, Side::Left)[0];
                inertial(
                    &mut ww,
                    m_hat,
                    &c,
                    cylinder_inertia(m_hat, 2.0 * sm.hat_com_height.max(0.1), 0.15),
                )
            }
            None => inertial(&mut ww, tiny, &zero, tiny_i),
        }
    })?;
    for side in [Side::Left, Side::Right] {
        let sn = side_name(side);
        let limits = biped.limits.leg(side).to_array();
        let coms = masses.map(|(sm, _)| sm.local_coms(biped, side));
        let mut parent_buf = Name::default();
        parent_buf.set("", "pelvis");
        for k in 0..6 {
            let mut child = Name::default();
            child.set(sn, LINK_NAMES[k]);
            let mut jn = Name::default();
            jn.set(sn, JOINT_NAMES[k]);
            link(w, child.as_str(), |w| {
                let mut ww = Adapter(w);
                let (len, m, com, r) = match (k, masses, coms) {
                    (2, Some((_, (_, mt, _, _))), Some(c)) => (s.l4, mt, c[1], 0.06),
                    (3, Some((_, (_, _, ms, _))), Some(c)) => (s.l5, ms, c[2], 0.045),
                    (5, Some((_, (_, _, _, mf))), Some(c)) => (s.l8, mf, c[3], 0.04),
                    _ => (0.0, tiny, zero, 0.0),
                };
                if k == 2 || k == 3 {
                    let rad = if k == 2 { 0.06 } else { 0.045 };
                    writeln!(
                        ww,
                        "    <visual><origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/><geometry><cylinder radius=\"{rad}\" length=\"{len}\"/></geometry></visual>",
                        -0.5 * len
                    )?;
                }
                if k == 5 {
                    let fl = s.l7 + s.heel;
                    writeln!(
                        ww,
                        "    <visual><origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/><geometry><box size=\"{fl} 0.09 {}\"/></geometry></visual>",
                        0.5 * (s.l7 - s.heel),
                        -0.5 * s.l8,
                        s.l8
                    )?;
                }
                if r > 0.0 {
                    inertial(&mut ww, m, &com, cylinder_inertia(m, len, r))
                } else {
                    inertial(&mut ww, m, &com, tiny_i)
                }
            })?;
            let lim = limits[k];
            joint(
                w,
                jn.as_str(),
                parent_buf.as_str(),
                child.as_str(),
                &biped.joint_offset(side, k),
                Some((LEG_AXES[k], lim, options.effort)),
            )?;
            parent_buf = child;
        }
        // Foot-fixed frames and the toe.
        let mut foot = Name::default();
        foot.set(sn, "foot");
        let mut meta = Name::default();
        meta.set(sn, "meta");
        let mut heel = Name::default();
        heel.set(sn, "heel");
        let mut toe = Name::default();
        toe.set(sn, "toe_link");
        for (n, parent, off) in [
            (&meta, &foot, biped.meta_offset()),
            (&heel, &meta, biped.support_offset(SupportPoint::Heel)),
        ] {
            link(w, n.as_str(), |_| Ok(()))?;
            let mut jn = Name::default();
            jn.set(n.as_str(), "joint");
            joint(w, jn.as_str(), parent.as_str(), n.as_str(), &off, None)?;
        }
        link(w, toe.as_str(), |w| {
            inertial(&mut Adapter(w), tiny, &zero, tiny_i)
        })?;
        let mut tj = Name::default();
        tj.set(sn, "toe");
        let toe_axis =
            options
                .toe_joints
                .then_some((Axis::Y, biped.limits.leg(side).toe, options.effort));
        joint(
            w,
            tj.as_str(),
            meta.as_str(),
            toe.as_str(),
            &biped.support_offset(SupportPoint::Toe),
            toe_axis,
        )?;
    }
    writeln!(w, "</robot>")
}

/// `&mut dyn Write` as a sized `impl Write`.
struct Adapter<'a>(&'a mut dyn Write);

impl Write for Adapter<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.write_str(s)
    }
}

/// A short fixed-capacity name `prefix_suffix` (no allocation).
#[derive(Clone, Copy)]
struct Name {
    buf: [u8; 48],
    len: usize,
}

impl Default for Name {
    fn default() -> Self {
        Self {
            buf: [0; 48],
            len: 0,
        }
    }
}

impl Name {
    fn set(&mut self, prefix: &str, suffix: &str) {
        self.len = 0;
        if !prefix.is_empty() {
            self.push(prefix);
            self.push("_");
        }
        self.push(suffix);
    }

    fn push(&mut self, s: &str) {
        for b in s.bytes() {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
        }
    }

    fn as_str(&self) -> &str {
        core::str::from_utf8(self.buf.get(..self.len).unwrap_or(&[])).unwrap_or("")
    }
}
