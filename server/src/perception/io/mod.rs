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
