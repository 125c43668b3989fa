//! How series are told apart: each of up to eight series of a panel has its own colour and its
//! own dash pattern, all drawn with the same width, so two series stay apart in grey print and
//! for readers with a colour-vision deficiency, and a series drawn over an identical one still
//! shows the one below through its gaps.

/// Stroke width of every series, px.
pub const LINE_WIDTH: f64 = 2.0;

/// The colours, in order: Okabe-Ito's (distinct for the common colour-vision deficiencies)
/// without its yellow, which is too light on white, then black and Paul Tol's wine.
pub const PALETTE: [[u8; 3]; 8] = [
    [0, 114, 178],   // blue
    [213, 94, 0],    // vermillion
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [230, 159, 0],   // orange
    [86, 180, 233],  // sky blue
    [0, 0, 0],       // black
    [136, 34, 85],   // wine
];

/// Dash patterns (on, off, ... in px at [`LINE_WIDTH`]); empty is solid. Each differs from
/// every other in its rhythm, not only its scale.
pub const DASHES: [&[f64]; 8] = [
    &[],
    &[10.0, 5.0],
    &[12.0, 4.0, 2.0, 4.0],
    &[2.0, 3.0],
    &[20.0, 6.0],
    &[12.0, 4.0, 2.0, 4.0, 2.0, 4.0],
    &[5.0, 4.0],
    &[20.0, 5.0, 6.0, 5.0],
];

/// Series a panel can tell apart.
pub const MAX_SERIES: usize = PALETTE.len();

/// The colour of series `index` of a panel (repeats after [`MAX_SERIES`]).
pub fn colour(index: usize) -> [u8; 3] {
    PALETTE[index % PALETTE.len()]
}

/// The dash pattern of series `index` of a panel.
pub fn dash(index: usize) -> &'static [f64] {
    DASHES[index % DASHES.len()]
}

/// "#RRGGBB".
pub fn hex(colour: [u8; 3]) -> String {
    format!("#{:02X}{:02X}{:02X}", colour[0], colour[1], colour[2])
}

#[cfg(test)]
mod tests {
    use super::{DASHES, PALETTE};

    #[test]
    fn every_series_has_its_own_colour_and_dash() {
        for i in 0..PALETTE.len() {
            for j in 0..i {
                assert_ne!(PALETTE[i], PALETTE[j]);
                assert_ne!(DASHES[i], DASHES[j]);
            }
        }
    }

    #[test]
    fn every_colour_stands_out_on_white() {
        // WCAG relative luminance below 0.5: none as light as Okabe-Ito's yellow (0.78).
        let linear = |c: u8| {
            let c = f64::from(c) / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        for [r, g, b] in PALETTE {
            let l = 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
            assert!(l < 0.5, "{r} {g} {b}: {l}");
        }
    }
}
