//! Scalar field types of PCD and PLY files and their decoding from raw bytes (shared by both readers).

/// Byte order of a binary body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endian {
    /// Least significant byte first (PCD binary, PLY `binary_little_endian`).
    Little,
    /// Most significant byte first (PLY `binary_big_endian`).
    Big,
}

/// One numeric field type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
}

impl Scalar {
    /// Size in bytes.
    pub fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::I64 | Self::U64 | Self::F64 => 8,
        }
    }

    /// The type of a PCD field from its `TYPE` letter (I, U, F) and `SIZE` in bytes.
    pub fn from_pcd(letter: &str, size: usize) -> Option<Self> {
        Some(match (letter, size) {
            ("I", 1) => Self::I8,
            ("U", 1) => Self::U8,
            ("I", 2) => Self::I16,
            ("U", 2) => Self::U16,
            ("I", 4) => Self::I32,
            ("U", 4) => Self::U32,
            ("I", 8) => Self::I64,
            ("U", 8) => Self::U64,
            ("F", 4) => Self::F32,
            ("F", 8) => Self::F64,
            _ => return None,
        })
    }

    /// The type of a PLY property from its name (`float`, `float32`, `uchar`, …).
    pub fn from_ply(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    /// Decodes one value from the first `self.size()` bytes of `bytes`; `None` if there are fewer.
    pub fn decode(self, bytes: &[u8], endian: Endian) -> Option<f64> {
        let raw = bytes.get(..self.size())?;
        let mut buf = [0u8; 8];
        buf[..raw.len()].copy_from_slice(raw);
        if endian == Endian::Big {
            buf[..raw.len()].reverse();
        }
        let [b0, b1, b2, b3, ..] = buf;
        Some(match self {
            Self::I8 => f64::from(b0 as i8),
            Self::U8 => f64::from(b0),
            Self::I16 => f64::from(i16::from_le_bytes([b0, b1])),
            Self::U16 => f64::from(u16::from_le_bytes([b0, b1])),
            Self::I32 => f64::from(i32::from_le_bytes([b0, b1, b2, b3])),
            Self::U32 => f64::from(u32::from_le_bytes([b0, b1, b2, b3])),
            Self::I64 => i64::from_le_bytes(buf) as f64,
            Self::U64 => u64::from_le_bytes(buf) as f64,
            Self::F32 => f64::from(f32::from_le_bytes([b0, b1, b2, b3])),
            Self::F64 => f64::from_le_bytes(buf),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_both_byte_orders() {
        let le = 1.5f32.to_le_bytes();
        let be = 1.5f32.to_be_bytes();
        assert_eq!(Scalar::F32.decode(&le, Endian::Little), Some(1.5));
        assert_eq!(Scalar::F32.decode(&be, Endian::Big), Some(1.5));
        assert_eq!(Scalar::I16.decode(&(-3i16).to_be_bytes(), Endian::Big), Some(-3.0));
        assert_eq!(Scalar::F64.decode(&(-2.25f64).to_le_bytes(), Endian::Little), Some(-2.25));
        assert_eq!(Scalar::U8.decode(&[200], Endian::Little), Some(200.0));
    }

    #[test]
    fn short_input_is_none() {
        assert_eq!(Scalar::F64.decode(&[0; 7], Endian::Little), None);
    }

    #[test]
    fn names_map_to_types() {
        assert_eq!(Scalar::from_pcd("F", 4), Some(Scalar::F32));
        assert_eq!(Scalar::from_pcd("F", 2), None);
        assert_eq!(Scalar::from_ply("uchar"), Some(Scalar::U8));
        assert_eq!(Scalar::from_ply("float64"), Some(Scalar::F64));
        assert_eq!(Scalar::from_ply("quad"), None);
    }
}
