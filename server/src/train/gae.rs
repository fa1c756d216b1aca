//! Generalised advantage estimation (Schulman et al.), as rsl_rl computes it: time-outs are not
//! terminal (their reward is bootstrapped with γ·V(s) before this runs), terminations are.

/// Advantages and returns for a rollout stored time-major (`[t][env]`, `steps × envs`).
///
/// `dones[t][e]` marks that step `t` ended env `e`'s episode (after a termination the next value is
/// not used); `last_values` are the critic's values of the states after the last step.
pub fn compute_gae(
    rewards: &[f32],
    values: &[f32],
    dones: &[bool],
    last_values: &[f32],
    envs: usize,
    gamma: f32,
    lambda: f32,
) -> (Vec<f32>, Vec<f32>) {
    let steps = rewards.len() / envs;
    let mut advantages = vec![0.0f32; rewards.len()];
    let mut next_adv = vec![0.0f32; envs];
    for t in (0..steps).rev() {
        for e in 0..envs {
            let i = t * envs + e;
            let next_value = if t + 1 == steps { last_values[e] } else { values[i + envs] };
            let not_done = if dones[i] { 0.0 } else { 1.0 };
            let delta = rewards[i] + gamma * next_value * not_done - values[i];
            next_adv[e] = delta + gamma * lambda * not_done * next_adv[e];
            advantages[i] = next_adv[e];
        }
    }
    let returns = advantages.iter().zip(values).map(|(a, v)| a + v).collect();
    (advantages, returns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_steps_by_hand_with_a_done() {
        // One env, γ = 0.5, λ = 0.5. Rewards 1, 2, 3; values 0.5, 1, 1.5; step 1 ends the episode;
        // the value after the last step is 2.
        let (adv, ret) = compute_gae(&[1.0, 2.0, 3.0], &[0.5, 1.0, 1.5], &[false, true, false], &[2.0], 1, 0.5, 0.5);
        // t=2: δ = 3 + 0.5·2 − 1.5 = 2.5, A = 2.5
        // t=1: done: δ = 2 − 1 = 1, A = 1
        // t=0: δ = 1 + 0.5·1 − 0.5 = 1, A = 1 + 0.25·1 = 1.25
        assert_eq!(adv, vec![1.25, 1.0, 2.5]);
        assert_eq!(ret, vec![1.75, 2.0, 4.0]);
    }

    #[test]
    fn matches_a_naive_discounted_sum_when_lambda_is_one() {
        // With λ = 1 and no dones, A_t + V_t = Σ γ^k r_{t+k} + γ^{T−t} V_T.
        let r = [0.3f32, -0.2, 0.9, 0.1];
        let v = [0.1f32, 0.4, -0.3, 0.2];
        let (_, ret) = compute_gae(&r, &v, &[false; 4], &[0.7], 1, 0.9, 1.0);
        for t in 0..4 {
            let mut g = 0.0f32;
            for k in t..4 {
                g += 0.9f32.powi((k - t) as i32) * r[k];
            }
            g += 0.9f32.powi((4 - t) as i32) * 0.7;
            assert!((ret[t] - g).abs() < 1e-5);
        }
    }
}
