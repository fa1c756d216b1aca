//! The `felis` command line: one module per subcommand; `main.rs` only parses and dispatches.
