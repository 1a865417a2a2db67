//! Styling shared by every figure: size, condition colours, fonts and type
//! sizes.
//!
//! Colours come from the Okabe–Ito palette (Okabe & Ito 2008, "Color Universal
//! Design"), which stays distinguishable under the common forms of colour
//! blindness. A condition's colour is fixed by its position in the run's
//! ordered list of conditions, so a condition has the same colour in every
//! figure of a run.

use std::sync::OnceLock;

use plotters::style::{FontStyle, RGBColor};

use super::error::PlotError;

/// Font family name under which DejaVu Sans is registered; also plotters'
/// default family, so any text plotters draws on its own uses it too.
pub const FONT_FAMILY: &str = "sans-serif";

/// The Okabe–Ito colours in the order conditions receive them. Yellow
/// (`#F0E442`) comes last among the colours because it has the lowest contrast
/// against the white background; black closes the list.
pub const OKABE_ITO: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0xF0, 0xE4, 0x42), // yellow
    RGBColor(0x00, 0x00, 0x00), // black
];

/// Colour of the condition at `index` in the run's condition list. The palette
/// repeats after eight conditions.
pub fn condition_colour(index: usize) -> RGBColor {
    OKABE_ITO[index % OKABE_ITO.len()]
}

/// Registers DejaVu Sans (regular and bold, from the `dejavu` crate's
/// embedded bytes) as [`FONT_FAMILY`] with plotters, once per process. Every
/// figure function calls this; calling it again is cheap.
pub fn ensure_fonts() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "DejaVu Sans regular could not be parsed".to_string())?;
            plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, dejavu::sans::bold())
                .map_err(|_| "DejaVu Sans bold could not be parsed".to_string())
        })
        .clone()
        .map_err(PlotError::Font)
}

/// The run's conditions in their fixed order; a condition's position gives its
/// colour.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConditionPalette {
    conditions: Vec<String>,
    /// Position of each condition (a map: a run may have many levels).
    index: std::collections::HashMap<String, usize>,
}

impl ConditionPalette {
    /// Builds the palette from the ordered condition names. Duplicate or empty
    /// names are rejected. An empty list is allowed (for figures without
    /// conditions, such as the correlation heat map).
    pub fn new<S: AsRef<str>>(conditions: &[S]) -> Result<Self, PlotError> {
        let mut names: Vec<String> = Vec::with_capacity(conditions.len());
        let mut index = std::collections::HashMap::with_capacity(conditions.len());
        for c in conditions {
            let c = c.as_ref();
            if c.trim().is_empty() {
                return Err(PlotError::InvalidArgument("condition names must not be empty".into()));
            }
            if index.insert(c.to_string(), names.len()).is_some() {
                return Err(PlotError::InvalidArgument(format!("condition {c:?} is listed twice")));
            }
            names.push(c.to_string());
        }
        Ok(Self { conditions: names, index })
    }

    /// The conditions in order.
    pub fn conditions(&self) -> &[String] {
        &self.conditions
    }

    /// Position of `condition` in the list.
    pub fn index(&self, condition: &str) -> Result<usize, PlotError> {
        self.index.get(condition).copied().ok_or_else(|| PlotError::UnknownCondition(condition.to_string()))
    }

    /// Colour of `condition`.
    pub fn colour(&self, condition: &str) -> Result<RGBColor, PlotError> {
        self.index(condition).map(condition_colour)
    }
}

/// Size and colours of the figures of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureStyle {
    width: u32,
    height: u32,
    palette: ConditionPalette,
}

impl FigureStyle {
    /// Smallest (and default) figure width in pixels.
    pub const MIN_WIDTH: u32 = 1600;
    /// Smallest (and default) figure height in pixels.
    pub const MIN_HEIGHT: u32 = 1000;
    /// Largest accepted width or height, to keep a mistyped size from
    /// allocating gigabytes.
    pub const MAX_SIDE: u32 = 8000;

    /// A 1600 × 1000 px style for the given ordered conditions.
    pub fn new<S: AsRef<str>>(conditions: &[S]) -> Result<Self, PlotError> {
        Ok(Self { width: Self::MIN_WIDTH, height: Self::MIN_HEIGHT, palette: ConditionPalette::new(conditions)? })
    }

    /// The same style at another size; sizes below 1600 × 1000 px or above
    /// [`Self::MAX_SIDE`] are rejected. Type sizes and line widths scale with
    /// the figure.
    pub fn with_size(mut self, width: u32, height: u32) -> Result<Self, PlotError> {
        if width < Self::MIN_WIDTH || height < Self::MIN_HEIGHT {
            return Err(PlotError::InvalidArgument(format!(
                "figure size {width}×{height} px is below the minimum {}×{} px",
                Self::MIN_WIDTH,
                Self::MIN_HEIGHT
            )));
        }
        if width > Self::MAX_SIDE || height > Self::MAX_SIDE {
            return Err(PlotError::InvalidArgument(format!(
                "figure size {width}×{height} px exceeds {} px per side",
                Self::MAX_SIDE
            )));
        }
        self.width = width;
        self.height = height;
        Ok(self)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The run's condition palette.
    pub fn palette(&self) -> &ConditionPalette {
        &self.palette
    }

    /// Colour of `condition` (see [`ConditionPalette::colour`]).
    pub fn colour(&self, condition: &str) -> Result<RGBColor, PlotError> {
        self.palette.colour(condition)
    }

    /// Scale factor relative to the 1600 × 1000 px base size (≥ 1).
    pub fn scale(&self) -> f64 {
        (self.width as f64 / Self::MIN_WIDTH as f64).min(self.height as f64 / Self::MIN_HEIGHT as f64)
    }

    /// Type sizes in pixels (font scale = ascender-to-descender height).
    pub(crate) fn type_sizes(&self) -> TypeSizes {
        let s = self.scale();
        TypeSizes {
            title: 44.0 * s,
            axis: 36.0 * s,
            tick: 31.0 * s,
            legend: 31.0 * s,
            note: 31.0 * s,
            min: 22.0 * s,
            line: 4.0 * s,
            pad: 24.0 * s,
        }
    }
}

/// Type sizes and spacing derived from the figure size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TypeSizes {
    pub title: f64,
    pub axis: f64,
    pub tick: f64,
    pub legend: f64,
    pub note: f64,
    /// Smallest size text may be shrunk to when it has to fit a cell or slot.
    pub min: f64,
    /// Width of data lines.
    pub line: f64,
    /// Outer and inner padding.
    pub pad: f64,
}
