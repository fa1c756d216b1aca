//! The SDK's checksum on `LowCmd_` and `LowState_` (go2-facts.md §4.3): CRC-32 with polynomial
//! 0x04C11DB7, init 0xFFFFFFFF, MSB first, no final XOR (CRC-32/MPEG-2), over the message's C struct
//! laid out little-endian with natural alignment, as 32-bit words, all but the last (the crc field
//! itself). The firmware drops a `LowCmd_` whose crc does not match, so every command is sealed here.
//!
//! The C layout differs from the CDR wire form (C pads each nested struct to its alignment; CDR
//! does not), so the packing below is written out field by field; the sizes are the SDK's (812
//! and 1180 bytes).

use super::idl::{LowCmd, LowState};

/// Bytes of `LowCmd_` as a C struct.
pub const LOW_CMD_C_SIZE: usize = 812;
/// Bytes of `LowState_` as a C struct.
pub const LOW_STATE_C_SIZE: usize = 1180;

const MPEG2: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_MPEG_2);

/// The SDK's `crc32_core` over `words`.
pub fn crc32_words(words: impl IntoIterator<Item = u32>) -> u32 {
    let mut digest = MPEG2.digest();
    for w in words {
        digest.update(&w.to_be_bytes());
    }
    digest.finalize()
}

/// CRC of a C-layout buffer: its little-endian words, all but the last.
fn crc_of_layout(bytes: &[u8]) -> u32 {
    let n = bytes.len() / 4 - 1;
    crc32_words((0..n).map(|i| u32::from_le_bytes([bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]])))
}

/// A little-endian writer that aligns each scalar to its size, as a C compiler lays out a struct.
struct CLayout(Vec<u8>);

impl CLayout {
    fn align(&mut self, a: usize) {
        while !self.0.len().is_multiple_of(a) {
            self.0.push(0);
        }
    }
    fn u8s(&mut self, v: &[u8]) {
        self.0.extend_from_slice(v);
    }
    fn u16(&mut self, v: u16) {
        self.align(2);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i16(&mut self, v: i16) {
        self.u16(v as u16);
    }
    fn u32(&mut self, v: u32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.u32(v as u32);
    }
    fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }
}

/// `LowCmd_` as the SDK's C struct.
pub fn low_cmd_layout(cmd: &LowCmd) -> Vec<u8> {
    let mut b = CLayout(Vec::with_capacity(LOW_CMD_C_SIZE));
    b.u8s(&cmd.head);
    b.u8s(&[cmd.level_flag, cmd.frame_reserve]);
    cmd.sn.iter().chain(&cmd.version).for_each(|&v| b.u32(v));
    b.u16(cmd.bandwidth);
    for m in &cmd.motor_cmd {
        b.align(4);
        b.u8s(&[m.mode]);
        [m.q, m.dq, m.tau, m.kp, m.kd].iter().for_each(|&v| b.f32(v));
        m.reserve.iter().for_each(|&v| b.u32(v));
    }
    b.u8s(&[cmd.bms_cmd.off]);
    b.u8s(&cmd.bms_cmd.reserve);
    b.u8s(&cmd.wireless_remote);
    b.u8s(&cmd.led);
    b.u8s(&cmd.fan);
    b.u8s(&[cmd.gpio]);
    b.u32(cmd.reserve);
    b.u32(cmd.crc);
    b.0
}

/// `LowState_` as the SDK's C struct.
pub fn low_state_layout(s: &LowState) -> Vec<u8> {
    let mut b = CLayout(Vec::with_capacity(LOW_STATE_C_SIZE));
    b.u8s(&s.head);
    b.u8s(&[s.level_flag, s.frame_reserve]);
    s.sn.iter().chain(&s.version).for_each(|&v| b.u32(v));
    b.u16(s.bandwidth);
    let imu = &s.imu_state;
    imu.quaternion.iter().chain(&imu.gyroscope).chain(&imu.accelerometer).chain(&imu.rpy).for_each(|&v| b.f32(v));
    b.u8s(&[imu.temperature]);
    for m in &s.motor_state {
        b.align(4);
        b.u8s(&[m.mode]);
        [m.q, m.dq, m.ddq, m.tau_est, m.q_raw, m.dq_raw, m.ddq_raw].iter().for_each(|&v| b.f32(v));
        b.u8s(&[m.temperature]);
        b.u32(m.lost);
        m.reserve.iter().for_each(|&v| b.u32(v));
    }
    let bms = &s.bms_state;
    b.align(4);
    b.u8s(&[bms.version_high, bms.version_low, bms.status, bms.soc]);
    b.i32(bms.current);
    b.u16(bms.cycle);
    b.u8s(&bms.bq_ntc);
    b.u8s(&bms.mcu_ntc);
    bms.cell_vol.iter().for_each(|&v| b.u16(v));
    s.foot_force.iter().chain(&s.foot_force_est).for_each(|&v| b.i16(v));
    b.u32(s.tick);
    b.u8s(&s.wireless_remote);
    b.u8s(&[s.bit_flag]);
    b.f32(s.adc_reel);
    b.u8s(&[s.temperature_ntc1, s.temperature_ntc2]);
    b.f32(s.power_v);
    b.f32(s.power_a);
    s.fan_frequency.iter().for_each(|&v| b.u16(v));
    b.u32(s.reserve);
    b.u32(s.crc);
    b.0
}

/// The crc a `LowCmd_` must carry.
pub fn low_cmd_crc(cmd: &LowCmd) -> u32 {
    crc_of_layout(&low_cmd_layout(cmd))
}

/// The crc a `LowState_` must carry.
pub fn low_state_crc(s: &LowState) -> u32 {
    crc_of_layout(&low_state_layout(s))
}

/// Sets `cmd.crc`.
pub fn seal_low_cmd(cmd: &mut LowCmd) {
    cmd.crc = low_cmd_crc(cmd);
}

/// Sets `s.crc`.
pub fn seal_low_state(s: &mut LowState) {
    s.crc = low_state_crc(s);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The SDK's word-wise loop, written from the algorithm (go2-facts §4.3): for each 32-bit word,
    /// MSB first, shift the register left, XOR the polynomial when the bit shifted out differs
    /// from the data bit.
    fn crc32_core_reference(words: &[u32]) -> u32 {
        let mut crc: u32 = 0xFFFF_FFFF;
        for &w in words {
            for bit in (0..32).rev() {
                let top = crc & 0x8000_0000 != 0;
                crc <<= 1;
                if top ^ ((w >> bit) & 1 != 0) {
                    crc ^= 0x04C1_1DB7;
                }
            }
        }
        crc
    }

    #[test]
    fn crc_matches_the_word_wise_algorithm_on_random_buffers() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..50 {
            let words: Vec<u32> = (0..rng.random_range(1..300)).map(|_| rng.random()).collect();
            assert_eq!(crc32_words(words.iter().copied()), crc32_core_reference(&words));
        }
    }

    #[test]
    fn crc_of_known_words() {
        // CRC-32/MPEG-2's check value is over the bytes "123456789"; as words, "1234" "5678" read
        // big-endian feed the same bits.
        let bytes = *b"12345678";
        let words = [u32::from_be_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]), u32::from_be_bytes([bytes[4], bytes[5], bytes[6], bytes[7]])];
        assert_eq!(crc32_words(words), MPEG2.checksum(b"12345678"));
        assert_eq!(MPEG2.checksum(b"123456789"), 0x0376_E6E7);
        // One zero word from the all-ones register: hand-run of the loop above.
        assert_eq!(crc32_words([0]), crc32_core_reference(&[0]));
        assert_eq!(crc32_words([0]), 0xC704_DD7B);
    }

    #[test]
    fn an_empty_command_carries_the_crc_the_interop_peer_computes() {
        // tests/dds/unitree_peer.py (a table-driven CRC over the struct module's packing) gives
        // 0x322AC991 for head FE EF, level_flag 0xFF and every other field zero.
        let cmd = LowCmd { head: [0xFE, 0xEF], level_flag: 0xFF, ..Default::default() };
        assert_eq!(low_cmd_crc(&cmd), 0x322A_C991);
    }

    #[test]
    fn layouts_have_the_sdks_sizes_and_offsets() {
        let mut cmd = LowCmd::default();
        cmd.motor_cmd[0].q = 1.0;
        cmd.crc = 0xAABB_CCDD;
        let b = low_cmd_layout(&cmd);
        assert_eq!(b.len(), LOW_CMD_C_SIZE);
        // motor_cmd starts at 24 (after head, flags, sn, version, bandwidth and 2 pad bytes); q at +4.
        assert_eq!(&b[28..32], &1.0f32.to_le_bytes());
        assert_eq!(&b[808..812], &0xAABB_CCDDu32.to_le_bytes());
        let s = LowState { tick: 0x0102_0304, ..Default::default() };
        let b = low_state_layout(&s);
        assert_eq!(b.len(), LOW_STATE_C_SIZE);
        // tick after: 24 header + 56 imu + 20·48 motors + 44 bms + 16 foot forces = 1100.
        assert_eq!(&b[1100..1104], &0x0102_0304u32.to_le_bytes());
    }

    #[test]
    fn the_crc_excludes_its_own_field_and_covers_every_other() {
        let mut cmd = LowCmd::default();
        seal_low_cmd(&mut cmd);
        let sealed = cmd.crc;
        cmd.crc ^= 0xFFFF;
        assert_eq!(low_cmd_crc(&cmd), sealed);
        cmd.motor_cmd[11].kd = 0.5;
        assert_ne!(low_cmd_crc(&cmd), sealed);
        let mut s = LowState::default();
        seal_low_state(&mut s);
        let sealed = s.crc;
        s.fan_frequency[3] = 1;
        assert_ne!(low_state_crc(&s), sealed);
    }
}
