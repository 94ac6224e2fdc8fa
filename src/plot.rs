//! Plots of simulation results, written as PNG or SVG files.
//!
//! Three kinds of figure:
//!
//! * [`plot_time_series`]: one panel, several named curves against time;
//! * [`plot_panels`]: several [`Panel`]s stacked vertically, sharing the time axis (the paper's
//!   Figs. 4-7 style: joint angle, tip deflection, ... one above the other);
//! * [`plot_xy`]: curves with their own abscissa each (Campbell diagrams: frequency against speed).
//!
//! The output format follows the file's extension, case-insensitively: `.png` (a raster of
//! [`SINGLE_SIZE`] or [`panels_size`] pixels) or `.svg` (a vector drawing of the same nominal size). Any
//! other extension is [`PlotError::UnsupportedExtension`].
//!
//! Every curve has a legend entry, placed to the right of its panel's plotting area so it never hides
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
//! let panels = [Panel { y_label: "tip deflection (m)".into(), series: vec![("w".into(), w)] }];
//! plot_panels(Path::new("fig4.svg"), "Fig. 4", &t, &panels)?;
//! # Ok::<(), flexrobot::plot::PlotError>(())
//! ```

use std::ffi::OsStr;
use std::io;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

/// The embedded font (Open Sans Regular 1.10, Apache-2.0; see `assets/fonts/`).
static FONT_TTF: &[u8] = include_bytes!("../assets/fonts/OpenSans-Regular.ttf");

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
        let y_range = padded_range(curves.iter().flat_map(|c| c.y.iter().copied()), true);
        specs.push(PanelSpec {
            y_label: &panel.y_label,
            curves,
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

fn xy_figure(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
    markers: bool,
) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    if series.is_empty() {
        return Err(empty("the list of series"));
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
        curves.push(Curve {
            name,
            x,
            y,
            markers,
        });
    }
    // Dots at the ends of a scatter would sit on the frame: give its x axis the y axis's margin.
    let x_range = padded_range(curves.iter().flat_map(|c| c.x.iter().copied()), markers);
    let y_range = padded_range(curves.iter().flat_map(|c| c.y.iter().copied()), true);
    let figure = Figure {
        title,
        size: SINGLE_SIZE,
        panels: vec![PanelSpec {
            y_label,
            curves,
            y_range,
        }],
        x_label,
        x_range,
    };
    write_figure(path, format, &figure)
}

// ---------------------------------------------------------------------------------------------------
// Validation

fn empty(what: &str) -> PlotError {
    PlotError::Empty {
        what: what.to_owned(),
    }
}

fn check_finite(series: &str, values: &[f64]) -> Result<(), PlotError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite {
            series: series.to_owned(),
            index,
        }),
        None => Ok(()),
    }
}

fn check_time(t: &[f64]) -> Result<(), PlotError> {
    if t.is_empty() {
        return Err(empty("the time samples"));
    }
    check_finite("time", t)
}

fn time_curves<'a>(
    series: &'a [(String, Vec<f64>)],
    t: &'a [f64],
) -> Result<Vec<Curve<'a>>, PlotError> {
    series
        .iter()
        .map(|(name, y)| {
            if y.len() != t.len() {
                return Err(PlotError::LengthMismatch {
                    series: name.clone(),
                    expected: t.len(),
                    got: y.len(),
                });
            }
            check_finite(name, y)?;
            Ok(Curve {
                name,
                x: t,
                y,
                markers: false,
            })
        })
        .collect()
}

/// The range of finite `values`, widened when degenerate; `margin` adds 5 % on each side (for y axes,
/// so curves do not run along the frame).
fn padded_range(values: impl Iterator<Item = f64>, margin: bool) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if !span.is_finite() {
        // Values near ±f64::MAX of both signs: the span overflows; `check_ranges` reports it.
        return lo..hi;
    }
    let usable = |r: Range<f64>| (r.end - r.start).is_finite().then_some(r);
    // A constant (or nearly constant, relative to its magnitude) signal: give it a visible band,
    // reaching to zero if a band around it would overflow.
    if span <= 1e-12 * lo.abs().max(hi.abs()) {
        let half = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
        return usable((lo - half)..(hi + half)).unwrap_or(if lo > 0.0 {
            0.0..hi
        } else {
            lo..0.0
        });
    }
    let pad = 0.05 * span;
    margin
        .then(|| usable((lo - pad)..(hi + pad)))
        .flatten()
        .unwrap_or(lo..hi)
}

/// Axis ranges must have a finite span (finite values of both signs near ±`f64::MAX` do not).
fn check_ranges(figure: &Figure<'_>) -> Result<(), PlotError> {
    let ranges = std::iter::once(&figure.x_range).chain(figure.panels.iter().map(|p| &p.y_range));
    for range in ranges {
        if !(range.end - range.start).is_finite() {
            return Err(PlotError::Backend {
                message: format!(
                    "cannot draw an axis from {:e} to {:e}: its span overflows",
                    range.start, range.end
                ),
            });
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------------
// Rendering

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

struct Curve<'a> {
    name: &'a str,
    x: &'a [f64],
    y: &'a [f64],
    /// Draw the points as dots (a scatter plot) instead of joining them.
    markers: bool,
}

struct PanelSpec<'a> {
    y_label: &'a str,
    curves: Vec<Curve<'a>>,
    y_range: Range<f64>,
}

struct Figure<'a> {
    title: &'a str,
    size: (u32, u32),
    panels: Vec<PanelSpec<'a>>,
    x_label: &'a str,
    x_range: Range<f64>,
}

fn backend_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Backend {
        message: e.to_string(),
    }
}

/// Registers the embedded font as plotters' `sans-serif` family, once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_TTF).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Backend {
            message: "the embedded font could not be parsed".to_owned(),
        })
    }
}

fn render(format: Format, figure: &Figure<'_>) -> Result<Vec<u8>, PlotError> {
    ensure_font()?;
    let (w, h) = figure.size;
    match format {
        Format::Png => {
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let backend = BitMapBackend::with_buffer(&mut rgb, (w, h));
                let root = TextFix::new(backend, true).into_drawing_area();
                draw_figure(&root, figure)?;
                root.present().map_err(backend_error)?;
            }
            encode_png(&rgb, w, h)
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let backend = SVGBackend::with_string(&mut svg, (w, h));
                let root = TextFix::new(backend, false).into_drawing_area();
                draw_figure(&root, figure)?;
                root.present().map_err(backend_error)?;
            }
            Ok(svg.into_bytes())
        }
    }
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(backend_error)?;
    writer.write_image_data(rgb).map_err(backend_error)?;
    writer.finish().map_err(backend_error)?;
    Ok(out)
}

fn font(size: f64) -> TextStyle<'static> {
    (FontFamily::SansSerif, size).into_font().color(&BLACK)
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure<'_>,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(backend_error)?;
    let (width, _) = root.dim_in_pixel();
    let (title_area, body) = root.split_vertically(TITLE_HEIGHT);
    title_area
        .draw(&Text::new(
            figure.title.to_owned(),
            (width as i32 / 2, TITLE_HEIGHT as i32 / 2 + 4),
            font(TITLE_FONT).pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(backend_error)?;

    // One legend column for the whole figure, as wide as the longest name needs: swatch and gaps
    // (50 px) plus the name, with 15 % spare for SVG viewers whose sans-serif is wider than ours.
    let legend_width = figure
        .panels
        .iter()
        .flat_map(|p| p.curves.iter())
        .map(|c| {
            root.estimate_text_size(c.name, &font(LEGEND_FONT))
                .map(|(w, _)| w)
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0)
        .saturating_mul(115)
        / 100
        + 50;
    let legend_width = legend_width.clamp(LEGEND_MIN_WIDTH, LEGEND_MAX_WIDTH);

    // Vertical layout: every plotting area gets the same height; upper panels keep a gap for their
    // tick marks, the bottom one the time axis' labels.
    // (A single panel simply takes the whole body.)
    let n = figure.panels.len();
    let breaks: Vec<u32> = (1..n as u32)
        .map(|i| i * (TOP_MARGIN + PANEL_PLOT_HEIGHT + PANEL_GAP))
        .collect();
    let rows = body.split_by_breakpoints::<u32, u32, _, _>([], breaks);

    for (i, (panel, row)) in figure.panels.iter().zip(rows.iter()).enumerate() {
        let bottom = i + 1 == n;
        let (chart_area, legend_area) = row.split_horizontally(width.saturating_sub(legend_width));
        draw_panel(&chart_area, figure, panel, bottom)?;
        draw_legend(&legend_area, panel)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    figure: &Figure<'_>,
    panel: &PanelSpec<'_>,
    bottom: bool,
) -> Result<(), PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(TOP_MARGIN)
        // Room for the rotated y label, whose box SVG viewers fill with their own (often wider) font.
        .margin_left(8)
        .margin_right(10)
        .x_label_area_size(if bottom { X_AXIS_HEIGHT } else { PANEL_GAP })
        .y_label_area_size(Y_AXIS_WIDTH)
        .build_cartesian_2d(figure.x_range.clone(), panel.y_range.clone())
        .map_err(backend_error)?;

    let no_labels = |_: &f64| String::new();
    let (x_max_ticks, y_max_ticks) = (12, if figure.panels.len() == 1 { 10 } else { 6 });
    let x_format = tick_format(&figure.x_range, x_max_ticks);
    let y_format = tick_format(&panel.y_range, y_max_ticks);
    let x_ticks = |v: &f64| x_format(*v);
    let y_ticks = |v: &f64| y_format(*v);
    let mut mesh = chart.configure_mesh();
    mesh.bold_line_style(GRID)
        .max_light_lines(0)
        .axis_style(BLACK)
        .label_style(font(TICK_FONT))
        .axis_desc_style(font(DESC_FONT))
        .y_desc(panel.y_label)
        .y_label_formatter(&y_ticks)
        .x_labels(x_max_ticks)
        .y_labels(y_max_ticks);
    if bottom {
        mesh.x_desc(figure.x_label).x_label_formatter(&x_ticks);
    } else {
        mesh.x_label_formatter(&no_labels);
    }
    mesh.draw().map_err(backend_error)?;

    for (k, curve) in panel.curves.iter().enumerate() {
        let color = &PALETTE[k % PALETTE.len()];
        if curve.markers {
            chart
                .draw_series(
                    curve
                        .x
                        .iter()
                        .zip(curve.y.iter())
                        .map(|(&x, &y)| Circle::new((x, y), MARKER_RADIUS, color.filled())),
                )
                .map_err(backend_error)?;
        } else {
            let style = Color::stroke_width(color, LINE_WIDTH);
            chart
                .draw_series(LineSeries::new(
                    curve.x.iter().copied().zip(curve.y.iter().copied()),
                    style,
                ))
                .map_err(backend_error)?;
        }
    }
    Ok(())
}

/// The step between the labelled ticks plotters puts on an axis spanning `range` with at most
/// `max_ticks` labels: the smallest of 1, 2 or 5 times a power of ten that yields no more labels.
fn tick_step(range: &Range<f64>, max_ticks: usize) -> f64 {
    let (lo, hi) = (range.start.min(range.end), range.start.max(range.end));
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return 1.0;
    }
    let first = span.log10().floor() as i32 - 3;
    for exponent in first..first + 8 {
        for mantissa in [1.0, 2.0, 5.0] {
            let step = mantissa * 10f64.powi(exponent);
            let count = (hi / step).floor() - (lo / step).ceil() + 1.0;
            if count <= max_ticks as f64 {
                return step;
            }
        }
    }
    span
}

/// A tick label formatter for an axis spanning `range` with at most `max_ticks` labels: the same
/// number of decimals on every label, as many as the tick step needs; scientific notation for very
/// large or very small values.
fn tick_format(range: &Range<f64>, max_ticks: usize) -> impl Fn(f64) -> String + use<> {
    let step = tick_step(range, max_ticks);
    let step_exponent = step.log10().floor() as i32;
    let magnitude = range.start.abs().max(range.end.abs());
    let scientific = !(1e-3..1e5).contains(&magnitude);
    let decimals = if scientific {
        (magnitude.log10().floor() as i32 - step_exponent).clamp(0, 6) as usize
    } else {
        (-step_exponent).clamp(0, 12) as usize
    };
    let zero = step * 1e-6;
    move |v| {
        let v = if v.abs() < zero { 0.0 } else { v };
        if scientific && v != 0.0 {
            format!("{v:.decimals$e}")
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// Draws the legend of a panel in the column right of its plotting area: one coloured line and name
/// per curve, from the top of the plotting area down. When the entries do not all fit, the last row
/// says how many were left out.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &PanelSpec<'_>,
) -> Result<(), PlotError> {
    const ROW: i32 = 24;
    const SWATCH: i32 = 28;
    let (_, h) = area.dim_in_pixel();
    let x0 = 8;
    let top = TOP_MARGIN as i32 + ROW / 2 + 2;
    let fit = usize::try_from((h as i32 - top + ROW / 2) / ROW).unwrap_or(0);
    let n = panel.curves.len();
    let shown = if n <= fit { n } else { fit.saturating_sub(1) };
    let text_style = font(LEGEND_FONT).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = top;
    for (k, curve) in panel.curves.iter().take(shown).enumerate() {
        let style = Color::stroke_width(&PALETTE[k % PALETTE.len()], LINE_WIDTH + 1);
        area.draw(&PathElement::new(vec![(x0, y), (x0 + SWATCH, y)], style))
            .map_err(backend_error)?;
        area.draw(&Text::new(
            curve.name.to_owned(),
            (x0 + SWATCH + 8, y),
            text_style.clone(),
        ))
        .map_err(backend_error)?;
        y += ROW;
    }
    if shown < n && fit > 0 {
        area.draw(&Text::new(
            format!("+ {} more", n - shown),
            (x0, y),
            text_style,
        ))
        .map_err(backend_error)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------------
// Text
//
// plotters 0.3.7's ab_glyph text drawing places each glyph's bitmap at the pen position, ignoring the
// glyph's left side bearing, which gives visibly uneven letter spacing ("de flection"), and it scales
// glyphs by line height rather than by em, so raster text comes out smaller (Open Sans: by 10 %) than
// the `font-size` its SVG backend writes. `TextFix` wraps a backend and lays text out itself with the
// embedded font: the SVG backend's em, kerning, and each glyph's outline placed by its own bounds. For raster backends it
// also draws the text (coverage-blended pixels); vector backends keep drawing text as text, only the
// size estimates (which plotters uses to place labels) come from here, so both formats agree.

/// The embedded font, parsed once.
fn embedded_font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_TTF).ok())
        .as_ref()
}

/// One line of text laid out with its box's top-left corner at (0, 0).
struct LineLayout {
    glyphs: Vec<ab_glyph::Glyph>,
    width: f32,
    height: f32,
}

/// Lays `text` out on one line at plotters' font size `size` (an em of `size` × [`EM_PER_SIZE`]
/// pixels, as in the SVG output).
fn layout_line(font: &FontRef<'static>, size: f64, text: &str) -> LineLayout {
    let units_per_em = font.units_per_em().unwrap_or(1000.0);
    let em = (size * EM_PER_SIZE) as f32;
    let scale = PxScale::from(em * font.height_unscaled() / units_per_em);
    let scaled = font.as_scaled(scale);
    let mut glyphs = Vec::with_capacity(text.len());
    let mut x = 0.0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(prev) = prev {
            x += scaled.kern(prev, id);
        }
        glyphs.push(id.with_scale_and_position(scale, point(x, scaled.ascent())));
        x += scaled.h_advance(id);
        prev = Some(id);
    }
    LineLayout {
        glyphs,
        width: x,
        height: scaled.ascent() - scaled.descent(),
    }
}

/// A drawing backend that lays out (and, if `raster`, draws) text itself; everything else is the
/// wrapped backend's.
struct TextFix<B> {
    inner: B,
    raster: bool,
}

impl<B: DrawingBackend> TextFix<B> {
    fn new(inner: B, raster: bool) -> Self {
        Self { inner, raster }
    }
}

impl<B: DrawingBackend> DrawingBackend for TextFix<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        match embedded_font() {
            Some(font) => {
                let line = layout_line(font, style.size(), text);
                Ok((line.width.ceil() as u32, line.height.ceil() as u32))
            }
            None => self.inner.estimate_text_size(text, style),
        }
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let font = match embedded_font() {
            Some(font) if self.raster => font,
            _ => return self.inner.draw_text(text, style, pos),
        };
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let line = layout_line(font, style.size(), text);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -line.width / 2.0,
            HPos::Right => -line.width,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0.0,
            VPos::Center => -line.height / 2.0,
            VPos::Bottom => -line.height,
        };
        let transform = style.transform();
        let mut coverage = Vec::new();
        for glyph in line.glyphs {
            let Some(outline) = font.outline_glyph(glyph) else {
                continue; // blank glyph (space)
            };
            let bounds = outline.px_bounds();
            let x0 = (bounds.min.x + dx).round() as i32;
            let y0 = (bounds.min.y + dy).round() as i32;
            coverage.clear();
            outline.draw(|x, y, c| coverage.push((x, y, c)));
            for &(x, y, c) in &coverage {
                if c <= 0.0 {
                    continue;
                }
                let (tx, ty) = transform.transform(x0 + x as i32, y0 + y as i32);
                let pixel = BackendColor {
                    alpha: color.alpha * f64::from(c.min(1.0)),
                    rgb: color.rgb,
                };
                self.inner.draw_pixel((pos.0 + tx, pos.1 + ty), pixel)?;
            }
        }
        Ok(())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_one_two_five() {
        assert_eq!(tick_step(&(0.0..5.0), 12), 0.5);
        assert_eq!(tick_step(&(0.0..5.0), 5), 2.0);
        assert_eq!(tick_step(&(0.0..50.0), 12), 5.0);
        assert!((tick_step(&(-0.0165..0.0195), 10) - 0.005).abs() < 1e-15);
    }

    #[test]
    fn tick_labels_share_their_decimals() {
        let f = tick_format(&(-0.0165..0.0195), 10);
        assert_eq!(f(0.015), "0.015");
        assert_eq!(f(0.01), "0.010");
        assert_eq!(f(-1e-19), "0.000");
        let f = tick_format(&(0.0..5.0), 12);
        assert_eq!([f(0.0), f(0.5), f(5.0)], ["0.0", "0.5", "5.0"]);
        let f = tick_format(&(0.0..50.0), 12);
        assert_eq!(f(45.0), "45");
        let f = tick_format(&(0.0..3e-4), 6);
        assert_eq!([f(0.0), f(1e-4), f(2.5e-4)], ["0.0", "1.0e-4", "2.5e-4"]);
        let f = tick_format(&(0.0..2e6), 6);
        assert_eq!(f(1.5e6), "1.5e6");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(padded_range([0.0, 0.0].into_iter(), true), -1.0..1.0);
        assert_eq!(padded_range([2.0].into_iter(), false), 1.0..3.0);
        assert_eq!(padded_range([0.0, 10.0].into_iter(), true), -0.5..10.5);
        assert_eq!(padded_range(std::iter::empty(), true), 0.0..1.0);
    }

    #[test]
    fn text_layout_uses_the_svg_em_and_kerning() {
        let font = embedded_font().expect("embedded font parses");
        let line = layout_line(font, 24.8, "time (s)");
        // An em of 20 px; Open Sans' line box is about 1.36 em.
        assert!((line.height - 20.0 * 1.362).abs() < 0.1, "{}", line.height);
        assert!(line.width > 50.0 && line.width < 90.0, "{}", line.width);
        assert_eq!(layout_line(font, 24.8, "").width, 0.0);
    }
}
