//! The fitness histogram as a PNG.

use std::path::Path;

use super::report::Summary;

/// Draws the histogram of `summary` into `path`.
pub fn histogram_png(_path: &Path, _summary: &Summary, _title: &str) -> Result<(), String> {
    Err("plotting is not built yet".into())
}
