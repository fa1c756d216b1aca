//! Policies as ONNX files (paper III-A/B, V): the observation layouts, action processing, and the
//! tract-onnx runtime that checks a file against the layout it is meant for.

pub mod action;
pub mod driver;
pub mod foot_target;
pub mod observation;
pub mod onnx;
