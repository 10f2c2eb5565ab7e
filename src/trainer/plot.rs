//! The fitness histogram as a PNG (`nao3d trial --plot FILE.png`), the
//! picture of the thesis's figures 3.3 and 3.4: it shows whether a
//! parameter set scores many mediocre goals or a few good ones, which a mean
//! hides.
//!
//! Drawn with plotters' bitmap backend and its pure-Rust font rasteriser
//! (no system font library). Text needs a TrueType file: the first of
//! `$NAO3D_FONT` and a few usual DejaVu/Liberation paths; without one the
//! bars and axes are drawn unlabelled and a warning says so.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::*;
use tracing::warn;

use super::report::Summary;

const FONT_PATHS: [&str; 5] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation/LiberationSans-Regular.ttf",
];

/// Registers a font for plotters once; whether one is available.
fn font_ready() -> bool {
    static READY: OnceLock<bool> = OnceLock::new();
    *READY.get_or_init(|| {
        let candidates = std::env::var_os("NAO3D_FONT")
            .map(PathBuf::from)
            .into_iter()
            .chain(FONT_PATHS.iter().map(PathBuf::from));
        for p in candidates {
            let Ok(bytes) = std::fs::read(&p) else {
                continue;
            };
            // plotters keeps the font for the process's life
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
        warn!("no TrueType font found (set NAO3D_FONT): the plot has no labels");
        false
    })
}

/// Draws the histogram of `summary` into `path` (PNG, 900x540).
pub fn histogram_png(path: &Path, summary: &Summary, title: &str) -> Result<(), String> {
    let labels = font_ready();
    draw(path, summary, title, labels).map_err(|e| format!("cannot draw the plot: {e}"))
}

fn draw(
    path: &Path,
    summary: &Summary,
    title: &str,
    labels: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE)?;
    let (mut lo, mut hi) = (summary.min, summary.max);
    if hi <= lo {
        lo -= 0.5;
        hi += 0.5;
    }
    let pad = (hi - lo) * 0.02;
    let top = summary
        .histogram
        .iter()
        .map(|b| b.count as u32)
        .max()
        .unwrap_or(1)
        .max(1);
    let mut builder = ChartBuilder::on(&root);
    builder.margin(20);
    if labels {
        let caption = format!(
            "{title}: mean {:.3}, sd {:.3}, n {}",
            summary.mean, summary.sd, summary.n
        );
        builder
            .caption(caption, ("sans-serif", 22))
            .x_label_area_size(45)
            .y_label_area_size(55);
    }
    let mut chart =
        builder.build_cartesian_2d((lo - pad)..(hi + pad), 0u32..(top + top / 10 + 1))?;
    let mut mesh = chart.configure_mesh();
    if labels {
        mesh.x_desc("fitness").y_desc("trials");
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw()?;
    let bars = summary.histogram.iter().map(|b| {
        let (l, h) = if b.hi > b.lo {
            (b.lo, b.hi)
        } else {
            // all values equal: a narrow bar at the value
            (b.lo - 0.05, b.lo + 0.05)
        };
        Rectangle::new(
            [(l, 0), (h, b.count as u32)],
            RGBColor(52, 101, 164).filled(),
        )
    });
    chart.draw_series(bars)?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_png() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h.png");
        let s = Summary::of(&[0.0, 0.0, 0.2, 0.5, 0.45, -0.3, 1.1], 8);
        histogram_png(&path, &s, "test").unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        // degenerate: every value the same
        let s = Summary::of(&[0.0; 4], 8);
        histogram_png(&path, &s, "flat").unwrap();
    }
}
