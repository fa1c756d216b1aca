//! Action processing (go2-facts.md §1.7, §2.2): `q_target = default + 0.25 · action` in Isaac order,
//! reordered to SDK order. Non-finite, wrong-length or absurd actions are reported to the caller,
//! which turns them into a safe mode; they are never passed on.

use crate::go2::{self, NUM_JOINTS};

/// Largest raw action magnitude accepted (0.25 × 20 = 5 rad from the default pose is no posture).
pub const MAX_RAW_ACTION: f32 = 20.0;

/// Why an action was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActionError {
    /// Not 12 numbers.
    #[error("policy action has {0} entries, expected 12")]
    WrongLength(usize),
    /// NaN or infinity.
    #[error("policy action has a non-finite entry at index {0}")]
    NonFinite(usize),
    /// Beyond `MAX_RAW_ACTION`.
    #[error("policy action {value} at index {index} is beyond ±{MAX_RAW_ACTION}")]
    OutOfRange {
        /// Isaac index.
        index: usize,
        /// The value.
        value: f32,
    },
}

/// Checks a raw Isaac-order action.
pub fn validate(raw: &[f32]) -> Result<[f32; NUM_JOINTS], ActionError> {
    if raw.len() != NUM_JOINTS {
        return Err(ActionError::WrongLength(raw.len()));
    }
    for (i, &a) in raw.iter().enumerate() {
        if !a.is_finite() {
            return Err(ActionError::NonFinite(i));
        }
        if a.abs() > MAX_RAW_ACTION {
            return Err(ActionError::OutOfRange { index: i, value: a });
        }
    }
    Ok(std::array::from_fn(|i| raw[i]))
}

/// Joint targets, SDK order, from a raw Isaac-order action and an SDK-order default pose, clamped to
/// the mechanical joint ranges.
pub fn joint_targets(raw: &[f32], default_sdk: &[f64; NUM_JOINTS]) -> Result<[f64; NUM_JOINTS], ActionError> {
    let a = validate(raw)?;
    let a_sdk = go2::isaac_to_sdk(&a);
    Ok(std::array::from_fn(|j| {
        (default_sdk[j] + go2::ACTION_SCALE * a_sdk[j] as f64).clamp(go2::JOINT_RANGE_MIN[j], go2::JOINT_RANGE_MAX[j])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_and_reorder() {
        let mut raw = [0.0f32; 12];
        raw[9] = 0.4; // Isaac 9 = FR_calf = SDK motor 2
        raw[0] = -0.8; // Isaac 0 = FL_hip = SDK motor 3
        let q = joint_targets(&raw, &go2::STAND_POS).unwrap();
        assert!((q[2] - (-1.5 + 0.1)).abs() < 1e-6);
        assert!((q[3] - (0.1 - 0.2)).abs() < 1e-6);
        assert_eq!(q[0], go2::STAND_POS[0]);
    }

    #[test]
    fn bad_actions_are_refused() {
        assert_eq!(joint_targets(&[0.0; 11], &go2::STAND_POS), Err(ActionError::WrongLength(11)));
        let mut raw = [0.0f32; 12];
        raw[4] = f32::NAN;
        assert_eq!(validate(&raw), Err(ActionError::NonFinite(4)));
        raw[4] = 100.0;
        assert!(matches!(validate(&raw), Err(ActionError::OutOfRange { index: 4, .. })));
    }

    #[test]
    fn targets_stay_in_the_joint_ranges() {
        let q = joint_targets(&[19.0; 12], &go2::STAND_POS).unwrap();
        for j in 0..12 {
            assert!(q[j] <= go2::JOINT_RANGE_MAX[j] && q[j] >= go2::JOINT_RANGE_MIN[j]);
        }
    }
}
