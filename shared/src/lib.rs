//! Felis shared types.
