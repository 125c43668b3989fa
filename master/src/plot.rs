//! Line charts of results over time, as SVG and PNG, with nothing taken from the machine.
//!
//! A [`Figure`] is a title, a shared x axis and one or more stacked panels, each with its own
//! y axis and legend. The SVG is written here with sub-pixel coordinates ([`svg`]); the PNG is
//! that SVG rasterised by resvg, anti-aliased, with DejaVu Sans compiled into the binary
//! ([`font`]), so a fresh machine without any system font draws the same picture. Every series
//! of a panel has its own colour and dash pattern at one line width ([`style`]); titles and
//! labels may carry subscripts (`k_b`, [`Text::markup`]); series that coincide are named in the
//! legend ([`coincide`]); dense series are thinned to an envelope that keeps every extreme.

mod coincide;
mod draw;
mod envelope;
mod font;
mod raster;
mod style;
mod svg;
mod text;
mod ticks;
pub mod xy;

use std::path::Path;

use thiserror::Error;

pub use coincide::{TOLERANCE as COINCIDENCE_TOLERANCE, coincidences};
pub use envelope::envelope;
pub use style::{LINE_WIDTH, MAX_SERIES, hex};
pub use text::{Shift, Span, Text};
pub use ticks::{labels as tick_labels, ticks};
pub use xy::{Layer, Look, XyChart};

/// One line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: Text,
    /// (x, y) in the axes' units.
    pub points: Vec<(f64, f64)>,
}

/// One y axis and its lines (one unit).
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// With the unit, e.g. "force (N)".
    pub y_label: Text,
    pub series: Vec<Series>,
}

/// A chart: a title, panels stacked over one x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub title: Text,
    /// With the unit, e.g. "time (s)".
    pub x_label: Text,
    pub panels: Vec<Panel>,
    /// Shown x range; `None`: the data's.
    pub x_range: Option<(f64, f64)>,
}

/// The colour of series `index` of a panel.
pub fn series_colour(index: usize) -> [u8; 3] {
    style::colour(index)
}

/// The dash pattern of series `index` of a panel (on, off, ... px; empty: solid).
pub fn series_dash(index: usize) -> &'static [f64] {
    style::dash(index)
}

/// Why a figure could not be drawn.
#[derive(Debug, Error)]
pub enum PlotError {
    #[error("figure `{title}` has no data to plot")]
    NoData { title: String },
    #[error("cannot draw {path}: {message}")]
    Draw { path: String, message: String },
}

/// Pixel size of a figure of one or two panels.
pub const SIZE: (u32, u32) = (draw::WIDTH, draw::BASE_HEIGHT);

/// Extra height of each panel past the second, px.
pub const PANEL_HEIGHT: u32 = draw::PANEL_STEP;

impl Figure {
    /// Pixel size: [`SIZE`] for one or two panels, [`PANEL_HEIGHT`] more for each further one.
    pub fn size(&self) -> (u32, u32) {
        draw::size(self.panels.len())
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        draw::svg(self)
    }

    /// Writes the figure as a PNG file (the SVG, rasterised).
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let svg = self.to_svg()?;
        raster::write_png(&svg, path).map_err(|message| PlotError::Draw {
            path: path.display().to_string(),
            message,
        })
    }

    /// Writes the figure as an SVG file.
    pub fn write_svg(&self, path: &Path) -> Result<(), PlotError> {
        let svg = self.to_svg()?;
        std::fs::write(path, svg).map_err(|e| PlotError::Draw {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}
