//! Text of a figure with subscripts and superscripts: `k_b` in a caption is drawn as k with a
//! lowered, smaller b. Variable names and file names keep their underscores: only text built
//! with [`Text::markup`] is read as markup.

/// Where a run of text sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shift {
    Normal,
    Sub,
    Super,
}

/// A run of characters on one baseline.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Span {
    pub text: String,
    pub shift: Shift,
}

/// A label, title or legend entry.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Text {
    pub spans: Vec<Span>,
}

/// Sub- and superscripts are this much of the font size ...
pub const SCRIPT_SCALE: f64 = 0.7;
/// ... and sit this much of the font size below (sub) or above (super) the baseline.
pub const SUB_DROP: f64 = 0.25;
pub const SUPER_RISE: f64 = 0.4;

impl Text {
    /// `text` as it is, underscores included.
    pub fn plain(text: &str) -> Self {
        let mut out = Self::default();
        out.push(text, Shift::Normal);
        out
    }

    /// `text` read as markup, as LaTeX has it: `_x` lowers the one character x, `_{...}` the
    /// braced text, `^` likewise raises; `\_` and `\^` are the characters themselves. An `_` or
    /// `^` with nothing after it (or a space) is kept as it is.
    pub fn markup(text: &str) -> Self {
        let mut out = Self::default();
        let mut chars = text.chars().peekable();
        let mut normal = String::new();
        while let Some(c) = chars.next() {
            let shift = match c {
                '\\' if matches!(chars.peek(), Some('_' | '^')) => {
                    normal.extend(chars.next());
                    continue;
                }
                '_' => Shift::Sub,
                '^' => Shift::Super,
                _ => {
                    normal.push(c);
                    continue;
                }
            };
            let script: String = match chars.peek().copied() {
                Some('{') => {
                    chars.next();
                    chars.by_ref().take_while(|c| *c != '}').collect()
                }
                Some(next) if !next.is_whitespace() => {
                    chars.next();
                    next.to_string()
                }
                _ => String::new(),
            };
            if script.is_empty() {
                normal.push(c);
                continue;
            }
            out.push(&std::mem::take(&mut normal), Shift::Normal);
            out.push(&script, shift);
        }
        out.push(&normal, Shift::Normal);
        out
    }

    /// Appends `text` on `shift`, merged with the last span where it shares its baseline.
    pub fn push(&mut self, text: &str, shift: Shift) {
        if text.is_empty() {
            return;
        }
        match self.spans.last_mut() {
            Some(last) if last.shift == shift => last.text.push_str(text),
            _ => self.spans.push(Span {
                text: text.to_owned(),
                shift,
            }),
        }
    }

    /// Appends another text.
    pub fn append(&mut self, other: &Text) {
        for span in &other.spans {
            self.push(&span.text, span.shift);
        }
    }

    /// The characters without their placement (for messages and searches).
    pub fn to_plain_string(&self) -> String {
        self.spans.iter().map(|s| s.text.as_str()).collect()
    }

    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    /// The width in px when set at `px` (bold or not).
    pub fn width(&self, px: f64, bold: bool) -> f64 {
        self.spans
            .iter()
            .map(|s| {
                let size = if s.shift == Shift::Normal {
                    px
                } else {
                    px * SCRIPT_SCALE
                };
                super::font::text_width(&s.text, size, bold)
            })
            .sum()
    }

    /// Breaks the text at spaces into lines no wider than `width` px (a longer word stays whole
    /// on its own line). A word that starts with `=` stays with the word before it, so
    /// "k_b =-7000" is not torn apart.
    pub fn wrap(&self, width: f64, px: f64, bold: bool) -> Vec<Text> {
        let mut lines: Vec<Text> = Vec::new();
        let mut current = Text::default();
        for word in self.words() {
            let mut candidate = current.clone();
            if !candidate.is_empty() {
                candidate.push(" ", Shift::Normal);
            }
            candidate.append(&word);
            if current.is_empty() || candidate.width(px, bold) <= width {
                current = candidate;
            } else {
                lines.push(std::mem::replace(&mut current, word));
            }
        }
        if !current.is_empty() {
            lines.push(current);
        }
        lines
    }

    /// The words: runs between spaces of normal text (a script never ends a word); a word
    /// that starts with `=` is one with the word before it.
    fn words(&self) -> Vec<Text> {
        let mut words: Vec<Text> = Vec::new();
        for word in self.bare_words() {
            match words.last_mut() {
                Some(last) if word.to_plain_string().starts_with('=') => {
                    last.push(" ", Shift::Normal);
                    last.append(&word);
                }
                _ => words.push(word),
            }
        }
        words
    }

    fn bare_words(&self) -> Vec<Text> {
        let mut words = Vec::new();
        let mut word = Text::default();
        for span in &self.spans {
            if span.shift != Shift::Normal {
                word.push(&span.text, span.shift);
                continue;
            }
            let mut parts = span.text.split(' ').peekable();
            while let Some(part) = parts.next() {
                word.push(part, Shift::Normal);
                if parts.peek().is_some() && !word.is_empty() {
                    words.push(std::mem::take(&mut word));
                }
            }
        }
        if !word.is_empty() {
            words.push(word);
        }
        words
    }
}

#[cfg(test)]
mod tests {
    use super::{Shift, Span, Text};

    fn span(text: &str, shift: Shift) -> Span {
        Span {
            text: text.to_owned(),
            shift,
        }
    }

    #[test]
    fn markup_lowers_one_character_or_a_braced_group() {
        assert_eq!(
            Text::markup("k_b =-15000, k_{max}").spans,
            [
                span("k", Shift::Normal),
                span("b", Shift::Sub),
                span(" =-15000, k", Shift::Normal),
                span("max", Shift::Sub),
            ]
        );
        assert_eq!(
            Text::markup("m/s^2").spans,
            [span("m/s", Shift::Normal), span("2", Shift::Super)]
        );
    }

    #[test]
    fn escapes_and_lone_marks_stay_characters() {
        assert_eq!(Text::markup(r"a\_b c_ d^").to_plain_string(), "a_b c_ d^");
        assert_eq!(Text::markup(r"a\_b c_ d^").spans.len(), 1);
        assert_eq!(
            Text::plain("zs_ddot").spans,
            [span("zs_ddot", Shift::Normal)]
        );
    }

    #[test]
    fn wrapping_keeps_scripts_in_their_word() {
        let text = Text::markup("Skyhook at k_b =-15000 and k_b =-7000");
        let lines = text.wrap(150.0, 20.0, false);
        assert!(lines.len() > 1);
        let joined: Vec<String> = lines.iter().map(Text::to_plain_string).collect();
        assert_eq!(joined.join(" "), "Skyhook at kb =-15000 and kb =-7000");
        assert!(lines.iter().all(|l| l.width(20.0, false) <= 150.0));
        assert!(
            lines
                .iter()
                .any(|l| l.spans.contains(&span("b", Shift::Sub)))
        );
        assert!(
            lines.iter().all(|l| !l.to_plain_string().starts_with('=')),
            "{joined:?}"
        );
    }
}
