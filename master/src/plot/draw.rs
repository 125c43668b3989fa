//! Lays out a [`Figure`] and writes it as SVG: the wrapped title, the panels stacked over one
//! time axis (all with the same left edge, so their time axes line up), a grid, the series
//! clipped to their panel, and a legend per panel in the corner where it hides the least data.

use super::coincide::coincidences;
use super::envelope::envelope;
use super::style::{self, LINE_WIDTH};
use super::svg::{Anchor, Font, Stroke, Svg};
use super::text::{Shift, Text};
use super::ticks::{labels, ticks};
use super::{Figure, Panel, PlotError};

pub const WIDTH: u32 = 1200;
pub const BASE_HEIGHT: u32 = 700;
pub const PANEL_STEP: u32 = 240;

const TITLE_PX: f64 = 20.0;
const TITLE_LINE: f64 = 26.0;
const LABEL_PX: f64 = 18.0;
const TICK_PX: f64 = 15.0;
const LEGEND_PX: f64 = 16.0;
const LEGEND_LINE: f64 = 22.0;
const SAMPLE: f64 = 44.0;
const EDGE: f64 = 20.0;
const RIGHT: f64 = 30.0;
const GAP: f64 = 24.0;
/// Below the last panel: tick labels and the x label.
const BOTTOM: f64 = 72.0;
const TICK: f64 = 5.0;
const GRID: &str = "#EBEBEB";

pub fn size(panels: usize) -> (u32, u32) {
    let extra = u32::try_from(panels.saturating_sub(2)).unwrap_or(u32::MAX / PANEL_STEP);
    (
        WIDTH,
        BASE_HEIGHT.saturating_add(extra.saturating_mul(PANEL_STEP)),
    )
}

/// A panel's place and scales.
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

    fn right(&self) -> f64 {
        self.left + self.width
    }

    fn bottom(&self) -> f64 {
        self.top + self.height
    }
}

pub fn svg(figure: &Figure) -> Result<String, PlotError> {
    let no_data = || PlotError::NoData {
        title: figure.title.to_plain_string(),
    };
    let x = figure
        .x_range
        .or_else(|| x_extent(figure))
        .ok_or_else(no_data)?;
    if x.1.partial_cmp(&x.0) != Some(std::cmp::Ordering::Greater) || figure.panels.is_empty() {
        return Err(no_data());
    }
    let y_ranges: Vec<(f64, f64)> = figure
        .panels
        .iter()
        .map(|p| y_range(p, x))
        .collect::<Option<_>>()
        .ok_or_else(no_data)?;
    let (width, height) = size(figure.panels.len());
    let (w, h) = (f64::from(width), f64::from(height));
    let mut doc = Svg::new(width, height);

    let title = figure.title.wrap(w - 4.0 * EDGE, TITLE_PX, true);
    for (i, line) in title.iter().enumerate() {
        let baseline = 10.0 + TITLE_PX + TITLE_LINE * i as f64;
        let font = Font::new(TITLE_PX).bold().anchor(Anchor::Middle);
        doc.text((w / 2.0, baseline), line, font);
    }
    let top = 16.0 + TITLE_LINE * title.len() as f64 + 10.0;
    let n = figure.panels.len() as f64;
    let panel_height = (h - top - BOTTOM - GAP * (n - 1.0)) / n;

    let y_ticks: Vec<Vec<f64>> = y_ranges
        .iter()
        .map(|r| ticks(*r, panel_height, 50.0))
        .collect();
    let widest = y_ticks
        .iter()
        .flat_map(|t| labels(t))
        .map(|l| Text::plain(&l).width(TICK_PX, false))
        .fold(0.0, f64::max);
    let left = (EDGE + LABEL_PX + 12.0 + widest + TICK + 6.0).round();
    let plot_width = w - left - RIGHT;
    let x_ticks = ticks(x, plot_width, 100.0);

    let mut last = None;
    for (index, (panel, y)) in figure.panels.iter().zip(&y_ranges).enumerate() {
        let frame = Frame {
            left,
            top: (top + index as f64 * (panel_height + GAP)).round(),
            width: plot_width,
            height: panel_height.floor(),
            x,
            y: *y,
        };
        draw_panel(&mut doc, panel, &frame, &x_ticks, &y_ticks[index], index);
        last = Some(frame);
    }
    if let Some(frame) = last {
        draw_x_axis(&mut doc, &frame, &x_ticks, &figure.x_label);
    }
    Ok(doc.finish())
}

fn draw_panel(
    doc: &mut Svg,
    panel: &Panel,
    frame: &Frame,
    x_ticks: &[f64],
    y_ticks: &[f64],
    index: usize,
) {
    let clip = format!("panel{index}");
    doc.clip(&clip, frame.left, frame.top, frame.width, frame.height);
    for t in x_ticks {
        let (px, _) = frame.px((*t, frame.y.0));
        let px = crisp(px);
        doc.line((px, frame.top), (px, frame.bottom()), GRID, 1.0);
    }
    for (t, label) in y_ticks.iter().zip(labels(y_ticks)) {
        let (_, py) = frame.px((frame.x.0, *t));
        let py = crisp(py);
        doc.line((frame.left, py), (frame.right(), py), GRID, 1.0);
        doc.line((frame.left - TICK, py), (frame.left, py), "#000000", 1.0);
        let font = Font::new(TICK_PX).anchor(Anchor::End);
        let at = (frame.left - TICK - 4.0, py + 0.36 * TICK_PX);
        doc.text(at, &Text::plain(&label), font);
    }
    let centre = frame.top + frame.height / 2.0;
    let font = Font::new(LABEL_PX).anchor(Anchor::Middle).rotate(-90.0);
    doc.text((EDGE + LABEL_PX, centre), &panel.y_label, font);

    let buckets = (frame.width / 2.0).max(1.0) as usize;
    let mut drawn: Vec<Vec<(f64, f64)>> = Vec::new();
    for (i, series) in panel.series.iter().enumerate() {
        let shown = shown_points(&series.points, frame.x);
        let pixels: Vec<(f64, f64)> = envelope(&shown, frame.x, buckets)
            .into_iter()
            .map(|p| frame.px(p))
            .collect();
        let colour = style::hex(style::colour(i));
        let stroke = Stroke {
            colour: &colour,
            width: LINE_WIDTH,
            dash: style::dash(i),
        };
        doc.polyline(&pixels, stroke, Some(&clip));
        drawn.push(pixels);
    }
    doc.rect(
        (
            crisp(frame.left),
            crisp(frame.top),
            frame.width.round(),
            frame.height,
        ),
        "none",
        "#000000",
    );
    draw_legend(doc, panel, frame, &drawn);
}

fn draw_x_axis(doc: &mut Svg, frame: &Frame, x_ticks: &[f64], label: &Text) {
    let bottom = frame.bottom();
    for (t, text) in x_ticks.iter().zip(labels(x_ticks)) {
        let (px, _) = frame.px((*t, frame.y.0));
        let px = crisp(px);
        doc.line((px, bottom), (px, bottom + TICK), "#000000", 1.0);
        let font = Font::new(TICK_PX).anchor(Anchor::Middle);
        doc.text(
            (px, bottom + TICK + 4.0 + TICK_PX),
            &Text::plain(&text),
            font,
        );
    }
    let font = Font::new(LABEL_PX).anchor(Anchor::Middle);
    let at = (
        frame.left + frame.width / 2.0,
        bottom + TICK + 4.0 + TICK_PX + 12.0 + LABEL_PX,
    );
    doc.text(at, label, font);
}

/// The legend: one line sample and label per series, a note where a series coincides with
/// an earlier one, in the corner of the panel that covers the fewest drawn points.
fn draw_legend(doc: &mut Svg, panel: &Panel, frame: &Frame, drawn: &[Vec<(f64, f64)>]) {
    let points: Vec<&[(f64, f64)]> = panel.series.iter().map(|s| s.points.as_slice()).collect();
    let same = coincidences(&points, frame.x);
    let entries: Vec<Text> = panel
        .series
        .iter()
        .zip(&same)
        .map(|(series, twin)| {
            let mut label = series.label.clone();
            if let Some(first) = twin {
                label.push(" (coincides with ", Shift::Normal);
                label.append(&panel.series[*first].label);
                label.push(")", Shift::Normal);
            }
            label
        })
        .collect();
    if entries.is_empty() {
        return;
    }
    let text_width = entries
        .iter()
        .map(|e| e.width(LEGEND_PX, false))
        .fold(0.0, f64::max);
    let box_w = (8.0 + SAMPLE + 8.0 + text_width + 10.0).ceil();
    let box_h = (8.0 + LEGEND_LINE * entries.len() as f64 + 4.0).ceil();
    let (bx, by) = legend_corner(frame, (box_w, box_h), drawn);
    doc.rect((crisp(bx), crisp(by), box_w, box_h), "#FFFFFF", "#000000");
    for (i, entry) in entries.iter().enumerate() {
        let middle = by + 8.0 + LEGEND_LINE * (i as f64 + 0.5);
        let colour = style::hex(style::colour(i));
        let stroke = Stroke {
            colour: &colour,
            width: LINE_WIDTH,
            dash: style::dash(i),
        };
        doc.polyline(
            &[(bx + 8.0, middle), (bx + 8.0 + SAMPLE, middle)],
            stroke,
            None,
        );
        let at = (bx + 8.0 + SAMPLE + 8.0, middle + 0.36 * LEGEND_PX);
        doc.text(at, entry, Font::new(LEGEND_PX));
    }
}

/// The top-left corner of the legend: upper right, upper left, lower right, lower left, upper
/// or lower centre, whichever box covers the least length of drawn line (the first of equals).
fn legend_corner(frame: &Frame, (w, h): (f64, f64), drawn: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let inset = 10.0;
    let (left, centre, right) = (
        frame.left + inset,
        frame.left + (frame.width - w) / 2.0,
        frame.right() - inset - w,
    );
    let (top, bottom) = (frame.top + inset, frame.bottom() - inset - h);
    let corners = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (centre, top),
        (centre, bottom),
    ];
    let covered = |(x, y): (f64, f64)| -> f64 {
        drawn
            .iter()
            .flat_map(|line| line.windows(2))
            .map(|s| length_inside(s[0], s[1], (x, y, x + w, y + h)))
            .sum()
    };
    corners
        .into_iter()
        .map(|c| (c, covered(c)))
        .fold(None, |best: Option<((f64, f64), f64)>, (c, l)| match best {
            Some((_, b)) if b <= l => best,
            _ => Some((c, l)),
        })
        .map_or(corners[0], |(c, _)| c)
}

/// The length of segment `a`-`b` inside the box (x0, y0, x1, y1) (Liang-Barsky clipping).
fn length_inside(a: (f64, f64), b: (f64, f64), (x0, y0, x1, y1): (f64, f64, f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return 0.0;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    if t1 > t0 {
        (t1 - t0) * dx.hypot(dy)
    } else {
        0.0
    }
}

/// A 1 px line's coordinate on a pixel's centre, so grid and frame lines are sharp.
fn crisp(v: f64) -> f64 {
    v.floor() + 0.5
}

/// The finite points inside `x`, with the one on each side just outside, so a line leaves
/// the panel at its edge (it is clipped there) instead of stopping short.
fn shown_points(points: &[(f64, f64)], x: (f64, f64)) -> Vec<(f64, f64)> {
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let first = finite.partition_point(|p| p.0 < x.0).saturating_sub(1);
    let end = (finite.partition_point(|p| p.0 <= x.1) + 1).min(finite.len());
    finite
        .get(first..end)
        .map(<[_]>::to_vec)
        .unwrap_or_default()
}

/// The x range of every finite point.
fn x_extent(figure: &Figure) -> Option<(f64, f64)> {
    figure
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, _)| (*x, *x))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The y range of the points shown, padded by 5 % (a constant by 5 % of its value, 0 by 1).
fn y_range(panel: &Panel, x: (f64, f64)) -> Option<(f64, f64)> {
    let (lo, hi) = panel
        .series
        .iter()
        .flat_map(|s| &s.points)
        .filter(|(px, py)| *px >= x.0 && *px <= x.1 && py.is_finite())
        .map(|(_, y)| (*y, *y))
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))?;
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    Some((lo - pad, hi + pad))
}

#[cfg(test)]
mod tests {
    use super::{length_inside, shown_points, size};

    #[test]
    fn the_length_inside_a_box_is_the_clipped_segment_s() {
        let unit = (0.0, 0.0, 1.0, 1.0);
        assert!((length_inside((-1.0, 0.5), (2.0, 0.5), unit) - 1.0).abs() < 1e-12);
        assert!((length_inside((0.0, 0.0), (1.0, 1.0), unit) - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(length_inside((2.0, 0.0), (3.0, 1.0), unit), 0.0);
        assert!((length_inside((0.5, -1.0), (0.5, 0.25), unit) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn panels_past_the_second_make_the_figure_taller() {
        assert_eq!(size(1), (1200, 700));
        assert_eq!(size(2), (1200, 700));
        assert_eq!(size(4), (1200, 1180));
    }

    #[test]
    fn a_line_reaches_the_edges_of_its_window() {
        let points: Vec<(f64, f64)> = (0..10).map(|i| (f64::from(i), 0.0)).collect();
        let shown = shown_points(&points, (2.5, 6.0));
        assert_eq!(shown.first(), Some(&(2.0, 0.0)));
        assert_eq!(shown.last(), Some(&(7.0, 0.0)));
        assert_eq!(shown_points(&points, (-5.0, 20.0)), points);
    }
}
