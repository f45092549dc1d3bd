//! The `sinsrot` binary: parses the command line and runs the command.

use clap::Parser;
use sins_cli::args::Cli;
use sins_cli::error::EXIT_USAGE;
use sins_cli::{commands::dispatch, exec};

fn main() {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    std::process::exit(0);
                }
                _ => {
                    // clap's message spans several lines; the user gets one.
                    let text = e.to_string();
                    let line: Vec<&str> = text
                        .lines()
                        .take_while(|l| !l.trim().is_empty())
                        .map(str::trim)
                        .collect();
                    eprintln!("sinsrot: {}", line.join(" ").trim_start_matches("error: "));
                    std::process::exit(EXIT_USAGE);
                }
            }
        }
    };
    sins_core::limits::set_max_input_mib(cli.max_input_mib);
    exec::install_ctrlc();
    let status = match dispatch(&cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("sinsrot: {e}");
            // A command that failed after Ctrl-C (e.g. a read waiting for a FIFO's writer
            // that gave up) exits as interrupted.
            if exec::interrupted() {
                sins_cli::error::EXIT_INTERRUPTED
            } else {
                e.code
            }
        }
    };
    std::process::exit(status);
}
