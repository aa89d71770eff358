//! `poise/msg/Verdict`: the verdict as a ROS 2 CDR message (little endian, XCDR1).
//!
//! Same fields and names as the JSON `poise.Verdict`; `feet_cop` is flattened to four
//! numbers (left x, left y, right x, right y) because `ros2msg` has no nested arrays, and
//! a value that was not computed is NaN (JSON writes `null`). The two fields that are not
//! `float64` come last, so no padding sits between the numbers.

use std::borrow::Cow;

use super::VerdictMsg;
use crate::cdr::{CdrError, CdrReader, CdrWriter};
use crate::schema::Time;
use poise::{Sample, Verdict};

/// The `ros2msg` schema text of `poise/msg/Verdict`, as written into MCAP schema records.
pub const VERDICT_ROS2MSG: &str = "\
# poise/msg/Verdict: the balance verdict of one input sample (poise::Assessor::assess).
# Task-space frame (x forward, y left, z up), SI units. NaN: not computed (see class, reason).
builtin_interfaces/Time timestamp  # log time of the input sample
string source                      # topic of the input sample
string class                       # stable, marginal, step_required, unrecoverable, invalid_input
string reason                      # snake case; detail after a colon, e.g. missing_marker:left_heel
string phase                       # unknown, double, left_single, right_single, flight
float64[3] com                     # CoM of the sample, m
float64[4] feet_cop                # left x, left y, right x, right y extrapolated CoP, m
float64[2] saddle_point            # saddle point s0, m (Tiseo 2018 eq. A.5)
float64 saddle_heading             # heading of x_SS, rad (eq. 1)
float64 cop_distance               # distance between the extrapolated CoPs, m
float64[2] com_ss                  # CoM in the saddle frame, m
float64[2] xcom                    # extrapolated CoM c + v/omega0, m (Hof 2005)
float64[2] xcom_ss                 # XCoM in the saddle frame, m
float64 omega0                     # sqrt(g/l), 1/s
float64 potential_energy           # U = M g h_CoM, J (eq. 2-3)
float64 com_margin                 # CoM to BoS border, m, + inside (eq. 9)
float64 xcom_margin                # XCoM to BoS border, m, + inside (eq. 9)
float64[2] mos_ml                  # mediolateral MoS of the left, right foot, m (Hof 2007)
float64[2] zmp                     # cart-table ZMP, m
float64 zmp_margin                 # ZMP to support polygon, m, + inside
float64[2] cop                     # measured CoP, m
float64 cop_margin                 # measured CoP to support polygon, m, + inside
float64 capture_margin             # capture point to support polygon, m, + inside
float64 step_length_required       # m
float64[2] step_target             # where the step must land, m
float64[2] swing_landing           # planned landing of the swing foot (eq. 7), m
float64 landing_margin             # XCoM margin after the planned landing, m
uint32 substitutions               # marker substitutions, bit set (legend: poise.Verdict JSON Schema)
bool swing_clamped                 # whether eq. 7 was clamped
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
";

fn num(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

fn opt(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Encodes `m` as `poise/msg/Verdict` CDR into `w` (cleared first; no allocation once
/// `w` has grown to a message's size).
pub fn encode_cdr(m: &VerdictMsg<'_>, w: &mut CdrWriter) {
    let w = w.start();
    w.i32(i32::try_from(m.timestamp.sec).unwrap_or(i32::MAX))
        .u32(m.timestamp.nsec)
        .string(&m.source)
        .string(&m.class)
        .string(&m.reason)
        .string(&m.phase);
    // The 36 float64 fields lie back to back: one aligned block.
    let p = |x: [Option<f64>; 2]| [num(x[0]), num(x[1])];
    let [c0, c1, c2] = m.com.map(num);
    let ([l0, l1], [r0, r1]) = (p(m.feet_cop[0]), p(m.feet_cop[1]));
    let [s0, s1] = p(m.saddle_point);
    let [cs0, cs1] = p(m.com_ss);
    let [x0, x1] = p(m.xcom);
    let [xs0, xs1] = p(m.xcom_ss);
    let [mo0, mo1] = p(m.mos_ml);
    let [z0, z1] = p(m.zmp);
    let [cp0, cp1] = p(m.cop);
    let [st0, st1] = p(m.step_target);
    let [sw0, sw1] = p(m.swing_landing);
    w.f64s(&[
        c0,
        c1,
        c2,
        l0,
        l1,
        r0,
        r1,
        s0,
        s1,
        num(m.saddle_heading),
        num(m.cop_distance),
        cs0,
        cs1,
        x0,
        x1,
        xs0,
        xs1,
        num(m.omega0),
        num(m.potential_energy),
        num(m.com_margin),
        num(m.xcom_margin),
        mo0,
        mo1,
        z0,
        z1,
        num(m.zmp_margin),
        cp0,
        cp1,
        num(m.cop_margin),
        num(m.capture_margin),
        num(m.step_length_required),
        st0,
        st1,
        sw0,
        sw1,
        num(m.landing_margin),
    ])
    .u32(m.substitutions)
    .bool(m.swing_clamped);
}

/// [`encode_cdr`] of `VerdictMsg::new(log_ns, source, v, sample, Some(reason))`, the same
/// bytes, straight from the verdict (no intermediate message with its `Option`s), into
/// `w` (cleared first). See [`append_verdict_cdr`].
pub fn encode_verdict_cdr(
    log_ns: u64,
    source: &str,
    v: &Verdict,
    sample: Option<&Sample>,
    reason: &str,
    w: &mut CdrWriter,
) {
    let buf = w.clear();
    append_verdict_cdr(log_ns, source, v, sample, reason, buf);
}

/// Copies `bytes` to `m[at..]` (sized by the caller) and returns the offset after them.
fn put(m: &mut [u8], at: usize, bytes: &[u8]) -> usize {
    let end = at + bytes.len();
    if let Some(slot) = m.get_mut(at..end) {
        slot.copy_from_slice(bytes);
    }
    end
}

/// The `poise/msg/Verdict` CDR message of [`encode_verdict_cdr`], appended to `out` as
/// it stands (the message's alignment counts from where it starts): the per-sample path
/// of `poise assess`, which encodes straight into the MCAP chunk. The layout is worked
/// out first, the message's bytes are added zeroed in one step (the padding is then
/// already in place) and each field is stored at its offset.
pub fn append_verdict_cdr(
    log_ns: u64,
    source: &str,
    v: &Verdict,
    sample: Option<&Sample>,
    reason: &str,
    out: &mut Vec<u8>,
) {
    let strings = [
        source,
        super::class_name(v.class),
        reason,
        super::phase_name(v.phase),
    ];
    // Offsets from the message start; the CDR body (what alignment counts) begins after
    // the 4-byte encapsulation header, so 4-alignment of body and message coincide and
    // 8-alignment of the body is 4 mod 8 of the message.
    let mut end: usize = 4 + 8; // header, timestamp
    for s in strings {
        end = end.next_multiple_of(4) + 4 + s.len() + 1;
    }
    let numbers = (end - 4).next_multiple_of(8) + 4;
    // 36 float64, then (4-aligned after them) the uint32 and the bool.
    let total = numbers + 36 * 8 + 4 + 1;
    let start = out.len();
    out.resize(start + total, 0);
    let Some(m) = out.get_mut(start..) else {
        return;
    };
    let t = Time::from_nanos(log_ns);
    let mut at = put(m, 0, &[0, 1, 0, 0]);
    at = put(
        m,
        at,
        &i32::try_from(t.sec).unwrap_or(i32::MAX).to_le_bytes(),
    );
    at = put(m, at, &t.nsec.to_le_bytes());
    for s in strings {
        at = at.next_multiple_of(4);
        let len = u32::try_from(s.len() + 1).unwrap_or(u32::MAX);
        at = put(m, at, &len.to_le_bytes());
        at = put(m, at, s.as_bytes()) + 1; // the NUL is already there
    }
    // Not computed (non-finite) is NaN, as `encode_cdr` writes a `None`. `x · 0` is ±0
    // for every finite `x` and NaN for ∞ and NaN: `is_finite` as a multiply and a compare
    // (no sign-mask and integer compare per number): −48 instructions per verdict,
    // callgrind of `poise assess` on 2·10⁴ samples.
    let n = |x: f64| if x * 0.0 == 0.0 { x } else { f64::NAN };
    let (com, feet) = match sample {
        Some(s) => (
            [s.com.x, s.com.y, s.com.z],
            [
                s.feet[0].cop.x,
                s.feet[0].cop.y,
                s.feet[1].cop.x,
                s.feet[1].cop.y,
            ],
        ),
        None => ([f64::NAN; 3], [f64::NAN; 4]),
    };
    let values = [
        com[0],
        com[1],
        com[2],
        feet[0],
        feet[1],
        feet[2],
        feet[3],
        v.saddle_point[0],
        v.saddle_point[1],
        v.saddle_heading,
        v.cop_distance,
        v.com_ss[0],
        v.com_ss[1],
        v.xcom[0],
        v.xcom[1],
        v.xcom_ss[0],
        v.xcom_ss[1],
        v.omega0,
        v.potential_energy,
        v.com_margin,
        v.xcom_margin,
        v.mos_ml[0],
        v.mos_ml[1],
        v.zmp[0],
        v.zmp[1],
        v.zmp_margin,
        v.cop[0],
        v.cop[1],
        v.cop_margin,
        v.capture_margin,
        v.step_length_required,
        v.step_target[0],
        v.step_target[1],
        v.swing_landing[0],
        v.swing_landing[1],
        v.landing_margin,
    ];
    if let Some(block) = m.get_mut(numbers..numbers + 36 * 8) {
        for (b, x) in block.chunks_exact_mut(8).zip(values) {
            b.copy_from_slice(&n(x).to_le_bytes());
        }
    }
    let at = put(m, numbers + 36 * 8, &v.substitutions.0.to_le_bytes());
    put(m, at, &[u8::from(v.swing_clamped)]);
}

/// Decodes a `poise/msg/Verdict` CDR message (either byte order), borrowing its strings.
/// NaN and infinities come back as `None`, as in the JSON form.
///
/// # Errors
/// A [`CdrError`] when the bytes are not such a message.
pub fn decode_cdr(data: &[u8]) -> Result<VerdictMsg<'_>, CdrError> {
    let mut r = CdrReader::new(data)?;
    let sec = r.i32("timestamp.sec")?;
    let nsec = r.u32("timestamp.nanosec")?;
    let mut s = |f| r.string(f).map(Cow::Borrowed);
    let (source, class, reason, phase) = (s("source")?, s("class")?, s("reason")?, s("phase")?);
    let mut f = |name| r.f64(name).map(opt);
    let com = [f("com")?, f("com")?, f("com")?];
    let feet_cop = [
        [f("feet_cop")?, f("feet_cop")?],
        [f("feet_cop")?, f("feet_cop")?],
    ];
    let saddle_point = [f("saddle_point")?, f("saddle_point")?];
    let saddle_heading = f("saddle_heading")?;
    let cop_distance = f("cop_distance")?;
    let com_ss = [f("com_ss")?, f("com_ss")?];
    let xcom = [f("xcom")?, f("xcom")?];
    let xcom_ss = [f("xcom_ss")?, f("xcom_ss")?];
    let omega0 = f("omega0")?;
    let potential_energy = f("potential_energy")?;
    let com_margin = f("com_margin")?;
    let xcom_margin = f("xcom_margin")?;
    let mos_ml = [f("mos_ml")?, f("mos_ml")?];
    let zmp = [f("zmp")?, f("zmp")?];
    let zmp_margin = f("zmp_margin")?;
    let cop = [f("cop")?, f("cop")?];
    let cop_margin = f("cop_margin")?;
    let capture_margin = f("capture_margin")?;
    let step_length_required = f("step_length_required")?;
    let step_target = [f("step_target")?, f("step_target")?];
    let swing_landing = [f("swing_landing")?, f("swing_landing")?];
    let landing_margin = f("landing_margin")?;
    let substitutions = r.u32("substitutions")?;
    let swing_clamped = r.bool("swing_clamped")?;
    Ok(VerdictMsg {
        timestamp: Time {
            sec: u32::try_from(sec).unwrap_or(0),
            nsec,
        },
        source,
        class,
        reason,
        phase,
        com,
        feet_cop,
        saddle_point,
        saddle_heading,
        cop_distance,
        com_ss,
        xcom,
        xcom_ss,
        omega0,
        potential_energy,
        com_margin,
        xcom_margin,
        mos_ml,
        zmp,
        zmp_margin,
        cop,
        cop_margin,
        capture_margin,
        step_length_required,
        step_target,
        swing_landing,
        swing_clamped,
        landing_margin,
        substitutions,
    })
}
