//! Running mean and variance of observations (Welford/Chan), frozen into the exported actor's first
//! layer so the ONNX file takes raw observations like the Isaac Lab exports.

/// Per-feature running statistics.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RunningNorm {
    /// Mean per feature.
    pub mean: Vec<f64>,
    /// Variance per feature.
    pub var: Vec<f64>,
    /// Samples seen.
    pub count: f64,
}

impl RunningNorm {
    /// Statistics of nothing yet (mean 0, variance 1).
    pub fn new(n: usize) -> Self {
        Self { mean: vec![0.0; n], var: vec![1.0; n], count: 1e-4 }
    }

    /// Folds a batch (`rows × n`, row-major) in.
    pub fn update(&mut self, batch: &[f32], rows: usize) {
        let n = self.mean.len();
        if rows == 0 {
            return;
        }
        let mut mean = vec![0.0f64; n];
        let mut m2 = vec![0.0f64; n];
        for row in batch.chunks_exact(n) {
            for (i, &x) in row.iter().enumerate() {
                mean[i] += x as f64;
            }
        }
        mean.iter_mut().for_each(|m| *m /= rows as f64);
        for row in batch.chunks_exact(n) {
            for (i, &x) in row.iter().enumerate() {
                m2[i] += (x as f64 - mean[i]).powi(2);
            }
        }
        let b = rows as f64;
        let total = self.count + b;
        for i in 0..n {
            let delta = mean[i] - self.mean[i];
            let m_a = self.var[i] * self.count;
            let m_b = m2[i];
            self.var[i] = (m_a + m_b + delta * delta * self.count * b / total) / total;
            self.mean[i] += delta * b / total;
        }
        self.count = total;
    }

    /// Normalises in place: `(x − mean) / √(var + ε)`, clipped to ±10.
    pub fn apply(&self, x: &mut [f32]) {
        let n = self.mean.len();
        for row in x.chunks_exact_mut(n) {
            for (i, v) in row.iter_mut().enumerate() {
                *v = (((*v as f64 - self.mean[i]) / (self.var[i] + 1e-8).sqrt()) as f32).clamp(-10.0, 10.0);
            }
        }
    }

    /// Per-feature scale `1/√(var + ε)`.
    pub fn inv_std(&self) -> Vec<f64> {
        self.var.iter().map(|v| 1.0 / (v + 1e-8).sqrt()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_batch_statistics() {
        let mut norm = RunningNorm::new(2);
        norm.count = 0.0;
        norm.update(&[1.0, 10.0, 3.0, 10.0], 2);
        norm.update(&[5.0, 10.0, 7.0, 14.0], 2);
        // x: 1,3,5,7 → mean 4, var 5; y: 10,10,10,14 → mean 11, var 3
        assert!((norm.mean[0] - 4.0).abs() < 1e-9 && (norm.var[0] - 5.0).abs() < 1e-9);
        assert!((norm.mean[1] - 11.0).abs() < 1e-9 && (norm.var[1] - 3.0).abs() < 1e-9);
    }
}
