//! The fast BodyState decoder against `serde_json` (`float_roundtrip`): same values bit
//! for bit whenever the fast path answers, same result and error text always.

use proptest::prelude::*;

use super::{compact, decode_body_state_json, fast};
use crate::schema::{BodyState, FootState, Time, Vec3};

/// Every number of a state as bits (so 0.0 and -0.0 differ), and the rest.
fn bits(b: &BodyState) -> (Vec<Option<[u64; 3]>>, Time, String, [bool; 2]) {
    let v = |v: Option<Vec3>| v.map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]);
    (
        vec![v(b.com), v(b.com_velocity), v(b.left.cop), v(b.right.cop)],
        b.timestamp,
        b.frame_id.clone(),
        [b.left.contact, b.right.contact],
    )
}

fn serde(data: &[u8]) -> Result<BodyState, String> {
    serde_json::from_slice(data).map_err(|e| e.to_string())
}

/// The fast path, when it answers, agrees with serde; the public decoder always does.
fn agree(text: &str) {
    let want = serde(text.as_bytes());
    if let Some(got) = fast(text.as_bytes()) {
        let w = want
            .as_ref()
            .unwrap_or_else(|e| panic!("fast accepted, serde: {e}: {text}"));
        assert_eq!(bits(&got), bits(w), "{text}");
    }
    match (decode_body_state_json(text.as_bytes()), want) {
        (Ok(a), Ok(b)) => assert_eq!(bits(&a), bits(&b), "{text}"),
        (Err(a), Err(b)) => assert_eq!(a, b, "{text}"),
        (a, b) => panic!("{text}: {a:?} vs {b:?}"),
    }
}

/// A number written in one of several ways JSON allows.
fn number_text(x: f64, style: u8) -> String {
    match style % 5 {
        0 => serde_json::to_string(&x).unwrap_or_default(), // shortest round trip
        1 => format!("{x:e}"),
        2 => format!("{x:.20}"),
        3 => format!("{:.3}", x),
        _ => format!("{:E}", x * 1e-7),
    }
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -2.0f64..2.0,
        Just(0.0),
        Just(-0.0),
        (-30i32..30, 0u64..1_000_000_000).prop_map(|(e, m)| m as f64 * 10f64.powi(e)),
    ]
}

fn vec3_text(v: [f64; 3], style: u8, ws: &str) -> String {
    format!(
        "{{{ws}\"x\"{ws}:{ws}{}{ws},\"y\":{},{ws}\"z\":{}}}",
        number_text(v[0], style),
        number_text(v[1], style.wrapping_add(1)),
        number_text(v[2], style.wrapping_add(2)),
    )
}

prop_compose! {
    fn body_text()(
        sec in any::<u32>(), nsec in 0u32..1_000_000_000,
        com in proptest::option::of(proptest::array::uniform3(any_f64())),
        vel in proptest::option::weighted(0.8, proptest::array::uniform3(any_f64())),
        lcop in proptest::array::uniform3(any_f64()),
        rcop in proptest::option::of(proptest::array::uniform3(any_f64())),
        contact in any::<[bool; 2]>(),
        style in any::<u8>(),
        ws in prop_oneof![Just(""), Just(" "), Just("\n\t "), Just("\r\n")],
        order in any::<bool>(),
        drop_vel in any::<bool>(),
        frame in prop_oneof![Just(""), Just("world"), Just("odom\\n"), Just("\u{e9}")],
    ) -> String {
        let opt = |v: Option<[f64; 3]>, s: u8| v.map_or("null".to_owned(), |v| vec3_text(v, s, ws));
        let ts = format!("{{\"sec\":{ws}{sec},{ws}\"nsec\":{nsec}}}");
        let left = format!("{{\"cop\":{},\"contact\":{}}}", vec3_text(lcop, style, ws), contact[0]);
        let right = match rcop {
            Some(c) => format!("{{\"contact\":{},{ws}\"cop\":{}}}", contact[1], vec3_text(c, style, ws)),
            None => format!("{{\"contact\":{}}}", contact[1]),
        };
        let vel = if drop_vel { String::new() } else { format!(",\"com_velocity\":{}", opt(vel, style)) };
        if order {
            format!("{ws}{{\"timestamp\":{ts},\"frame_id\":\"{frame}\",\"com\":{}{vel},{ws}\"left\":{left},\"right\":{right}}}{ws}", opt(com, style))
        } else {
            format!("{{\"right\":{right},\"left\":{left},{ws}\"com\":{}{vel},\"frame_id\":\"{frame}\",\"timestamp\":{ts}}}", opt(com, style))
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn fast_decoder_matches_serde_bit_for_bit(text in body_text()) {
        agree(&text);
        // The common form must take the fast path.
        if !text.contains('\\') && text.is_ascii() {
            prop_assert!(fast(text.as_bytes()).is_some(), "{}", text);
        }
    }

    #[test]
    fn serde_json_output_takes_the_compact_path(
        sec in any::<u32>(), nsec in any::<u32>(),
        v in proptest::array::uniform12(any_f64()),
        some in any::<[bool; 4]>(), contact in any::<[bool; 2]>(),
        frame in prop_oneof![Just(""), Just("world"), Just("a\"b"), Just("\u{e9}t")],
    ) {
        let v3 = |i: usize| some[i / 3].then(|| Vec3::new(v[i], v[i + 1], v[i + 2]));
        let b = BodyState {
            timestamp: Time { sec, nsec },
            frame_id: frame.to_owned(),
            com: v3(0),
            com_velocity: v3(3),
            left: FootState { cop: v3(6), contact: contact[0] },
            right: FootState { cop: v3(9), contact: contact[1] },
        };
        let text = serde_json::to_string(&b).expect("json");
        agree(&text);
        if !frame.contains('"') {
            let got = compact(text.as_bytes());
            prop_assert!(got.is_some(), "{}", text);
            prop_assert_eq!(bits(&got.unwrap_or_default()), bits(&b));
        }
    }

    #[test]
    fn damaged_text_gives_serdes_result_and_error(text in body_text(), at in any::<prop::sample::Index>(), byte in any::<u8>(), cut in any::<bool>()) {
        let mut bytes = text.into_bytes();
        let i = at.index(bytes.len());
        if cut { bytes.truncate(i) } else { bytes[i] = byte }
        if let Ok(text) = String::from_utf8(bytes) {
            agree(&text);
        }
    }

    #[test]
    fn digit_strings_round_like_serde(int in "-?(0|[1-9][0-9]{0,25})", frac in "(\\.[0-9]{1,30})?", exp in "([eE][+-]?[0-9]{1,3})?") {
        let n = format!("{int}{frac}{exp}");
        agree(&format!("{{\"timestamp\":{{\"sec\":1,\"nsec\":2}},\"frame_id\":\"\",\"com\":{{\"x\":{n},\"y\":0,\"z\":1}},\"left\":{{\"contact\":true}},\"right\":{{\"contact\":false}}}}"));
    }
}

#[test]
fn edge_numbers_and_bad_inputs_agree_with_serde() {
    let with = |x: &str| {
        format!(
            "{{\"timestamp\":{{\"sec\":0,\"nsec\":0}},\"frame_id\":\"\",\"com\":{{\"x\":{x},\"y\":0,\"z\":1}},\"left\":{{\"contact\":true}},\"right\":{{\"contact\":false}}}}"
        )
    };
    for x in [
        "0",
        "-0",
        "-0.0",
        "0e400",
        "-0e-400",
        "1e-400",
        "1e308",
        "1.7976931348623157e308",
        "1.7976931348623159e308",
        "1e309",
        "4.9e-324",
        "2.4703282292062327e-324",
        "2.2250738585072011e-308",
        "9007199254740993",
        "123456789012345678901234567890",
        "0.1000000000000000055511151231257827",
        "1e22",
        "1e23",
        "9007199254740992e22",
        // Exponent digit runs long enough to overflow an i64 if read naively (the short
        // path must hand them to the general one, not panic).
        "1.5e00000000000000000000000001",
        "2e-99999999999999999999999999999",
        "3.25E+123456789012345678901234567890",
        "01",
        "1.",
        ".5",
        "+1",
        "1e",
        "--1",
        "1.e5",
        "NaN",
        "Infinity",
        "true",
        "null",
        "\"1\"",
    ] {
        agree(&with(x));
    }
    let good = with("0.5");
    assert!(fast(good.as_bytes()).is_some());
    for bad in [
        "",
        "{}",
        "null",
        "[]",
        &good[..good.len() - 1],
        &format!("{good}x"),
        &good.replace("\"sec\":0", "\"sec\":-1"),
        &good.replace("\"sec\":0", "\"sec\":1.5"),
        &good.replace("\"sec\":0", "\"sec\":4294967296"),
        &good.replace("\"nsec\":0", "\"nsec\":0,\"nsec\":1"),
        &good.replace("\"frame_id\":\"\",", ""),
        &good.replace(
            "\"frame_id\":\"\",",
            "\"frame_id\":\"\",\"extra\":[1,{\"a\":null}],",
        ),
        &good.replace("\"z\":1", "\"z\":1,\"w\":2"),
        &good.replace(",\"z\":1", ""),
        &good.replace("\"contact\":true", "\"contact\":1"),
        &good.replace("{\"contact\":true}", "{}"),
        &good.replace("\"com\":", "\"co\\u006d\":"),
    ] {
        agree(bad);
    }
    // A field serde ignores is also read right (through serde).
    let extra = good.replace("\"frame_id\":\"\",", "\"frame_id\":\"\",\"extra\":1,");
    assert!(fast(extra.as_bytes()).is_none());
    assert!(decode_body_state_json(extra.as_bytes()).is_ok());
    let _ = FootState::default();
}

proptest! {
    /// The exact integer rounding of m·10^e equals core's correctly rounded parser, bit
    /// for bit, over every u64 mantissa (17–20 digits and short ones) and its exponents.
    #[test]
    fn exact_decimal_rounding_is_cores_parser(
        m in prop_oneof![any::<u64>(), 1u64 << 53..100_000_000_000_000_000, 0u64..1000],
        e in -27i64..=27,
    ) {
        let want: f64 = format!("{m}e{e}").parse().expect("parses");
        let got = crate::assess::json_scan::exact_decimal(m, e).expect("in range");
        prop_assert_eq!(got.to_bits(), want.to_bits(), "{}e{}", m, e);
    }
}

/// Ties and near-ties of the exact rounding: the halfway points between neighbouring
/// doubles, written out in decimal, and one unit of the last digit either side.
#[test]
fn exact_decimal_rounds_halfway_cases_to_even() {
    assert_eq!(crate::assess::json_scan::exact_decimal(5, -28), None);
    assert_eq!(crate::assess::json_scan::exact_decimal(5, 28), None);
    // 2^53 + 1 is halfway between 2^53 and 2^53 + 2: ties to even (2^53); +1 past it up.
    let tie = (1u64 << 53) + 1;
    for (m, e) in [(tie, 0), (tie * 10, -1), (tie * 1000, -3)] {
        let got = crate::assess::json_scan::exact_decimal(m, e).expect("in range");
        assert_eq!(got, 9_007_199_254_740_992.0, "{m}e{e}");
    }
    let got = crate::assess::json_scan::exact_decimal(tie * 1000 + 1, -3).expect("in range");
    assert_eq!(got, 9_007_199_254_740_994.0);
    // 0.1 + half an ulp of 0.1, in 20 digits, both sides.
    for m in [1_000_000_000_000_000_055u64, 1_000_000_000_000_000_056] {
        let want: f64 = format!("{m}e-19").parse().expect("parses");
        let got = crate::assess::json_scan::exact_decimal(m, -19).expect("in range");
        assert_eq!(got.to_bits(), want.to_bits(), "{m}");
    }
}
