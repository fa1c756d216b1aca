//! Felis shared types.
pub mod modes;
