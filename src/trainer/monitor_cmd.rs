//! Monitor.
use std::process::ExitCode;
#[derive(Debug, clap::Args)]
pub struct MonitorArgs {}
pub fn run_monitor(_a: MonitorArgs) -> ExitCode {
    ExitCode::FAILURE
}
