//! The `felis` command line: one module per subcommand; `main.rs` only parses and dispatches.

pub mod bench;
pub mod bench_sim;
pub mod sim;
