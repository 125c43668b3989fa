//! Charts of one quantity against another (not against time): markers and lines in the same
//! axes, for the trade-offs of a design study (`qcar sweep-plot`): runs as markers coloured by
//! group, the Pareto front as a line with rings, a carpet as two families of lines.
//!
//! Same look as the line charts ([`super::Figure`]): the size, fonts, grid, ticks and palette;
//! the legend sits in a column right of the axes, so it never hides a point.

use super::style::{self, LINE_WIDTH};
use super::svg::{Anchor, Font, Stroke, Svg};
use super::text::Text;
use super::ticks::{labels, ticks};
use super::{PlotError, raster};

/// How a layer is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// Filled dots in palette colour `colour`.
    Dots { colour: usize },
    /// Rings (over the dots of other layers), black.
    Rings,
    /// A line in palette colour `colour` with that colour's dash pattern.
    Line { colour: usize },
    /// A thin grey line (the second family of a carpet).
    Thin,
}

/// Points drawn one way, with a legend entry if `label` is not empty.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    pub label: Text,
    pub points: Vec<(f64, f64)>,
    pub look: Look,
}

/// A chart: title, axis labels (with units) and layers, drawn in order.
#[derive(Debug, Clone, PartialEq)]
pub struct XyChart {
    pub title: Text,
    pub x_label: Text,
    pub y_label: Text,
    pub layers: Vec<Layer>,
    /// Notes under the legend (what the chart leaves out, say).
    pub notes: Vec<String>,
}

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 760;
const TITLE_PX: f64 = 20.0;
const LABEL_PX: f64 = 18.0;
const TICK_PX: f64 = 15.0;
const LEGEND_PX: f64 = 15.0;
const LEGEND_LINE: f64 = 22.0;
const LEGEND_WIDTH: f64 = 260.0;
const TICK: f64 = 5.0;
const GRID: &str = "#EBEBEB";
const GREY: &str = "#9A9A9A";
const DOT: f64 = 3.5;

impl XyChart {
    /// The chart as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let no_data = || PlotError::NoData {
            title: self.title.to_plain_string(),
        };
        let all = self.layers.iter().flat_map(|l| l.points.iter());
        let finite: Vec<(f64, f64)> = all
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let x = padded(finite.iter().map(|p| p.0)).ok_or_else(no_data)?;
        let y = padded(finite.iter().map(|p| p.1)).ok_or_else(no_data)?;
        let (w, h) = (f64::from(WIDTH), f64::from(HEIGHT));
        let mut doc = Svg::new(WIDTH, HEIGHT);
        let title = self.title.wrap(w - 80.0, TITLE_PX, true);
        for (i, line) in title.iter().enumerate() {
            let font = Font::new(TITLE_PX).bold().anchor(Anchor::Middle);
            doc.text((w / 2.0, 30.0 + 26.0 * i as f64), line, font);
        }
        let top = 46.0 + 26.0 * title.len() as f64;
        let height = h - top - 80.0;
        let y_ticks = ticks(y, height, 50.0);
        let widest = labels(&y_ticks)
            .iter()
            .map(|l| Text::plain(l).width(TICK_PX, false))
            .fold(0.0, f64::max);
        let left = (20.0 + LABEL_PX + 12.0 + widest + TICK + 6.0).round();
        let frame = Frame {
            left,
            top: top.round(),
            width: (w - left - LEGEND_WIDTH - 40.0).round(),
            height: height.floor(),
            x,
            y,
        };
        let x_ticks = ticks(x, frame.width, 110.0);
        frame.axes(&mut doc, &x_ticks, &y_ticks, &self.x_label, &self.y_label);
        doc.clip("xy", frame.left, frame.top, frame.width, frame.height);
        for layer in &self.layers {
            draw_layer(&mut doc, &frame, layer);
        }
        doc.rect(
            (frame.left + 0.5, frame.top + 0.5, frame.width, frame.height),
            "none",
            "#000000",
        );
        self.legend(&mut doc, frame.left + frame.width + 20.0, frame.top);
        Ok(doc.finish())
    }

    /// Writes the chart as PNG or SVG, by the extension of `path`.
    pub fn write(&self, path: &std::path::Path) -> Result<(), PlotError> {
        let svg = self.to_svg()?;
        let failed = |message: String| PlotError::Draw {
            path: path.display().to_string(),
            message,
        };
        let is_png = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if is_png {
            raster::write_png(&svg, path).map_err(failed)
        } else {
            std::fs::write(path, svg).map_err(|e| failed(e.to_string()))
        }
    }

    fn legend(&self, doc: &mut Svg, left: f64, top: f64) {
        let mut row = 0.0;
        for layer in self.layers.iter().filter(|l| !l.label.is_empty()) {
            let middle = top + 12.0 + LEGEND_LINE * row;
            let sample = [(left, middle), (left + 30.0, middle)];
            draw_points(doc, &sample, layer.look, None, true);
            let at = (left + 38.0, middle + 0.36 * LEGEND_PX);
            for (i, line) in layer
                .label
                .wrap(LEGEND_WIDTH - 40.0, LEGEND_PX, false)
                .iter()
                .enumerate()
            {
                doc.text(
                    (at.0, at.1 + LEGEND_LINE * i as f64),
                    line,
                    Font::new(LEGEND_PX),
                );
                row += 1.0;
            }
        }
        for note in &self.notes {
            let lines = Text::plain(note).wrap(LEGEND_WIDTH - 10.0, LEGEND_PX - 2.0, false);
            for line in lines {
                row += 1.0;
                doc.text(
                    (left, top + 12.0 + LEGEND_LINE * row),
                    &line,
                    Font::new(LEGEND_PX - 2.0),
                );
            }
        }
    }
}

/// The data's extent with 4 % room on each side (a single value gets +-1 or +-5 %).
fn padded(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.04 * span
    } else {
        (0.05 * lo.abs())
            .max(1e-12)
            .max(if lo == 0.0 { 1.0 } else { 0.0 })
    };
    Some((lo - pad, hi + pad))
}

struct Frame {
    left: f64,
    top: f64,
    width: f64,
    height: f64,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.left + (x - self.x.0) / (self.x.1 - self.x.0) * self.width,
            self.top + (self.y.1 - y) / (self.y.1 - self.y.0) * self.height,
        )
    }

    fn axes(
        &self,
        doc: &mut Svg,
        x_ticks: &[f64],
        y_ticks: &[f64],
        x_label: &Text,
        y_label: &Text,
    ) {
        let bottom = self.top + self.height;
        for (t, label) in x_ticks.iter().zip(labels(x_ticks)) {
            let px = self.px((*t, self.y.0)).0.round() + 0.5;
            doc.line((px, self.top), (px, bottom), GRID, 1.0);
            doc.line((px, bottom), (px, bottom + TICK), "#000000", 1.0);
            let font = Font::new(TICK_PX).anchor(Anchor::Middle);
            doc.text(
                (px, bottom + TICK + 4.0 + TICK_PX),
                &Text::plain(&label),
                font,
            );
        }
        for (t, label) in y_ticks.iter().zip(labels(y_ticks)) {
            let py = self.px((self.x.0, *t)).1.round() + 0.5;
            doc.line((self.left, py), (self.left + self.width, py), GRID, 1.0);
            doc.line((self.left - TICK, py), (self.left, py), "#000000", 1.0);
            let font = Font::new(TICK_PX).anchor(Anchor::End);
            doc.text(
                (self.left - TICK - 4.0, py + 0.36 * TICK_PX),
                &Text::plain(&label),
                font,
            );
        }
        let font = Font::new(LABEL_PX).anchor(Anchor::Middle);
        let at = (
            self.left + self.width / 2.0,
            bottom + TICK + 4.0 + TICK_PX + 12.0 + LABEL_PX,
        );
        doc.text(at, x_label, font);
        let font = Font::new(LABEL_PX).anchor(Anchor::Middle).rotate(-90.0);
        doc.text(
            (20.0 + LABEL_PX, self.top + self.height / 2.0),
            y_label,
            font,
        );
    }
}

fn draw_layer(doc: &mut Svg, frame: &Frame, layer: &Layer) {
    let pixels: Vec<(f64, f64)> = layer
        .points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|p| frame.px(*p))
        .collect();
    draw_points(doc, &pixels, layer.look, Some("xy"), false);
}

/// `pixels` drawn as `look`; `sample`: a legend's sample (one marker in the middle).
fn draw_points(doc: &mut Svg, pixels: &[(f64, f64)], look: Look, clip: Option<&str>, sample: bool) {
    let middle = |p: &[(f64, f64)]| vec![((p[0].0 + p[1].0) / 2.0, p[0].1)];
    match look {
        Look::Dots { colour } => {
            let c = style::hex(style::colour(colour));
            let at = if sample {
                middle(pixels)
            } else {
                pixels.to_vec()
            };
            for p in at {
                doc.circle(p, DOT, &c, &c, clip);
            }
        }
        Look::Rings => {
            if !sample {
                let stroke = Stroke {
                    colour: "#000000",
                    width: 1.5,
                    dash: &[],
                };
                doc.polyline(pixels, stroke, clip);
            }
            let at = if sample {
                middle(pixels)
            } else {
                pixels.to_vec()
            };
            for p in at {
                doc.circle(p, DOT + 3.0, "none", "#000000", clip);
            }
        }
        Look::Line { colour } => {
            let c = style::hex(style::colour(colour));
            let stroke = Stroke {
                colour: &c,
                width: LINE_WIDTH,
                dash: style::dash(colour),
            };
            doc.polyline(pixels, stroke, clip);
        }
        Look::Thin => {
            let stroke = Stroke {
                colour: GREY,
                width: 1.0,
                dash: &[],
            };
            doc.polyline(pixels, stroke, clip);
        }
    }
}
