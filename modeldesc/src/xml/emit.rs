//! An indenting XML emitter: two spaces per level, one element per line, attributes in the
//! order given, values escaped so that any string survives a parse.
//!
//! The first fault (a character XML cannot carry, vendor content that is not well-formed) is
//! recorded and returned at the end, so the writing code reads as a plain description of the
//! document.

use crate::error::write::WriteError;
use crate::lexical::Lexical;

/// A start tag being assembled.
pub struct Tag {
    name: &'static str,
    attributes: Vec<(&'static str, String)>,
}

impl Tag {
    pub fn new(name: &'static str) -> Self {
        Self {
            name,
            attributes: Vec::new(),
        }
    }

    /// An attribute that is always written.
    pub fn attr(mut self, key: &'static str, value: &impl Lexical) -> Self {
        self.attributes.push((key, value.to_xml()));
        self
    }

    /// An attribute written only when present.
    pub fn opt<T: Lexical>(self, key: &'static str, value: Option<&T>) -> Self {
        match value {
            Some(value) => self.attr(key, value),
            None => self,
        }
    }

    /// A value written only when it differs from the standard's default, so that defaults stay
    /// implicit and a read-then-write gives back the same text.
    pub fn unless<T: Lexical + PartialEq>(self, key: &'static str, value: &T, default: &T) -> Self {
        if value == default {
            self
        } else {
            self.attr(key, value)
        }
    }
}

/// The document being written.
pub struct Emitter {
    out: String,
    depth: usize,
    fault: Option<WriteError>,
}

impl Default for Emitter {
    fn default() -> Self {
        Self::new()
    }
}

impl Emitter {
    pub fn new() -> Self {
        Self {
            out: "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n".to_owned(),
            depth: 0,
            fault: None,
        }
    }

    /// `<name ...>` followed by children; close with [`Emitter::close`].
    pub fn open(&mut self, tag: Tag) {
        self.start_tag(&tag, ">");
        self.out.push('\n');
        self.depth += 1;
    }

    pub fn close(&mut self, name: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        self.out.push_str("</");
        self.out.push_str(name);
        self.out.push_str(">\n");
    }

    /// `<name .../>`.
    pub fn empty(&mut self, tag: Tag) {
        self.start_tag(&tag, "/>");
        self.out.push('\n');
    }

    /// An element whose content is raw XML, written verbatim on the same line as its tags so
    /// that reading it back gives exactly the same content.
    pub fn verbatim(&mut self, tag: Tag, content: &str, owner: &str) {
        if content.is_empty() {
            return self.empty(tag);
        }
        if let Err(reason) = check_well_formed(tag.name, content) {
            self.fail(WriteError::Annotation {
                tool: owner.to_owned(),
                reason,
            });
        }
        self.start_tag(&tag, ">");
        self.out.push_str(content);
        self.out.push_str("</");
        self.out.push_str(tag.name);
        self.out.push_str(">\n");
    }

    /// A list element with its items, or nothing at all when there are no items (the XSD
    /// forbids empty lists such as `<Outputs/>`).
    pub fn list<T>(&mut self, name: &'static str, items: &[T], item: fn(&mut Emitter, &T)) {
        if items.is_empty() {
            return;
        }
        self.open(Tag::new(name));
        for each in items {
            item(self, each);
        }
        self.close(name);
    }

    pub fn finish(self) -> Result<String, WriteError> {
        match self.fault {
            Some(fault) => Err(fault),
            None => Ok(self.out),
        }
    }

    fn start_tag(&mut self, tag: &Tag, end: &str) {
        self.indent();
        self.out.push('<');
        self.out.push_str(tag.name);
        for (key, value) in &tag.attributes {
            self.out.push(' ');
            self.out.push_str(key);
            self.out.push_str("=\"");
            if let Err(code) = escape_into(&mut self.out, value) {
                let context = format!("attribute \"{key}\" of <{}>", tag.name);
                self.fail(WriteError::IllegalCharacter { context, code });
            }
            self.out.push('"');
        }
        self.out.push_str(end);
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    fn fail(&mut self, fault: WriteError) {
        self.fault.get_or_insert(fault);
    }
}

/// Escapes an attribute value. Whitespace other than the space is written as a character
/// reference, because a parser normalises literal tabs and newlines in attributes to spaces.
/// Fails with the code point of a character XML 1.0 cannot represent at all.
fn escape_into(out: &mut String, value: &str) -> Result<(), u32> {
    let mut result = Ok(());
    for ch in value.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if is_xml_char(c) => out.push(c),
            c => {
                result = result.and(Err(u32::from(c)));
            }
        }
    }
    result
}

/// The Char production of XML 1.0.
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}')
        || c >= '\u{10000}'
}

/// Checks that `<name>content</name>` parses as one element whose inside is exactly `content`,
/// which is what the reader will do with it.
fn check_well_formed(name: &str, content: &str) -> Result<(), String> {
    use quick_xml::Reader;
    use quick_xml::events::Event;
    let document = format!("<{name}>{content}</{name}>");
    let mut reader = Reader::from_str(&document);
    let Ok(Event::Start(start)) = reader.read_event() else {
        return Err("cannot be wrapped in its element".to_owned());
    };
    let span = reader
        .read_to_end(start.name())
        .map_err(|e| e.to_string())?;
    let expected = name.len() as u64 + 2;
    if span.start != expected || span.end != expected + content.len() as u64 {
        return Err(format!("it closes </{name}> early"));
    }
    match reader.read_event() {
        Ok(Event::Eof) => Ok(()),
        Ok(_) => Err(format!("it closes </{name}> early")),
        Err(e) => Err(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_attribute_whitespace() {
        let mut out = String::new();
        assert_eq!(escape_into(&mut out, "a<b & \"c\"\n\td"), Ok(()));
        assert_eq!(out, "a&lt;b &amp; &quot;c&quot;&#10;&#9;d");
        assert_eq!(escape_into(&mut String::new(), "bell\u{7}"), Err(7));
    }

    #[test]
    fn vendor_content_must_stay_inside_its_element() {
        assert!(check_well_formed("Tool", "<a x=\"1\"><b/></a> text").is_ok());
        assert!(check_well_formed("Tool", "<a>").is_err());
        assert!(check_well_formed("Tool", "</Tool><Tool>").is_err());
    }
}
