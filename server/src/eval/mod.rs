//! Evaluations of shipped policies and of the state estimator on the simulator, each printing the
//! figures its issue asks for.

pub mod estimator;
pub mod locomotion;
pub mod navigation;
pub mod pedipulation;
