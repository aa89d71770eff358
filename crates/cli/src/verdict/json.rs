//! A hand-written JSON writer for [`VerdictMsg`]: the bytes serde_json would write (same
//! key order, shortest round-trip floats by the same `zmij` formatter, the same string
//! escapes), at a fraction of the cost, and without allocating once the buffer has grown.

use super::VerdictMsg;

/// Appends `m` as compact JSON to `out` (not cleared: the caller decides).
pub fn write_json(m: &VerdictMsg<'_>, out: &mut Vec<u8>) {
    let mut j = Json::new(out);
    j.raw(b"{\"timestamp\":{\"sec\":");
    j.uint(m.timestamp.sec);
    j.raw(b",\"nsec\":");
    j.uint(m.timestamp.nsec);
    j.raw(b"},\"source\":");
    j.string(&m.source);
    j.raw(b",\"class\":");
    j.string(&m.class);
    j.raw(b",\"reason\":");
    j.string(&m.reason);
    j.raw(b",\"phase\":");
    j.string(&m.phase);
    j.key_array(b"com", &m.com);
    j.raw(b",\"feet_cop\":[");
    j.array(&m.feet_cop[0]);
    j.raw(b",");
    j.array(&m.feet_cop[1]);
    j.raw(b"]");
    j.key_array(b"saddle_point", &m.saddle_point);
    j.key_num(b"saddle_heading", m.saddle_heading);
    j.key_num(b"cop_distance", m.cop_distance);
    j.key_array(b"com_ss", &m.com_ss);
    j.key_array(b"xcom", &m.xcom);
    j.key_array(b"xcom_ss", &m.xcom_ss);
    j.key_num(b"omega0", m.omega0);
    j.key_num(b"potential_energy", m.potential_energy);
    j.key_num(b"com_margin", m.com_margin);
    j.key_num(b"xcom_margin", m.xcom_margin);
    j.key_array(b"mos_ml", &m.mos_ml);
    j.key_array(b"zmp", &m.zmp);
    j.key_num(b"zmp_margin", m.zmp_margin);
    j.key_array(b"cop", &m.cop);
    j.key_num(b"cop_margin", m.cop_margin);
    j.key_num(b"capture_margin", m.capture_margin);
    j.key_num(b"step_length_required", m.step_length_required);
    j.key_array(b"step_target", &m.step_target);
    j.key_array(b"swing_landing", &m.swing_landing);
    j.raw(b",\"swing_clamped\":");
    j.raw(if m.swing_clamped { b"true" } else { b"false" });
    j.key_num(b"landing_margin", m.landing_margin);
    j.raw(b",\"substitutions\":");
    j.uint(m.substitutions);
    j.raw(b"}");
}

/// A compact JSON writer over a byte buffer (serde_json's formatting of numbers and
/// strings), for the messages poise writes by hand.
pub(crate) struct Json<'a> {
    pub(crate) out: &'a mut Vec<u8>,
    num: zmij::Buffer,
}

impl<'a> Json<'a> {
    /// A writer appending to `out`.
    pub(crate) fn new(out: &'a mut Vec<u8>) -> Self {
        Self {
            out,
            num: zmij::Buffer::new(),
        }
    }
}

impl Json<'_> {
    pub(crate) fn raw(&mut self, b: &[u8]) {
        self.out.extend_from_slice(b);
    }

    pub(crate) fn uint(&mut self, mut x: u32) {
        let mut digits = [0u8; 10];
        let mut i = digits.len();
        loop {
            i -= 1;
            digits[i] = b'0' + (x % 10) as u8;
            x /= 10;
            if x == 0 {
                break;
            }
        }
        self.out.extend_from_slice(&digits[i..]);
    }

    pub(crate) fn num(&mut self, x: Option<f64>) {
        match x {
            // The scene's many zeros and ones (ground z, orientations, colours): the text
            // serde_json writes for them, without the shortest-digits search.
            Some(v) if v.to_bits() == 0 => self.out.extend_from_slice(b"0.0"),
            Some(1.0) => self.out.extend_from_slice(b"1.0"),
            Some(v) if v.is_finite() => {
                let s = self.num.format_finite(v);
                self.out.extend_from_slice(s.as_bytes());
            }
            _ => self.out.extend_from_slice(b"null"),
        }
    }

    fn key(&mut self, k: &[u8]) {
        self.out.extend_from_slice(b",\"");
        self.out.extend_from_slice(k);
        self.out.extend_from_slice(b"\":");
    }

    fn key_num(&mut self, k: &[u8], x: Option<f64>) {
        self.key(k);
        self.num(x);
    }

    fn array(&mut self, xs: &[Option<f64>]) {
        self.out.push(b'[');
        for (i, x) in xs.iter().enumerate() {
            if i > 0 {
                self.out.push(b',');
            }
            self.num(*x);
        }
        self.out.push(b']');
    }

    fn key_array(&mut self, k: &[u8], xs: &[Option<f64>]) {
        self.key(k);
        self.array(xs);
    }

    /// A string with serde_json's escapes: `\"`, `\\`, `\b \f \n \r \t`, other control
    /// characters as `\u00xx`.
    pub(crate) fn string(&mut self, s: &str) {
        const HEX: &[u8; 16] = b"0123456789abcdef";
        self.out.push(b'"');
        let bytes = s.as_bytes();
        let mut start = 0;
        for (i, &b) in bytes.iter().enumerate() {
            let esc: &[u8] = match b {
                b'"' => b"\\\"",
                b'\\' => b"\\\\",
                0x08 => b"\\b",
                0x0c => b"\\f",
                b'\n' => b"\\n",
                b'\r' => b"\\r",
                b'\t' => b"\\t",
                0..0x20 => b"",
                _ => continue,
            };
            self.out.extend_from_slice(&bytes[start..i]);
            start = i + 1;
            if esc.is_empty() {
                self.out.extend_from_slice(b"\\u00");
                self.out.push(HEX[usize::from(b >> 4)]);
                self.out.push(HEX[usize::from(b & 0xf)]);
            } else {
                self.out.extend_from_slice(esc);
            }
        }
        self.out.extend_from_slice(&bytes[start..]);
        self.out.push(b'"');
    }
}
