//! Felis shared types.
pub mod modes;
pub mod protocol;
