//! Minimal NumPy `.npy` / `.npz` reading and writing: little-endian `f2`, `f4`, `f8`, `i4`, `i8`,
//! `u1`, `u4` and unicode `U<n>` arrays in C order, inside a (deflated) zip archive, exactly as
//! `numpy.savez_compressed` writes them and `numpy.load` reads them. Only what airwake tables
//! need; the format is specified in the NumPy NEP 1 ("A simple file format for NumPy arrays").

use std::collections::BTreeMap;
use std::io::{Read, Seek, Write};

/// Element data of one array.
#[derive(Debug, Clone, PartialEq)]
pub enum NpyData {
    /// IEEE 754 binary16 (`<f2`), kept as its bit patterns.
    F16(Vec<u16>),
    F32(Vec<f32>),
    F64(Vec<f64>),
    I32(Vec<i32>),
    I64(Vec<i64>),
    U8(Vec<u8>),
    U32(Vec<u32>),
    /// Fixed-width unicode strings (`<U n`), one per element.
    Str(Vec<String>),
}

/// One array: its shape (empty for a 0-d scalar) and its elements in C order.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    pub shape: Vec<usize>,
    pub data: NpyData,
}

impl NpyArray {
    pub fn scalar_f64(v: f64) -> Self {
        Self {
            shape: vec![],
            data: NpyData::F64(vec![v]),
        }
    }
    pub fn scalar_i64(v: i64) -> Self {
        Self {
            shape: vec![],
            data: NpyData::I64(vec![v]),
        }
    }
    pub fn vec_f64(v: &[f64]) -> Self {
        Self {
            shape: vec![v.len()],
            data: NpyData::F64(v.to_vec()),
        }
    }
    pub fn vec_i64(v: &[i64]) -> Self {
        Self {
            shape: vec![v.len()],
            data: NpyData::I64(v.to_vec()),
        }
    }
    pub fn f32_nd(shape: Vec<usize>, v: Vec<f32>) -> Self {
        Self {
            shape,
            data: NpyData::F32(v),
        }
    }
    pub fn string(s: &str) -> Self {
        Self {
            shape: vec![],
            data: NpyData::Str(vec![s.to_owned()]),
        }
    }
    /// Number of elements the shape implies.
    pub fn shape_len(&self) -> usize {
        self.shape.iter().product()
    }
    /// Number of elements stored.
    pub fn len(&self) -> usize {
        match &self.data {
            NpyData::F16(v) => v.len(),
            NpyData::F32(v) => v.len(),
            NpyData::F64(v) => v.len(),
            NpyData::I32(v) => v.len(),
            NpyData::I64(v) => v.len(),
            NpyData::U8(v) => v.len(),
            NpyData::U32(v) => v.len(),
            NpyData::Str(v) => v.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// All elements as `f64` (numbers only).
    pub fn to_f64(&self) -> Option<Vec<f64>> {
        Some(match &self.data {
            NpyData::F16(v) => v
                .iter()
                .map(|&x| half::f16::from_bits(x).to_f64())
                .collect(),
            NpyData::F32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::F64(v) => v.clone(),
            NpyData::I32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::I64(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U8(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::U32(v) => v.iter().map(|&x| x as f64).collect(),
            NpyData::Str(_) => return None,
        })
    }
    /// All elements as `i64` (integers only).
    pub fn to_i64(&self) -> Option<Vec<i64>> {
        Some(match &self.data {
            NpyData::I32(v) => v.iter().map(|&x| x as i64).collect(),
            NpyData::I64(v) => v.clone(),
            NpyData::U8(v) => v.iter().map(|&x| x as i64).collect(),
            NpyData::U32(v) => v.iter().map(|&x| x as i64).collect(),
            _ => return None,
        })
    }
    fn descr(&self) -> String {
        match &self.data {
            NpyData::F16(_) => "<f2".into(),
            NpyData::F32(_) => "<f4".into(),
            NpyData::F64(_) => "<f8".into(),
            NpyData::I32(_) => "<i4".into(),
            NpyData::I64(_) => "<i8".into(),
            NpyData::U8(_) => "|u1".into(),
            NpyData::U32(_) => "<u4".into(),
            NpyData::Str(v) => {
                let n = v
                    .iter()
                    .map(|s| s.chars().count())
                    .max()
                    .unwrap_or(0)
                    .max(1);
                format!("<U{n}")
            }
        }
    }
}

/// Errors of `.npy`/`.npz` parsing (without a file name; the caller adds it).
#[derive(Debug, thiserror::Error)]
pub enum NpyError {
    #[error("i/o: {0}")]
    Io(#[from] std::io::Error),
    #[error("not a zip archive (.npz): {0}")]
    Zip(String),
    #[error("member {member}: {msg}")]
    Bad { member: String, msg: String },
}

fn bad(member: &str, msg: impl Into<String>) -> NpyError {
    NpyError::Bad {
        member: member.to_owned(),
        msg: msg.into(),
    }
}

/// Serialise one array as `.npy` (version 1.0) bytes.
pub fn encode_npy(a: &NpyArray) -> Vec<u8> {
    let shape = match a.shape.len() {
        0 => "()".to_owned(),
        1 => format!("({},)", a.shape[0]),
        _ => format!(
            "({})",
            a.shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let descr = a.descr();
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // magic(6) + version(2) + len(2) + header + '\n' padded to a multiple of 64
    let unpadded = 10 + header.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    header.push_str(&" ".repeat(pad));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + a.len() * 8);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    match &a.data {
        NpyData::F16(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::F32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::F64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::I32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::I64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::U8(v) => out.extend_from_slice(v),
        NpyData::U32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::Str(v) => {
            let n: usize = descr[2..].parse().unwrap_or(1);
            for s in v {
                let mut k = 0;
                for ch in s.chars() {
                    out.extend_from_slice(&(ch as u32).to_le_bytes());
                    k += 1;
                }
                for _ in k..n {
                    out.extend_from_slice(&0u32.to_le_bytes());
                }
            }
        }
    }
    out
}

/// Largest uncompressed `.npy` member of an `.npz` read, bytes (1 GiB: the shipped airwake
/// tables are tens of MB; a larger member is refused with an error naming it).
pub const MAX_MEMBER_BYTES: u64 = 1 << 30;
/// Widest NumPy string dtype read (`<U4096`), characters.
pub const MAX_STRING_CHARS: usize = 4096;

/// Parse `.npy` bytes.
pub fn decode_npy(member: &str, b: &[u8]) -> Result<NpyArray, NpyError> {
    if b.len() < 10 || &b[..6] != b"\x93NUMPY" {
        return Err(bad(member, "missing the NUMPY magic string"));
    }
    let (hlen, start) = match b[6] {
        1 => (u16::from_le_bytes([b[8], b[9]]) as usize, 10),
        2 | 3 => {
            if b.len() < 12 {
                return Err(bad(member, "truncated header"));
            }
            (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12)
        }
        v => return Err(bad(member, format!("unsupported .npy version {v}"))),
    };
    let hend = start + hlen;
    if b.len() < hend {
        return Err(bad(member, "truncated header"));
    }
    let header =
        std::str::from_utf8(&b[start..hend]).map_err(|_| bad(member, "header not text"))?;
    let descr = dict_value(header, "descr")
        .ok_or_else(|| bad(member, "header has no 'descr'"))?
        .trim_matches(|c| c == '\'' || c == '"')
        .to_owned();
    let fortran = dict_value(header, "fortran_order").unwrap_or("False");
    if fortran.trim() != "False" {
        return Err(bad(member, "Fortran-ordered arrays are not supported"));
    }
    let shape_s =
        dict_value(header, "shape").ok_or_else(|| bad(member, "header has no 'shape'"))?;
    let shape: Vec<usize> = shape_s
        .trim_matches(|c| c == '(' || c == ')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(member, format!("bad shape {shape_s}")))?;
    // Checked: a shape whose element count overflows (e.g. (2, 2, 2^62)) must not wrap to a
    // small count that later indexing trusts.
    let n: usize = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or_else(|| {
            bad(
                member,
                format!("shape {shape:?} has more elements than can be addressed"),
            )
        })?;
    let body = &b[hend..];
    // Every array is decoded from bytes the file holds: the declared size is checked against
    // them (with checked arithmetic) before anything is allocated.
    let need = |sz: usize| -> Result<(), NpyError> {
        match n.checked_mul(sz) {
            Some(bytes) if bytes <= body.len() => Ok(()),
            bytes => Err(bad(
                member,
                format!(
                    "data holds {} bytes but shape {:?} of {descr} needs {}",
                    body.len(),
                    shape,
                    bytes.map_or_else(
                        || "more than can be addressed".to_owned(),
                        |b| b.to_string()
                    )
                ),
            )),
        }
    };
    let data = match descr.as_str() {
        "<f2" => {
            need(2)?;
            NpyData::F16(
                body.chunks_exact(2)
                    .take(n)
                    .map(|c| u16::from_le_bytes([c[0], c[1]]))
                    .collect(),
            )
        }
        "<f4" => {
            need(4)?;
            NpyData::F32(
                body.chunks_exact(4)
                    .take(n)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            )
        }
        "<f8" => {
            need(8)?;
            NpyData::F64(
                body.chunks_exact(8)
                    .take(n)
                    .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                    .collect(),
            )
        }
        "<i4" => {
            need(4)?;
            NpyData::I32(
                body.chunks_exact(4)
                    .take(n)
                    .map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            )
        }
        "<i8" => {
            need(8)?;
            NpyData::I64(
                body.chunks_exact(8)
                    .take(n)
                    .map(|c| i64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                    .collect(),
            )
        }
        "<u4" => {
            need(4)?;
            NpyData::U32(
                body.chunks_exact(4)
                    .take(n)
                    .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect(),
            )
        }
        "|u1" | "<u1" => {
            need(1)?;
            NpyData::U8(body[..n].to_vec())
        }
        d if d.starts_with("<U") => {
            let w: usize = d[2..]
                .parse()
                .map_err(|_| bad(member, format!("bad dtype {d}")))?;
            if !(1..=MAX_STRING_CHARS).contains(&w) {
                return Err(bad(
                    member,
                    format!("dtype {d}: string width must be 1…{MAX_STRING_CHARS} characters"),
                ));
            }
            need(4 * w)?;
            let mut v = Vec::with_capacity(n);
            for c in body.chunks_exact(4 * w).take(n) {
                let s: String = c
                    .chunks_exact(4)
                    .map(|q| u32::from_le_bytes([q[0], q[1], q[2], q[3]]))
                    .take_while(|&u| u != 0)
                    .map(|u| char::from_u32(u).unwrap_or('\u{fffd}'))
                    .collect();
                v.push(s);
            }
            NpyData::Str(v)
        }
        d => {
            return Err(bad(
                member,
                format!("unsupported dtype {d} (supported: <f2 <f4 <f8 <i4 <i8 <u4 |u1 <U)"),
            ));
        }
    };
    Ok(NpyArray { shape, data })
}

/// Value text of `'key': value` in a NumPy header dict (value up to the matching delimiter).
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let pat1 = format!("'{key}'");
    let pat2 = format!("\"{key}\"");
    let pos = header.find(&pat1).or_else(|| header.find(&pat2))?;
    let rest = &header[pos + pat1.len()..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    if rest.starts_with('(') {
        let end = rest.find(')')?;
        Some(&rest[..=end])
    } else {
        let end = rest.find([',', '}']).unwrap_or(rest.len());
        Some(rest[..end].trim())
    }
}

/// Write named arrays as a deflate-compressed `.npz` archive into `w`.
pub fn write_npz<W: Write + Seek>(
    w: W,
    arrays: &BTreeMap<String, NpyArray>,
) -> Result<(), NpyError> {
    let mut zw = zip::ZipWriter::new(w);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(true);
    for (name, a) in arrays {
        zw.start_file(format!("{name}.npy"), opts)
            .map_err(|e| NpyError::Zip(e.to_string()))?;
        zw.write_all(&encode_npy(a))?;
    }
    zw.finish().map_err(|e| NpyError::Zip(e.to_string()))?;
    Ok(())
}

/// Read every `.npy` member of an `.npz` archive.
pub fn read_npz<R: Read + Seek>(r: R) -> Result<BTreeMap<String, NpyArray>, NpyError> {
    let mut za = zip::ZipArchive::new(r).map_err(|e| NpyError::Zip(e.to_string()))?;
    let mut out = BTreeMap::new();
    for i in 0..za.len() {
        let mut f = za.by_index(i).map_err(|e| NpyError::Zip(e.to_string()))?;
        let name = f
            .name()
            .map_err(|e| NpyError::Zip(e.to_string()))?
            .into_owned();
        let Some(stem) = name.strip_suffix(".npy") else {
            continue;
        };
        // Bounded: the size a zip header claims is not trusted for the allocation, and the
        // inflated bytes are capped (a zip bomb stops at the limit, not at the machine's memory).
        if f.size() > MAX_MEMBER_BYTES {
            return Err(bad(
                stem,
                format!(
                    "declares {} bytes uncompressed; the limit is {MAX_MEMBER_BYTES} bytes",
                    f.size()
                ),
            ));
        }
        let mut buf = Vec::with_capacity((f.size() as usize).min(1 << 20));
        (&mut f).take(MAX_MEMBER_BYTES + 1).read_to_end(&mut buf)?;
        if buf.len() as u64 > MAX_MEMBER_BYTES {
            return Err(bad(
                stem,
                format!("inflates past the limit of {MAX_MEMBER_BYTES} bytes"),
            ));
        }
        let a = decode_npy(stem, &buf)?;
        out.insert(stem.to_owned(), a);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_round_trip_all_types() {
        let arrays = [
            NpyArray::f32_nd(vec![2, 3], vec![1.0, 2.0, 3.0, 4.0, 5.0, -6.5]),
            NpyArray {
                shape: vec![3],
                // 1.0, -2.5 and the largest finite binary16 (65504), as numpy writes them
                data: NpyData::F16(vec![0x3c00, 0xc100, 0x7bff]),
            },
            NpyArray::scalar_f64(4.25),
            NpyArray::vec_i64(&[1, -2, 3]),
            NpyArray::string("baked by voltwake ✓"),
            NpyArray {
                shape: vec![2],
                data: NpyData::U8(vec![7, 9]),
            },
        ];
        for a in arrays {
            let b = encode_npy(&a);
            // header block is 64-byte aligned as NEP 1 requires
            let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
            assert_eq!((10 + hlen) % 64, 0);
            assert_eq!(decode_npy("x", &b).unwrap(), a);
        }
    }

    #[test]
    fn npz_round_trip_and_header_parse() {
        let mut m = BTreeMap::new();
        m.insert("a".to_owned(), NpyArray::vec_f64(&[1.0, 2.0]));
        m.insert(
            "b".to_owned(),
            NpyArray::f32_nd(vec![1, 1, 2], vec![3.0, 4.0]),
        );
        let mut cur = std::io::Cursor::new(Vec::new());
        write_npz(&mut cur, &m).unwrap();
        cur.set_position(0);
        assert_eq!(read_npz(cur).unwrap(), m);
        // a header exactly as numpy 1.x writes it
        let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }";
        assert_eq!(dict_value(h, "shape"), Some("(3, 2)"));
        assert_eq!(dict_value(h, "descr"), Some("'<f8'"));
    }

    /// Raw `.npy` bytes with a hand-written header (hostile shapes and dtypes).
    fn raw_npy(descr: &str, shape: &str, body: &[u8]) -> Vec<u8> {
        let header =
            format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}\n");
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(header.len() as u16).to_le_bytes());
        b.extend_from_slice(header.as_bytes());
        b.extend_from_slice(body);
        b
    }

    /// Issue 14's hostile headers: each is an error naming the member, never a panic or an
    /// allocation of what the header claims.
    #[test]
    fn hostile_shapes_and_dtypes_are_errors() {
        let cases = [
            // element count 2·2·2^62 wraps to 0 in release builds
            ("<f4", "(2, 2, 4611686018427387904)", "can be addressed"),
            // string width × 4 overflows / chunk size 0
            ("<U4611686018427387904", "(1,)", "string width"),
            ("<U0", "(1152921504606846976,)", "string width"),
            // a plausible width whose byte count overflows with the element count
            (
                "<U8",
                "(1152921504606846976,)",
                "needs more than can be addressed",
            ),
            ("<f8", "(1000000000000,)", "needs 8000000000000"),
        ];
        for (descr, shape, want) in cases {
            let b = raw_npy(descr, shape, &[0u8; 64]);
            let e = decode_npy("member", &b).unwrap_err().to_string();
            assert!(
                e.contains("member") && e.contains(want),
                "{descr} {shape}: {e}"
            );
        }
    }

    #[test]
    fn truncated_data_is_an_error() {
        let a = NpyArray::vec_f64(&[1.0, 2.0, 3.0]);
        let mut b = encode_npy(&a);
        b.truncate(b.len() - 8);
        let e = decode_npy("x", &b).unwrap_err().to_string();
        assert!(e.contains("needs 24"), "{e}");
    }
}
