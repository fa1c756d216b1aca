//! A task's reward as a table of named terms, as Isaac Lab's `RewTerm` tables give it (paper III-A,
//! R^l, R^p and R^n): each row holds a term's name, as `[rewards]` and the logs know it, beside the
//! function that computes its unweighted value; the weights are read from `[rewards]` by name.

use super::config::{ConfigError, RewardWeights};

/// One reward term of a task `T`: its name and its unweighted value from the task and what its
/// step produced (`S`), usually one function of [`super::rewards`].
pub struct RewardTerm<T, S> {
    /// The term's name in `[rewards]` and in the log columns.
    pub name: &'static str,
    /// The term's unweighted value.
    pub f: fn(&T, &S) -> f64,
}

/// The names of a table's terms, in its order.
pub fn names<T, S>(terms: &[RewardTerm<T, S>]) -> Vec<&'static str> {
    terms.iter().map(|t| t.name).collect()
}

/// A task's terms with their weights from `[rewards]`.
pub struct WeightedTerms<T: 'static, S: 'static> {
    terms: &'static [RewardTerm<T, S>],
    weights: Vec<f64>,
}

impl<T, S> WeightedTerms<T, S> {
    /// `terms` weighed by `weights`; refused when `[rewards]` leaves a term out or names one the
    /// table does not have.
    pub fn new(terms: &'static [RewardTerm<T, S>], weights: &RewardWeights) -> Result<Self, ConfigError> {
        Ok(Self { terms, weights: weights.resolve(&names(terms))? })
    }

    /// The terms' names, in log order.
    pub fn names(&self) -> Vec<&'static str> {
        names(self.terms)
    }

    /// The weight of the term called `name`, if the table has one.
    pub fn weight(&self, name: &str) -> Option<f64> {
        self.terms.iter().position(|t| t.name == name).map(|k| self.weights[k])
    }

    /// The step reward: each term times its signed weight times `dt` (Isaac Lab's scaling), written
    /// per term into `out` for the logs; returns their sum.
    pub fn weigh(&self, task: &T, step: &S, dt: f64, out: &mut [f32]) -> f64 {
        let mut reward = 0.0;
        for (k, (term, w)) in self.terms.iter().zip(&self.weights).enumerate() {
            let weighted = w * (term.f)(task, step) * dt;
            out[k] = weighted as f32;
            reward += weighted;
        }
        reward
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TERMS: &[RewardTerm<f64, f64>] = &[RewardTerm { name: "task", f: |t, _| *t }, RewardTerm { name: "step", f: |_, s| *s }];

    #[test]
    fn weigh_scales_each_term_by_weight_and_dt() {
        let weights: RewardWeights = toml::from_str("step = -4.0\ntask = 1.5").unwrap();
        let table = WeightedTerms::new(TERMS, &weights).unwrap();
        assert_eq!(table.names(), ["task", "step"]);
        assert_eq!((table.weight("step"), table.weight("other")), (Some(-4.0), None));
        let mut out = [0.0f32; 2];
        let r = table.weigh(&2.0, &1.0, 0.02, &mut out);
        assert!((r - (3.0 - 4.0) * 0.02).abs() < 1e-12, "{r}");
        assert!((out[0] - 0.06).abs() < 1e-7 && (out[1] + 0.08).abs() < 1e-7, "{out:?}");
    }

    #[test]
    fn a_table_is_refused_with_the_term_its_weights_lack() {
        let weights: RewardWeights = toml::from_str("task = 1.0").unwrap();
        let err = WeightedTerms::new(TERMS, &weights).err().unwrap();
        assert!(err.to_string().contains("`step`"), "{err}");
    }
}
