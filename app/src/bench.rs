use anyhow::Result;
use std::process::ExitCode;
pub fn run(_j: bool, _q: bool, _o: Option<&str>) -> Result<ExitCode> {
    anyhow::bail!("bench: in progress")
}
