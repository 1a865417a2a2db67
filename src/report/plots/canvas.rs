//! Drawing surface and axis layout shared by the figure modules.
//!
//! All figures are laid out in pixel coordinates: [`Frame::layout`] measures
//! the title, tick labels, axis titles and legend with the embedded font and
//! sizes the plot rectangle so that no text is clipped and the legend sits
//! outside the data area. The figure modules then draw their marks with
//! [`Frame::px`] / [`Frame::py`].

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use super::error::PlotError;
use super::font::bearings;
use super::glyphs;
use super::raster::{self, Pixels};
use super::style::{ensure_fonts, FigureStyle, TypeSizes, FONT_FAMILY};

/// Ascender height as a fraction of the font scale (DejaVu Sans: 1901 of
/// 2384 units between ascender and descender).
const ASCENT: f64 = 0.797;
/// Cap height as a fraction of the font scale (1493 / 2384).
const CAP: f64 = 0.626;
/// Descender depth as a fraction of the font scale (483 / 2384).
const DESCENT: f64 = 0.203;
/// Line advance as a multiple of the font scale.
pub(crate) const LINE: f64 = 1.15;

pub(crate) const TEXT: RGBColor = RGBColor(0x1A, 0x1A, 0x1A);
pub(crate) const AXIS: RGBColor = RGBColor(0x33, 0x33, 0x33);
pub(crate) const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
pub(crate) const LEGEND_BORDER: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);

/// Horizontal text alignment relative to the anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HAlign {
    Left,
    Center,
    Right,
}

/// Vertical text alignment relative to the anchor point: `Top` puts the
/// ascender line there, `Middle` centres capital letters on it, `Bottom` puts
/// the descender line there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VAlign {
    Top,
    Middle,
    Bottom,
}

/// An axis-aligned rectangle in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub l: f64,
    pub t: f64,
    pub r: f64,
    pub b: f64,
}

impl Rect {
    pub fn new(l: f64, t: f64, r: f64, b: f64) -> Self {
        Self { l, t, r, b }
    }
    pub fn intersects(&self, o: &Rect) -> bool {
        self.l < o.r && o.l < self.r && self.t < o.b && o.t < self.b
    }
    pub fn contains_point(&self, x: f64, y: f64) -> bool {
        x >= self.l && x <= self.r && y >= self.t && y <= self.b
    }
    pub fn inside(&self, o: &Rect) -> bool {
        self.l >= o.l && self.r <= o.r && self.t >= o.t && self.b <= o.b
    }
    pub fn width(&self) -> f64 {
        self.r - self.l
    }
    pub fn height(&self) -> f64 {
        self.b - self.t
    }
}

fn ipt(x: f64, y: f64) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

/// The PNG being drawn: an RGB pixel buffer, encoded and written to its
/// file by [`Canvas::finish`].
pub(crate) struct Canvas<'a> {
    path: &'a Path,
    pixels: std::cell::RefCell<Vec<u8>>,
    pixel_size: (u32, u32),
    pub sizes: TypeSizes,
    pub width: f64,
    pub height: f64,
}

impl<'a> Canvas<'a> {
    /// Opens a white canvas of the style's size that will be written to
    /// `path` (which must end in `.png` and whose folder must exist).
    pub fn new(path: &'a Path, style: &FigureStyle) -> Result<Self, PlotError> {
        let is_png = path.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("png")).unwrap_or(false);
        if !is_png {
            return Err(PlotError::InvalidArgument(format!("figure path {} must end in .png", path.display())));
        }
        if let Some(parent) = path.parent() {
            if !parent.as_os_str().is_empty() {
                let meta = std::fs::metadata(parent)
                    .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", parent.display())))?;
                if !meta.is_dir() {
                    return Err(PlotError::Io(std::io::Error::new(
                        std::io::ErrorKind::NotADirectory,
                        format!("{} is not a directory", parent.display()),
                    )));
                }
            }
        }
        ensure_fonts()?;
        let (w, h) = (style.width(), style.height());
        // white from the start: the pixels filling the area with WHITE gives
        let canvas = Self {
            path,
            pixels: std::cell::RefCell::new(white_buffer(3 * w as usize * h as usize)),
            pixel_size: (w, h),
            sizes: style.type_sizes(),
            width: w as f64,
            height: h as f64,
        };
        Ok(canvas)
    }

    /// Runs `draw` on a drawing area over the pixel buffer.
    fn with_area<R>(&self, draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> R) -> R {
        let mut pixels = self.pixels.borrow_mut();
        let area = BitMapBackend::with_buffer(&mut pixels, self.pixel_size).into_drawing_area();
        draw(&area)
    }

    /// Runs `draw` on the pixel buffer as [`raster::Pixels`] (the strokes
    /// and glyphs written directly, as the bitmap backend writes them).
    fn with_pixels(&self, draw: impl FnOnce(&mut Pixels<'_>)) -> Result<(), PlotError> {
        let mut pixels = self.pixels.borrow_mut();
        let mut px = Pixels::new(&mut pixels, self.pixel_size)
            .ok_or_else(|| PlotError::Drawing("invalid pixel buffer".into()))?;
        draw(&mut px);
        Ok(())
    }

    /// Encodes and writes the PNG.
    ///
    /// The encoder filters every row with the Sub filter and compresses fast
    /// instead of trying every filter per row: on the shipped reports the
    /// files come out 10–35 % larger with the same pixels, and a report of
    /// 300 box plots renders in about three quarters of the time. The file
    /// is replaced atomically, so a reader never sees half a figure.
    pub fn finish(self) -> Result<(), PlotError> {
        let (w, h) = self.pixel_size;
        let pixels = self.pixels.into_inner();
        let mut bytes = Vec::with_capacity(pixels.len() / 8);
        {
            let mut encoder = png::Encoder::new(&mut bytes, w, h);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_compression(png::Compression::Fast);
            encoder.set_filter(png::FilterType::Sub);
            encoder.set_adaptive_filter(png::AdaptiveFilterType::NonAdaptive);
            let mut writer = encoder.write_header().map_err(|e| PlotError::Drawing(format!("PNG encoding: {e}")))?;
            writer.write_image_data(&pixels).map_err(|e| PlotError::Drawing(format!("PNG encoding: {e}")))?;
        }
        SPARE.with(|spare| *spare.borrow_mut() = pixels);
        crate::shared::atomic_file::write_atomic(self.path, &bytes)
            .map_err(|e| PlotError::Io(std::io::Error::new(e.kind(), format!("{}: {e}", self.path.display()))))?;
        Ok(())
    }

    fn font(size: f64, bold: bool) -> FontDesc<'static> {
        let style = if bold { FontStyle::Bold } else { FontStyle::Normal };
        FontDesc::new(FontFamily::Name(FONT_FAMILY), size, style)
    }

    /// Advance width of a single line of text in pixels (as plotters
    /// measures it: [`glyphs::width`]).
    pub fn text_width(&self, text: &str, size: f64, bold: bool) -> Result<f64, PlotError> {
        if let Some(w) = glyphs::width(text, size, bold) {
            return Ok(w);
        }
        let style = TextStyle::from(Self::font(size, bold));
        let (w, _) = self.with_area(|a| a.estimate_text_size(text, &style))?;
        Ok(w as f64)
    }

    /// Pen offset (with kerning), left side bearing and text of each visible
    /// glyph of `line`. Drawing glyph by glyph at pen + bearing corrects the
    /// backend, which draws every glyph's ink box at the pen position. The
    /// pen offset is the width of the line up to and including the glyph
    /// minus the glyph's own width ([`glyphs::pens`], one pass).
    fn glyph_positions<'t>(&self, line: &'t str, size: f64, bold: bool) -> Result<Vec<(f64, f64, &'t str)>, PlotError> {
        let bearings = bearings(bold);
        let bearing = |glyph: &str| {
            let ch = glyph.chars().next().unwrap_or(' ');
            bearings.map(|b| b.lsb_px(ch, size).floor()).unwrap_or(0.0)
        };
        if let Some(pens) = glyphs::pens(line, size, bold) {
            return Ok(pens
                .into_iter()
                .filter_map(|(start, end, pen)| line.get(start..end).map(|g| (pen, bearing(g), g)))
                .collect());
        }
        let mut out = Vec::with_capacity(line.len());
        for (i, ch) in line.char_indices() {
            if ch.is_whitespace() {
                continue;
            }
            let end = i + ch.len_utf8();
            let (Some(upto), Some(glyph)) = (line.get(..end), line.get(i..end)) else {
                continue;
            };
            let pen = self.text_width(upto, size, bold)? - self.text_width(glyph, size, bold)?;
            out.push((pen, bearing(glyph), glyph));
        }
        Ok(out)
    }

    /// Draws the glyphs `(anchor, text)` of one line in `colour`, rotated
    /// to read upwards when `up`: each glyph's cached coverage
    /// ([`glyphs::Glyphs`]) blended pixel by pixel as plotters' text path
    /// blends it (the same pixels); through plotters' text path when the
    /// font cannot be read from its bytes.
    fn paint_glyphs(
        &self,
        placed: &[((i32, i32), &str)],
        size: f64,
        bold: bool,
        colour: &RGBColor,
        up: bool,
    ) -> Result<(), PlotError> {
        let RGBColor(r, g, b) = *colour;
        for &((x0, y0), text) in placed {
            let ch = text.chars().next().unwrap_or(' ');
            let Some(cells) = glyphs::Glyphs::coverage(ch, size, bold) else {
                let transform = if up { FontTransform::Rotate270 } else { FontTransform::None };
                let style = TextStyle::from(Self::font(size, bold))
                    .color(colour)
                    .pos(Pos::new(HPos::Left, VPos::Top))
                    .transform(transform);
                self.with_area(|a| a.draw_text(text, &style, (x0, y0)))?;
                continue;
            };
            self.with_pixels(|px| {
                for &(dx, dy, c) in cells.iter() {
                    let (x, y) = if up { (x0 + dy, y0 - dx) } else { (x0 + dx, y0 + dy) };
                    px.draw_pixel((x, y), RGBAColor(r, g, b, 1.0 * c as f64).to_backend_color());
                }
            })?;
        }
        Ok(())
    }

    /// Width of the widest line.
    pub fn lines_width(&self, lines: &[String], size: f64, bold: bool) -> Result<f64, PlotError> {
        let mut w: f64 = 0.0;
        for l in lines {
            w = w.max(self.text_width(l, size, bold)?);
        }
        Ok(w)
    }

    /// Height of `n` lines of text of the given size.
    pub fn lines_height(n: usize, size: f64) -> f64 {
        if n == 0 {
            0.0
        } else {
            (ASCENT + DESCENT) * size + (n as f64 - 1.0) * LINE * size
        }
    }

    /// Breaks `text` into lines no wider than `max_w` at spaces (and after
    /// `_`, `/` or `-` inside long words). A single word wider than `max_w`
    /// stays on its own line; callers detect that with [`Self::lines_width`].
    pub fn wrap(&self, text: &str, size: f64, max_w: f64) -> Result<Vec<String>, PlotError> {
        let mut lines = Vec::new();
        for para in text.split('\n') {
            let mut current = String::new();
            for word in split_words(para) {
                let candidate =
                    if current.is_empty() { word.trim_start().to_string() } else { format!("{current}{word}") };
                if current.is_empty() || self.text_width(candidate.trim_end(), size, false)? <= max_w {
                    current = candidate;
                } else {
                    lines.push(current.trim_end().to_string());
                    current = word.trim_start().to_string();
                }
            }
            lines.push(current.trim_end().to_string());
        }
        Ok(lines)
    }

    /// Draws one or more lines of horizontal text anchored at `(x, y)`.
    #[allow(clippy::too_many_arguments)]
    pub fn text(
        &self,
        lines: &[String],
        size: f64,
        bold: bool,
        colour: &RGBColor,
        x: f64,
        y: f64,
        h: HAlign,
        v: VAlign,
    ) -> Result<(), PlotError> {
        let n = lines.len();
        let block = Self::lines_height(n, size);
        let top = match v {
            VAlign::Top => y,
            VAlign::Middle => {
                if n <= 1 {
                    // centre the capitals on y
                    y - CAP * size / 2.0 - (ASCENT - CAP) * size
                } else {
                    y - block / 2.0
                }
            }
            VAlign::Bottom => y - block,
        };
        for (i, line) in lines.iter().enumerate() {
            if line.is_empty() {
                continue;
            }
            let w = self.text_width(line, size, bold)?;
            let x0 = match h {
                HAlign::Left => x,
                HAlign::Center => x - w / 2.0,
                HAlign::Right => x - w,
            };
            let baseline = top + ASCENT * size + i as f64 * LINE * size;
            // the backend puts the baseline half a font scale below the anchor
            let placed: Vec<((i32, i32), &str)> = self
                .glyph_positions(line, size, bold)?
                .into_iter()
                .map(|(pen, bearing, ch)| (ipt(x0 + pen + bearing, baseline - size / 2.0), ch))
                .collect();
            self.paint_glyphs(&placed, size, bold, colour, false)?;
        }
        Ok(())
    }

    /// Single line of horizontal text.
    #[allow(clippy::too_many_arguments)]
    pub fn text1(
        &self,
        line: &str,
        size: f64,
        bold: bool,
        colour: &RGBColor,
        x: f64,
        y: f64,
        h: HAlign,
        v: VAlign,
    ) -> Result<(), PlotError> {
        self.text(&[line.to_string()], size, bold, colour, x, y, h, v)
    }

    /// Draws one line of text rotated to read bottom-to-top. `(x, y)` is the
    /// anchor: `h` aligns along the text direction (vertical on screen:
    /// `Left` = text starts at `y`, going up), `left_edge` is the screen x of the
    /// ascender side.
    #[allow(clippy::too_many_arguments)]
    pub fn text_up(
        &self,
        line: &str,
        size: f64,
        bold: bool,
        colour: &RGBColor,
        left_edge: f64,
        y: f64,
        h: HAlign,
    ) -> Result<(), PlotError> {
        let w = self.text_width(line, size, bold)?;
        let start_y = match h {
            HAlign::Left => y,
            HAlign::Center => y + w / 2.0,
            HAlign::Right => y + w,
        };
        let baseline_x = left_edge + ASCENT * size;
        // Rotate270 maps the unrotated offset (u, v) to (v, -u); the baseline
        // lies at v = size / 2.
        let placed: Vec<((i32, i32), &str)> = self
            .glyph_positions(line, size, bold)?
            .into_iter()
            .map(|(pen, bearing, ch)| (ipt(baseline_x - size / 2.0, start_y - pen - bearing), ch))
            .collect();
        self.paint_glyphs(&placed, size, bold, colour, true)
    }

    /// Filled rectangle.
    pub fn fill_rect(&self, r: Rect, colour: RGBAColor) -> Result<(), PlotError> {
        self.with_area(|a| a.draw(&Rectangle::new([ipt(r.l, r.t), ipt(r.r, r.b)], colour.filled())))?;
        Ok(())
    }

    /// Rectangle outline (the pixels of plotters' `Rectangle`, drawn by
    /// [`raster::stroke_rect`]).
    pub fn stroke_rect(&self, r: Rect, colour: RGBAColor, width: f64) -> Result<(), PlotError> {
        let width = width.round().max(1.0) as u32;
        self.with_pixels(|p| raster::stroke_rect(p, ipt(r.l, r.t), ipt(r.r, r.b), colour.to_backend_color(), width))
    }

    /// Polyline: plotters' `PathElement` one pixel wide, its pixels drawn by
    /// [`raster::wide_path`] when wider.
    pub fn line(&self, pts: &[(f64, f64)], colour: RGBAColor, width: f64) -> Result<(), PlotError> {
        let width = width.round().max(1.0) as u32;
        let pts: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| ipt(x, y)).collect();
        if width > 1 {
            return self.with_pixels(|p| raster::wide_path(p, &pts, colour.to_backend_color(), width));
        }
        let style = ShapeStyle { color: colour, filled: false, stroke_width: width };
        self.with_area(|a| a.draw(&PathElement::new(pts, style)))?;
        Ok(())
    }

    /// Dashed polyline.
    pub fn dashed(
        &self,
        pts: &[(f64, f64)],
        colour: RGBAColor,
        width: f64,
        dash: f64,
        gap: f64,
    ) -> Result<(), PlotError> {
        let style = ShapeStyle { color: colour, filled: false, stroke_width: width.round().max(1.0) as u32 };
        let pts: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| ipt(x, y)).collect();
        let dash = dash.round().max(1.0) as u32;
        let gap = gap.round().max(1.0) as u32;
        self.with_area(|a| a.draw(&DashedPathElement::new(pts, dash, gap, style)))?;
        Ok(())
    }

    /// Filled polygon (the pixels of plotters' `Polygon`, drawn by
    /// [`raster::polygon`]).
    pub fn polygon(&self, pts: &[(f64, f64)], colour: RGBAColor) -> Result<(), PlotError> {
        let pts: Vec<(i32, i32)> = pts.iter().map(|&(x, y)| ipt(x, y)).collect();
        self.with_pixels(|p| raster::polygon(p, &pts, colour.to_backend_color()))
    }

    /// Filled circle with an optional outline.
    pub fn dot(
        &self,
        x: f64,
        y: f64,
        radius: f64,
        fill: RGBAColor,
        outline: Option<(RGBAColor, f64)>,
    ) -> Result<(), PlotError> {
        let r = radius.round().max(1.0) as i32;
        self.with_area(|a| a.draw(&Circle::new(ipt(x, y), r, fill.filled())))?;
        if let Some((c, w)) = outline {
            let style = ShapeStyle { color: c, filled: false, stroke_width: w.round().max(1.0) as u32 };
            self.with_area(|a| a.draw(&Circle::new(ipt(x, y), r, style)))?;
        }
        Ok(())
    }
}

thread_local! {
    /// The pixel buffer of this thread's last finished figure, reused by
    /// its next: a report of many figures then asks the system for fresh
    /// (page-faulted, zeroed) memory once per thread instead of once per
    /// figure.
    static SPARE: std::cell::RefCell<Vec<u8>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A buffer of `len` bytes 0xFF (white pixels), reusing this thread's spare.
fn white_buffer(len: usize) -> Vec<u8> {
    let mut buf = SPARE.with(|spare| std::mem::take(&mut *spare.borrow_mut()));
    buf.clear();
    buf.resize(len, 0xFF);
    buf
}

/// Splits a label into wrap units: words keep their leading space; long
/// identifiers like `Avg_ActionConsistency` may break after `_`, `/` or `-`.
fn split_words(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    for ch in text.chars() {
        if ch == ' ' && !cur.trim().is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        cur.push(ch);
        if ch == '_' || ch == '/' || ch == '-' {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Formats a number with a fixed number of decimals, using a true minus sign
/// and never printing "−0".
pub(crate) fn fmt_num(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    let is_zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if is_zero {
        s.trim_start_matches('-').to_string()
    } else if let Some(rest) = s.strip_prefix('-') {
        format!("\u{2212}{rest}")
    } else {
        s
    }
}

/// A numeric axis: its range and tick positions.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Linear {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
    pub decimals: usize,
}

impl Linear {
    /// Axis covering `[min, max]` plus `pad` (fraction of the span) on both
    /// sides; `integer` restricts ticks to whole numbers.
    pub fn from_data(min: f64, max: f64, pad: f64, integer: bool) -> Self {
        let (lo, hi) = padded(min, max, pad);
        Self::fixed(lo, hi, integer)
    }

    /// Axis over exactly `[lo, hi]` (swapped if reversed, widened if empty).
    pub fn fixed(lo: f64, hi: f64, integer: bool) -> Self {
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        let (lo, hi) = if hi - lo > 0.0 { (lo, hi) } else { padded(lo, hi, 0.0) };
        let (ticks, decimals) = nice_ticks(lo, hi, 6, integer);
        Self { lo, hi, ticks, decimals }
    }

    pub fn labels(&self) -> Vec<String> {
        self.ticks.iter().map(|&t| fmt_num(t, self.decimals)).collect()
    }

    fn frac(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }
}

/// `[min, max]` widened by `pad` × span on each side; a zero span is widened
/// to ±10 % of the value (±0.5 around zero).
pub(crate) fn padded(min: f64, max: f64, pad: f64) -> (f64, f64) {
    let span = max - min;
    if span > 0.0 && span.is_finite() {
        (min - pad * span, max + pad * span)
    } else {
        let d = if min.abs() > 0.0 { min.abs() * 0.1 } else { 0.5 };
        (min - d, max + d)
    }
}

/// Tick positions inside `[lo, hi]` with the smallest step of the form 1, 2,
/// 2.5 or 5 × 10^k that gives at most `target + 1` ticks (after Heckbert 1990,
/// "Nice numbers for graph labels"), and the number of decimals that prints
/// them exactly. `integer` allows whole-number steps only.
pub(crate) fn nice_ticks(lo: f64, hi: f64, target: usize, integer: bool) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return (vec![lo], 0);
    }
    let max_ticks = target.max(2) + 1;
    let count = |step: f64| ((hi / step + 1e-9).floor() - (lo / step - 1e-9).ceil() + 1.0).max(0.0);
    let k0 = (span / max_ticks as f64).log10().floor() as i32 - 1;
    let mut chosen = None;
    'search: for k in k0..k0 + 4 {
        let mag = 10f64.powi(k);
        for factor in [1.0, 2.0, 2.5, 5.0] {
            let step = factor * mag;
            if integer && (step < 1.0 || (factor == 2.5 && step < 10.0)) {
                continue;
            }
            if count(step) <= max_ticks as f64 {
                chosen = Some((factor, step, k));
                break 'search;
            }
        }
    }
    let (factor, step, exp) = chosen.unwrap_or((1.0, 10f64.powi(k0 + 4), k0 + 4));
    // k · factor · 10^exp, dividing for negative exponents so that e.g. 0.6
    // comes out as the double nearest to 0.6
    let value = |k: f64| {
        if exp < 0 {
            k * factor / 10f64.powi(-exp)
        } else {
            k * factor * 10f64.powi(exp)
        }
    };
    let first = (lo / step - 1e-9).ceil();
    let mut ticks = Vec::new();
    let mut k = first;
    while k * step <= hi + 1e-9 * step && ticks.len() < 100 {
        let v = value(k);
        ticks.push(if v.abs() < 1e-9 * step { 0.0 } else { v });
        k += 1.0;
    }
    let mut decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    if factor == 2.5 && step < 10.0 {
        decimals += 1;
    }
    (ticks, decimals.min(8))
}

/// Kind and labels of one axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum AxisKind {
    Linear(Linear),
    /// Categories at positions 0, 1, … (x: left to right; y: top to bottom).
    Categories(Vec<String>),
}

impl AxisKind {
    fn n_categories(&self) -> usize {
        match self {
            AxisKind::Linear(_) => 0,
            AxisKind::Categories(c) => c.len(),
        }
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mark {
    /// Filled square (bars, boxes).
    Square,
    /// Line over a light ribbon.
    LineRibbon,
    /// Filled dot.
    Dot,
    /// Dashed line over a light ribbon (fit and confidence band).
    DashedRibbon,
    /// Error bar (vertical line with caps).
    ErrorBar,
}

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub label: String,
    pub colour: RGBColor,
    pub mark: Mark,
}

/// Legend, drawn in a column to the right of the plot.
#[derive(Debug, Clone, PartialEq)]
struct LegendLayout {
    rows: Vec<(Vec<String>, RGBColor, Mark)>,
    rect: Rect,
}

/// Inputs of [`Frame::layout`].
pub(crate) struct FrameSpec<'s> {
    pub title: &'s str,
    pub x_title: &'s str,
    pub y_title: &'s str,
    pub x: AxisKind,
    pub y: AxisKind,
    pub legend: Vec<LegendEntry>,
    /// Pixels to keep free right of the plot (besides the legend), e.g. for a
    /// colour bar.
    pub right_reserve: f64,
    /// Draw vertical grid lines at numeric x ticks.
    pub x_grid: bool,
    /// Draw horizontal grid lines at numeric y ticks.
    pub y_grid: bool,
    /// Draw the axis lines and tick marks (off for the heat map).
    pub axis_lines: bool,
}

/// A laid-out figure: the plot rectangle and everything around it.
pub(crate) struct Frame {
    pub plot: Rect,
    pub x: AxisKind,
    pub y: AxisKind,
    title_lines: Vec<String>,
    y_title: String,
    y_title_size: f64,
    x_title_lines: Vec<String>,
    x_labels: Vec<Vec<String>>,
    x_labels_rotated: bool,
    x_label_size: f64,
    y_labels: Vec<Vec<String>>,
    y_label_size: f64,
    legend: Option<LegendLayout>,
    x_grid: bool,
    y_grid: bool,
    axis_lines: bool,
    tick_len: f64,
}

impl Frame {
    /// Measures all text and computes the plot rectangle.
    pub fn layout(c: &Canvas, spec: FrameSpec) -> Result<Frame, PlotError> {
        let s = c.sizes;
        let pad = s.pad;
        let gap = 0.4 * s.tick;
        let tick_len = 0.35 * s.tick;

        // title
        let title_lines = if spec.title.trim().is_empty() {
            Vec::new()
        } else {
            wrap_bold(c, spec.title, s.title, c.width - 2.0 * pad)?
        };
        let mut top = pad;
        if !title_lines.is_empty() {
            top += Canvas::lines_height(title_lines.len(), s.title) + 0.8 * pad;
        }
        // leave room for the top y tick label that is centred on the top edge
        top += 0.5 * s.tick;

        // legend column
        let mut right = c.width - pad - spec.right_reserve;
        let mut legend = None;
        if !spec.legend.is_empty() {
            let max_label = 0.22 * c.width;
            let mut rows = Vec::new();
            let mut label_w: f64 = 0.0;
            for e in &spec.legend {
                let lines = c.wrap(&e.label, s.legend, max_label)?;
                label_w = label_w.max(c.lines_width(&lines, s.legend, false)?);
                rows.push((lines, e.colour, e.mark));
            }
            let swatch = 1.6 * s.legend;
            let inner = 0.5 * s.legend;
            let w = inner + swatch + 0.4 * s.legend + label_w + inner;
            let mut h = inner;
            for (lines, _, _) in &rows {
                h += row_height(lines.len(), s.legend);
            }
            h += inner;
            let l = right - w;
            legend = Some(LegendLayout { rows, rect: Rect::new(l, top, right, top + h) });
            right = l - pad;
        }

        // y axis labels
        let (y_labels, y_label_size) = match &spec.y {
            AxisKind::Linear(a) => (a.labels().into_iter().map(|l| vec![l]).collect::<Vec<_>>(), s.tick),
            AxisKind::Categories(cats) => {
                let mut v = Vec::new();
                for cat in cats {
                    v.push(c.wrap(cat, s.tick, 0.28 * c.width)?);
                }
                (v, s.tick)
            }
        };
        let mut y_lab_w: f64 = 0.0;
        for l in &y_labels {
            y_lab_w = y_lab_w.max(c.lines_width(l, y_label_size, false)?);
        }
        let y_title = spec.y_title.to_string();
        let has_y_title = !y_title.trim().is_empty();
        let left = pad + if has_y_title { (ASCENT + DESCENT) * s.axis + gap } else { 0.0 } + y_lab_w + gap + tick_len;

        // x axis labels
        let plot_w = (right - left).max(10.0);
        let x_labels;
        let mut x_labels_rotated = false;
        let mut x_label_size = s.tick;
        let x_lab_h = match &spec.x {
            AxisKind::Linear(a) => {
                x_labels = a.labels().into_iter().map(|l| vec![l]).collect();
                Canvas::lines_height(1, s.tick)
            }
            AxisKind::Categories(cats) => {
                let slot = plot_w / cats.len().max(1) as f64;
                let mut size = s.tick;
                let mut wrapped;
                // shrink the type until every word fits its slot, then rotate
                loop {
                    wrapped = Vec::new();
                    let mut fits = true;
                    for cat in cats {
                        let lines = c.wrap(cat, size, 0.92 * slot)?;
                        if c.lines_width(&lines, size, false)? > 0.92 * slot || lines.len() > 3 {
                            fits = false;
                        }
                        wrapped.push(lines);
                    }
                    if fits || size <= s.min {
                        if !fits {
                            x_labels_rotated = true;
                        }
                        break;
                    }
                    size = (size - 2.0).max(s.min);
                }
                if x_labels_rotated {
                    // blank categories leave their room to the labelled ones
                    let labelled: Vec<usize> =
                        cats.iter().enumerate().filter(|(_, c)| !c.is_empty()).map(|(i, _)| i).collect();
                    let spacing = labelled.windows(2).map(|w| w[1] - w[0]).min().unwrap_or(1).max(1) as f64;
                    size = s.tick.min(0.8 * slot * spacing / (ASCENT + DESCENT)).max(s.min * 0.8);
                    wrapped = cats.iter().map(|cat| vec![cat.clone()]).collect();
                    let mut h: f64 = 0.0;
                    for l in &wrapped {
                        h = h.max(c.lines_width(l, size, false)?);
                    }
                    x_labels = wrapped;
                    x_label_size = size;
                    h.min(0.35 * c.height)
                } else {
                    let n = wrapped.iter().map(|l| l.len()).max().unwrap_or(1);
                    x_labels = wrapped;
                    x_label_size = size;
                    Canvas::lines_height(n, size)
                }
            }
        };
        let x_title = spec.x_title.to_string();
        let x_title_lines = if x_title.trim().is_empty() { Vec::new() } else { c.wrap(&x_title, s.axis, plot_w)? };
        let x_title_h =
            if x_title_lines.is_empty() { 0.0 } else { Canvas::lines_height(x_title_lines.len(), s.axis) + gap };
        let bottom = c.height - pad - x_title_h - x_lab_h - gap - tick_len;

        // keep a numeric x axis' last tick label inside the figure
        let mut plot = Rect::new(left, top, right, bottom.max(top + 10.0));
        if let AxisKind::Linear(a) = &spec.x {
            if let (Some(&last), Some(label)) = (a.ticks.last(), x_labels.last().and_then(|l| l.first())) {
                let w = c.text_width(label, x_label_size, false)?;
                let px = plot.l + a.frac(last) * plot.width();
                let limit = c.width - 0.5 * pad;
                if legend.is_none() && px + w / 2.0 > limit {
                    plot.r -= px + w / 2.0 - limit;
                }
            }
        }

        // the y title shrinks to fit the plot height
        let mut y_title_size = s.axis;
        if has_y_title {
            while y_title_size > s.min && c.text_width(&y_title, y_title_size, false)? > plot.height() {
                y_title_size -= 1.0;
            }
        }

        Ok(Frame {
            plot,
            x: spec.x,
            y: spec.y,
            title_lines,
            y_title,
            y_title_size,
            x_title_lines,
            x_labels,
            x_labels_rotated,
            x_label_size,
            y_labels,
            y_label_size,
            legend,
            x_grid: spec.x_grid,
            y_grid: spec.y_grid,
            axis_lines: spec.axis_lines,
            tick_len: if spec.axis_lines { tick_len } else { 0.0 },
        })
    }

    /// Pixel x of a data x (a numeric value, or a category position).
    pub fn px(&self, v: f64) -> f64 {
        match &self.x {
            AxisKind::Linear(a) => self.plot.l + a.frac(v) * self.plot.width(),
            AxisKind::Categories(c) => {
                let n = c.len().max(1) as f64;
                self.plot.l + (v + 0.5) / n * self.plot.width()
            }
        }
    }

    /// Pixel y of a data y (a numeric value, or a category position counted
    /// from the top).
    pub fn py(&self, v: f64) -> f64 {
        match &self.y {
            AxisKind::Linear(a) => self.plot.b - a.frac(v) * self.plot.height(),
            AxisKind::Categories(c) => {
                let n = c.len().max(1) as f64;
                self.plot.t + (v + 0.5) / n * self.plot.height()
            }
        }
    }

    /// Width in pixels of one x category slot.
    pub fn x_slot(&self) -> f64 {
        self.plot.width() / self.x.n_categories().max(1) as f64
    }

    /// Height in pixels of one y category slot.
    pub fn y_slot(&self) -> f64 {
        self.plot.height() / self.y.n_categories().max(1) as f64
    }

    /// Draws the grid (under the data): call before the marks.
    pub fn draw_grid(&self, c: &Canvas) -> Result<(), PlotError> {
        let w = (c.sizes.line * 0.4).max(1.0);
        if self.y_grid {
            if let AxisKind::Linear(a) = &self.y {
                for &t in &a.ticks {
                    let y = self.py(t);
                    c.line(&[(self.plot.l, y), (self.plot.r, y)], GRID.to_rgba(), w)?;
                }
            }
        }
        if self.x_grid {
            if let AxisKind::Linear(a) = &self.x {
                for &t in &a.ticks {
                    let x = self.px(t);
                    c.line(&[(x, self.plot.t), (x, self.plot.b)], GRID.to_rgba(), w)?;
                }
            }
        }
        Ok(())
    }

    /// Draws axes, ticks, tick labels, axis titles, the title and the legend
    /// (over the data): call after the marks.
    pub fn draw_axes(&self, c: &Canvas) -> Result<(), PlotError> {
        let s = c.sizes;
        let gap = 0.4 * s.tick;
        let aw = (s.line * 0.5).max(1.0);
        let p = self.plot;
        if self.axis_lines {
            c.line(&[(p.l, p.t), (p.l, p.b), (p.r, p.b)], AXIS.to_rgba(), aw)?;
        }

        // x ticks
        let x_positions: Vec<f64> = match &self.x {
            AxisKind::Linear(a) => a.ticks.iter().map(|&t| self.px(t)).collect(),
            AxisKind::Categories(cats) => (0..cats.len()).map(|i| self.px(i as f64)).collect(),
        };
        for (x, lines) in x_positions.iter().zip(&self.x_labels) {
            if self.axis_lines {
                c.line(&[(*x, p.b), (*x, p.b + self.tick_len)], AXIS.to_rgba(), aw)?;
            }
            let ty = p.b + self.tick_len + gap;
            if self.x_labels_rotated {
                let first = lines.first().map(String::as_str).unwrap_or("");
                let size = self.x_label_size;
                let left_edge = x - (ASCENT + DESCENT) * size / 2.0 + (ASCENT - CAP) * size * 0.5;
                c.text_up(first, size, false, &TEXT, left_edge, ty, HAlign::Right)?;
            } else {
                c.text(lines, self.x_label_size, false, &TEXT, *x, ty, HAlign::Center, VAlign::Top)?;
            }
        }

        // y ticks
        let y_positions: Vec<f64> = match &self.y {
            AxisKind::Linear(a) => a.ticks.iter().map(|&t| self.py(t)).collect(),
            AxisKind::Categories(cats) => (0..cats.len()).map(|i| self.py(i as f64)).collect(),
        };
        for (y, lines) in y_positions.iter().zip(&self.y_labels) {
            if self.axis_lines {
                c.line(&[(p.l - self.tick_len, *y), (p.l, *y)], AXIS.to_rgba(), aw)?;
            }
            c.text(
                lines,
                self.y_label_size,
                false,
                &TEXT,
                p.l - self.tick_len - gap,
                *y,
                HAlign::Right,
                VAlign::Middle,
            )?;
        }

        // axis titles
        if !self.x_title_lines.is_empty() {
            let y = c.height - s.pad - Canvas::lines_height(self.x_title_lines.len(), s.axis);
            c.text(&self.x_title_lines, s.axis, false, &TEXT, (p.l + p.r) / 2.0, y, HAlign::Center, VAlign::Top)?;
        }
        if !self.y_title.trim().is_empty() {
            c.text_up(&self.y_title, self.y_title_size, false, &TEXT, s.pad, (p.t + p.b) / 2.0, HAlign::Center)?;
        }

        // title
        if !self.title_lines.is_empty() {
            c.text(&self.title_lines, s.title, true, &TEXT, c.width / 2.0, s.pad, HAlign::Center, VAlign::Top)?;
        }

        if let Some(lg) = &self.legend {
            draw_legend(c, lg)?;
        }
        Ok(())
    }
}

fn wrap_bold(c: &Canvas, text: &str, size: f64, max_w: f64) -> Result<Vec<String>, PlotError> {
    // bold glyphs are about 10 % wider than regular ones
    c.wrap(text, size * 1.1, max_w)
}

fn row_height(lines: usize, size: f64) -> f64 {
    (lines.max(1) as f64 - 1.0) * LINE * size + 1.5 * size
}

fn draw_legend(c: &Canvas, lg: &LegendLayout) -> Result<(), PlotError> {
    let s = c.sizes;
    let size = s.legend;
    c.fill_rect(lg.rect, WHITE.to_rgba())?;
    c.stroke_rect(lg.rect, LEGEND_BORDER.to_rgba(), (s.line * 0.4).max(1.0))?;
    let inner = 0.5 * size;
    let swatch = 1.6 * size;
    let mut y = lg.rect.t + inner;
    for (lines, colour, mark) in &lg.rows {
        let h = row_height(lines.len(), size);
        let cy = y + 0.75 * size;
        let x0 = lg.rect.l + inner;
        match mark {
            Mark::Square => {
                let half = 0.4 * size;
                let r = Rect::new(x0 + swatch / 2.0 - half, cy - half, x0 + swatch / 2.0 + half, cy + half);
                c.fill_rect(r, colour.mix(0.85))?;
                c.stroke_rect(r, AXIS.to_rgba(), 1.0)?;
            }
            Mark::LineRibbon => {
                let r = Rect::new(x0, cy - 0.3 * size, x0 + swatch, cy + 0.3 * size);
                c.fill_rect(r, colour.mix(0.22))?;
                c.line(&[(x0, cy), (x0 + swatch, cy)], colour.to_rgba(), s.line)?;
            }
            Mark::Dot => {
                c.dot(x0 + swatch / 2.0, cy, 0.3 * size, colour.to_rgba(), Some((WHITE.to_rgba(), 1.0)))?;
            }
            Mark::DashedRibbon => {
                let r = Rect::new(x0, cy - 0.3 * size, x0 + swatch, cy + 0.3 * size);
                c.fill_rect(r, colour.mix(0.18))?;
                c.dashed(&[(x0, cy), (x0 + swatch, cy)], colour.to_rgba(), s.line * 0.9, 0.45 * size, 0.25 * size)?;
            }
            Mark::ErrorBar => {
                let xm = x0 + swatch / 2.0;
                let (t, b) = (cy - 0.45 * size, cy + 0.45 * size);
                let w = (s.line * 0.6).max(2.0);
                c.line(&[(xm, t), (xm, b)], colour.to_rgba(), w)?;
                c.line(&[(xm - 0.3 * size, t), (xm + 0.3 * size, t)], colour.to_rgba(), w)?;
                c.line(&[(xm - 0.3 * size, b), (xm + 0.3 * size, b)], colour.to_rgba(), w)?;
            }
        }
        // the first line's capitals are centred on the swatch
        let text_top = cy - (ASCENT - CAP / 2.0) * size;
        c.text(lines, size, false, &TEXT, x0 + swatch + 0.4 * size, text_top, HAlign::Left, VAlign::Top)?;
        y += h;
    }
    Ok(())
}

/// Deterministic pseudo-random offset in `[-1, 1)` for point `index` of group
/// `group` (the SplitMix64 finaliser of Steele, Lea & Flood 2014): jitter that
/// is identical on every run and needs no random-number state.
pub(crate) fn jitter(group: usize, index: usize) -> f64 {
    let mut z = (group as u64)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(index as u64)
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// Sorts `(position, condition)` pairs by the condition's palette position;
/// rejects conditions missing from the palette and duplicates.
pub(crate) fn palette_order(style: &FigureStyle, labels: &[&str]) -> Result<Vec<usize>, PlotError> {
    let mut idx = Vec::with_capacity(labels.len());
    for (i, l) in labels.iter().enumerate() {
        let p = style.palette().index(l)?;
        if labels[..i].contains(l) {
            return Err(PlotError::InvalidArgument(format!("condition {l:?} appears twice")));
        }
        idx.push((p, i));
    }
    idx.sort();
    Ok(idx.into_iter().map(|(_, i)| i).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks_unit_range() {
        let (t, d) = nice_ticks(0.0, 1.0, 6, false);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(d, 1);
    }

    #[test]
    fn nice_ticks_quarter_steps() {
        let (t, d) = nice_ticks(-0.05, 1.3, 6, false);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2]);
        assert_eq!(d, 1);
        let (t, d) = nice_ticks(0.86, 1.01, 6, false);
        assert_eq!(t, vec![0.875, 0.9, 0.925, 0.95, 0.975, 1.0]);
        assert_eq!(d, 3);
    }

    #[test]
    fn nice_ticks_integer() {
        let (t, d) = nice_ticks(0.5, 11.5, 6, true);
        assert_eq!(t, vec![2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(d, 0);
        let (t, _) = nice_ticks(0.5, 3.5, 6, true);
        assert_eq!(t, vec![1.0, 2.0, 3.0]);
        // a rating scale from -3 to 3 gets every whole number
        let (t, d) = nice_ticks(-3.24, 3.24, 6, false);
        assert_eq!(t, vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!(d, 0);
    }

    #[test]
    fn number_format() {
        assert_eq!(fmt_num(-0.0001, 2), "0.00");
        assert_eq!(fmt_num(-1.5, 1), "\u{2212}1.5");
        assert_eq!(fmt_num(2.0, 0), "2");
    }

    #[test]
    fn jitter_is_deterministic_and_bounded() {
        let a: Vec<f64> = (0..1000).map(|i| jitter(3, i)).collect();
        let b: Vec<f64> = (0..1000).map(|i| jitter(3, i)).collect();
        assert_eq!(a, b);
        assert!(a.iter().all(|v| (-1.0..1.0).contains(v)));
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        assert!(mean.abs() < 0.1, "mean {mean}");
        assert!(a.iter().any(|&v| v < -0.8) && a.iter().any(|&v| v > 0.8));
    }

    #[test]
    fn words_split_for_wrapping() {
        assert_eq!(
            split_words("Avg_ActionConsistency per episode"),
            vec!["Avg_", "ActionConsistency", " per", " episode"]
        );
    }
}
