//! `sinsrot`: run, sweep, plot and reproduce rotation-modulated INS error analyses.
//!
//! A thin layer over `sins-core`: argument parsing, files, threads and progress live here;
//! every piece of physics and the sweep expansion live in the core. The binary is
//! `src/main.rs`; this library exposes the same commands to the workspace's benchmarks and
//! tests.

pub mod args;
pub mod commands;
pub mod error;
pub mod exec;
pub mod import_motion;
pub mod mcap;
pub mod output;
pub mod plot;
pub mod sweep_cmd;
pub mod table1;
