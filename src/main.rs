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
            commands::say(&format!("error: {}", error_chain(&err)));
            ExitCode::from(2)
        }
    }
}

/// The error and its causes on one line, each cause once: our errors
/// already quote the operating system's words, which are also their source.
fn error_chain(err: &anyhow::Error) -> String {
    let mut message = err.to_string();
    for cause in err.chain().skip(1) {
        let text = cause.to_string();
        if !message.contains(&text) {
            message.push_str(": ");
            message.push_str(&text);
        }
    }
    message
}
