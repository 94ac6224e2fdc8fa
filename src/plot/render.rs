//! Rendering a figure in memory: the font registration, the panels, ticks and legends, PNG encoding.

use std::ops::Range;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::text::TextFix;
use super::{
    CurveKind, DESC_FONT, FONT_TTF, Figure, Format, GRID, LEGEND_FONT, LEGEND_MAX_WIDTH,
    LEGEND_MIN_WIDTH, LINE_WIDTH, MARKER_RADIUS, PALETTE, PANEL_GAP, PANEL_PLOT_HEIGHT, PanelSpec,
    PlotError, REFERENCE, TICK_FONT, TITLE_FONT, TITLE_HEIGHT, TOP_MARGIN, X_AXIS_HEIGHT,
    Y_AXIS_WIDTH,
};

pub(super) fn backend_error(e: impl std::fmt::Display) -> PlotError {
    PlotError::Backend {
        message: e.to_string(),
    }
}

/// Registers the embedded font as plotters' `sans-serif` family, once per process.
pub(super) fn ensure_font() -> Result<(), PlotError> {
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

pub(super) fn render(format: Format, figure: &Figure<'_>) -> Result<Vec<u8>, PlotError> {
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

pub(super) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(backend_error)?;
    writer.write_image_data(rgb).map_err(backend_error)?;
    writer.finish().map_err(backend_error)?;
    Ok(out)
}

pub(super) fn font(size: f64) -> TextStyle<'static> {
    (FontFamily::SansSerif, size).into_font().color(&BLACK)
}

pub(super) fn draw_figure<DB: DrawingBackend>(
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
        .flat_map(legend_entries)
        .map(|(name, _)| {
            root.estimate_text_size(name, &font(LEGEND_FONT))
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

pub(super) fn draw_panel<DB: DrawingBackend>(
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

    // References first, so the data is drawn over them.
    let (plot_width, _) = chart.plotting_area().dim_in_pixel();
    for &(_, level) in &panel.references {
        let dashes = dashes(&figure.x_range, plot_width);
        chart
            .draw_series(dashes.into_iter().map(|(a, b)| {
                PathElement::new(vec![(a, level), (b, level)], REFERENCE.stroke_width(1))
            }))
            .map_err(backend_error)?;
    }
    for (k, curve) in panel.curves.iter().enumerate() {
        let color = &PALETTE[k % PALETTE.len()];
        match curve.kind {
            CurveKind::Markers => {
                chart
                    .draw_series(
                        curve
                            .x
                            .iter()
                            .zip(curve.y.iter())
                            .map(|(&x, &y)| Circle::new((x, y), MARKER_RADIUS, color.filled())),
                    )
                    .map_err(backend_error)?;
            }
            CurveKind::Line => {
                let style = Color::stroke_width(color, LINE_WIDTH);
                chart
                    .draw_series(LineSeries::new(
                        curve.x.iter().copied().zip(curve.y.iter().copied()),
                        style,
                    ))
                    .map_err(backend_error)?;
            }
        }
    }
    Ok(())
}

/// Dash length and gap (px) of a reference line.
const DASH: (f64, f64) = (9.0, 6.0);

/// The dashes of a horizontal line across `x_range`, drawn `width_px` pixels wide: (start, end) in
/// data units, the last one cut at the range's end.
pub(super) fn dashes(x_range: &Range<f64>, width_px: u32) -> Vec<(f64, f64)> {
    let span = x_range.end - x_range.start;
    if !(span.is_finite() && span > 0.0) || width_px == 0 {
        return vec![(x_range.start, x_range.end)];
    }
    let per_px = span / f64::from(width_px);
    let (on, period) = (DASH.0 * per_px, (DASH.0 + DASH.1) * per_px);
    let count = (span / period).ceil() as usize;
    (0..count)
        .map(|i| {
            let a = x_range.start + i as f64 * period;
            (a, (a + on).min(x_range.end))
        })
        .collect()
}

/// The step between the labelled ticks plotters puts on an axis spanning `range` with at most
/// `max_ticks` labels: the smallest of 1, 2 or 5 times a power of ten that yields no more labels.
pub(super) fn tick_step(range: &Range<f64>, max_ticks: usize) -> f64 {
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
pub(super) fn tick_format(range: &Range<f64>, max_ticks: usize) -> impl Fn(f64) -> String + use<> {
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

/// What a legend entry shows left of its name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Swatch {
    /// A curve drawn as a line.
    Line(RGBColor),
    /// A scatter's points.
    Dot(RGBColor),
    /// A reference level.
    Dashed,
}

impl Swatch {
    pub(super) fn of(kind: CurveKind, color: RGBColor) -> Self {
        match kind {
            CurveKind::Line => Swatch::Line(color),
            CurveKind::Markers => Swatch::Dot(color),
        }
    }
}

/// A panel's legend entries: the curves' (in their colours), then the references'.
pub(super) fn legend_entries<'a>(panel: &PanelSpec<'a>) -> Vec<(&'a str, Swatch)> {
    panel
        .curves
        .iter()
        .enumerate()
        .map(|(k, c)| (c.name, Swatch::of(c.kind, PALETTE[k % PALETTE.len()])))
        .chain(
            panel
                .references
                .iter()
                .map(|(name, _)| (*name, Swatch::Dashed)),
        )
        .collect()
}

/// Draws the legend of a panel in the column right of its plotting area: one swatch (a line, a dot or
/// a dashed reference) and name per curve, then per reference, from the top of the plotting area down. When the entries do not all fit, the last row
/// says how many were left out.
pub(super) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &PanelSpec<'_>,
) -> Result<(), PlotError> {
    const ROW: i32 = 24;
    const SWATCH: i32 = 28;
    let (_, h) = area.dim_in_pixel();
    let x0 = 8;
    let top = TOP_MARGIN as i32 + ROW / 2 + 2;
    let fit = usize::try_from((h as i32 - top + ROW / 2) / ROW).unwrap_or(0);
    let entries = legend_entries(panel);
    let n = entries.len();
    let shown = if n <= fit { n } else { fit.saturating_sub(1) };
    let text_style = font(LEGEND_FONT).pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = top;
    for (name, swatch) in entries.iter().take(shown) {
        match *swatch {
            Swatch::Line(color) => area
                .draw(&PathElement::new(
                    vec![(x0, y), (x0 + SWATCH, y)],
                    color.stroke_width(LINE_WIDTH + 1),
                ))
                .map_err(backend_error)?,
            Swatch::Dot(color) => area
                .draw(&Circle::new(
                    (x0 + SWATCH / 2, y),
                    MARKER_RADIUS + 1,
                    color.filled(),
                ))
                .map_err(backend_error)?,
            Swatch::Dashed => {
                let dash = DASH.0 as i32;
                for a in [x0, x0 + SWATCH - dash] {
                    area.draw(&PathElement::new(
                        vec![(a, y), (a + dash, y)],
                        REFERENCE.stroke_width(1),
                    ))
                    .map_err(backend_error)?;
                }
            }
        }
        area.draw(&Text::new(
            (*name).to_owned(),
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
