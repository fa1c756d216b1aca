//! ONNX export of a trained actor with the same contract as Isaac Lab / rsl_rl exports: one input
//! `obs` `[batch, obs_dim]`, one output `actions` `[batch, act_dim]`, Gemm and Elu nodes, opset 11,
//! Isaac joint order. The running observation normalisation is folded into the first Gemm
//! (`W' = W · diag(1/σ)`, `b' = b − W' μ`), so the file takes raw observations.
//!
//! Written with tract-onnx's own protobuf types (prost), so what we write is what our runtime reads.

use std::path::Path;

use prost::Message;
use tract_onnx::pb;

use super::mlp::Mlp;
use super::ppo::ActorCritic;

/// The actor with normalisation folded in (identical outputs on raw observations, up to the ±10 clip
/// of normalised inputs, which the export drops).
pub fn folded_actor(ac: &ActorCritic) -> Mlp {
    let mut actor = ac.actor.clone();
    if ac.normalize_obs {
        let inv_std = ac.norm.inv_std();
        let first = &mut actor.layers[0];
        for o in 0..first.n_out {
            let mut shift = 0.0f64;
            for i in 0..first.n_in {
                let w = first.w[o * first.n_in + i] as f64 * inv_std[i];
                first.w[o * first.n_in + i] = w as f32;
                shift += w * ac.norm.mean[i];
            }
            first.b[o] = (first.b[o] as f64 - shift) as f32;
        }
    }
    actor
}

fn tensor(name: &str, dims: &[usize], data: &[f32]) -> pb::TensorProto {
    pb::TensorProto {
        name: name.to_string(),
        dims: dims.iter().map(|&d| d as i64).collect(),
        data_type: pb::tensor_proto::DataType::Float as i32,
        float_data: data.to_vec(),
        ..Default::default()
    }
}

fn value_info(name: &str, width: usize) -> pb::ValueInfoProto {
    use pb::tensor_shape_proto::dimension::Value;
    use pb::tensor_shape_proto::Dimension;
    let dim = |v: Value| Dimension { value: Some(v), ..Default::default() };
    pb::ValueInfoProto {
        name: name.to_string(),
        r#type: Some(pb::TypeProto {
            value: Some(pb::type_proto::Value::TensorType(pb::type_proto::Tensor {
                elem_type: pb::tensor_proto::DataType::Float as i32,
                shape: Some(pb::TensorShapeProto { dim: vec![dim(Value::DimParam("batch".into())), dim(Value::DimValue(width as i64))] }),
            })),
            ..Default::default()
        }),
        ..Default::default()
    }
}

fn attr_int(name: &str, v: i64) -> pb::AttributeProto {
    pb::AttributeProto { name: name.into(), r#type: pb::attribute_proto::AttributeType::Int as i32, i: v, ..Default::default() }
}

fn attr_float(name: &str, v: f32) -> pb::AttributeProto {
    pb::AttributeProto { name: name.into(), r#type: pb::attribute_proto::AttributeType::Float as i32, f: v, ..Default::default() }
}

/// The ONNX model bytes of an MLP mapping `obs` to `actions`.
pub fn mlp_to_onnx(net: &Mlp, doc: &str) -> Vec<u8> {
    let mut nodes = Vec::new();
    let mut inits = Vec::new();
    let mut x = "obs".to_string();
    for (i, layer) in net.layers.iter().enumerate() {
        let (w, b) = (format!("actor.{}.weight", 2 * i), format!("actor.{}.bias", 2 * i));
        inits.push(tensor(&w, &[layer.n_out, layer.n_in], &layer.w));
        inits.push(tensor(&b, &[layer.n_out], &layer.b));
        let last = i + 1 == net.layers.len();
        let y = if last { "actions".to_string() } else { format!("gemm_{i}") };
        nodes.push(pb::NodeProto {
            name: format!("Gemm_{i}"),
            op_type: "Gemm".into(),
            input: vec![x.clone(), w, b],
            output: vec![y.clone()],
            attribute: vec![attr_float("alpha", 1.0), attr_float("beta", 1.0), attr_int("transB", 1)],
            ..Default::default()
        });
        x = y;
        if !last {
            let y = format!("elu_{i}");
            nodes.push(pb::NodeProto {
                name: format!("Elu_{i}"),
                op_type: "Elu".into(),
                input: vec![x.clone()],
                output: vec![y.clone()],
                attribute: vec![attr_float("alpha", 1.0)],
                ..Default::default()
            });
            x = y;
        }
    }
    let model = pb::ModelProto {
        ir_version: 6,
        producer_name: "felis".into(),
        producer_version: env!("CARGO_PKG_VERSION").into(),
        doc_string: doc.into(),
        opset_import: vec![pb::OperatorSetIdProto { domain: String::new(), version: 11 }],
        graph: Some(pb::GraphProto {
            name: "actor".into(),
            node: nodes,
            initializer: inits,
            input: vec![value_info("obs", net.n_in())],
            output: vec![value_info("actions", net.n_out())],
            ..Default::default()
        }),
        ..Default::default()
    };
    model.encode_to_vec()
}

/// Writes the actor of `ac` (normalisation folded in) as ONNX to `path`, atomically.
pub fn export_actor(ac: &ActorCritic, path: &Path, doc: &str) -> std::io::Result<()> {
    let bytes = mlp_to_onnx(&folded_actor(ac), doc);
    let tmp = path.with_extension("onnx.tmp");
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(tmp, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::onnx::OnnxPolicy;
    use crate::train::ppo::PpoConfig;
    use rand::{Rng, SeedableRng};

    #[test]
    fn export_round_trip_matches_the_trainer() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut ac = ActorCritic::new(49, 12, &PpoConfig::default(), &mut rng);
        // Make the output non-trivial and the normaliser non-identity.
        for w in &mut ac.actor.layers.last_mut().unwrap().w {
            *w *= 100.0;
        }
        let data: Vec<f32> = (0..49 * 64).map(|_| rng.random_range(-2.0..3.0)).collect();
        ac.norm.update(&data, 64);
        let obs: Vec<f32> = (0..49 * 5).map(|_| rng.random_range(-1.0..1.0)).collect();
        let expect = ac.act_mean(&obs, 5);
        let dir = std::env::temp_dir().join(format!("felis-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("actor.onnx");
        export_actor(&ac, &path, "test").unwrap();
        let policy = OnnxPolicy::load(&path, 49, 12).unwrap();
        assert_eq!((policy.input_name.as_str(), policy.output_name.as_str()), ("obs", "actions"));
        let got = policy.run_batch(&obs, 5).unwrap();
        for (g, e) in got.iter().zip(&expect) {
            assert!((g - e).abs() < 1e-5 * (1.0 + e.abs()), "{g} vs {e}");
        }
    }
}
