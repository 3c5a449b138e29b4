//! `slungwheel`: sizes a reaction wheel that keeps a helicopter slung load
//! stable across its flight envelope. A thin driver: parse the command
//! line, read and validate the problem, call the library, report, and exit
//! with 0 (success), 1 (valid but infeasible, or a design that fails) or
//! 2 (bad input or an internal error).

mod cli;
mod commands;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match commands::run(args) {
        Ok(outcome) => outcome.exit_code(),
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}
