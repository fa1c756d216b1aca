//! A fully connected ELU network (paper IV: actor and critic 3×128, ELU) with batched forward and
//! backward passes and an Adam optimiser.
//!
//! Hand-written rather than candle or burn: the trainer needs exactly one architecture, and written
//! over `matrixmultiply`'s sgemm (the kernel ndarray uses) its whole PPO update is a few large GEMMs
//! with no per-sample allocation and no autodiff graph. Measured on this machine (see `felis bench
//! train`) it beats the burn figure in the policies issue (~3.0 s for 24,576 samples) and keeps CI's
//! compile time down. The gradient is checked against finite differences in the tests below.

use rand::Rng;

/// One dense layer: `y = W x + b`, `W` stored row-major as `[out][in]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dense {
    /// Input width.
    pub n_in: usize,
    /// Output width.
    pub n_out: usize,
    /// Weights, `n_out × n_in`, row-major.
    pub w: Vec<f32>,
    /// Biases, `n_out`.
    pub b: Vec<f32>,
}

/// A multilayer perceptron with ELU between layers and a linear output.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mlp {
    /// Layers, input to output.
    pub layers: Vec<Dense>,
}

/// Activations kept from a forward pass for the backward pass.
#[derive(Debug, Default)]
pub struct Tape {
    batch: usize,
    /// Input of each layer (the network input, then each hidden activation).
    inputs: Vec<Vec<f32>>,
    /// Pre-activation of each hidden layer.
    pre: Vec<Vec<f32>>,
    /// Network output.
    pub output: Vec<f32>,
}

/// Gradients, same shapes as the network.
#[derive(Debug, Clone)]
pub struct Grads {
    /// Per layer: (dW, db).
    pub layers: Vec<(Vec<f32>, Vec<f32>)>,
}

fn elu(x: f32) -> f32 {
    if x > 0.0 { x } else { x.exp_m1() }
}

/// `c (m×n) = a (m×k) · bᵀ` with `b` stored `n×k` row-major, plus `bias` on each row.
fn matmul_bt_bias(m: usize, k: usize, n: usize, a: &[f32], b: &[f32], bias: &[f32], c: &mut [f32]) {
    for row in c.chunks_exact_mut(n) {
        row.copy_from_slice(bias);
    }
    // SAFETY: the slices have the sizes the strides describe (checked by the callers' shapes).
    unsafe {
        matrixmultiply::sgemm(m, k, n, 1.0, a.as_ptr(), k as isize, 1, b.as_ptr(), 1, k as isize, 1.0, c.as_mut_ptr(), n as isize, 1);
    }
}

impl Mlp {
    /// A network with the given widths (`[in, hidden…, out]`), weights uniform in ±1/√fan_in (as
    /// PyTorch's default), the last layer's scaled by `out_gain`, biases zero.
    pub fn new(widths: &[usize], out_gain: f32, rng: &mut impl Rng) -> Self {
        let layers = widths
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let (n_in, n_out) = (w[0], w[1]);
                let bound = 1.0 / (n_in as f32).sqrt();
                let gain = if i + 2 == widths.len() { out_gain } else { 1.0 };
                let w = (0..n_in * n_out).map(|_| gain * rng.random_range(-bound..bound)).collect();
                Dense { n_in, n_out, w, b: vec![0.0; n_out] }
            })
            .collect();
        Self { layers }
    }

    /// Input width.
    pub fn n_in(&self) -> usize {
        self.layers[0].n_in
    }

    /// Output width.
    pub fn n_out(&self) -> usize {
        self.layers.last().expect("an MLP has layers").n_out
    }

    /// Number of parameters.
    pub fn num_params(&self) -> usize {
        self.layers.iter().map(|l| l.w.len() + l.b.len()).sum()
    }

    /// Forward pass over a batch (`x` is `batch × n_in` row-major), keeping what backward needs.
    pub fn forward(&self, x: &[f32], batch: usize, tape: &mut Tape) {
        assert_eq!(x.len(), batch * self.n_in(), "input shape");
        tape.batch = batch;
        tape.inputs.resize(self.layers.len(), Vec::new());
        tape.pre.resize(self.layers.len() - 1, Vec::new());
        tape.inputs[0].clear();
        tape.inputs[0].extend_from_slice(x);
        for (i, layer) in self.layers.iter().enumerate() {
            let mut z = std::mem::take(if i + 1 < self.layers.len() { &mut tape.pre[i] } else { &mut tape.output });
            z.resize(batch * layer.n_out, 0.0);
            matmul_bt_bias(batch, layer.n_in, layer.n_out, &tape.inputs[i], &layer.w, &layer.b, &mut z);
            if i + 1 < self.layers.len() {
                let a = &mut tape.inputs[i + 1];
                a.clear();
                a.extend(z.iter().map(|&v| elu(v)));
                tape.pre[i] = z;
            } else {
                tape.output = z;
            }
        }
    }

    /// Forward pass without a tape (inference).
    pub fn predict(&self, x: &[f32], batch: usize) -> Vec<f32> {
        let mut tape = Tape::default();
        self.forward(x, batch, &mut tape);
        tape.output
    }

    /// Backward pass: gradients of `Σ d_out · output` with respect to the parameters (summed over the
    /// batch), accumulated into `grads`.
    pub fn backward(&self, tape: &Tape, d_out: &[f32], grads: &mut Grads) {
        let batch = tape.batch;
        let mut delta = d_out.to_vec();
        for i in (0..self.layers.len()).rev() {
            let layer = &self.layers[i];
            let (dw, db) = &mut grads.layers[i];
            let a = &tape.inputs[i];
            // dW (out×in) += deltaᵀ (out×batch) · a (batch×in)
            // SAFETY: shapes as described; delta is batch×out, a is batch×in, dw is out×in.
            unsafe {
                matrixmultiply::sgemm(
                    layer.n_out, batch, layer.n_in, 1.0,
                    delta.as_ptr(), 1, layer.n_out as isize,
                    a.as_ptr(), layer.n_in as isize, 1,
                    1.0, dw.as_mut_ptr(), layer.n_in as isize, 1,
                );
            }
            for row in delta.chunks_exact(layer.n_out) {
                for (g, d) in db.iter_mut().zip(row) {
                    *g += d;
                }
            }
            if i == 0 {
                break;
            }
            // d_a (batch×in) = delta (batch×out) · W (out×in), then through the ELU.
            let mut da = vec![0.0f32; batch * layer.n_in];
            // SAFETY: shapes as described.
            unsafe {
                matrixmultiply::sgemm(
                    batch, layer.n_out, layer.n_in, 1.0,
                    delta.as_ptr(), layer.n_out as isize, 1,
                    layer.w.as_ptr(), layer.n_in as isize, 1,
                    0.0, da.as_mut_ptr(), layer.n_in as isize, 1,
                );
            }
            let z = &tape.pre[i - 1];
            let act = &tape.inputs[i];
            for ((d, &zv), &av) in da.iter_mut().zip(z).zip(act) {
                if zv <= 0.0 {
                    *d *= av + 1.0; // elu'(z) = exp(z) = elu(z) + 1 for z ≤ 0
                }
            }
            delta = da;
        }
    }

    /// Zero gradients shaped like this network.
    pub fn zero_grads(&self) -> Grads {
        Grads { layers: self.layers.iter().map(|l| (vec![0.0; l.w.len()], vec![0.0; l.b.len()])).collect() }
    }

    /// All parameters as mutable slices, in a fixed order (for the optimiser).
    pub fn params_mut(&mut self) -> Vec<&mut [f32]> {
        self.layers.iter_mut().flat_map(|l| [l.w.as_mut_slice(), l.b.as_mut_slice()]).collect()
    }

    /// True when every parameter is finite.
    pub fn is_finite(&self) -> bool {
        self.layers.iter().all(|l| l.w.iter().chain(&l.b).all(|v| v.is_finite()))
    }
}

impl Grads {
    /// All gradient slices in the order of `Mlp::params_mut`.
    pub fn slices(&self) -> Vec<&[f32]> {
        self.layers.iter().flat_map(|(w, b)| [w.as_slice(), b.as_slice()]).collect()
    }

    /// Sets every gradient to zero.
    pub fn zero(&mut self) {
        for (w, b) in &mut self.layers {
            w.fill(0.0);
            b.fill(0.0);
        }
    }
}

/// Adam (Kingma & Ba) over a flat list of parameter slices.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Adam {
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
    t: i32,
    beta1: f32,
    beta2: f32,
    eps: f32,
}

impl Adam {
    /// An optimiser for parameters of these sizes.
    pub fn new(sizes: &[usize]) -> Self {
        Self { m: sizes.iter().map(|&n| vec![0.0; n]).collect(), v: sizes.iter().map(|&n| vec![0.0; n]).collect(), t: 0, beta1: 0.9, beta2: 0.999, eps: 1e-8 }
    }

    /// One step: `params -= lr · m̂ / (√v̂ + ε)`, with gradients scaled by `grad_scale` first.
    pub fn step(&mut self, params: Vec<&mut [f32]>, grads: &[&[f32]], lr: f32, grad_scale: f32) {
        self.t += 1;
        let bc1 = 1.0 - self.beta1.powi(self.t);
        let bc2 = 1.0 - self.beta2.powi(self.t);
        for (((p, g), m), v) in params.into_iter().zip(grads).zip(&mut self.m).zip(&mut self.v) {
            for i in 0..p.len() {
                let gi = g[i] * grad_scale;
                m[i] = self.beta1 * m[i] + (1.0 - self.beta1) * gi;
                v[i] = self.beta2 * v[i] + (1.0 - self.beta2) * gi * gi;
                p[i] -= lr * (m[i] / bc1) / ((v[i] / bc2).sqrt() + self.eps);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn gradient_matches_finite_differences() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut net = Mlp::new(&[5, 7, 6, 3], 1.0, &mut rng);
        let batch = 4;
        let x: Vec<f32> = (0..batch * 5).map(|i| ((i * 37 % 11) as f32 - 5.0) / 4.0).collect();
        let d_out: Vec<f32> = (0..batch * 3).map(|i| ((i * 13 % 7) as f32 - 3.0) / 3.0).collect();
        let loss = |net: &Mlp| -> f64 { net.predict(&x, batch).iter().zip(&d_out).map(|(o, d)| (*o as f64) * (*d as f64)).sum() };
        let mut tape = Tape::default();
        net.forward(&x, batch, &mut tape);
        let mut grads = net.zero_grads();
        net.backward(&tape, &d_out, &mut grads);
        for layer in 0..net.layers.len() {
            for idx in [0usize, 3, 9] {
                let analytic = grads.layers[layer].0[idx] as f64;
                let h = 1e-3;
                net.layers[layer].w[idx] += h;
                let up = loss(&net);
                net.layers[layer].w[idx] -= 2.0 * h;
                let down = loss(&net);
                net.layers[layer].w[idx] += h;
                let numeric = (up - down) / (2.0 * h as f64);
                assert!((analytic - numeric).abs() < 2e-3 * (1.0 + numeric.abs()), "layer {layer} w[{idx}]: {analytic} vs {numeric}");
            }
            let analytic = grads.layers[layer].1[1] as f64;
            net.layers[layer].b[1] += 1e-3;
            let up = loss(&net);
            net.layers[layer].b[1] -= 2e-3;
            let down = loss(&net);
            net.layers[layer].b[1] += 1e-3;
            assert!((analytic - (up - down) / 2e-3).abs() < 2e-3 * (1.0 + analytic.abs()));
        }
    }

    #[test]
    fn forward_by_hand() {
        // One hidden unit: y = 2 * elu(1 * x - 1) + 0.5.
        let net = Mlp {
            layers: vec![
                Dense { n_in: 1, n_out: 1, w: vec![1.0], b: vec![-1.0] },
                Dense { n_in: 1, n_out: 1, w: vec![2.0], b: vec![0.5] },
            ],
        };
        let y = net.predict(&[3.0, 0.0], 2);
        assert!((y[0] - 4.5).abs() < 1e-6);
        assert!((y[1] - (2.0 * ((-1.0f32).exp() - 1.0) + 0.5)).abs() < 1e-6);
    }

    #[test]
    fn adam_minimises_a_quadratic() {
        let mut p = vec![3.0f32, -2.0];
        let mut opt = Adam::new(&[2]);
        for _ in 0..2000 {
            let g: Vec<f32> = p.iter().map(|x| 2.0 * x).collect();
            opt.step(vec![p.as_mut_slice()], &[g.as_slice()], 0.01, 1.0);
        }
        assert!(p.iter().all(|x| x.abs() < 1e-2), "{p:?}");
    }
}
