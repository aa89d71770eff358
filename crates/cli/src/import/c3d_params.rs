//! A minimal reader of the C3D parameter section, for the one thing c3dio 0.8 drops:
//! `EVENT:TIMES` (its parser takes `len % 2` pairs instead of `len / 2`).
//!
//! Layout (C3D user guide): the parameter section starts at block `byte[0]` of the
//! header (512-byte blocks, from 1); after a 4-byte header (byte 3: processor, 84 Intel,
//! 85 DEC, 86 MIPS) come records `name_len:i8, group_id:i8, name, next:u16`, then for a
//! parameter (`group_id > 0`) `type:i8, ndims:u8, dims[ndims]:u8, data`. A group record
//! has `group_id < 0` and id `-group_id`.

/// A parameter's type code (−1 char, 1 byte, 2 int16, 4 float), dimensions and raw data.
#[derive(Clone, Debug, PartialEq)]
pub struct RawParam<'a> {
    /// Element size in bytes, signed as in the file (−1 for characters).
    pub kind: i8,
    /// Dimensions.
    pub dims: Vec<usize>,
    /// Raw bytes.
    pub data: &'a [u8],
    /// Processor type (84 Intel, 85 DEC, 86 MIPS).
    pub processor: u8,
}

/// Finds `GROUP:NAME` (case-insensitive); `None` when absent or the section is malformed.
#[must_use]
pub fn find_param<'a>(bytes: &'a [u8], group: &str, name: &str) -> Option<RawParam<'a>> {
    let start = 512 * usize::from(*bytes.first()?).checked_sub(1)?;
    let processor = *bytes.get(start + 3)?;
    let mut pos = start + 4;
    let mut group_id: Option<i8> = None;
    let mut params = Vec::new();
    loop {
        let name_len = usize::from(i8::from_le_bytes([*bytes.get(pos)?]).unsigned_abs());
        let id = i8::from_le_bytes([*bytes.get(pos + 1)?]);
        if name_len == 0 {
            break;
        }
        let rec_name = bytes.get(pos + 2..pos + 2 + name_len)?;
        let next_at = pos + 2 + name_len;
        let next = bytes.get(next_at..next_at + 2)?;
        let next = if processor == 86 {
            u16::from_be_bytes([next[0], next[1]])
        } else {
            u16::from_le_bytes([next[0], next[1]])
        };
        let body = next_at + 2;
        if id < 0 && rec_name.eq_ignore_ascii_case(group.as_bytes()) {
            group_id = Some(-id);
        } else if id > 0 && rec_name.eq_ignore_ascii_case(name.as_bytes()) {
            params.push((id, body));
        }
        if next == 0 {
            break;
        }
        pos = next_at + usize::from(next);
    }
    let gid = group_id?;
    let &(_, body) = params.iter().find(|(id, _)| *id == gid)?;
    let kind = i8::from_le_bytes([*bytes.get(body)?]);
    let ndims = usize::from(*bytes.get(body + 1)?);
    let dims: Vec<usize> = bytes
        .get(body + 2..body + 2 + ndims)?
        .iter()
        .map(|&d| usize::from(d))
        .collect();
    let count: usize = dims.iter().product::<usize>().max(usize::from(ndims == 0));
    let size = count.checked_mul(usize::from(kind.unsigned_abs()))?;
    let data_at = body + 2 + ndims;
    Some(RawParam {
        kind,
        dims,
        data: bytes.get(data_at..data_at.checked_add(size)?)?,
        processor,
    })
}

impl RawParam<'_> {
    /// The data as floats (type 4), in the file's processor format.
    #[must_use]
    pub fn floats(&self) -> Vec<f32> {
        if self.kind != 4 {
            return Vec::new();
        }
        self.data
            .chunks_exact(4)
            .map(|b| match self.processor {
                86 => f32::from_be_bytes([b[0], b[1], b[2], b[3]]),
                // DEC F-float: 16-bit words swapped, exponent bias 2 higher than IEEE.
                85 => f32::from_le_bytes([b[2], b[3], b[0], b[1]]) / 4.0,
                _ => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            })
            .collect()
    }

    /// The data as strings (type −1, dims `[len, n]`), trimmed.
    #[must_use]
    pub fn strings(&self) -> Vec<String> {
        if self.kind != -1 {
            return Vec::new();
        }
        let len = self.dims.first().copied().unwrap_or(self.data.len()).max(1);
        self.data
            .chunks(len)
            .map(|c| String::from_utf8_lossy(c).trim().to_owned())
            .collect()
    }
}
