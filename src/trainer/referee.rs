//! Referee.
use std::process::ExitCode;
#[derive(Debug, clap::Args)]
pub struct RefereeArgs {}
pub fn run_referee(_a: RefereeArgs) -> ExitCode {
    ExitCode::FAILURE
}
