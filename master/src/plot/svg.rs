//! A small SVG writer with float coordinates (two decimals: a hundredth of a pixel), so lines
//! sit between pixels as computed and the rasteriser anti-aliases them.

use std::fmt::Write;

use super::font::FAMILY;
use super::text::{SCRIPT_SCALE, SUB_DROP, SUPER_RISE, Shift, Text};

/// Horizontal anchor of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// How a text is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Font {
    pub px: f64,
    pub bold: bool,
    pub anchor: Anchor,
    /// Degrees, about the anchor point (-90: reads upwards).
    pub rotate: f64,
}

impl Font {
    pub fn new(px: f64) -> Self {
        Self {
            px,
            bold: false,
            anchor: Anchor::Start,
            rotate: 0.0,
        }
    }

    pub fn bold(self) -> Self {
        Self { bold: true, ..self }
    }

    pub fn anchor(self, anchor: Anchor) -> Self {
        Self { anchor, ..self }
    }

    pub fn rotate(self, rotate: f64) -> Self {
        Self { rotate, ..self }
    }
}

/// A line's look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke<'a> {
    pub colour: &'a str,
    pub width: f64,
    pub dash: &'a [f64],
}

/// An SVG document being written.
pub struct Svg {
    out: String,
}

/// A coordinate with at most two decimals, no trailing zeros.
pub fn num(value: f64) -> String {
    let text = format!("{value:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// Text escaped for XML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

impl Svg {
    /// A document `width` x `height` px on white.
    pub fn new(width: u32, height: u32) -> Self {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
             viewBox=\"0 0 {width} {height}\" font-family=\"{FAMILY}\">"
        );
        let _ = writeln!(
            out,
            "<rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{height}\" fill=\"#FFFFFF\"/>"
        );
        Self { out }
    }

    /// The finished document.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }

    /// A clip rectangle others refer to as `url(#id)`.
    pub fn clip(&mut self, id: &str, x: f64, y: f64, w: f64, h: f64) {
        let _ = writeln!(
            self.out,
            "<clipPath id=\"{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
            num(x),
            num(y),
            num(w),
            num(h)
        );
    }

    /// A rectangle; `fill` and `stroke` as SVG colours ("none" for none).
    pub fn rect(&mut self, (x, y, w, h): (f64, f64, f64, f64), fill: &str, stroke: &str) {
        let _ = writeln!(
            self.out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"{stroke}\" \
             stroke-width=\"1\"/>",
            num(x),
            num(y),
            num(w),
            num(h)
        );
    }

    /// A straight line of `width` px.
    pub fn line(&mut self, (x1, y1): (f64, f64), (x2, y2): (f64, f64), colour: &str, width: f64) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{colour}\" stroke-width=\"{}\"/>",
            num(x1),
            num(y1),
            num(x2),
            num(y2),
            num(width)
        );
    }

    /// A marker: a circle of radius `r` px, filled with `fill` ("none" for a ring) and outlined
    /// in `stroke`.
    pub fn circle(
        &mut self,
        (x, y): (f64, f64),
        r: f64,
        fill: &str,
        stroke: &str,
        clip: Option<&str>,
    ) {
        let clip = clip.map_or(String::new(), |c| format!(" clip-path=\"url(#{c})\""));
        let _ = writeln!(
            self.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{fill}\" stroke=\"{stroke}\" \
             stroke-width=\"1.5\"{clip}/>",
            num(x),
            num(y),
            num(r)
        );
    }

    /// A data line, optionally clipped to `clip`.
    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: Stroke<'_>, clip: Option<&str>) {
        let mut coords = String::with_capacity(points.len() * 14);
        for (x, y) in points {
            let _ = write!(coords, "{},{} ", num(*x), num(*y));
        }
        let dash = if stroke.dash.is_empty() {
            String::new()
        } else {
            let list: Vec<String> = stroke.dash.iter().map(|d| num(*d)).collect();
            format!(" stroke-dasharray=\"{}\"", list.join(" "))
        };
        let clip = clip.map_or(String::new(), |c| format!(" clip-path=\"url(#{c})\""));
        let _ = writeln!(
            self.out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{dash} \
             stroke-linejoin=\"round\" stroke-linecap=\"butt\"{clip}/>",
            coords.trim_end(),
            stroke.colour,
            num(stroke.width)
        );
    }

    /// `text` with its baseline at `(x, y)`; sub- and superscripts as `<tspan>`s shifted by
    /// `dy` (which every SVG viewer and resvg follow) and set smaller.
    pub fn text(&mut self, (x, y): (f64, f64), text: &Text, font: Font) {
        let anchor = match font.anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let weight = if font.bold {
            " font-weight=\"bold\""
        } else {
            ""
        };
        let rotate = if font.rotate == 0.0 {
            String::new()
        } else {
            format!(
                " transform=\"rotate({} {} {})\"",
                num(font.rotate),
                num(x),
                num(y)
            )
        };
        let _ = write!(
            self.out,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\"{weight}{rotate} \
             fill=\"#000000\" xml:space=\"preserve\">",
            num(x),
            num(y),
            num(font.px)
        );
        let mut offset = 0.0;
        for span in &text.spans {
            let target = match span.shift {
                Shift::Normal => 0.0,
                Shift::Sub => SUB_DROP * font.px,
                Shift::Super => -SUPER_RISE * font.px,
            };
            let size = if span.shift == Shift::Normal {
                String::new()
            } else {
                format!(" font-size=\"{}\"", num(font.px * SCRIPT_SCALE))
            };
            let dy = target - offset;
            offset = target;
            if dy == 0.0 && size.is_empty() {
                self.out.push_str(&escape(&span.text));
            } else {
                let _ = write!(
                    self.out,
                    "<tspan dy=\"{}\"{size}>{}</tspan>",
                    num(dy),
                    escape(&span.text)
                );
            }
        }
        self.out.push_str("</text>\n");
    }
}

#[cfg(test)]
mod tests {
    use super::{Font, Svg, num};
    use crate::plot::text::Text;

    #[test]
    fn numbers_keep_two_decimals_at_most() {
        assert_eq!(num(12.0), "12");
        assert_eq!(num(12.345), "12.35");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-0.001), "0");
    }

    #[test]
    fn a_subscript_is_a_lowered_smaller_tspan_and_the_rest_returns() {
        let mut svg = Svg::new(100, 100);
        svg.text((10.0, 20.0), &Text::markup("k_b = 1 & 2"), Font::new(20.0));
        let doc = svg.finish();
        assert!(
            doc.contains(
                "k<tspan dy=\"5\" font-size=\"14\">b</tspan><tspan dy=\"-5\"> = 1 &amp; 2</tspan>"
            ),
            "{doc}"
        );
    }
}
