//! The one font of every figure, DejaVu Sans, compiled into the binary (the `dejavu` crate): the
//! layout measures text with it (skrifa) and the rasteriser draws with it (a fontdb database
//! holding only these faces), so a fresh machine without any system font draws the same PNG.

use std::collections::HashMap;
use std::sync::{Arc, LazyLock};

use resvg::usvg::fontdb::Database;
use skrifa::instance::{LocationRef, Size};
use skrifa::{FontRef, MetadataProvider};

/// The family the SVG asks for; viewers without DejaVu fall back to their sans-serif.
pub const FAMILY: &str = "DejaVu Sans, sans-serif";

/// The faces for the rasteriser: DejaVu Sans regular and bold, also as "sans-serif".
pub fn database() -> Arc<Database> {
    static DB: LazyLock<Arc<Database>> = LazyLock::new(|| {
        let mut db = Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    });
    Arc::clone(&DB)
}

/// Advance widths of one face at 1 px, per character.
struct Widths {
    table: HashMap<char, f32>,
    /// Em width assumed for characters outside the table (Greek, symbols): the layout only
    /// needs widths for margins and legend boxes, so an estimate does.
    fallback: f32,
}

impl Widths {
    fn of(bytes: &[u8]) -> Self {
        let mut table = HashMap::new();
        let Ok(font) = FontRef::new(bytes) else {
            // A compiled-in font that does not parse is a build defect; estimate instead.
            return Self {
                table,
                fallback: 0.6,
            };
        };
        let charmap = font.charmap();
        let metrics = font.glyph_metrics(Size::new(1.0), LocationRef::default());
        // Printable ASCII, Latin-1 and the few signs figures use.
        let wanted = (' '..='~')
            .chain('\u{a0}'..='\u{ff}')
            .chain(['−', '²', '³', '·', '…', '–', '—', '°', 'µ']);
        for c in wanted {
            if let Some(width) = charmap.map(c).and_then(|g| metrics.advance_width(g)) {
                table.insert(c, width);
            }
        }
        Self {
            table,
            fallback: 0.6,
        }
    }

    fn width(&self, text: &str, px: f64) -> f64 {
        let em: f32 = text
            .chars()
            .map(|c| *self.table.get(&c).unwrap_or(&self.fallback))
            .sum();
        f64::from(em) * px
    }
}

/// The width in px of `text` set in DejaVu Sans at `px` (bold or not), without kerning.
pub fn text_width(text: &str, px: f64, bold: bool) -> f64 {
    static REGULAR: LazyLock<Widths> = LazyLock::new(|| Widths::of(dejavu::sans::regular()));
    static BOLD: LazyLock<Widths> = LazyLock::new(|| Widths::of(dejavu::sans::bold()));
    if bold { &BOLD } else { &REGULAR }.width(text, px)
}

#[cfg(test)]
mod tests {
    use super::text_width;

    #[test]
    fn widths_are_dejavu_s() {
        // DejaVu Sans: "0" advances 1303/2048 em, space 651/2048 em.
        assert!((text_width("0", 2048.0, false) - 1303.0).abs() < 1e-3);
        assert!((text_width(" ", 2048.0, false) - 651.0).abs() < 1e-3);
        assert!(text_width("Wide", 16.0, true) > text_width("Wide", 16.0, false));
    }
}
