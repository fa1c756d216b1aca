//! Evaluations of shipped policies on the simulator, each printing the figures its issue asks for.

pub mod locomotion;
pub mod navigation;
pub mod pedipulation;
