//! `sinsrot`: run, sweep, plot and reproduce rotation-modulated INS error analyses.
//!
//! A thin layer over `sins-core`: argument parsing, files, threads and progress live here;
//! every piece of physics and the sweep expansion live in the core. The binary is
//! `src/main.rs`; this library exposes the same commands to the workspace's benchmarks and
//! tests.
//!
//! | module | what |
//! |---|---|
//! | [`args`] | the command line and its value parsers |
//! | [`commands`] | one function per command |
//! | [`sweep_cmd`] | `sinsrot sweep`, and what `reproduce` shares with it |
//! | [`exec`] | running scenarios: limits, MCAP sinks, lockstep groups, Ctrl-C |
//! | [`mcap`] | a run's MCAP log: channels, messages, writer, reader |
//! | [`plot`] | SVG figures of error histories |
//! | [`table1`] | the Table-1 report beside the paper's numbers |
//! | [`budget_cmd`] | `sinsrot budget`: the error budget, budget.md, .csv, .json and the Pareto chart |
//! | [`tolerance_cmd`] | `sinsrot tolerance`: calibration tolerances, tolerance.md and .json |
//! | [`reproduce`] | the readings of the paper's set-up that `reproduce` runs |
//! | [`import_motion`] | a gnss-ins-sim motion definition as a scenario |
//! | [`output`] | files that appear whole, the output directory, CSV and JSON tables |
//! | [`error`] | the one error type and the exit statuses |
//! | [`work`] | big work announced before it starts (`--yes`), and its progress |

pub mod args;
pub mod budget_cmd;
pub mod commands;
pub mod compare_cmd;
pub mod error;
pub mod exec;
pub mod import_motion;
pub mod mcap;
pub mod output;
pub mod plot;
pub mod reproduce;
pub mod sweep_cmd;
pub mod table1;
pub mod tolerance_cmd;
pub mod work;
