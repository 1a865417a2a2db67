//! Correlation heat map: a square matrix of correlation coefficients, each
//! cell coloured on a diverging scale from −1 (blue) through 0 (near white)
//! to +1 (red), with the coefficient and its significance stars written in
//! the cell and a colour bar at the right. Above [`ANNOTATE_MAX`] variables
//! the cells carry colour only, and above [`LABEL_MAX`] only every k-th
//! variable is labelled, so the figure stays readable.
//!
//! Stands for handover fig. 11 (correlation matrix of the key metrics). The
//! colour scale is ColorBrewer's RdBu (Brewer, colorbrewer2.org), which is
//! readable with the common colour-vision deficiencies.

use std::path::Path;

use plotters::style::{Color, RGBColor, WHITE};
use serde::{Deserialize, Serialize};

use super::canvas::{fmt_num, AxisKind, Canvas, Frame, FrameSpec, HAlign, Rect, VAlign, AXIS, TEXT};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::style::FigureStyle;

/// Input of [`correlation_heatmap`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorrelationHeatmap {
    /// Figure title.
    pub title: String,
    /// Variable names, one per row and column (row 0 at the top, column 0 at
    /// the left).
    pub variables: Vec<String>,
    /// Correlation matrix, `r[row][column]`, square, values in [−1, 1].
    pub r: Vec<Vec<f64>>,
    /// Optional p values of the same shape; when given, stars are appended to
    /// each off-diagonal coefficient (see [`crate::stats::apa::stars`]).
    pub p: Option<Vec<Vec<f64>>>,
    /// Label of the colour bar, e.g. `"Pearson r"`.
    pub scale_label: String,
}

/// The most variables whose cells are annotated with r and stars.
pub const ANNOTATE_MAX: usize = 15;

/// The most variables labelled on each axis; above it every k-th variable
/// is, with k = ⌈n / LABEL_MAX⌉ (the first always).
pub const LABEL_MAX: usize = 40;

/// The step k of the labelled variables among `n` ([`LABEL_MAX`]).
pub fn label_step(n: usize) -> usize {
    n.div_ceil(LABEL_MAX).max(1)
}

/// ColorBrewer RdBu with 11 classes, from −1 (dark blue) to +1 (dark red).
const RDBU: [RGBColor; 11] = [
    RGBColor(0x05, 0x30, 0x61),
    RGBColor(0x21, 0x66, 0xAC),
    RGBColor(0x43, 0x93, 0xC3),
    RGBColor(0x92, 0xC5, 0xDE),
    RGBColor(0xD1, 0xE5, 0xF0),
    RGBColor(0xF7, 0xF7, 0xF7),
    RGBColor(0xFD, 0xDB, 0xC7),
    RGBColor(0xF4, 0xA5, 0x82),
    RGBColor(0xD6, 0x60, 0x4D),
    RGBColor(0xB2, 0x18, 0x2B),
    RGBColor(0x67, 0x00, 0x1F),
];

/// Colour of a correlation `r` (clamped to [−1, 1]), linearly interpolated
/// between the RdBu stops.
pub(crate) fn diverging(r: f64) -> RGBColor {
    let t = ((r.clamp(-1.0, 1.0) + 1.0) / 2.0) * (RDBU.len() - 1) as f64;
    let i = (t.floor() as usize).min(RDBU.len() - 2);
    let f = t - i as f64;
    let (a, b) = (RDBU[i], RDBU[i + 1]);
    let mix = |x: u8, y: u8| (x as f64 + f * (y as f64 - x as f64)).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Relative luminance of an sRGB colour (ITU-R BT.709 weights on the
/// gamma-encoded channels, enough to choose black or white text).
fn luminance(c: RGBColor) -> f64 {
    (0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64) / 255.0
}

/// Writes the correlation heat map: rows and columns labelled with the
/// variable names, each cell coloured by r and labelled with r (two
/// decimals) and its stars, a colour bar from −1 to 1 at the right.
///
/// Stands for handover fig. 11. From a run: the pairwise correlation matrix
/// of the participant-level metrics (and its p values).
pub fn correlation_heatmap(path: &Path, style: &FigureStyle, fig: &CorrelationHeatmap) -> Result<(), PlotError> {
    let n = fig.variables.len();
    check_non_empty(n, || "variables".into())?;
    check_len(n, fig.r.len(), || "rows of r".into())?;
    for (i, row) in fig.r.iter().enumerate() {
        check_len(n, row.len(), || format!("row {i} of r"))?;
        check_finite(row, || format!("row {i} of r"))?;
        if let Some(j) = row.iter().position(|v| v.abs() > 1.0 + 1e-9) {
            return Err(PlotError::InvalidArgument(format!("r[{i}][{j}] = {} lies outside [-1, 1]", row[j])));
        }
    }
    if let Some(p) = &fig.p {
        check_len(n, p.len(), || "rows of p".into())?;
        for (i, row) in p.iter().enumerate() {
            check_len(n, row.len(), || format!("row {i} of p"))?;
            check_finite(row, || format!("row {i} of p"))?;
            if let Some(j) = row.iter().position(|v| !(0.0..=1.0).contains(v)) {
                return Err(PlotError::InvalidArgument(format!("p[{i}][{j}] = {} lies outside [0, 1]", row[j])));
            }
        }
    }

    let c = Canvas::new(path, style)?;
    let s = c.sizes;
    let step = label_step(n);
    let names: Vec<String> =
        fig.variables.iter().enumerate().map(|(i, v)| if i % step == 0 { v.clone() } else { String::new() }).collect();
    let annotate = n <= ANNOTATE_MAX;
    // colour bar: bar, ticks and tick labels, rotated label
    let bar_w = 1.2 * s.tick;
    let tick_w = c.text_width("\u{2212}0.5", s.tick, false)?.max(c.text_width("\u{2212}1.0", s.tick, false)?);
    let has_scale_label = !fig.scale_label.trim().is_empty();
    let reserve =
        1.2 * s.pad + bar_w + 0.5 * s.tick + tick_w + if has_scale_label { 0.5 * s.tick + 1.1 * s.axis } else { 0.0 };
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.title,
            x_title: "",
            y_title: "",
            x: AxisKind::Categories(names.clone()),
            y: AxisKind::Categories(names),
            legend: Vec::new(),
            right_reserve: reserve,
            x_grid: false,
            y_grid: false,
            axis_lines: false,
        },
    )?;
    let (cw, ch) = (frame.x_slot(), frame.y_slot());

    // cell labels: one size for all cells, shrunk until the widest fits
    let mut texts =
        vec![vec![(String::new(), String::new()); if annotate { n } else { 0 }]; if annotate { n } else { 0 }];
    for i in 0..texts.len() {
        for j in 0..n {
            let r = fig.r[i][j];
            let stars = match &fig.p {
                Some(p) if i != j => crate::stats::apa::stars(p[i][j]),
                _ => "",
            };
            texts[i][j] = (fmt_num(r, 2), stars.to_string());
        }
    }
    let mut size = s.tick;
    let two_lines;
    loop {
        let mut widest_one: f64 = 0.0;
        let mut widest_two: f64 = 0.0;
        for row in &texts {
            for (num, stars) in row {
                widest_one = widest_one.max(c.text_width(&format!("{num}{stars}"), size, false)?);
                widest_two = widest_two.max(c.text_width(num, size, false)?.max(c.text_width(stars, size, false)?));
            }
        }
        let h1 = Canvas::lines_height(1, size);
        let h2 = Canvas::lines_height(2, size);
        if widest_one <= 0.88 * cw && h1 <= 0.8 * ch {
            two_lines = false;
            break;
        }
        if widest_two <= 0.88 * cw && h2 <= 0.85 * ch {
            two_lines = true;
            break;
        }
        if size <= 0.6 * s.min {
            two_lines = widest_one > 0.88 * cw;
            break;
        }
        size -= 1.0;
    }

    let gapw = (0.04 * cw.min(ch)).max(1.0).min(4.0 * style.scale());
    for (i, r_row) in fig.r.iter().enumerate() {
        for (j, &r) in r_row.iter().enumerate() {
            let x = frame.px(j as f64);
            let y = frame.py(i as f64);
            let fill = diverging(r);
            let cell = Rect::new(
                x - cw / 2.0 + gapw / 2.0,
                y - ch / 2.0 + gapw / 2.0,
                x + cw / 2.0 - gapw / 2.0,
                y + ch / 2.0 - gapw / 2.0,
            );
            c.fill_rect(cell, fill.to_rgba())?;
            let Some((num, stars)) = texts.get(i).and_then(|row| row.get(j)) else { continue };
            let ink = if luminance(fill) < 0.5 { WHITE } else { TEXT };
            let lines = if two_lines && !stars.is_empty() {
                vec![num.clone(), stars.clone()]
            } else {
                vec![format!("{num}{stars}")]
            };
            c.text(&lines, size, i == j, &ink, x, y, HAlign::Center, VAlign::Middle)?;
        }
    }

    // colour bar
    let p = frame.plot;
    let bx0 = p.r + 1.2 * s.pad;
    let bx1 = bx0 + bar_w;
    let bar_h = (p.height() * 0.8).min(0.7 * c.height);
    let bt = p.t + (p.height() - bar_h) / 2.0;
    let steps = bar_h.round().max(2.0) as usize;
    for k in 0..steps {
        let v = 1.0 - 2.0 * (k as f64 + 0.5) / steps as f64;
        let y0 = bt + k as f64 * bar_h / steps as f64;
        let y1 = bt + (k + 1) as f64 * bar_h / steps as f64;
        c.fill_rect(Rect::new(bx0, y0, bx1, y1 + 1.0), diverging(v).to_rgba())?;
    }
    c.stroke_rect(Rect::new(bx0, bt, bx1, bt + bar_h), AXIS.to_rgba(), 1.0)?;
    for v in [-1.0, -0.5, 0.0, 0.5, 1.0] {
        let y = bt + (1.0 - v) / 2.0 * bar_h;
        c.line(&[(bx1, y), (bx1 + 0.3 * s.tick, y)], AXIS.to_rgba(), 1.5)?;
        c.text1(&fmt_num(v, 1), s.tick, false, &TEXT, bx1 + 0.45 * s.tick, y, HAlign::Left, VAlign::Middle)?;
    }
    if has_scale_label {
        let lx = bx1 + 0.5 * s.tick + tick_w + 0.5 * s.tick;
        c.text_up(&fig.scale_label, s.axis, false, &TEXT, lx, bt + bar_h / 2.0, HAlign::Center)?;
    }

    frame.draw_axes(&c)?;
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_ends_and_centre() {
        assert_eq!(diverging(-1.0), RGBColor(0x05, 0x30, 0x61));
        assert_eq!(diverging(0.0), RGBColor(0xF7, 0xF7, 0xF7));
        assert_eq!(diverging(1.0), RGBColor(0x67, 0x00, 0x1F));
        assert_eq!(diverging(7.0), RGBColor(0x67, 0x00, 0x1F));
    }
}
