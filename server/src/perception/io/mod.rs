//! Point-cloud files: PCD and PLY in, x, y, z out (paper V: the LiDAR cloud in the base frame).
//!
//! The format is sniffed from the content, not the file name. Readers never panic on bad input:
//! every malformed, truncated or unrecognised file is a [`ReadError`]. Non-finite coordinates are
//! passed through; `perception::cloud` drops and counts them.

pub mod pcd;
pub mod ply;
pub mod scalar;

use std::path::Path;

use nalgebra::Point3;

/// Why a cloud file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// Neither a PCD header nor the PLY magic.
    #[error("not a PCD or PLY point cloud")]
    NotPointCloud,
    /// A malformed PCD header or body.
    #[error("bad PCD file: {0}")]
    Pcd(String),
    /// A malformed PLY header or body.
    #[error("bad PLY file: {0}")]
    Ply(String),
    /// A required coordinate field is absent.
    #[error("the cloud has no `{0}` field")]
    MissingField(String),
    /// The body ends before the declared number of points.
    #[error("truncated cloud: header declares {expected} points, body holds {got}")]
    Truncated { expected: usize, got: usize },
}

/// The non-blank lines of an ASCII body (PCD `DATA ascii`, PLY `format ascii`); `Err` when the
/// body is not text.
pub(crate) fn ascii_lines(body: &[u8]) -> Result<impl Iterator<Item = &str>, String> {
    let text = std::str::from_utf8(body).map_err(|_| "ascii body is not text".to_string())?;
    Ok(text.lines().filter(|l| !l.trim().is_empty()))
}

/// The point of one ASCII line, shared by the PCD and PLY readers: `cols` are the value indices
/// of x, y, z; a line with fewer than `min_values` values (or too few for `cols`) or a value that
/// is not a number is an error naming `what` (point / vertex) and its index `i`.
pub(crate) fn ascii_xyz(line: &str, cols: [usize; 3], min_values: usize, what: &str, i: usize) -> Result<Point3<f64>, String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let need = min_values.max(cols.iter().max().map_or(0, |c| c + 1));
    if words.len() < need {
        return Err(format!("{what} {i}: {} values, expected {need}", words.len()));
    }
    let value = |c: usize| words[c].parse::<f64>().map_err(|_| format!("{what} {i}: `{}` is not a number", words[c]));
    Ok(Point3::new(value(cols[0])?, value(cols[1])?, value(cols[2])?))
}

/// A cloud file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CloudFormat {
    Pcd,
    Ply,
}

/// Which format the bytes are in, if any.
pub fn sniff(bytes: &[u8]) -> Option<CloudFormat> {
    if ply::sniff(bytes) {
        Some(CloudFormat::Ply)
    } else if pcd::sniff(bytes) {
        Some(CloudFormat::Pcd)
    } else {
        None
    }
}

/// Parses a PCD or PLY file held in memory.
pub fn parse_cloud(bytes: &[u8]) -> Result<Vec<Point3<f64>>, ReadError> {
    match sniff(bytes) {
        Some(CloudFormat::Pcd) => pcd::parse(bytes),
        Some(CloudFormat::Ply) => ply::parse(bytes),
        None => Err(ReadError::NotPointCloud),
    }
}

/// Reads a PCD or PLY file.
pub fn read_cloud(path: &Path) -> Result<Vec<Point3<f64>>, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io { path: path.display().to_string(), source })?;
    parse_cloud(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_lines_give_points_or_named_errors() {
        let lines: Vec<&str> = ascii_lines(b"1 2 3\n\n  \n4 5 6 7\n").unwrap().collect();
        assert_eq!(lines, ["1 2 3", "4 5 6 7"]);
        assert!(ascii_lines(&[0xff, 0xfe]).err().is_some_and(|e| e.contains("not text")));
        assert_eq!(ascii_xyz("4 5 6 7", [1, 2, 3], 4, "point", 0).unwrap(), Point3::new(5.0, 6.0, 7.0));
        assert_eq!(ascii_xyz("1 2", [0, 1, 2], 0, "vertex", 3).unwrap_err(), "vertex 3: 2 values, expected 3");
        assert_eq!(ascii_xyz("1 2 3", [0, 1, 2], 4, "point", 1).unwrap_err(), "point 1: 3 values, expected 4");
        assert!(ascii_xyz("1 2 x", [0, 1, 2], 3, "point", 2).unwrap_err().contains("`x` is not a number"));
    }

    #[test]
    fn sniffs_by_content() {
        let p = [Point3::new(1.0, 2.0, 3.0)];
        assert_eq!(sniff(&pcd::write(&p, pcd::PcdData::Binary)), Some(CloudFormat::Pcd));
        assert_eq!(sniff(&ply::write(&p, ply::PlyFormat::Ascii)), Some(CloudFormat::Ply));
        assert_eq!(parse_cloud(&ply::write(&p, ply::PlyFormat::Ascii)).unwrap(), p.to_vec());
    }

    #[test]
    fn non_clouds_are_rejected() {
        for bytes in [&b""[..], b"hello world\n", b"\x89PNG\r\n\x1a\n\0\0", b"{\"points\": []}", &[0xff; 64]] {
            assert!(matches!(parse_cloud(bytes), Err(ReadError::NotPointCloud)));
        }
    }

    #[test]
    fn missing_file_is_an_io_error() {
        let err = read_cloud(Path::new("/nonexistent/cloud.pcd")).unwrap_err();
        assert!(matches!(err, ReadError::Io { .. }));
        assert!(err.to_string().contains("/nonexistent/cloud.pcd"));
    }

    #[test]
    fn empty_cloud_reads_as_no_points() {
        let bytes = pcd::write(&[], pcd::PcdData::Binary);
        assert!(parse_cloud(&bytes).unwrap().is_empty());
    }
}
