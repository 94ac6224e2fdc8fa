//! Anti-aliased strokes and dots for the raster backend.
//!
//! plotters' bitmap backend draws a wide polyline as one polygon filled by the even-odd rule: where the
//! polyline folds back on itself (a steep spike) the overlapping parts cancel and the spike is drawn as
//! a hollow outline, and every edge is aliased. Here a stroke is the union of one capsule (the points
//! within half the line width of a segment) per segment; each pixel gets the coverage
//! `clamp(r + 1/2 − d, 0, 1)` of the capsule nearest to it (d the distance from the pixel's centre to
//! the segment, r the half width), which is exact for a straight edge crossing the pixel at a right
//! angle and within a few per cent at other angles. Taking the largest coverage over the segments (not
//! their sum) keeps joints and folds solid and free of darker seams.

/// Per-pixel coverage of one shape being drawn, over an image of a fixed size. The buffer is sized
/// once, on the first shape, and reset by [`Coverage::drain`], which visits only the touched pixels.
#[derive(Debug, Default)]
pub(super) struct Coverage {
    width: u32,
    height: u32,
    values: Vec<f32>,
    touched: Vec<usize>,
}

impl Coverage {
    pub(super) fn new((width, height): (u32, u32)) -> Self {
        Self {
            width,
            height,
            values: Vec::new(),
            touched: Vec::new(),
        }
    }

    fn mark(&mut self, x: i32, y: i32, c: f32) {
        if c <= 0.0 {
            return;
        }
        let i = y as usize * self.width as usize + x as usize;
        let v = &mut self.values[i];
        if *v == 0.0 {
            self.touched.push(i);
        }
        if c > *v {
            *v = c;
        }
    }

    /// The pixels (inclusive bounds, clipped to the image) within `pad` of the box spanned by `a`, `b`.
    fn pixel_box(&self, a: (f64, f64), b: (f64, f64), pad: f64) -> Option<(i32, i32, i32, i32)> {
        if self.width == 0 || self.height == 0 {
            return None;
        }
        let clip = |v: f64, n: u32| v.clamp(-1.0, f64::from(n)) as i32;
        let x0 = clip((a.0.min(b.0) - pad).floor(), self.width).max(0);
        let x1 = clip((a.0.max(b.0) + pad).ceil(), self.width).min(self.width as i32 - 1);
        let y0 = clip((a.1.min(b.1) - pad).floor(), self.height).max(0);
        let y1 = clip((a.1.max(b.1) + pad).ceil(), self.height).min(self.height as i32 - 1);
        (x0 <= x1 && y0 <= y1).then_some((x0, x1, y0, y1))
    }

    fn ensure_buffer(&mut self) {
        let n = self.width as usize * self.height as usize;
        if self.values.len() != n {
            self.values = vec![0.0; n];
        }
    }

    /// Adds the capsule of half width `r` around the segment `a`–`b`. Coordinates are in pixels, pixel
    /// (i, j) being centred on (i, j) (plotters' integer coordinates name pixels).
    pub(super) fn add_segment(&mut self, a: (f64, f64), b: (f64, f64), r: f64) {
        let Some((x0, x1, y0, y1)) = self.pixel_box(a, b, r + 1.0) else {
            return;
        };
        self.ensure_buffer();
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (px, py) = (f64::from(x) - a.0, f64::from(y) - a.1);
                let s = if len2 > 0.0 {
                    ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = (px - s * dx).hypot(py - s * dy);
                self.mark(x, y, (r + 0.5 - d).clamp(0.0, 1.0) as f32);
            }
        }
    }

    /// Adds a filled disc of radius `r` centred on `c`.
    pub(super) fn add_disc(&mut self, c: (f64, f64), r: f64) {
        self.add_segment(c, c, r);
    }

    /// Visits every covered pixel once, as (x, y, coverage in (0, 1]), and clears the coverage.
    pub(super) fn drain<E>(
        &mut self,
        mut visit: impl FnMut(i32, i32, f32) -> Result<(), E>,
    ) -> Result<(), E> {
        let width = self.width as usize;
        let mut result = Ok(());
        for &i in &self.touched {
            let c = std::mem::take(&mut self.values[i]);
            if result.is_ok() {
                result = visit((i % width) as i32, (i / width) as i32, c);
            }
        }
        self.touched.clear();
        result
    }
}
