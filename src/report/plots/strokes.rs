//! Wide horizontal and vertical line segments drawn as the sweep lines of
//! plotters' polygon fill, without the general fill.
//!
//! plotters draws a path wider than one pixel as a polygon
//! (plotters-backend-0.3.7 `rasterizer::path::polygonize`) filled by a
//! sweep-line rasteriser (`rasterizer::polygon::fill_polygon`) that, for
//! every sweep line, rebuilds and sorts its list of active edges. For a
//! segment from (x₁, y) to (x₂, y) of width w the polygon is the rectangle
//! [min x, max x] × [⌊y − w/2⌉, ⌊y + w/2⌉] (each offset rounded half away
//! from zero, as `f64::round`), and for a vertical one the transpose. The
//! fill of such a rectangle [S₀, S₁] × [C₀, C₁], sweeping along the longer
//! side S (along y when both are equal), draws on every sweep line s with
//! S₀ ≤ s < S₁ — and on s = S₁ too when C₁ − C₀ ≤ 1 — a one-pixel line
//! across from C₀ to C₁ (both included); its anti-aliasing pixels have zero
//! coverage at integer vertices and leave the bitmap as it is. [`AxisStroke`]
//! makes exactly those one-pixel line calls on the backend, in the same
//! order, so the pixels are plotters' own (a test compares the two on
//! segments of every direction, length and width).

use plotters::element::{Drawable, PointCollection};
use plotters::style::ShapeStyle;
use plotters_backend::{BackendColor, BackendCoord, DrawingBackend, DrawingErrorKind};

/// The one-pixel lines that fill a wide horizontal or vertical segment.
pub(crate) struct AxisStroke {
    lines: Vec<(BackendCoord, BackendCoord)>,
    colour: BackendColor,
}

impl AxisStroke {
    /// The sweep lines of the path `pts` drawn with `style`, when it is one
    /// horizontal or vertical segment between two distinct points, wider
    /// than one pixel and not transparent; `None` otherwise (plotters'
    /// general path then draws it).
    pub fn new(pts: &[BackendCoord], style: &ShapeStyle) -> Option<AxisStroke> {
        let &[a, b] = pts else { return None };
        let width = style.stroke_width;
        let colour = plotters::style::Color::to_backend_color(&style.color);
        if width < 2 || a == b || (a.0 != b.0 && a.1 != b.1) || colour.alpha == 0.0 {
            return None;
        }
        // the offsets of polygonize: the centre ± w/2 along the normal, rounded
        let offset = |c: i32, n: f64| (f64::from(c) + n * f64::from(width) / 2.0).round() as i32;
        let horizontal = a.1 == b.1;
        let ((x0, x1), (y0, y1)) = if horizontal {
            ((a.0.min(b.0), a.0.max(b.0)), (offset(a.1, -1.0), offset(a.1, 1.0)))
        } else {
            ((offset(a.0, -1.0), offset(a.0, 1.0)), (a.1.min(b.1), a.1.max(b.1)))
        };
        if x0 == x1 || y0 == y1 {
            return None;
        }
        let mut lines = Vec::new();
        if x1 - x0 > y1 - y0 {
            for x in x0..=x1 {
                if x < x1 || y1 - y0 <= 1 {
                    lines.push(((x, y0), (x, y1)));
                }
            }
        } else {
            for y in y0..=y1 {
                if y < y1 || x1 - x0 <= 1 {
                    lines.push(((x0, y), (x1, y)));
                }
            }
        }
        Some(AxisStroke { lines, colour })
    }
}

impl<'a> PointCollection<'a, BackendCoord> for &'a AxisStroke {
    type Point = &'a BackendCoord;
    type IntoIter = std::iter::Empty<&'a BackendCoord>;

    /// None: the lines are in the backend's pixels already (the canvas
    /// draws on the whole bitmap, whose coordinates are the backend's).
    fn point_iter(self) -> Self::IntoIter {
        std::iter::empty()
    }
}

impl<DB: DrawingBackend> Drawable<DB> for AxisStroke {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        _: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        for &(from, to) in &self.lines {
            backend.draw_line(from, to, &self.colour)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    use super::*;

    /// The bitmap of one segment drawn by plotters' path and by the sweep lines.
    fn both(a: BackendCoord, b: BackendCoord, width: u32, colour: RGBAColor) -> (Vec<u8>, Vec<u8>) {
        let (w, h) = (60u32, 50u32);
        let style = ShapeStyle { color: colour, filled: false, stroke_width: width };
        let mut plotted = vec![0xFF; 3 * (w * h) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut plotted, (w, h)).into_drawing_area();
            area.draw(&PathElement::new(vec![a, b], style)).unwrap();
        }
        let mut swept = vec![0xFF; 3 * (w * h) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut swept, (w, h)).into_drawing_area();
            let stroke = AxisStroke::new(&[a, b], &style).expect("an axis-aligned wide segment");
            area.draw(&stroke).unwrap();
        }
        (plotted, swept)
    }

    #[test]
    fn sweep_lines_give_plotters_pixels() {
        let colours = [RGBColor(0x33, 0x33, 0x33).to_rgba(), RGBColor(200, 30, 90).mix(0.55)];
        let mut cases = 0;
        for width in 2..=7u32 {
            for len in 1..=14i32 {
                for (x, y) in [(20, 20), (3, 2), (1, 1), (55, 45), (0, 25)] {
                    for (dx, dy) in [(len, 0), (-len, 0), (0, len), (0, -len)] {
                        for colour in colours {
                            let (p, s) = both((x, y), (x + dx, y + dy), width, colour);
                            assert!(p == s, "({x}, {y}) + ({dx}, {dy}), width {width}");
                            cases += 1;
                        }
                    }
                }
            }
        }
        assert!(cases > 3000);
    }

    #[test]
    fn other_paths_are_left_to_plotters() {
        let style = ShapeStyle { color: BLACK.to_rgba(), filled: false, stroke_width: 3 };
        assert!(AxisStroke::new(&[(0, 0), (5, 5)], &style).is_none(), "sloped");
        assert!(AxisStroke::new(&[(0, 0), (5, 0), (5, 5)], &style).is_none(), "a corner");
        assert!(AxisStroke::new(&[(2, 2), (2, 2)], &style).is_none(), "a point");
        let thin = ShapeStyle { stroke_width: 1, ..style };
        assert!(AxisStroke::new(&[(0, 0), (5, 0)], &thin).is_none(), "one pixel wide");
        let clear = ShapeStyle { color: BLACK.mix(0.0), ..style };
        assert!(AxisStroke::new(&[(0, 0), (5, 0)], &clear).is_none(), "transparent");
    }
}
