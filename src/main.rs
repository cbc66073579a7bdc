//! The `qmaze` binary: parse the command line and dispatch.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::main()
}
