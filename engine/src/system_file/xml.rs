//! Reading an XML system file with roxmltree: elements by local name (the SSP and OSP
//! namespaces are not checked element by element, so a file with an unusual prefix still
//! reads), attributes that must be there, numbers, and the line of every element for errors.

use std::path::{Path, PathBuf};

use roxmltree::{Document, Node};

use super::error::SystemFileError;

/// The text of the file at `path`; `what` names the file in the error.
pub(super) fn read_text(path: &Path, what: &str) -> Result<String, SystemFileError> {
    std::fs::read_to_string(path).map_err(|e| SystemFileError {
        file: path.to_path_buf(),
        line: 0,
        message: format!("cannot read the {what}: {e}"),
    })
}

/// `text` (of the file at `path`) parsed, a syntax error located at its line.
pub(super) fn parse<'t>(path: &Path, text: &'t str) -> Result<Document<'t>, SystemFileError> {
    Document::parse(text).map_err(|e| SystemFileError {
        file: path.to_path_buf(),
        line: e.pos().row as usize,
        message: format!("not well-formed XML: {e}"),
    })
}

/// A parsed file and its name, to locate errors.
pub(super) struct Xml<'a> {
    pub file: PathBuf,
    pub doc: &'a Document<'a>,
}

impl<'a> Xml<'a> {
    pub fn new(file: &Path, doc: &'a Document<'a>) -> Self {
        Self {
            file: file.to_path_buf(),
            doc,
        }
    }

    /// The 1-based line an element starts on.
    pub fn line(&self, node: Node) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
    }

    pub fn error(&self, node: Node, message: impl Into<String>) -> SystemFileError {
        SystemFileError {
            file: self.file.clone(),
            line: self.line(node),
            message: message.into(),
        }
    }

    /// An attribute the element must have.
    pub fn required<'n>(&self, node: Node<'n, 'n>, name: &str) -> Result<&'n str, SystemFileError> {
        node.attribute(name).ok_or_else(|| {
            self.error(
                node,
                format!("<{}> has no `{name}` attribute", node.tag_name().name()),
            )
        })
    }

    /// A number attribute, if present.
    pub fn number(&self, node: Node, name: &str) -> Result<Option<f64>, SystemFileError> {
        node.attribute(name)
            .map(|text| self.parse_number(node, name, text))
            .transpose()
    }

    pub fn parse_number(&self, node: Node, what: &str, text: &str) -> Result<f64, SystemFileError> {
        let value: f64 = text.trim().parse().map_err(|_| {
            self.error(
                node,
                format!(
                    "<{}> {what} = {text:?} is not a number",
                    node.tag_name().name()
                ),
            )
        })?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(
                node,
                format!("<{}> {what} must be finite", node.tag_name().name()),
            ))
        }
    }

    /// A boolean attribute (`true`/`false`/`1`/`0`, as XML Schema writes them), if present.
    pub fn boolean(&self, node: Node, name: &str) -> Result<Option<bool>, SystemFileError> {
        node.attribute(name)
            .map(|text| self.parse_boolean(node, name, text))
            .transpose()
    }

    pub fn parse_boolean(
        &self,
        node: Node,
        what: &str,
        text: &str,
    ) -> Result<bool, SystemFileError> {
        match text.trim() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            _ => Err(self.error(
                node,
                format!(
                    "<{}> {what} = {text:?} is not a boolean",
                    node.tag_name().name()
                ),
            )),
        }
    }
}

/// The element children of `node` whose local name is `name`.
pub(super) fn children<'a, 'i>(
    node: Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The first element child named `name`.
pub(super) fn child<'a, 'i>(node: Node<'a, 'i>, name: &'a str) -> Option<Node<'a, 'i>> {
    children(node, name).next()
}

/// Every element child.
pub(super) fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(Node::is_element)
}

/// The text of `node`, trimmed.
pub(super) fn text<'a>(node: Node<'a, '_>) -> &'a str {
    node.text().map_or("", str::trim)
}
