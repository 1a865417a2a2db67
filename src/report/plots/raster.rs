//! Lines wider than one pixel, rasterised as plotters 0.3 rasterises them,
//! pixel for pixel, without its per-scan-line allocations.
//!
//! plotters draws a stroke of width `w > 1` as a polygon: a path is
//! outlined by `plotters_backend::rasterizer::polygonize` (the offset
//! polygon at ±w/2 with mitred joins), a single segment by the four corners
//! at ±w/2 normal to it, and the polygon is filled by a sweep over the
//! longer side of its bounding box. At every sweep position the edges that
//! cross it are sorted by their crossing and filled pairwise: the pixels
//! strictly between two crossings are painted, the two end pixels blended
//! with the crossings' fractional parts. plotters rebuilds and re-sorts its
//! list of active edges in a fresh vector at every position, which made
//! those fills about half of the instructions of a report of many box
//! plots. [`fill_polygon`] is the same sweep with the same arithmetic
//! (edge crossings in `f64` from the same integer vertices, the same stable
//! ordering, the same backend calls for the same pixels), keeping its edge
//! lists across positions; `tests` compare its pixels with plotters' own on
//! random paths, segments and colours.

use plotters_backend::{BackendColor, BackendCoord};

/// One polygon edge as plotters' sweep tracks it: `step` steps along the
/// sweep axis from the edge's start, and the crossing on the other axis is
/// `cross_from + (cross_to − cross_from) · step / steps`, kept in
/// `pos` (computed once per step, as plotters computes it at every use).
#[derive(Debug, Clone, Copy)]
struct Edge {
    step: u32,
    steps: u32,
    cross_from: i32,
    cross_to: i32,
    pos: f64,
}

impl Edge {
    /// The edge from `from` to `to` swept along x; `None` when it is
    /// parallel to the sweep position (vertical).
    fn horizontal_sweep(mut from: BackendCoord, mut to: BackendCoord) -> Option<Edge> {
        if from.0 == to.0 {
            return None;
        }
        if from.0 > to.0 {
            std::mem::swap(&mut from, &mut to);
        }
        let mut edge = Edge { step: 0, steps: (to.0 - from.0) as u32, cross_from: from.1, cross_to: to.1, pos: 0.0 };
        edge.pos = edge.crossing();
        Some(edge)
    }

    fn vertical_sweep(from: BackendCoord, to: BackendCoord) -> Option<Edge> {
        Edge::horizontal_sweep((from.1, from.0), (to.1, to.0))
    }

    /// Sweep positions left before the edge ends.
    fn steps_left(&self) -> i32 {
        (self.steps - self.step) as i32
    }

    /// Moves the edge to the next sweep position.
    fn advance(&mut self) {
        self.step += 1;
        self.pos = self.crossing();
    }

    /// Where the edge crosses the current sweep position.
    fn crossing(&self) -> f64 {
        f64::from(self.cross_from)
            + (i64::from(self.cross_to - self.cross_from) * i64::from(self.step)) as f64 / f64::from(self.steps)
    }

    fn cross_at(&self) -> f64 {
        self.pos
    }
}

/// Stable insertion sort by crossing: the order `Vec::sort` gives plotters'
/// edges (a stable sort's result is fixed by its comparison), cheaper for the
/// few edges a stroke has.
fn sort_by_crossing(edges: &mut [Edge]) {
    for i in 1..edges.len() {
        let mut j = i;
        while j > 0 && edges[j - 1].cross_at() > edges[j].cross_at() {
            edges.swap(j - 1, j);
            j -= 1;
        }
    }
}

/// An RGB pixel buffer (3 bytes a pixel, rows top to bottom) written as
/// plotters' `BitMapBackend` writes it: the same clipping, the same
/// rounding of the blend (`⌊256·α⌋` as the weight; the backend's eight-pixel
/// blend rounds down where its one-pixel blend rounds towards the old
/// value, and both are kept).
pub(crate) struct Pixels<'a> {
    buf: &'a mut [u8],
    w: i32,
    h: i32,
}

impl<'a> Pixels<'a> {
    /// The buffer of a `w × h` image; `None` if its length is not `3·w·h`.
    pub fn new(buf: &'a mut [u8], (w, h): (u32, u32)) -> Option<Self> {
        (buf.len() == 3 * w as usize * h as usize).then_some(Self { buf, w: w as i32, h: h as i32 })
    }

    /// `p` moved into `[0, w] × [0, h]`, as a plotters drawing area
    /// truncates the points of an element before its backend draws it.
    fn truncate(&self, p: BackendCoord) -> BackendCoord {
        (p.0.min(self.w).max(0), p.1.min(self.h).max(0))
    }

    fn at(&self, x: i32, y: i32) -> usize {
        3 * (y as usize * self.w as usize + x as usize)
    }

    /// One pixel in `color`: set when nearly opaque, else blended with
    /// weight `⌊256·α⌋` (`BitMapBackend::draw_pixel`).
    #[inline]
    pub fn draw_pixel(&mut self, (x, y): BackendCoord, color: BackendColor) {
        if x < 0 || y < 0 || x >= self.w || y >= self.h {
            return;
        }
        let i = self.at(x, y);
        let (r, g, b) = color.rgb;
        let px = &mut self.buf[i..i + 3];
        if color.alpha >= 1.0 - 1.0 / 256.0 {
            px.copy_from_slice(&[r, g, b]);
        } else if color.alpha > 0.0 {
            let a = floor(color.alpha * 256.0) as u64;
            blend(&mut px[0], r, a);
            blend(&mut px[1], g, a);
            blend(&mut px[2], b, a);
        }
    }

    /// A one-pixel line whose ends share x or y, as
    /// `BitMapBackend::draw_line` draws it.
    fn axis_line(&mut self, from: BackendCoord, to: BackendCoord, color: BackendColor) {
        let (r, g, b) = color.rgb;
        if color.alpha >= 1.0 {
            if from.1 == to.1 {
                self.fill_rect(from, (to.0 + 1, to.1 + 1), (r, g, b));
            } else {
                self.fill_column(from.0, (from.1, to.1), (r, g, b));
            }
        } else {
            self.blend_rect(from, (to.0 + 1, to.1 + 1), (r, g, b), color.alpha);
        }
    }

    /// The corners normalised and clipped to the image, as the backend's
    /// rectangle fills take them: `[x0, x1) × [y0, y1)`, or `None` if empty.
    fn clip(&self, a: BackendCoord, b: BackendCoord) -> Option<(i32, i32, i32, i32)> {
        let (x0, y0) = (a.0.min(b.0).max(0), a.1.min(b.1).max(0));
        let (x1, y1) = (a.0.max(b.0).min(self.w), a.1.max(b.1).min(self.h));
        (x0 < x1 && y0 < y1).then_some((x0, y0, x1, y1))
    }

    /// `RGBPixel::fill_rect_fast`.
    fn fill_rect(&mut self, a: BackendCoord, b: BackendCoord, rgb: (u8, u8, u8)) {
        let Some((x0, y0, x1, y1)) = self.clip(a, b) else {
            return;
        };
        for y in y0..y1 {
            let (s, e) = (self.at(x0, y), self.at(x1, y));
            for px in self.buf[s..e].chunks_exact_mut(3) {
                px.copy_from_slice(&[rgb.0, rgb.1, rgb.2]);
            }
        }
    }

    /// `PixelFormat::fill_vertical_line_fast`: the column from y0 to y1
    /// inclusive (either order), clipped.
    fn fill_column(&mut self, x: i32, (mut y0, mut y1): (i32, i32), rgb: (u8, u8, u8)) {
        if x < 0 || x >= self.w {
            return;
        }
        if y0 > y1 {
            std::mem::swap(&mut y0, &mut y1);
        }
        for y in y0.max(0)..=y1.min(self.h - 1) {
            let i = self.at(x, y);
            self.buf[i..i + 3].copy_from_slice(&[rgb.0, rgb.1, rgb.2]);
        }
    }

    /// `RGBPixel::blend_rect_fast`: per row, the first `8·⌊(n − 1)/8⌋`
    /// pixels take `⌊(old·(256 − a) + new·a)/256⌋`, the rest the one-pixel
    /// blend.
    fn blend_rect(&mut self, a: BackendCoord, b: BackendCoord, rgb: (u8, u8, u8), alpha: f64) {
        let alpha = alpha.clamp(0.0, 1.0);
        if alpha == 0.0 {
            return;
        }
        let Some((x0, y0, x1, y1)) = self.clip(a, b) else {
            return;
        };
        let a = floor(256.0 * alpha) as u64;
        let count = (x1 - x0) as usize;
        let wide = (count - 1) / 8 * 8;
        let new = [rgb.0, rgb.1, rgb.2];
        for y in y0..y1 {
            let s = self.at(x0, y);
            for (k, px) in self.buf[s..s + 3 * count].chunks_exact_mut(3).enumerate() {
                for (old, &n) in px.iter_mut().zip(&new) {
                    if k < wide {
                        *old = ((u64::from(*old) * (256 - a) + u64::from(n) * a) >> 8) as u8;
                    } else {
                        blend(old, n, a);
                    }
                }
            }
        }
    }
}

/// The backend's one-pixel blend of `new` into `prev` with weight `a / 256`.
#[inline]
fn blend(prev: &mut u8, new: u8, a: u64) {
    if new > *prev {
        *prev += (u64::from(new - *prev) * a / 256) as u8
    } else {
        *prev -= (u64::from(*prev - new) * a / 256) as u8
    }
}

/// The polygon `vertices` filled in `color` as plotters' `Polygon` element
/// is drawn on a drawing area over the whole bitmap: the vertices truncated
/// to the area, then [`fill_polygon`].
pub(crate) fn polygon(px: &mut Pixels<'_>, vertices: &[BackendCoord], color: BackendColor) {
    let vertices: Vec<BackendCoord> = vertices.iter().map(|&p| px.truncate(p)).collect();
    fill_polygon(px, &vertices, color)
}

/// Fills the polygon `vertices` in `color` exactly as
/// `plotters_backend::rasterizer::fill_polygon` fills it on a
/// `BitMapBackend`.
fn fill_polygon(px: &mut Pixels<'_>, vertices: &[BackendCoord], color: BackendColor) {
    let Some(&(x0, y0)) = vertices.first() else {
        return;
    };
    let (mut x_span, mut y_span) = ((x0, x0), (y0, y0));
    for &(x, y) in vertices {
        x_span = (x_span.0.min(x), x_span.1.max(x));
        y_span = (y_span.0.min(y), y_span.1.max(y));
    }
    // all points on one vertical or horizontal line
    if x_span.0 == x_span.1 || y_span.0 == y_span.1 {
        return px.axis_line((x_span.0, y_span.0), (x_span.1, y_span.1), color);
    }
    let horizontal_sweep = x_span.1 - x_span.0 > y_span.1 - y_span.0;
    if is_rectangle(vertices, x_span, y_span) {
        return fill_rectangle(px, x_span, y_span, horizontal_sweep, color);
    }
    let n = vertices.len();
    let mut edges: Vec<(BackendCoord, BackendCoord)> = (0..n).map(|i| (vertices[i], vertices[(i + 1) % n])).collect();
    edges.sort_by_key(|((x1, y1), (x2, y2))| if horizontal_sweep { *x1.min(x2) } else { *y1.min(y2) });
    for edge in edges.iter_mut() {
        let swap = if horizontal_sweep { (edge.0).0 > (edge.1).0 } else { (edge.0).1 > (edge.1).1 };
        if swap {
            std::mem::swap(&mut edge.0, &mut edge.1);
        }
    }
    let (low, high) = if horizontal_sweep { x_span } else { y_span };
    let mut idx = 0;
    let mut active: Vec<Edge> = Vec::with_capacity(8);
    for sweep_line in low..=high {
        active.retain_mut(|e| {
            let alive = e.steps_left() > 0;
            if alive {
                e.advance();
            }
            alive
        });
        while idx < edges.len() {
            let (start, end) = edges[idx];
            let line = if horizontal_sweep { start.0 } else { start.1 };
            if line > sweep_line {
                break;
            }
            let edge =
                if horizontal_sweep { Edge::horizontal_sweep(start, end) } else { Edge::vertical_sweep(start, end) };
            if let Some(edge) = edge {
                active.push(edge);
            }
            idx += 1;
        }
        sort_by_crossing(&mut active);
        let mut first: Option<Edge> = None;
        let mut second: Option<Edge> = None;
        for edge in &active {
            if first.is_none() {
                first = Some(*edge);
            } else if second.is_none() {
                second = Some(*edge);
            }
            let (Some(a), Some(b)) = (first, second) else {
                continue;
            };
            if a.steps_left() == 0 && b.steps_left() != 0 {
                first = Some(b);
                second = None;
                continue;
            }
            if a.steps_left() != 0 && b.steps_left() == 0 {
                second = None;
                continue;
            }
            let from = a.cross_at();
            let to = b.cross_at();
            if a.steps_left() == 0 && b.steps_left() == 0 && to - from > 1.0 {
                first = None;
                second = None;
                continue;
            }
            if horizontal_sweep {
                px.axis_line((sweep_line, ceil(from) as i32), (sweep_line, floor(to) as i32), color);
                px.draw_pixel((sweep_line, floor(from) as i32), color.mix(ceil(from) - from));
                px.draw_pixel((sweep_line, ceil(to) as i32), color.mix(to - floor(to)));
            } else {
                px.axis_line((ceil(from) as i32, sweep_line), (floor(to) as i32, sweep_line), color);
                px.draw_pixel((floor(from) as i32, sweep_line), color.mix(ceil(from) - from));
                px.draw_pixel((ceil(to) as i32, sweep_line), color.mix(floor(to) - to));
            }
            first = None;
            second = None;
        }
    }
}

/// `x.floor()` for pixel coordinates and blend weights (|x| < 2³¹), without
/// the library call `f64::floor` compiles to on baseline x86-64. It may give
/// 0 where `floor` gives −0, which no caller tells apart (a weight of ±0 paints
/// nothing, and both convert to the pixel 0).
#[inline]
fn floor(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// `x.ceil()` as [`floor`] gives `x.floor()`.
#[inline]
fn ceil(x: f64) -> f64 {
    let t = x as i64 as f64;
    if t < x {
        t + 1.0
    } else {
        t
    }
}

/// Whether `vertices` are the four corners of the rectangle `x_span × y_span`
/// (both spans wider than 0) in order around it, every edge axis-aligned.
fn is_rectangle(vertices: &[BackendCoord], x_span: (i32, i32), y_span: (i32, i32)) -> bool {
    let corner = |&(x, y): &BackendCoord| (x == x_span.0 || x == x_span.1) && (y == y_span.0 || y == y_span.1);
    vertices.len() == 4
        && vertices.iter().all(corner)
        && (0..4).all(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % 4]);
            (a.0 == b.0) != (a.1 == b.1)
        })
}

/// The sweep of [`fill_polygon`] over an axis-aligned rectangle, done at
/// once. Its two edges along the sweep cross every position at the whole
/// pixels `lo` and `hi` of the other axis, so every position from the
/// first up to the one before the last paints the pixels `lo ..= hi` (the
/// end pixels' weights are 0), and the last position paints them too only
/// when `hi − lo ≤ 1`. Swept along x these are one-pixel columns, each
/// blended with the backend's one-pixel blend; swept along y, rows, which
/// the backend blends as one rectangle row by row.
fn fill_rectangle(
    px: &mut Pixels<'_>,
    (xa, xb): (i32, i32),
    (ya, yb): (i32, i32),
    horizontal_sweep: bool,
    color: BackendColor,
) {
    let (r, g, b) = color.rgb;
    if horizontal_sweep {
        let last = if yb - ya > 1 { xb - 1 } else { xb };
        if color.alpha >= 1.0 {
            px.fill_rect((xa, ya), (last + 1, yb + 1), (r, g, b));
        } else {
            for x in xa..=last {
                px.blend_rect((x, ya), (x + 1, yb + 1), (r, g, b), color.alpha);
            }
        }
    } else {
        let last = if xb - xa > 1 { yb - 1 } else { yb };
        if color.alpha >= 1.0 {
            px.fill_rect((xa, ya), (xb + 1, last + 1), (r, g, b));
        } else {
            px.blend_rect((xa, ya), (xb + 1, last + 1), (r, g, b), color.alpha);
        }
    }
}

/// A path of stroke width `width > 1` as plotters' `PathElement` is drawn on
/// a drawing area over the whole bitmap: the points truncated to the area,
/// then (the backend's `draw_path`) the filled outline `polygonize` gives.
pub(crate) fn wide_path(px: &mut Pixels<'_>, points: &[BackendCoord], color: BackendColor, width: u32) {
    if color.alpha == 0.0 {
        return;
    }
    let points: Vec<BackendCoord> = points.iter().map(|&p| px.truncate(p)).collect();
    let outline = plotters_backend::rasterizer::polygonize(&points, width);
    fill_polygon(px, &outline, color)
}

/// One segment of stroke width `width > 1` as plotters' line rasteriser
/// draws it (a rectangle outline's sides): the quadrilateral of the end
/// points moved ±width/2 along the normal, truncated to whole pixels.
fn wide_segment(px: &mut Pixels<'_>, from: BackendCoord, to: BackendCoord, color: BackendColor, width: u32) {
    let v = (i64::from(to.0 - from.0), i64::from(to.1 - from.1));
    let l = ((v.0 * v.0 + v.1 * v.1) as f64).sqrt();
    if l < 1e-5 {
        return;
    }
    let v = (v.0 as f64 / l, v.1 as f64 / l);
    let r = f64::from(width) / 2.0;
    let mut trans = [(v.1 * r, -v.0 * r), (-v.1 * r, v.0 * r)];
    let mut vertices = [(0, 0); 4];
    let mut k = 0;
    for point in [from, to] {
        for t in trans {
            vertices[k] = ((f64::from(point.0) + t.0) as i32, (f64::from(point.1) + t.1) as i32);
            k += 1;
        }
        trans.swap(0, 1);
    }
    fill_polygon(px, &vertices, color)
}

/// A rectangle outline of stroke width `width` as plotters' `Rectangle`
/// element is drawn on a drawing area over the whole bitmap: the corners
/// truncated to the area, then (`rasterizer::draw_rect` on a
/// `BitMapBackend`) its four sides, each an axis-aligned line.
pub(crate) fn stroke_rect(
    px: &mut Pixels<'_>,
    upper_left: BackendCoord,
    bottom_right: BackendCoord,
    color: BackendColor,
    width: u32,
) {
    if color.alpha == 0.0 {
        return;
    }
    let (upper_left, bottom_right) = (px.truncate(upper_left), px.truncate(bottom_right));
    let (ul, br) = (
        (upper_left.0.min(bottom_right.0), upper_left.1.min(bottom_right.1)),
        (upper_left.0.max(bottom_right.0), upper_left.1.max(bottom_right.1)),
    );
    let sides = [
        ((ul.0, ul.1), (ul.0, br.1)),
        ((ul.0, ul.1), (br.0, ul.1)),
        ((br.0, br.1), (ul.0, br.1)),
        ((br.0, br.1), (br.0, ul.1)),
    ];
    for (from, to) in sides {
        match width {
            0 => {}
            1 => px.axis_line(from, to, color),
            _ => wide_segment(px, from, to, color, width),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    const W: u32 = 120;
    const H: u32 = 90;

    /// A deterministic stream of small integers (SplitMix64).
    struct Stream(u64);
    impl Stream {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn below(&mut self, n: u64) -> i32 {
            (self.next() % n) as i32
        }
    }

    fn colour(s: &mut Stream) -> RGBAColor {
        let alpha = [1.0, 0.45, 0.35, 0.85, 0.2][s.below(5) as usize];
        RGBAColor(s.below(256) as u8, s.below(256) as u8, s.below(256) as u8, alpha)
    }

    /// A background that is not uniform, so blending differences show.
    fn background() -> Vec<u8> {
        (0..3 * W * H).map(|i| (i * 37 % 251) as u8).collect()
    }

    fn with_plotters(draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>)) -> Vec<u8> {
        let mut pixels = background();
        {
            let area = BitMapBackend::with_buffer(&mut pixels, (W, H)).into_drawing_area();
            draw(&area);
        }
        pixels
    }

    fn with_raster(draw: impl FnOnce(&mut Pixels<'_>)) -> Vec<u8> {
        let mut pixels = background();
        draw(&mut Pixels::new(&mut pixels, (W, H)).unwrap());
        pixels
    }

    /// A point inside or a little outside the bitmap; `axis` keeps x or y of
    /// the previous point, for axis-aligned strokes.
    fn point(s: &mut Stream, prev: Option<BackendCoord>, axis: i32) -> BackendCoord {
        let p = (s.below(W as u64 + 20) - 10, s.below(H as u64 + 20) - 10);
        match (prev, axis) {
            (Some(q), 0) => (q.0, p.1),
            (Some(q), 1) => (p.0, q.1),
            _ => p,
        }
    }

    #[test]
    fn paths_match_plotters_pixel_for_pixel() {
        let mut s = Stream(7);
        for case in 0..3000 {
            let n = 2 + s.below(4) as usize;
            let axis = s.below(3);
            let mut pts: Vec<BackendCoord> = Vec::with_capacity(n);
            for _ in 0..n {
                let prev = pts.last().copied();
                pts.push(point(&mut s, prev, axis));
            }
            if s.below(10) == 0 {
                let p = pts[0];
                pts.insert(1, p);
            }
            let width = 2 + s.below(8) as u32;
            let c = colour(&mut s);
            let style = ShapeStyle { color: c, filled: false, stroke_width: width };
            let want = with_plotters(|a| a.draw(&PathElement::new(pts.clone(), style)).unwrap());
            let got = with_raster(|p| wide_path(p, &pts, c.to_backend_color(), width));
            assert!(want == got, "case {case}: path {pts:?}, width {width}, colour {c:?}");
        }
    }

    #[test]
    fn single_pixels_match_plotters() {
        let mut s = Stream(17);
        for case in 0..3000 {
            let p = point(&mut s, None, 2);
            let alpha = [1.0, 1.0 - 0.5 / 256.0, 0.999, 0.5, 0.0, -0.2, 0.01, 0.73][s.below(8) as usize];
            let c = RGBAColor(s.below(256) as u8, s.below(256) as u8, s.below(256) as u8, alpha);
            let want = with_plotters(|a| a.draw_pixel(p, &c).unwrap());
            let got = with_raster(|px| px.draw_pixel(p, c.to_backend_color()));
            assert!(want == got, "case {case}: pixel {p:?}, colour {c:?}");
        }
    }

    #[test]
    fn rectangle_outlines_match_plotters_pixel_for_pixel() {
        let mut s = Stream(11);
        for case in 0..1500 {
            let (a, b) = (point(&mut s, None, 2), point(&mut s, None, 2));
            let width = 1 + s.below(8) as u32;
            let c = colour(&mut s);
            let style = ShapeStyle { color: c, filled: false, stroke_width: width };
            let want = with_plotters(|area| area.draw(&Rectangle::new([a, b], style)).unwrap());
            let got = with_raster(|p| stroke_rect(p, a, b, c.to_backend_color(), width));
            assert!(want == got, "case {case}: rectangle {a:?}–{b:?}, width {width}, colour {c:?}");
        }
    }

    #[test]
    fn polygons_match_plotters_pixel_for_pixel() {
        let mut s = Stream(13);
        for case in 0..1500 {
            let n = 3 + s.below(5) as usize;
            let mut pts: Vec<BackendCoord> = (0..n).map(|_| point(&mut s, None, 2)).collect();
            if case % 3 == 0 {
                // an axis-aligned rectangle, thin or wide, from any corner, either way round
                let (a, b) = (pts[0], pts[1]);
                let b = if case % 6 == 0 { (a.0 + 1 + s.below(3), b.1) } else { b };
                let mut corners = vec![a, (b.0, a.1), b, (a.0, b.1)];
                corners.rotate_left(s.below(4) as usize);
                if s.below(2) == 0 {
                    corners.reverse();
                }
                pts = corners;
            }
            let c = colour(&mut s);
            let want = with_plotters(|a| a.draw(&Polygon::new(pts.clone(), c.filled())).unwrap());
            let got = with_raster(|p| polygon(p, &pts, c.to_backend_color()));
            assert!(want == got, "case {case}: polygon {pts:?}, colour {c:?}");
        }
    }
}
