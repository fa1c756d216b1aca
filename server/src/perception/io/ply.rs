//! PLY (Stanford polygon) files: reading the x, y, z of the `vertex` element from `ascii`,
//! `binary_little_endian` and `binary_big_endian` bodies, and writing `ascii` and little-endian ones.
//! Elements before `vertex` (rare) are skipped, list properties included.

use nalgebra::Point3;

use super::ReadError;
use super::scalar::{Endian, Scalar};

/// Body encoding of a PLY file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlyFormat {
    Ascii,
    Binary(Endian),
}

/// One property of an element: a scalar, or a list with a count type and an item type.
#[derive(Debug, Clone)]
enum Property {
    Scalar { name: String, scalar: Scalar },
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

fn bad(msg: impl Into<String>) -> ReadError {
    ReadError::Ply(msg.into())
}

/// Does the file start with the PLY magic line?
pub fn sniff(bytes: &[u8]) -> bool {
    bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n")
}

fn parse_header(bytes: &[u8]) -> Result<(PlyFormat, Vec<Element>, usize), ReadError> {
    let mut pos = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut first = true;
    while pos < bytes.len() {
        let end = bytes[pos..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| pos + i);
        let line = std::str::from_utf8(&bytes[pos..end]).map_err(|_| bad("header is not text"))?.trim();
        pos = (end + 1).min(bytes.len());
        let words: Vec<&str> = line.split_whitespace().collect();
        if first {
            if line != "ply" {
                return Err(bad("missing `ply` magic"));
            }
            first = false;
            continue;
        }
        match words.as_slice() {
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => PlyFormat::Ascii,
                    "binary_little_endian" => PlyFormat::Binary(Endian::Little),
                    "binary_big_endian" => PlyFormat::Binary(Endian::Big),
                    other => return Err(bad(format!("unknown format `{other}`"))),
                })
            }
            ["element", name, count] => elements.push(Element {
                name: name.to_string(),
                count: count.parse().map_err(|_| bad(format!("element {name}: bad count `{count}`")))?,
                properties: Vec::new(),
            }),
            ["property", "list", count, item, _name] => {
                let (count, item) = (
                    Scalar::from_ply(count).ok_or_else(|| bad(format!("unknown type `{count}`")))?,
                    Scalar::from_ply(item).ok_or_else(|| bad(format!("unknown type `{item}`")))?,
                );
                elements.last_mut().ok_or_else(|| bad("property before element"))?.properties.push(Property::List { count, item });
            }
            ["property", ty, name] => {
                let scalar = Scalar::from_ply(ty).ok_or_else(|| bad(format!("unknown type `{ty}`")))?;
                elements
                    .last_mut()
                    .ok_or_else(|| bad("property before element"))?
                    .properties
                    .push(Property::Scalar { name: name.to_string(), scalar });
            }
            ["end_header"] => {
                let format = format.ok_or_else(|| bad("no format line"))?;
                return Ok((format, elements, pos));
            }
            _ => return Err(bad(format!("unexpected header line `{line}`"))),
        }
    }
    Err(bad("header ends without end_header"))
}

/// Reads the x, y, z of every vertex (non-finite values are kept; cleaning drops them).
pub fn parse(bytes: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    let (format, elements, body_start) = parse_header(bytes)?;
    let vertex_at = elements.iter().position(|e| e.name == "vertex").ok_or_else(|| bad("no vertex element"))?;
    let vertex = &elements[vertex_at];
    let column = |name: &str| {
        vertex
            .properties
            .iter()
            .position(|p| matches!(p, Property::Scalar { name: n, .. } if n == name))
            .ok_or_else(|| ReadError::MissingField(name.to_string()))
    };
    let xyz = [column("x")?, column("y")?, column("z")?];
    let body = &bytes[body_start..];
    match format {
        PlyFormat::Ascii => parse_ascii(&elements[..vertex_at], vertex, xyz, body),
        PlyFormat::Binary(endian) => parse_binary(&elements[..vertex_at], vertex, xyz, body, endian),
    }
}

fn parse_ascii(before: &[Element], vertex: &Element, xyz: [usize; 3], body: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    let skip: usize = before.iter().map(|e| e.count).sum();
    let mut lines = super::ascii_lines(body).map_err(bad)?.skip(skip);
    let mut out = Vec::with_capacity(vertex.count.min(body.len() / 2 + 1));
    for i in 0..vertex.count {
        let Some(line) = lines.next() else {
            return Err(ReadError::Truncated { expected: vertex.count, got: i });
        };
        out.push(super::ascii_xyz(line, xyz, 0, "vertex", i).map_err(bad)?);
    }
    Ok(out)
}

/// Reads one element instance starting at `pos`; returns the scalar values and the next position.
fn read_record(element: &Element, body: &[u8], mut pos: usize, endian: Endian, values: &mut Vec<f64>) -> Option<usize> {
    values.clear();
    for p in &element.properties {
        match p {
            Property::Scalar { scalar, .. } => {
                values.push(scalar.decode(body.get(pos..)?, endian)?);
                pos += scalar.size();
            }
            Property::List { count, item } => {
                let n = count.decode(body.get(pos..)?, endian)?;
                if !(0.0..=1e9).contains(&n) {
                    return None;
                }
                pos = pos.checked_add(count.size() + n as usize * item.size())?;
                values.push(f64::NAN); // placeholder keeps scalar columns aligned with property indices
            }
        }
    }
    (pos <= body.len()).then_some(pos)
}

fn parse_binary(
    before: &[Element],
    vertex: &Element,
    xyz: [usize; 3],
    body: &[u8],
    endian: Endian,
) -> Result<Vec<Point3<f64>>, ReadError> {
    let mut pos = 0;
    let mut values = Vec::new();
    for e in before {
        for _ in 0..e.count {
            pos = read_record(e, body, pos, endian, &mut values).ok_or_else(|| bad(format!("element {} is truncated", e.name)))?;
        }
    }
    let min_step: usize = vertex.properties.iter().map(|p| match p {
        Property::Scalar { scalar, .. } => scalar.size(),
        Property::List { count, .. } => count.size(),
    }).sum();
    let mut out = Vec::with_capacity(vertex.count.min(body.len() / min_step.max(1) + 1));
    for i in 0..vertex.count {
        pos = read_record(vertex, body, pos, endian, &mut values)
            .ok_or(ReadError::Truncated { expected: vertex.count, got: i })?;
        out.push(Point3::new(values[xyz[0]], values[xyz[1]], values[xyz[2]]));
    }
    Ok(out)
}

/// Writes `points` as a PLY file with float x, y, z vertex properties.
pub fn write(points: &[Point3<f64>], format: PlyFormat) -> Vec<u8> {
    let name = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::Binary(Endian::Little) => "binary_little_endian",
        PlyFormat::Binary(Endian::Big) => "binary_big_endian",
    };
    let mut out = format!(
        "ply\nformat {name} 1.0\ncomment felis\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        points.len()
    )
    .into_bytes();
    for p in points {
        let v = [p.x as f32, p.y as f32, p.z as f32];
        match format {
            PlyFormat::Ascii => out.extend_from_slice(format!("{} {} {}\n", v[0], v[1], v[2]).as_bytes()),
            PlyFormat::Binary(Endian::Little) => v.iter().for_each(|c| out.extend_from_slice(&c.to_le_bytes())),
            PlyFormat::Binary(Endian::Big) => v.iter().for_each(|c| out.extend_from_slice(&c.to_be_bytes())),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Point3<f64>> {
        vec![Point3::new(1.0, 2.0, 3.0), Point3::new(-0.5, 0.25, 0.125)]
    }

    #[test]
    fn round_trips_every_format() {
        for f in [PlyFormat::Ascii, PlyFormat::Binary(Endian::Little), PlyFormat::Binary(Endian::Big)] {
            let bytes = write(&sample(), f);
            assert!(sniff(&bytes));
            assert_eq!(parse(&bytes).unwrap(), sample(), "{f:?}");
        }
    }

    #[test]
    fn skips_elements_and_lists_before_vertex() {
        let mut bytes = b"ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty list uchar int ids\n\
            property double t\nelement vertex 1\nproperty uchar red\nproperty double z\nproperty float x\n\
            property float y\nelement face 5\nproperty list uchar int vertex_indices\nend_header\n"
            .to_vec();
        bytes.push(2);
        bytes.extend_from_slice(&[0u8; 8]);
        bytes.extend_from_slice(&9.0f64.to_le_bytes());
        bytes.push(255);
        bytes.extend_from_slice(&3.5f64.to_le_bytes());
        bytes.extend_from_slice(&1.5f32.to_le_bytes());
        bytes.extend_from_slice(&2.5f32.to_le_bytes());
        assert_eq!(parse(&bytes).unwrap(), vec![Point3::new(1.5, 2.5, 3.5)]);
    }

    #[test]
    fn ascii_skips_leading_elements() {
        let text = "ply\nformat ascii 1.0\nelement meta 2\nproperty int a\nelement vertex 1\nproperty float x\n\
                    property float y\nproperty float z\nend_header\n7\n8\n1 2 3\n";
        assert_eq!(parse(text.as_bytes()).unwrap(), vec![Point3::new(1.0, 2.0, 3.0)]);
    }

    #[test]
    fn bad_files_are_errors() {
        let cut = write(&sample(), PlyFormat::Binary(Endian::Little));
        assert!(matches!(parse(&cut[..cut.len() - 1]), Err(ReadError::Truncated { expected: 2, got: 1 })));
        let cases: [&[u8]; 5] = [
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
            b"ply\nformat ascii 1.0\nelement face 1\nend_header\n",
            b"ply\nformat weird 1.0\nend_header\n",
            b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n",
            b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 x\n",
        ];
        for c in cases {
            assert!(parse(c).is_err(), "{}", String::from_utf8_lossy(c));
        }
        let huge = b"ply\nformat binary_little_endian 1.0\nelement vertex 99999999999999\nproperty float x\n\
            property float y\nproperty float z\nend_header\n\0\0\0\0";
        assert!(matches!(parse(huge), Err(ReadError::Truncated { got: 0, .. })));
    }
}
