//! Plots of simulation results, written as PNG or SVG files.
//!
//! Three kinds of figure:
//!
//! * [`plot_time_series`]: one panel, several named curves against time;
//! * [`plot_panels`]: several [`Panel`]s stacked vertically, sharing the time axis (the paper's
//!   Figs. 4-7 style: joint angle, tip deflection, ... one above the other);
//! * [`plot_xy`]: curves with their own abscissa each (Campbell diagrams: frequency against speed);
//! * [`plot_scatter`] and [`plot_scatter_panels`]: points not joined (the samples of a study), in one
//!   panel or in several stacked panels sharing the x axis.
//!
//! A [`Panel`] may carry reference levels (a set point), drawn grey and dashed under the data. Fields
//! of one unit whose sizes differ by orders of magnitude go into panels of their own
//! ([`panels_by_magnitude`]).
//!
//! The output format follows the file's extension, case-insensitively: `.png` (a raster of
//! [`SINGLE_SIZE`] or [`panels_size`] pixels) or `.svg` (a vector drawing of the same nominal size). Any
//! other extension is [`PlotError::UnsupportedExtension`].
//!
//! PNG lines and dots are anti-aliased, and a wide line is the union of its segments' strokes, so a
//! steep spike is drawn solid (see `stroke.rs`).
//!
//! Every curve has a legend entry (a line, or a dot for a scatter), placed to the right of its panel's plotting area so it never hides
//! data (a panel with more curves than its height has room for lists the first ones and "+ N more").
//! Curves are coloured from the ten-colour Tableau palette, which repeats after ten curves. Axis labels are the caller's, units included (`"tip deflection (m)"`); the time axis is always
//! `"time (s)"`.
//!
//! Text is drawn with the Open Sans font embedded in this crate (`assets/fonts/`, Apache-2.0), so no
//! system font library is involved. In SVG files text stays text, with `font-family="sans-serif"`.
//!
//! A file is written whole or not at all: the figure is rendered in memory, the bytes are written to a
//! temporary file in the target's directory, and that file is renamed over the target. A failure at any
//! point leaves the target as it was (absent, or its previous content) and no temporary file behind.
//!
//! ```no_run
//! use flexrobot::plot::{plot_time_series, Panel, plot_panels};
//! use std::path::Path;
//!
//! let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
//! let w: Vec<f64> = t.iter().map(|&t| 0.01 * (10.0 * t).sin()).collect();
//! plot_time_series(Path::new("tip.png"), "Tip deflection", &[("w(L, t)".into(), w.clone())], &t,
//!     "tip deflection (m)")?;
//! let panels = [Panel { y_label: "tip deflection (m)".into(), series: vec![("w".into(), w)],
//!     references: vec![("zero".into(), 0.0)] }];
//! plot_panels(Path::new("fig4.svg"), "Fig. 4", &t, &panels)?;
//! # Ok::<(), flexrobot::plot::PlotError>(())
//! ```

use std::ffi::OsStr;
use std::io;
use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

mod render;
mod stroke;
#[cfg(test)]
mod tests;
mod text;
mod validate;

use render::render;
use validate::{check_finite, check_ranges, check_time, empty, padded_range, time_curves};

/// The embedded font (Open Sans Regular 1.10, Apache-2.0; see `assets/fonts/`).
static FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/OpenSans-Regular.ttf");

/// Size in pixels of the figures of [`plot_time_series`] and [`plot_xy`]: (width, height).
pub const SINGLE_SIZE: (u32, u32) = (1024, 640);

/// Width in pixels of every figure.
const WIDTH: u32 = SINGLE_SIZE.0;
/// Height of the title band.
const TITLE_HEIGHT: u32 = 50;
/// Height of one panel's plotting area in [`plot_panels`].
const PANEL_PLOT_HEIGHT: u32 = 230;
/// Height of the area under the bottom panel holding the time axis' ticks and label.
const X_AXIS_HEIGHT: u32 = 60;
/// Gap under each upper panel of [`plot_panels`] (holds the tick marks).
const PANEL_GAP: u32 = 14;
/// Width of the area left of each plotting area holding the y ticks and label.
const Y_AXIS_WIDTH: u32 = 100;
/// Margin above each plotting area, so the top tick label is not cut.
const TOP_MARGIN: u32 = 10;
/// Legend column width bounds.
const LEGEND_MIN_WIDTH: u32 = 120;
const LEGEND_MAX_WIDTH: u32 = 340;

/// Font sizes in plotters' unit, which its SVG backend writes as `font-size` = size × [`EM_PER_SIZE`]
/// pixels (27.0 is an em of 21.8 px); raster text is drawn with the same em (see [`TextFix`]).
const TITLE_FONT: f64 = 27.0;
const DESC_FONT: f64 = 21.0;
const TICK_FONT: f64 = 17.5;
const LEGEND_FONT: f64 = 18.5;
/// Pixels per em per unit of plotters' font size (its SVG backend writes `font-size` as size / 1.24).
const EM_PER_SIZE: f64 = 1.0 / 1.24;
const LINE_WIDTH: u32 = 2;

/// Colours of the curves, in order (Tableau 10), repeated when there are more curves.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
/// Radius (px) of a scatter plot's dots.
const MARKER_RADIUS: i32 = 3;
const GRID: RGBColor = RGBColor(225, 225, 225);
/// Colour of reference levels (dashed, under the data).
const REFERENCE: RGBColor = RGBColor(90, 90, 90);

/// Size in pixels, (width, height), of a [`plot_panels`] figure with `n` panels.
pub fn panels_size(n: usize) -> (u32, u32) {
    let n = u32::try_from(n.max(1)).unwrap_or(u32::MAX);
    let per_panel = TOP_MARGIN + PANEL_PLOT_HEIGHT;
    let height = TITLE_HEIGHT
        .saturating_add(per_panel.saturating_mul(n))
        .saturating_add(PANEL_GAP.saturating_mul(n - 1))
        .saturating_add(X_AXIS_HEIGHT);
    (WIDTH, height)
}

/// Why a plot was not written. Nothing was written then (an existing target keeps its content).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The path's extension is neither `.png` nor `.svg`.
    #[error("cannot plot to {}: the extension must be .png or .svg", path.display())]
    UnsupportedExtension {
        /// The requested output path.
        path: PathBuf,
    },
    /// Something that must not be empty was: the time samples, the list of series or panels, a panel's
    /// series, or a series' points.
    #[error("nothing to plot: {what} is empty")]
    Empty {
        /// What was empty.
        what: String,
    },
    /// A series has another number of values than its abscissa.
    #[error("series {series:?} has {got} values, expected {expected}")]
    LengthMismatch {
        /// The series' name.
        series: String,
        /// The number of abscissa values (time samples, or the series' own x values).
        expected: usize,
        /// The number of values the series has.
        got: usize,
    },
    /// A value is NaN or infinite. `series` is the curve's name, `"time"` for the time samples, or
    /// `"<name> (x)"` for the abscissa of a [`plot_xy`] curve.
    #[error("series {series:?} has a non-finite value at index {index}")]
    NonFinite {
        /// The series' name.
        series: String,
        /// Index of the first non-finite value.
        index: usize,
    },
    /// The drawing library or the PNG encoder failed.
    #[error("plot rendering failed: {message}")]
    Backend {
        /// The library's message.
        message: String,
    },
    /// Writing the file failed.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The target path.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
}

/// One panel of [`plot_panels`]: curves sharing a y axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// The y axis label, units included, e.g. `"joint angle (rad)"`.
    pub y_label: String,
    /// The curves: name (legend entry) and one value per time sample.
    pub series: Vec<(String, Vec<f64>)>,
    /// Constant reference levels (name, value), e.g. a step's set point: drawn as grey dashed lines
    /// under the curves, so data that runs along a reference stays visible, and listed after the curves
    /// in the legend.
    pub references: Vec<(String, f64)>,
}

/// One panel of [`plot_scatter_panels`]: point sets sharing a y axis, `(name, x, y)` each.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScatterPanel {
    /// The y axis label, units included.
    pub y_label: String,
    /// The point sets: name (legend entry), abscissae and ordinates (of equal length).
    pub series: Vec<(String, Vec<f64>, Vec<f64>)>,
}

/// The largest |value| over a panel's curves and references (0 for an empty panel).
pub fn peak(panel: &Panel) -> f64 {
    panel
        .series
        .iter()
        .flat_map(|(_, y)| y.iter())
        .chain(panel.references.iter().map(|(_, v)| v))
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// Whether fields whose peaks are `peaks` need panels of their own: the largest peak exceeds `ratio`
/// times the smallest non-zero one. A field that is zero throughout is drawn beside any other (it
/// shrinks nothing); non-finite peaks are ignored.
pub fn peaks_differ(peaks: &[f64], ratio: f64) -> bool {
    let nonzero = peaks
        .iter()
        .map(|p| p.abs())
        .filter(|p| p.is_finite() && *p > 0.0);
    let (lo, hi) = nonzero.fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    });
    hi > ratio * lo
}

/// Fields of one unit (one [`Panel`] each, e.g. the w and the v deflections) as one panel labelled
/// `merged_label`, or, when their [`peak`]s differ by more than `ratio` ([`peaks_differ`]), as they
/// are, one panel per field: a 0.16 m curve beside a 3.5e-5 m one would draw the small one as a flat
/// line on the zero axis.
pub fn panels_by_magnitude(fields: Vec<Panel>, merged_label: &str, ratio: f64) -> Vec<Panel> {
    let peaks: Vec<f64> = fields.iter().map(peak).collect();
    if fields.len() < 2 || peaks_differ(&peaks, ratio) {
        return fields;
    }
    let mut merged = Panel {
        y_label: merged_label.to_owned(),
        ..Panel::default()
    };
    for field in fields {
        merged.series.extend(field.series);
        merged.references.extend(field.references);
    }
    vec![merged]
}

/// Plots named curves against time in one panel.
///
/// Each series has one value per element of `t` (seconds). The x axis is labelled `"time (s)"`, the y
/// axis `y_label`. The format follows `path`'s extension (`.png` or `.svg`).
pub fn plot_time_series(
    path: &Path,
    title: &str,
    series: &[(String, Vec<f64>)],
    t: &[f64],
    y_label: &str,
) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    check_time(t)?;
    if series.is_empty() {
        return Err(empty("the list of series"));
    }
    let curves = time_curves(series, t)?;
    let x_range = padded_range(t.iter().copied(), false);
    let y_range = padded_range(curves.iter().flat_map(|c| c.y.iter().copied()), true);
    let figure = Figure {
        title,
        size: SINGLE_SIZE,
        panels: vec![PanelSpec {
            y_label,
            curves,
            references: Vec::new(),
            y_range,
        }],
        x_label: "time (s)",
        x_range,
    };
    write_figure(path, format, &figure)
}

/// Plots panels stacked vertically that share the time axis (`"time (s)"`, labelled under the bottom
/// panel only). Each panel has its own y axis and legend. The figure is [`panels_size`] pixels.
pub fn plot_panels(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    check_time(t)?;
    if panels.is_empty() {
        return Err(empty("the list of panels"));
    }
    let x_range = padded_range(t.iter().copied(), false);
    let mut specs = Vec::with_capacity(panels.len());
    for (i, panel) in panels.iter().enumerate() {
        if panel.series.is_empty() {
            return Err(empty(&format!(
                "the series of panel {i} ({:?})",
                panel.y_label
            )));
        }
        let curves = time_curves(&panel.series, t)?;
        let references: Vec<(&str, f64)> = panel
            .references
            .iter()
            .map(|(name, v)| (name.as_str(), *v))
            .collect();
        for (name, v) in &references {
            check_finite(name, &[*v])?;
        }
        let y_range = padded_range(
            curves
                .iter()
                .flat_map(|c| c.y.iter().copied())
                .chain(references.iter().map(|r| r.1)),
            true,
        );
        specs.push(PanelSpec {
            y_label: &panel.y_label,
            curves,
            references,
            y_range,
        });
    }
    let figure = Figure {
        title,
        size: panels_size(panels.len()),
        panels: specs,
        x_label: "time (s)",
        x_range,
    };
    write_figure(path, format, &figure)
}

/// Plots curves that each have their own abscissa: `(name, x, y)` with `x.len() == y.len()`, e.g. the
/// natural frequencies of a Campbell diagram against rotation speed. The figure is [`SINGLE_SIZE`].
pub fn plot_xy(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
) -> Result<(), PlotError> {
    xy_figure(path, title, x_label, y_label, series, false)
}

/// Like [`plot_xy`], with each point drawn as a dot and no joining line: samples of a study, whose order
/// means nothing.
pub fn plot_scatter(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
) -> Result<(), PlotError> {
    xy_figure(path, title, x_label, y_label, series, true)
}

/// Like [`plot_scatter`] with several panels stacked vertically that share the x axis (`x_label`,
/// labelled under the bottom panel only), each with its own y axis and legend: one panel per figure
/// of a study, say. The figure is [`SINGLE_SIZE`] for one panel and [`panels_size`] for more.
pub fn plot_scatter_panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[ScatterPanel],
) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    if panels.is_empty() {
        return Err(empty("the list of panels"));
    }
    let mut specs = Vec::with_capacity(panels.len());
    for panel in panels {
        specs.push(xy_panel(&panel.y_label, &panel.series, CurveKind::Markers)?);
    }
    let x_range = padded_range(
        specs
            .iter()
            .flat_map(|p| p.curves.iter().flat_map(|c| c.x.iter().copied())),
        true,
    );
    let size = if specs.len() == 1 {
        SINGLE_SIZE
    } else {
        panels_size(specs.len())
    };
    let figure = Figure {
        title,
        size,
        panels: specs,
        x_label,
        x_range,
    };
    write_figure(path, format, &figure)
}

fn xy_figure(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
    markers: bool,
) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    let kind = if markers {
        CurveKind::Markers
    } else {
        CurveKind::Line
    };
    let panel = xy_panel(y_label, series, kind)?;
    // Dots at the ends of a scatter would sit on the frame: give its x axis the y axis's margin.
    let x_range = padded_range(
        panel.curves.iter().flat_map(|c| c.x.iter().copied()),
        markers,
    );
    let figure = Figure {
        title,
        size: SINGLE_SIZE,
        panels: vec![panel],
        x_label,
        x_range,
    };
    write_figure(path, format, &figure)
}

/// One panel of curves with their own abscissae, checked.
fn xy_panel<'a>(
    y_label: &'a str,
    series: &'a [(String, Vec<f64>, Vec<f64>)],
    kind: CurveKind,
) -> Result<PanelSpec<'a>, PlotError> {
    if series.is_empty() {
        return Err(empty(&format!("the series of panel {y_label:?}")));
    }
    let mut curves = Vec::with_capacity(series.len());
    for (name, x, y) in series {
        if x.is_empty() {
            return Err(empty(&format!("series {name:?}")));
        }
        if y.len() != x.len() {
            return Err(PlotError::LengthMismatch {
                series: name.clone(),
                expected: x.len(),
                got: y.len(),
            });
        }
        check_finite(&format!("{name} (x)"), x)?;
        check_finite(name, y)?;
        curves.push(Curve { name, x, y, kind });
    }
    let y_range = padded_range(curves.iter().flat_map(|c| c.y.iter().copied()), true);
    Ok(PanelSpec {
        y_label,
        curves,
        references: Vec::new(),
        y_range,
    })
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

impl Format {
    fn of(path: &Path) -> Result<Self, PlotError> {
        let ext = path
            .extension()
            .and_then(OsStr::to_str)
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") if path.file_name().is_some() => Ok(Self::Png),
            Some("svg") if path.file_name().is_some() => Ok(Self::Svg),
            _ => Err(PlotError::UnsupportedExtension {
                path: path.to_owned(),
            }),
        }
    }
}

/// How a curve is drawn, in its panel and in the legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CurveKind {
    /// Points joined by a line; a line in the legend.
    Line,
    /// Points drawn as dots and not joined (a scatter plot: samples whose order means nothing); a dot
    /// in the legend.
    Markers,
}

struct Curve<'a> {
    name: &'a str,
    x: &'a [f64],
    y: &'a [f64],
    kind: CurveKind,
}

struct PanelSpec<'a> {
    y_label: &'a str,
    curves: Vec<Curve<'a>>,
    /// Constant levels drawn dashed under the curves: (name, value).
    references: Vec<(&'a str, f64)>,
    y_range: Range<f64>,
}

struct Figure<'a> {
    title: &'a str,
    size: (u32, u32),
    panels: Vec<PanelSpec<'a>>,
    x_label: &'a str,
    x_range: Range<f64>,
}

// ---------------------------------------------------------------------------------------------------
// Writing

fn write_figure(path: &Path, format: Format, figure: &Figure<'_>) -> Result<(), PlotError> {
    check_ranges(figure)?;
    let bytes = render(format, figure)?;
    write_atomically(path, &bytes)
}

/// Writes `bytes` to `path` whole or not at all ([`crate::output::write_atomically`]). Used for every
/// output file of the CLI, not only plots.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    crate::output::write_atomically(path, |w| w.write_all(bytes)).map_err(|e| PlotError::Io {
        path: e.path,
        source: e.source,
    })
}
