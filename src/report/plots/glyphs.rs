//! Text measured and drawn with rasterised glyphs kept for reuse: the same
//! pixels as plotters' `ab_glyph` text path, without rasterising a glyph's
//! outline again for every time it is drawn, and without measuring a line
//! once per glyph prefix.
//!
//! plotters draws a glyph by scaling the font to `size` (as `f32`), taking
//! the glyph's outline at the origin, and rasterising it into coverage
//! values `c ∈ [0, 1]` per pixel of its pixel bounds; a pixel at `(x, y)` of
//! the bounds lands at `(x, y + ⌊size / 2 + min_y⌋)` from the anchor
//! (truncated towards zero, as `as i32`), rotated by the text's transform,
//! and is blended into the bitmap with the colour's alpha times `c`
//! (plotters-0.3.7 `style/font/ab_glyph.rs`, plotters-backend-0.3.7
//! `DrawingBackend::draw_text`). [`Glyphs`] keeps that list of
//! `(x, y, c)` per face, size and character, so a glyph drawn a thousand
//! times across a report's figures is rasterised once per thread.
//!
//! A line's width is plotters' `estimate_layout`: the advances and kerning
//! pairs summed in `f32` in reading order, truncated to whole pixels; the
//! pen position of every glyph of a line comes from one pass of the same
//! sums ([`pens`]) instead of one measurement per prefix.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont};

/// One face of DejaVu Sans as ab_glyph reads it (the bytes plotters is
/// given by [`super::style::ensure_fonts`]).
fn face(bold: bool) -> Option<&'static FontRef<'static>> {
    static REGULAR: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    static BOLD: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    let (cell, bytes) = if bold { (&BOLD, dejavu::sans::bold()) } else { (&REGULAR, dejavu::sans::regular()) };
    cell.get_or_init(|| FontRef::try_from_slice(bytes).ok()).as_ref()
}

/// The coverage of one glyph: `(x, y, c)` offsets from the text anchor
/// (before rotation) and coverage values, in plotters' drawing order.
pub(crate) type Coverage = Rc<[(i32, i32, f32)]>;

/// The rasterised glyphs of this thread, by face, size and character.
pub(crate) struct Glyphs;

thread_local! {
    static CACHE: RefCell<HashMap<(bool, u32, char), Coverage>> = RefCell::new(HashMap::new());
}

/// More distinct glyphs than a report draws (a few sizes × a few hundred
/// characters); the cache is emptied when it grows past this, so a run of
/// unusual text cannot make it grow without bound.
const MAX_GLYPHS: usize = 8192;

impl Glyphs {
    /// The coverage of `c` in the face at `size`; `None` when the font
    /// cannot be read (plotters then fails to draw text too) — an empty
    /// list for a glyph without an outline (a space).
    pub fn coverage(c: char, size: f64, bold: bool) -> Option<Coverage> {
        let key = (bold, (size as f32).to_bits(), c);
        if let Some(hit) = CACHE.with(|cache| cache.borrow().get(&key).cloned()) {
            return Some(hit);
        }
        let font = face(bold)?.as_scaled(size as f32);
        let glyph = font.scaled_glyph(c);
        let mut cells = Vec::new();
        if let Some(outline) = font.outline_glyph(glyph) {
            let bounds = outline.px_bounds();
            let y_shift = ((size as f32) / 2.0 + bounds.min.y) as i32;
            outline.draw(|x, y, v| cells.push((x as i32, y as i32 + y_shift, v)));
        }
        let cells: Coverage = cells.into();
        CACHE.with(|cache| {
            let mut cache = cache.borrow_mut();
            if cache.len() >= MAX_GLYPHS {
                cache.clear();
            }
            cache.insert(key, cells.clone());
        });
        Some(cells)
    }
}

/// The width of `text` in whole pixels as plotters measures it (advances
/// and kerning summed in `f32`, truncated); `None` when the font cannot be
/// read.
pub(crate) fn width(text: &str, size: f64, bold: bool) -> Option<f64> {
    let font = face(bold)?.as_scaled(size as f32);
    let mut x = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        x += font.h_advance(id);
        if let Some(p) = prev {
            x += font.kern(p, id);
        }
        prev = Some(id);
    }
    Some(x as i32 as u32 as f64)
}

/// For every character of `line` that is not white space: its byte range
/// and its pen offset, the width of the line up to and including it minus
/// its own width, each measured as [`width`] measures (so the offsets are
/// those of measuring every prefix, in one pass).
pub(crate) fn pens(line: &str, size: f64, bold: bool) -> Option<Vec<(usize, usize, f64)>> {
    let font = face(bold)?.as_scaled(size as f32);
    let mut out = Vec::with_capacity(line.len());
    let mut x = 0f32;
    let mut prev = None;
    for (i, c) in line.char_indices() {
        let id = font.glyph_id(c);
        let advance = font.h_advance(id);
        x += advance;
        if let Some(p) = prev {
            x += font.kern(p, id);
        }
        prev = Some(id);
        if c.is_whitespace() {
            continue;
        }
        let upto = x as i32 as u32 as f64;
        let own = advance as i32 as u32 as f64;
        out.push((i, i + c.len_utf8(), upto - own));
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_glyph_is_rasterised_once_and_spaces_have_no_ink() {
        let a = Glyphs::coverage('a', 13.0, false).unwrap();
        let again = Glyphs::coverage('a', 13.0, false).unwrap();
        assert!(Rc::ptr_eq(&a, &again), "the second look-up is the cached list");
        assert!(!a.is_empty() && a.iter().all(|&(_, _, c)| (0.0..=1.0).contains(&c)));
        assert!(Glyphs::coverage(' ', 13.0, false).unwrap().is_empty());
        let bold = Glyphs::coverage('a', 13.0, true).unwrap();
        assert!(!Rc::ptr_eq(&a, &bold));
    }

    #[test]
    fn pens_are_the_prefix_widths() {
        let line = "Avg_Trust (1–7), AV";
        let pens = pens(line, 17.0, false).unwrap();
        for &(start, end, pen) in &pens {
            let upto = width(&line[..end], 17.0, false).unwrap();
            let own = width(&line[start..end], 17.0, false).unwrap();
            assert_eq!(pen, upto - own, "{}", &line[start..end]);
        }
        assert_eq!(pens.len(), line.chars().filter(|c| !c.is_whitespace()).count());
    }
}
