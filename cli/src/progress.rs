//! Progress bars on standard error; hidden when it is not a terminal (indicatif's rule), so
//! redirected output and tests see none.

use std::ops::ControlFlow;

use graspmc::evaluate::DemonstrationProgress;
use graspmc::learner::SketchProgress;
use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `length` steps labelled `label`.
pub fn bar(length: u64, label: &str) -> ProgressBar {
    let bar = ProgressBar::new(length);
    bar.set_style(
        ProgressStyle::with_template("{msg:>14} [{bar:36}] {pos}/{len} {elapsed_precise} (eta {eta})")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_message(label.to_owned());
    bar
}

/// Shows a demonstration search on `bar`: surface points gone through, demonstrations found.
pub fn show_demonstrations(bar: &ProgressBar, progress: &DemonstrationProgress) -> ControlFlow<()> {
    bar.set_length(progress.surface_points as u64);
    bar.set_position(progress.surface_points_done as u64);
    bar.set_message(format!("demos {}/{}", progress.found, progress.count));
    ControlFlow::Continue(())
}

/// Shows the drawing of a rough sketch on `bar`: proposals kept of the sketch's size.
pub fn show_sketch(bar: &ProgressBar, progress: &SketchProgress) -> ControlFlow<()> {
    bar.set_length(progress.size as u64);
    bar.set_position(progress.points as u64);
    ControlFlow::Continue(())
}
