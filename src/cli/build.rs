//! Building the accelerator before a render, with a progress bar when it takes a while.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use crate::search::BuildInfo;
use crate::tracer::Tracer;

/// A build shorter than this shows no bar.
const QUIET: Duration = Duration::from_millis(300);

/// Builds the tracer's accelerator now and says what it made. On a terminal, a build that
/// is still running after [`QUIET`] shows a bar on stderr of the objects sorted into the
/// structure so far.
pub(crate) fn build(tracer: &Tracer<'_>) -> BuildInfo {
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let info = tracer.build(&mut |done, total| {
        if !terminal {
            return;
        }
        if bar.is_none() && started.elapsed() >= QUIET && done < total {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "building the {msg} {bar:40} {pos}/{len} objects {elapsed_precise}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_message(tracer.accel().name());
            bar = Some(b);
        }
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    info
}
