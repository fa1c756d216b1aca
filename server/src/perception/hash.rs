//! A fast hash for packed integer keys (voxels, grid columns): the splitmix64 finaliser. Full
//! avalanche in a few instructions; std's SipHash costs more than the work around each lookup in
//! the voxel grid and the k-NN grid, and a plain multiply leaves the top bits (which hashbrown's
//! tags use) blind to the high key bits.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Hasher for `u64` keys; other inputs are folded in 8 bytes at a time.
#[derive(Default)]
pub struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut b = [0u8; 8];
            b[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(b));
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = mix(self.0 ^ v);
    }
}

/// The splitmix64 finaliser.
pub fn mix(v: u64) -> u64 {
    let mut x = v;
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// A hash map keyed by packed `u64` keys.
pub type KeyMap<V> = HashMap<u64, V, BuildHasherDefault<KeyHasher>>;

/// ⌊v⌋ as an integer without a libm call (x86-64 without SSE4.1 has no rounding instruction);
/// saturates far out, NaN gives 0.
pub fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v { t.saturating_sub(1) } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_and_mix() {
        assert_eq!((floor_i64(-0.5), floor_i64(2.0), floor_i64(-3.0), floor_i64(2.7)), (-1, 2, -3, 2));
        assert_eq!((floor_i64(1e300), floor_i64(-1e300), floor_i64(f64::NAN)), (i64::MAX, i64::MIN, 0));
        // Keys differing only in their high bits spread over the top bits too.
        let tops: std::collections::HashSet<u64> = (0..64u64).map(|x| mix(x << 42) >> 58).collect();
        assert!(tops.len() > 30, "{}", tops.len());
        let mut m: KeyMap<u32> = KeyMap::default();
        m.insert(7, 1);
        assert_eq!(m.get(&7), Some(&1));
    }
}
