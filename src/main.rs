//! The `whitted` command: parse the command line, run it, report an error once.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = whitted::cli::Cli::parse();
    match whitted::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(error.exit_code())
        }
    }
}
