//! Left side bearings of the embedded DejaVu Sans glyphs.
//!
//! plotters' `ab_glyph` text renderer places each glyph's ink box at the pen
//! position, dropping the glyph's left side bearing; letters with a small or
//! negative bearing (such as `j`) then stand apart from their neighbours. The
//! canvas draws text glyph by glyph and adds the bearing read here from the
//! font's `hmtx` and `cmap` tables (OpenType spec, "hmtx — Horizontal Metrics"
//! and "cmap — Character to Glyph Index Mapping", format 4).
//!
//! Every read is bounds-checked: a table that cannot be parsed yields `None`
//! and text is then drawn without the correction.

use std::collections::HashMap;
use std::sync::OnceLock;

/// Bearings of one font face.
#[derive(Debug)]
pub(crate) struct Bearings {
    /// Ascender minus descender in font units (ab_glyph's pixel scale spans
    /// this height).
    height: f64,
    lsb: HashMap<char, i16>,
}

impl Bearings {
    /// Left side bearing of `c` in pixels at font scale `size`.
    pub fn lsb_px(&self, c: char, size: f64) -> f64 {
        self.lsb.get(&c).map(|&v| v as f64 * size / self.height).unwrap_or(0.0)
    }
}

/// Bearings of DejaVu Sans regular (`bold = false`) or bold.
pub(crate) fn bearings(bold: bool) -> Option<&'static Bearings> {
    static REGULAR: OnceLock<Option<Bearings>> = OnceLock::new();
    static BOLD: OnceLock<Option<Bearings>> = OnceLock::new();
    if bold {
        BOLD.get_or_init(|| parse(dejavu::sans::bold())).as_ref()
    } else {
        REGULAR.get_or_init(|| parse(dejavu::sans::regular())).as_ref()
    }
}

fn u16_at(b: &[u8], off: usize) -> Option<u16> {
    let s = b.get(off..off.checked_add(2)?)?;
    Some(u16::from_be_bytes([s[0], s[1]]))
}

fn i16_at(b: &[u8], off: usize) -> Option<i16> {
    u16_at(b, off).map(|v| v as i16)
}

fn u32_at(b: &[u8], off: usize) -> Option<u32> {
    let s = b.get(off..off.checked_add(4)?)?;
    Some(u32::from_be_bytes([s[0], s[1], s[2], s[3]]))
}

/// Offset of table `tag` in the font file.
fn table(b: &[u8], tag: &[u8; 4]) -> Option<usize> {
    let n = u16_at(b, 4)? as usize;
    (0..n).find_map(|i| {
        let rec = 12 + 16 * i;
        (b.get(rec..rec + 4)? == tag).then(|| u32_at(b, rec + 8).map(|o| o as usize))?
    })
}

fn parse(b: &[u8]) -> Option<Bearings> {
    let hhea = table(b, b"hhea")?;
    let ascent = i16_at(b, hhea + 4)? as f64;
    let descent = i16_at(b, hhea + 6)? as f64;
    let n_metrics = u16_at(b, hhea + 34)? as usize;
    let hmtx = table(b, b"hmtx")?;
    let lsb_of = |gid: u16| -> Option<i16> {
        let g = gid as usize;
        if g < n_metrics {
            i16_at(b, hmtx + 4 * g + 2)
        } else {
            i16_at(b, hmtx + 4 * n_metrics + 2 * (g - n_metrics))
        }
    };
    // cmap: the Windows Unicode BMP subtable (platform 3, encoding 1), format 4
    let cmap = table(b, b"cmap")?;
    let n_sub = u16_at(b, cmap + 2)? as usize;
    let sub = (0..n_sub).find_map(|i| {
        let rec = cmap + 4 + 8 * i;
        let (platform, encoding) = (u16_at(b, rec)?, u16_at(b, rec + 2)?);
        let off = cmap + u32_at(b, rec + 4)? as usize;
        (platform == 3 && encoding == 1 && u16_at(b, off)? == 4).then_some(off)
    })?;
    let seg_x2 = u16_at(b, sub + 6)? as usize;
    let ends = sub + 14;
    let starts = ends + seg_x2 + 2;
    let deltas = starts + seg_x2;
    let ranges = deltas + seg_x2;
    let mut lsb = HashMap::new();
    for s in 0..seg_x2 / 2 {
        let end = u16_at(b, ends + 2 * s)?;
        let start = u16_at(b, starts + 2 * s)?;
        let delta = u16_at(b, deltas + 2 * s)?;
        let range_off = u16_at(b, ranges + 2 * s)? as usize;
        if start > end || start == 0xFFFF {
            continue;
        }
        for code in start..=end {
            let gid = if range_off == 0 {
                code.wrapping_add(delta)
            } else {
                let at = ranges + 2 * s + range_off + 2 * (code - start) as usize;
                match u16_at(b, at)? {
                    0 => 0,
                    g => g.wrapping_add(delta),
                }
            };
            if gid == 0 {
                continue;
            }
            if let (Some(ch), Some(v)) = (char::from_u32(code as u32), lsb_of(gid)) {
                lsb.insert(ch, v);
            }
        }
    }
    let height = ascent - descent;
    (height > 0.0).then_some(Bearings { height, lsb })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dejavu_bearings_parse() {
        let r = bearings(false).expect("regular face parses");
        // DejaVu Sans: 'j' has a negative left side bearing, 'H' a positive one
        assert!(r.lsb_px('j', 100.0) < 0.0);
        assert!(r.lsb_px('H', 100.0) > 5.0);
        assert!(bearings(true).is_some());
    }
}
