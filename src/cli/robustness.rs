//! `whitted robustness`: the hard-case checks, run with naive and with robust kernels.

use clap::Args;

use crate::ground::error::Result;
use crate::teach::robustness::{run_all, table, Effort};

/// `whitted robustness`.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// Run 2 000 trials per configuration instead of 100 000.
    #[arg(long)]
    pub quick: bool,
}

/// Runs `whitted robustness`: prints, for each hard case, its trials, the trials that broke
/// the pass criterion with naive and with robust kernels, and the time per trial of each.
///
/// # Errors
/// None so far; the signature matches the other subcommands.
pub fn run(args: &RobustnessArgs) -> Result<()> {
    let effort = if args.quick {
        Effort::QUICK
    } else {
        Effort::FULL
    };
    crate::output::write_stdout(&table(&run_all(effort)))?;
    Ok(())
}
