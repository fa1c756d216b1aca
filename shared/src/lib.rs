//! Felis shared types.
pub mod mission;
pub mod modes;
pub mod protocol;
