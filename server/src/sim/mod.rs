//! Simulated Go2 world (MuJoCo 3.17). Work in progress.
