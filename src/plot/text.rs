//! Text layout with the embedded font (`TextFix`, a backend wrapper), so raster and SVG text agree; the
//! wrapper also draws raster paths and dots anti-aliased (see `stroke`).

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

use super::stroke::Coverage;
use super::{EM_PER_SIZE, FONT_TTF};

//
// plotters 0.3.7's ab_glyph text drawing places each glyph's bitmap at the pen position, ignoring the
// glyph's left side bearing, which gives visibly uneven letter spacing ("de flection"), and it scales
// glyphs by line height rather than by em, so raster text comes out smaller (Open Sans: by 10 %) than
// the `font-size` its SVG backend writes. `TextFix` wraps a backend and lays text out itself with the
// embedded font: the SVG backend's em, kerning, and each glyph's outline placed by its own bounds. For raster backends it
// also draws the text (coverage-blended pixels); vector backends keep drawing text as text, only the
// size estimates (which plotters uses to place labels) come from here, so both formats agree.

/// The embedded font, parsed once.
pub(super) fn embedded_font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_TTF).ok())
        .as_ref()
}

/// One line of text laid out with its box's top-left corner at (0, 0).
pub(super) struct LineLayout {
    pub(super) glyphs: Vec<ab_glyph::Glyph>,
    pub(super) width: f32,
    pub(super) height: f32,
}

/// Lays `text` out on one line at plotters' font size `size` (an em of `size` × [`EM_PER_SIZE`]
/// pixels, as in the SVG output).
pub(super) fn layout_line(font: &FontRef<'static>, size: f64, text: &str) -> LineLayout {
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
///
/// A raster backend also gets anti-aliased paths and filled circles ([`Coverage`]).
pub(super) struct TextFix<B> {
    inner: B,
    raster: bool,
    coverage: Coverage,
}

impl<B: DrawingBackend> TextFix<B> {
    pub(super) fn new(inner: B, raster: bool) -> Self {
        let coverage = Coverage::new(inner.get_size());
        Self {
            inner,
            raster,
            coverage,
        }
    }

    /// Draws the shape accumulated in `self.coverage` in `color`, each pixel blended by its coverage.
    fn flush_coverage(
        &mut self,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        let inner = &mut self.inner;
        self.coverage.drain(|x, y, c| {
            let pixel = BackendColor {
                alpha: color.alpha * f64::from(c),
                rgb: color.rgb,
            };
            inner.draw_pixel((x, y), pixel)
        })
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
        if !self.raster {
            return self.inner.draw_path(path, style);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let r = f64::from(style.stroke_width().max(1)) / 2.0;
        let point = |(x, y): BackendCoord| (f64::from(x), f64::from(y));
        let mut points = path.into_iter().map(point);
        let Some(mut a) = points.next() else {
            return Ok(());
        };
        let mut single = true;
        for b in points {
            self.coverage.add_segment(a, b, r);
            a = b;
            single = false;
        }
        if single {
            self.coverage.add_disc(a, r);
        }
        self.flush_coverage(color)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !(self.raster && fill) {
            return self.inner.draw_circle(center, radius, style, fill);
        }
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.coverage.add_disc(
            (f64::from(center.0), f64::from(center.1)),
            f64::from(radius),
        );
        self.flush_coverage(color)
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
