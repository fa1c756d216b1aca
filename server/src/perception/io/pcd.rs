//! PCD (Point Cloud Library) files: reading `ascii`, `binary` and `binary_compressed` bodies, and
//! writing `ascii` and `binary` ones. Only the x, y, z fields are kept; other fields are skipped.
//!
//! Format reference: PCL's "The PCD (Point Cloud Data) file format" (header keys VERSION, FIELDS,
//! SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA). Binary bodies are little endian,
//! point-major; `binary_compressed` is LZF over a field-major layout.

use nalgebra::Point3;

use super::ReadError;
use super::scalar::{Endian, Scalar};

/// Body encoding of a PCD file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PcdData {
    Ascii,
    Binary,
    BinaryCompressed,
}

/// One field of the header (`FIELDS`, `SIZE`, `TYPE`, `COUNT` columns).
#[derive(Debug, Clone)]
struct Field {
    name: String,
    scalar: Scalar,
    count: usize,
}

/// The parsed header and where the body starts.
#[derive(Debug)]
struct Header {
    fields: Vec<Field>,
    points: usize,
    data: PcdData,
    body_start: usize,
}

impl Header {
    /// Index of the named field (the first element is used when COUNT > 1).
    fn field(&self, name: &str) -> Result<usize, ReadError> {
        self.fields
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| ReadError::MissingField(name.to_string()))
    }

    /// Bytes of one point in a point-major binary body.
    fn point_step(&self) -> usize {
        self.fields.iter().map(|f| f.scalar.size() * f.count).sum()
    }
}

fn bad(msg: impl Into<String>) -> ReadError {
    ReadError::Pcd(msg.into())
}

/// Parses the header lines up to and including `DATA`.
fn parse_header(bytes: &[u8]) -> Result<Header, ReadError> {
    let mut names: Option<Vec<String>> = None;
    let mut sizes: Option<Vec<usize>> = None;
    let mut types: Option<Vec<String>> = None;
    let mut counts: Option<Vec<usize>> = None;
    let (mut width, mut height, mut points): (Option<usize>, usize, Option<usize>) = (None, 1, None);
    let mut pos = 0;
    while pos < bytes.len() {
        let end = bytes[pos..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| pos + i);
        let line = std::str::from_utf8(&bytes[pos..end]).map_err(|_| bad("header is not text"))?;
        pos = (end + 1).min(bytes.len());
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut words = line.split_whitespace();
        let key = words.next().unwrap_or_default().to_ascii_uppercase();
        let rest: Vec<&str> = words.collect();
        let numbers = |what: &str| -> Result<Vec<usize>, ReadError> {
            rest.iter().map(|w| w.parse::<usize>().map_err(|_| bad(format!("{what}: `{w}` is not a count")))).collect()
        };
        let one = |what: &str| -> Result<usize, ReadError> {
            numbers(what)?.first().copied().ok_or_else(|| bad(format!("{what} has no value")))
        };
        match key.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" => names = Some(rest.iter().map(|s| s.to_string()).collect()),
            "SIZE" => sizes = Some(numbers("SIZE")?),
            "TYPE" => types = Some(rest.iter().map(|s| s.to_ascii_uppercase()).collect()),
            "COUNT" => counts = Some(numbers("COUNT")?),
            "WIDTH" => width = Some(one("WIDTH")?),
            "HEIGHT" => height = one("HEIGHT")?,
            "POINTS" => points = Some(one("POINTS")?),
            "DATA" => {
                let data = match rest.first().map(|s| s.to_ascii_lowercase()).as_deref() {
                    Some("ascii") => PcdData::Ascii,
                    Some("binary") => PcdData::Binary,
                    Some("binary_compressed") => PcdData::BinaryCompressed,
                    other => return Err(bad(format!("unknown DATA encoding {other:?}"))),
                };
                let names = names.ok_or_else(|| bad("no FIELDS line"))?;
                let n = names.len();
                let sizes = sizes.unwrap_or_else(|| vec![4; n]);
                let types = types.unwrap_or_else(|| vec!["F".into(); n]);
                let counts = counts.unwrap_or_else(|| vec![1; n]);
                if sizes.len() != n || types.len() != n || counts.len() != n {
                    return Err(bad(format!(
                        "FIELDS ({n}), SIZE ({}), TYPE ({}) and COUNT ({}) disagree",
                        sizes.len(),
                        types.len(),
                        counts.len()
                    )));
                }
                let fields = names
                    .into_iter()
                    .zip(sizes)
                    .zip(types)
                    .zip(counts)
                    .map(|(((name, size), letter), count)| {
                        let scalar = Scalar::from_pcd(&letter, size)
                            .ok_or_else(|| bad(format!("field {name}: TYPE {letter} SIZE {size} unsupported")))?;
                        if count == 0 {
                            return Err(bad(format!("field {name}: COUNT 0")));
                        }
                        Ok(Field { name, scalar, count })
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                let declared = width.map(|w| w.saturating_mul(height));
                let points = points.or(declared).ok_or_else(|| bad("neither POINTS nor WIDTH given"))?;
                return Ok(Header { fields, points, data, body_start: pos });
            }
            other => return Err(bad(format!("unknown header key `{other}`"))),
        }
    }
    Err(bad("header ends without a DATA line"))
}

/// Does this look like a PCD file (first significant line is a PCD header key)?
pub fn sniff(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(4096)];
    let text = String::from_utf8_lossy(head);
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(|l| ["VERSION", "FIELDS"].iter().any(|k| l.to_ascii_uppercase().starts_with(k)))
        || text.starts_with("# .PCD")
}

/// Reads the x, y, z of every point of a PCD file (non-finite values are kept; cleaning drops them).
pub fn parse(bytes: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    let header = parse_header(bytes)?;
    let xyz = [header.field("x")?, header.field("y")?, header.field("z")?];
    let body = &bytes[header.body_start..];
    match header.data {
        PcdData::Ascii => parse_ascii(&header, xyz, body),
        PcdData::Binary => parse_binary(&header, xyz, body),
        PcdData::BinaryCompressed => parse_compressed(&header, xyz, body),
    }
}

fn parse_ascii(header: &Header, xyz: [usize; 3], body: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    // Token index of the first element of each field.
    let mut starts = Vec::with_capacity(header.fields.len());
    let mut acc = 0;
    for f in &header.fields {
        starts.push(acc);
        acc += f.count;
    }
    let tokens_per_point = acc;
    let cols = xyz.map(|i| starts[i]);
    let mut out = Vec::with_capacity(header.points.min(body.len() / 2 + 1));
    for (line_no, line) in super::ascii_lines(body).map_err(bad)?.take(header.points).enumerate() {
        out.push(super::ascii_xyz(line, cols, tokens_per_point, "point", line_no).map_err(bad)?);
    }
    if out.len() < header.points {
        return Err(ReadError::Truncated { expected: header.points, got: out.len() });
    }
    Ok(out)
}

fn parse_binary(header: &Header, xyz: [usize; 3], body: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    let step = header.point_step();
    let offsets = byte_offsets(header);
    let need = header.points.checked_mul(step).ok_or_else(|| bad("POINTS too large"))?;
    if body.len() < need {
        return Err(ReadError::Truncated { expected: header.points, got: body.len() / step.max(1) });
    }
    let cols = xyz.map(|i| (offsets[i], header.fields[i].scalar));
    Ok(body[..need]
        .chunks_exact(step)
        .map(|rec| {
            let v = |(off, s): (usize, Scalar)| s.decode(&rec[off..], Endian::Little).unwrap_or(f64::NAN);
            Point3::new(v(cols[0]), v(cols[1]), v(cols[2]))
        })
        .collect())
}

/// Byte offset of each field inside one point-major record.
fn byte_offsets(header: &Header) -> Vec<usize> {
    let mut acc = 0;
    header
        .fields
        .iter()
        .map(|f| {
            let o = acc;
            acc += f.scalar.size() * f.count;
            o
        })
        .collect()
}

fn parse_compressed(header: &Header, xyz: [usize; 3], body: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    let word = |i: usize| -> Result<usize, ReadError> {
        let b = body.get(i..i + 4).ok_or(ReadError::Truncated { expected: header.points, got: 0 })?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    let (compressed, uncompressed) = (word(0)?, word(4)?);
    let data = body.get(8..8 + compressed).ok_or(ReadError::Truncated { expected: header.points, got: 0 })?;
    let raw = lzf_decompress(data, uncompressed)?;
    // Field-major: all values of field 0, then all of field 1, ...
    let mut starts = Vec::with_capacity(header.fields.len());
    let mut acc = 0usize;
    for f in &header.fields {
        starts.push(acc);
        acc += f.scalar.size() * f.count * header.points;
    }
    if raw.len() < acc {
        return Err(ReadError::Truncated { expected: header.points, got: 0 });
    }
    let cols = xyz.map(|i| (starts[i], header.fields[i].scalar.size() * header.fields[i].count, header.fields[i].scalar));
    Ok((0..header.points)
        .map(|p| {
            let v = |(start, stride, s): (usize, usize, Scalar)| {
                s.decode(&raw[start + p * stride..], Endian::Little).unwrap_or(f64::NAN)
            };
            Point3::new(v(cols[0]), v(cols[1]), v(cols[2]))
        })
        .collect())
}

/// LZF decompression (liblzf's format, as PCL writes it), with every read and write bounds-checked.
fn lzf_decompress(input: &[u8], out_len: usize) -> Result<Vec<u8>, ReadError> {
    let corrupt = || bad("binary_compressed body is corrupt");
    let mut out = Vec::with_capacity(out_len.min(input.len().saturating_mul(64)));
    let mut i = 0;
    while i < input.len() {
        let ctrl = usize::from(input[i]);
        i += 1;
        if ctrl < 32 {
            let run = ctrl + 1;
            let lit = input.get(i..i + run).ok_or_else(corrupt)?;
            out.extend_from_slice(lit);
            i += run;
        } else {
            let mut len = ctrl >> 5;
            if len == 7 {
                len += usize::from(*input.get(i).ok_or_else(corrupt)?);
                i += 1;
            }
            let back = ((ctrl & 0x1f) << 8) + usize::from(*input.get(i).ok_or_else(corrupt)?) + 1;
            i += 1;
            let from = out.len().checked_sub(back).ok_or_else(corrupt)?;
            for k in 0..len + 2 {
                let b = out[from + k];
                out.push(b);
            }
        }
        if out.len() > out_len {
            return Err(corrupt());
        }
    }
    if out.len() != out_len {
        return Err(corrupt());
    }
    Ok(out)
}

/// Writes `points` as a PCD file with float32 x, y, z fields (`ascii` or `binary` body).
pub fn write(points: &[Point3<f64>], data: PcdData) -> Vec<u8> {
    let encoding = match data {
        PcdData::Ascii => "ascii",
        PcdData::Binary | PcdData::BinaryCompressed => "binary",
    };
    let n = points.len();
    let mut out = format!(
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n\
         COUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {encoding}\n"
    )
    .into_bytes();
    for p in points {
        let v = [p.x as f32, p.y as f32, p.z as f32];
        if data == PcdData::Ascii {
            out.extend_from_slice(format!("{} {} {}\n", v[0], v[1], v[2]).as_bytes());
        } else {
            v.iter().for_each(|c| out.extend_from_slice(&c.to_le_bytes()));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Point3<f64>> {
        vec![Point3::new(1.0, 2.0, 3.0), Point3::new(-0.5, 0.25, f64::NAN), Point3::new(0.0, 0.0, 1.5)]
    }

    fn same(a: &[Point3<f64>], b: &[Point3<f64>]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(p, q)| {
                p.iter().zip(q.iter()).all(|(x, y)| (x.is_nan() && y.is_nan()) || (x - y).abs() < 1e-6)
            })
    }

    #[test]
    fn ascii_and_binary_round_trip() {
        for data in [PcdData::Ascii, PcdData::Binary] {
            let bytes = write(&sample(), data);
            assert!(sniff(&bytes));
            assert!(same(&parse(&bytes).unwrap(), &sample()), "{data:?}");
        }
    }

    #[test]
    fn extra_fields_types_and_counts_are_skipped() {
        let mut bytes = b"VERSION .7\nFIELDS rgb x y z normal\nSIZE 4 8 8 2 4\nTYPE U F F I F\nCOUNT 1 1 1 1 3\n\
            WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n"
            .to_vec();
        bytes.extend_from_slice(&7u32.to_le_bytes());
        bytes.extend_from_slice(&1.25f64.to_le_bytes());
        bytes.extend_from_slice(&(-2.5f64).to_le_bytes());
        bytes.extend_from_slice(&(-3i16).to_le_bytes());
        bytes.extend_from_slice(&[0u8; 12]);
        assert_eq!(parse(&bytes).unwrap(), vec![Point3::new(1.25, -2.5, -3.0)]);
    }

    #[test]
    fn ascii_with_intensity_column() {
        let text = "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 2\nHEIGHT 1\nDATA ascii\n\
                    1 2 3 9\nnan 0 0 9\n";
        let pts = parse(text.as_bytes()).unwrap();
        assert_eq!(pts.len(), 2);
        assert_eq!(pts[0], Point3::new(1.0, 2.0, 3.0));
        assert!(pts[1].x.is_nan());
    }

    #[test]
    fn truncated_binary_is_an_error() {
        let bytes = write(&sample(), PcdData::Binary);
        let cut = &bytes[..bytes.len() - 5];
        assert!(matches!(parse(cut), Err(ReadError::Truncated { expected: 3, got: 2 })));
        // Header alone, body empty.
        let header_end = bytes.len() - 36;
        assert!(matches!(parse(&bytes[..header_end]), Err(ReadError::Truncated { .. })));
    }

    #[test]
    fn truncated_ascii_is_an_error() {
        let bytes = write(&sample(), PcdData::Ascii);
        let text = String::from_utf8(bytes).unwrap();
        let cut: String = text.lines().take(text.lines().count() - 1).collect::<Vec<_>>().join("\n");
        assert!(matches!(parse(cut.as_bytes()), Err(ReadError::Truncated { .. })));
    }

    #[test]
    fn malformed_headers_are_errors() {
        let cases: [&[u8]; 6] = [
            b"FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n",
            b"FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
            b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA lzma\n",
            b"FIELDS x y z\nSIZE 3 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n",
            b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n",
            b"FIELDS x y z\nWIDTH 1\nDATA ascii\n1 2 banana\n",
        ];
        for c in cases {
            assert!(parse(c).is_err(), "{}", String::from_utf8_lossy(c));
        }
    }

    #[test]
    fn huge_declared_count_does_not_allocate_or_panic() {
        let text = b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 18446744073709551615\nDATA binary\n\0\0";
        assert!(parse(text).is_err());
        let text = b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1000000000000\nDATA ascii\n1 2 3\n";
        assert!(matches!(parse(text), Err(ReadError::Truncated { got: 1, .. })));
    }

    /// A literal-only LZF stream is the simplest valid compressed body; a back reference checks copies.
    #[test]
    fn binary_compressed_reads_field_major_lzf() {
        // Two points, fields x y z (f32): raw field-major = x0 x1 y0 y1 z0 z1.
        let vals = [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0];
        let raw: Vec<u8> = vals.iter().flat_map(|v| v.to_le_bytes()).collect();
        let mut lzf = vec![(raw.len() - 1) as u8];
        lzf.extend_from_slice(&raw);
        let mut bytes = b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n".to_vec();
        bytes.extend_from_slice(&(lzf.len() as u32).to_le_bytes());
        bytes.extend_from_slice(&(raw.len() as u32).to_le_bytes());
        bytes.extend_from_slice(&lzf);
        assert_eq!(parse(&bytes).unwrap(), vec![Point3::new(1.0, 3.0, 5.0), Point3::new(2.0, 4.0, 6.0)]);
        // "abcabcab": 3 literals, then a back reference of length 5 at distance 3.
        let stream = [2, b'a', b'b', b'c', (3 << 5), 2];
        assert_eq!(lzf_decompress(&stream, 8).unwrap(), b"abcabcab");
        assert!(lzf_decompress(&[0x20, 9], 4).is_err(), "reference before the start");
        assert!(lzf_decompress(&[5, 1], 6).is_err(), "literal run past the end");
    }
}
