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
//! | [`commands`] | one room per subcommand: `run`, `sweep` (with its resume and its truth chunks), `plot`, `reproduce` (with the readings of the paper's set-up), `import-motion`, `tolerance`, `budget`, `compare-schemes` |
//! | [`exec`] | running scenarios: limits, MCAP sinks, lockstep groups, Ctrl-C |
//! | [`mcap`] | a run's MCAP log: channels, messages, writer, reader |
//! | [`plot`] | SVG figures of error histories |
//! | [`table1`] | the Table-1 report beside the paper's numbers, and Table 1 under every reading of the set-up |
//! | [`output`] | files that appear whole and the output directory; CSV and JSON tables |
//! | [`error`] | the one error type and the exit statuses |
//! | [`work`] | big work announced before it starts (`--yes`), and its progress |

pub mod args;
pub mod commands;
pub mod error;
pub mod exec;
pub mod mcap;
pub mod output;
pub mod plot;
pub mod table1;
pub mod work;
