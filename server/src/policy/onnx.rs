//! ONNX actors run with tract-onnx (paper V: "Policy inference is performed using ONNX models").
//!
//! The contract is the Isaac Lab / rsl_rl export's: one float input (named `obs` by convention; the
//! name is read, not assumed) of shape `[batch, obs_dim]`, one float output `actions` of shape
//! `[batch, act_dim]`, Isaac joint order. Loading checks the file against the layout it is meant for
//! and fails with a message naming the file and what is wrong: missing, not ONNX, wrong width, NaN
//! weights (a probe run must give finite outputs).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use tract_onnx::prelude::*;
use tract_onnx::tract_hir::infer::Factoid;
use tract_onnx::tract_hir::internal::DimLike;

/// Why a policy could not be loaded or run.
#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    /// The file does not exist.
    #[error("policy file {0} not found")]
    Missing(PathBuf),
    /// tract could not read or compile it.
    #[error("policy file {path} is not a usable ONNX model: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// tract's message.
        reason: String,
    },
    /// Input or output widths differ from the layout.
    #[error("policy file {path}: {what} has width {got}, expected {expected}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// "input" or "output".
        what: &'static str,
        /// Width in the file.
        got: usize,
        /// Width of the layout.
        expected: usize,
    },
    /// A probe run gave NaN or infinity.
    #[error("policy file {0}: outputs are not finite on a probe observation (NaN weights?)")]
    NonFinite(PathBuf),
    /// Inference failed at run time.
    #[error("policy inference failed: {0}")]
    Inference(String),
}

/// A loaded actor.
pub struct OnnxPolicy {
    path: PathBuf,
    model: InferenceModel,
    plans: Mutex<HashMap<usize, Arc<TypedRunnableModel>>>,
    /// Name of the input.
    pub input_name: String,
    /// Name of the output.
    pub output_name: String,
    /// Observation width.
    pub obs_dim: usize,
    /// Action width.
    pub act_dim: usize,
}

impl std::fmt::Debug for OnnxPolicy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "OnnxPolicy({}, {} → {})", self.path.display(), self.obs_dim, self.act_dim)
    }
}

fn invalid(path: &Path, e: impl std::fmt::Display) -> PolicyError {
    PolicyError::Invalid { path: path.to_path_buf(), reason: e.to_string() }
}

impl OnnxPolicy {
    /// Loads `path` and checks it maps `obs_dim` inputs to `act_dim` outputs.
    pub fn load(path: &Path, obs_dim: usize, act_dim: usize) -> Result<Self, PolicyError> {
        if !path.exists() {
            return Err(PolicyError::Missing(path.to_path_buf()));
        }
        let model = tract_onnx::onnx().model_for_path(path).map_err(|e| invalid(path, e))?;
        let input = *model.input_outlets().map_err(|e| invalid(path, e))?.first().ok_or_else(|| invalid(path, "no input"))?;
        let output = *model.output_outlets().map_err(|e| invalid(path, e))?.first().ok_or_else(|| invalid(path, "no output"))?;
        let input_name = model.node(input.node).name.clone();
        let output_name = model.outlet_label(output).unwrap_or(&model.node(output.node).name).to_string();
        let policy = Self { path: path.to_path_buf(), model, plans: Mutex::new(HashMap::new()), input_name, output_name, obs_dim, act_dim };
        // Compiling for batch 1 checks the input width; running a probe checks the output.
        let probe = vec![0.1f32; obs_dim];
        let out = policy.run_batch(&probe, 1).map_err(|e| match e {
            PolicyError::Inference(reason) => {
                let declared = policy.declared_input_width();
                match declared {
                    Some(w) if w != obs_dim => PolicyError::Shape { path: path.to_path_buf(), what: "input", got: w, expected: obs_dim },
                    _ => invalid(path, reason),
                }
            }
            other => other,
        })?;
        if out.len() != act_dim {
            return Err(PolicyError::Shape { path: path.to_path_buf(), what: "output", got: out.len(), expected: act_dim });
        }
        if out.iter().any(|v| !v.is_finite()) {
            return Err(PolicyError::NonFinite(path.to_path_buf()));
        }
        Ok(policy)
    }

    /// The file it came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn declared_input_width(&self) -> Option<usize> {
        let fact = self.model.input_fact(0).ok()?;
        let shape = fact.shape.concretize()?;
        shape.last()?.to_usize().ok()
    }

    fn plan(&self, batch: usize) -> Result<Arc<TypedRunnableModel>, PolicyError> {
        let mut plans = self.plans.lock().map_err(|_| PolicyError::Inference("plan cache poisoned".into()))?;
        if let Some(p) = plans.get(&batch) {
            return Ok(p.clone());
        }
        if let Some(w) = self.declared_input_width()
            && w != self.obs_dim
        {
            return Err(PolicyError::Shape { path: self.path.clone(), what: "input", got: w, expected: self.obs_dim });
        }
        let plan = self
            .model
            .clone()
            .with_input_fact(0, f32::fact([batch, self.obs_dim]).into())
            .and_then(|m| m.into_optimized())
            .and_then(|m| m.into_runnable())
            .map_err(|e| PolicyError::Inference(format!("{e:#}")))?;
        plans.insert(batch, plan.clone());
        Ok(plan)
    }

    /// Actions for `batch` observations (`batch × obs_dim`, row-major) → `batch × act_dim`.
    pub fn run_batch(&self, obs: &[f32], batch: usize) -> Result<Vec<f32>, PolicyError> {
        if obs.len() != batch * self.obs_dim {
            return Err(PolicyError::Inference(format!("got {} numbers for {batch} observations of width {}", obs.len(), self.obs_dim)));
        }
        let plan = self.plan(batch)?;
        let input = Tensor::from_shape(&[batch, self.obs_dim], obs).map_err(|e| PolicyError::Inference(e.to_string()))?;
        let out = plan.run(tvec!(input.into())).map_err(|e| PolicyError::Inference(format!("{e:#}")))?;
        let view = out[0].to_plain_array_view::<f32>().map_err(|e| PolicyError::Inference(e.to_string()))?;
        Ok(view.iter().copied().collect())
    }

    /// Actions for one observation.
    pub fn run(&self, obs: &[f32]) -> Result<Vec<f32>, PolicyError> {
        self.run_batch(obs, 1)
    }
}

/// The four reference exports of the paper's group, for compatibility tests and `felis run-policy`.
pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference/onnx")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_and_garbage_files_are_clear_errors() {
        let err = OnnxPolicy::load(Path::new("/no/such/policy.onnx"), 49, 12).unwrap_err();
        assert!(err.to_string().contains("not found"), "{err}");
        let dir = std::env::temp_dir().join(format!("felis-onnx-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.onnx");
        std::fs::write(&bad, b"this is not a protobuf").unwrap();
        let err = OnnxPolicy::load(&bad, 49, 12).unwrap_err();
        assert!(err.to_string().contains("bad.onnx"), "{err}");
    }

    #[test]
    fn reference_exports_load_with_their_widths_and_refuse_others() {
        let dir = reference_dir();
        if !dir.exists() {
            eprintln!("skipped: {} is not beside this checkout", dir.display());
            return;
        }
        for (file, obs, act) in [("flat_policy_v5.onnx", 45, 12), ("flat_policy_v7.onnx", 49, 12), ("rough_policy_v1.onnx", 49, 12), ("flat_nav_policy.onnx", 10, 3)] {
            let p = OnnxPolicy::load(&dir.join(file), obs, act).unwrap();
            assert_eq!(p.input_name, "obs", "{file}");
            assert_eq!(p.output_name, "actions", "{file}");
            let batch = p.run_batch(&vec![0.0; 3 * obs], 3).unwrap();
            assert_eq!(batch.len(), 3 * act);
            let one = p.run(&vec![0.0; obs]).unwrap();
            assert!((batch[0] - one[0]).abs() < 1e-5);
        }
        let err = OnnxPolicy::load(&dir.join("flat_policy_v5.onnx"), 49, 12).unwrap_err();
        assert!(matches!(err, PolicyError::Shape { what: "input", got: 45, expected: 49, .. }), "{err}");
        let err = OnnxPolicy::load(&dir.join("flat_nav_policy.onnx"), 10, 12).unwrap_err();
        assert!(matches!(err, PolicyError::Shape { what: "output", got: 3, expected: 12, .. }), "{err}");
    }
}
