//! Skill benches.
use std::process::ExitCode;
#[derive(Debug, clap::Args)]
pub struct BenchArgs {}
pub fn run_bench(_a: BenchArgs) -> ExitCode {
    ExitCode::FAILURE
}
