//! Policies as ONNX files (paper III-A/B, V): the observation layouts, action processing, the
//! tract-onnx runtime that checks a file against the layout it is meant for, one driver per policy
//! kind (`driver`: locomotion, pedipulation), the pedipulation command (`foot_target`) and the
//! navigation policy's contract (`navigation`), which training and the missions share.

pub mod action;
pub mod driver;
pub mod foot_target;
pub mod navigation;
pub mod observation;
pub mod onnx;
