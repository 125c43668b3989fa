//! Strict access to an element's attributes and children: every attribute and child the typed
//! layer takes is ticked off, and whatever is left over is reported as unknown, by name.

use super::dom::Element;
use crate::error::read::{ReadError, ReadErrorKind};
use crate::lexical::Lexical;

/// The attributes of one element, taken one by one.
pub(crate) struct Attrs<'e> {
    element: &'e Element,
    taken: Vec<bool>,
}

impl<'e> Attrs<'e> {
    pub(crate) fn new(element: &'e Element) -> Self {
        Self {
            element,
            taken: vec![false; element.attributes.len()],
        }
    }

    fn error(&self, kind: ReadErrorKind) -> ReadError {
        ReadError::new(self.element.line, kind)
    }

    /// The raw text of an attribute, if present.
    pub(crate) fn text(&mut self, name: &str) -> Option<&'e str> {
        let position = self
            .element
            .attributes
            .iter()
            .position(|(k, _)| k == name)?;
        if let Some(taken) = self.taken.get_mut(position) {
            *taken = true;
        }
        self.element
            .attributes
            .get(position)
            .map(|(_, v)| v.as_str())
    }

    /// An optional attribute parsed into its type.
    pub(crate) fn get<T: Lexical>(&mut self, name: &str) -> Result<Option<T>, ReadError> {
        let Some(text) = self.text(name) else {
            return Ok(None);
        };
        match T::parse_xml(text) {
            Some(value) => Ok(Some(value)),
            None => Err(self.error(ReadErrorKind::InvalidValue {
                element: self.element.name.clone(),
                attribute: name.to_owned(),
                value: text.to_owned(),
                expected: T::expected(),
            })),
        }
    }

    /// A required attribute parsed into its type.
    pub(crate) fn required<T: Lexical>(&mut self, name: &str) -> Result<T, ReadError> {
        self.get(name)?.ok_or_else(|| {
            self.error(ReadErrorKind::MissingAttribute {
                element: self.element.name.clone(),
                attribute: name.to_owned(),
            })
        })
    }

    /// A boolean capability flag, false when absent (every FMI 2.0 flag defaults to false).
    pub(crate) fn flag(&mut self, name: &str) -> Result<bool, ReadError> {
        Ok(self.get(name)?.unwrap_or(false))
    }

    /// Fails on the first attribute nobody took, and on text where none belongs. Namespace
    /// declarations and `xsi:` attributes (schema locations) are XML machinery, not FMI
    /// attributes, and are let through.
    pub(crate) fn finish(self) -> Result<(), ReadError> {
        let leftover = self
            .element
            .attributes
            .iter()
            .zip(&self.taken)
            .find(|((key, _), taken)| {
                !**taken && !key.starts_with("xmlns") && !key.starts_with("xsi:")
            });
        if let Some(((key, _), _)) = leftover {
            return Err(self.error(ReadErrorKind::UnknownAttribute {
                element: self.element.name.clone(),
                attribute: key.clone(),
            }));
        }
        if self.element.has_text {
            return Err(self.error(ReadErrorKind::UnexpectedText {
                element: self.element.name.clone(),
            }));
        }
        Ok(())
    }
}

/// The child elements of one element, taken by name in whatever order they appear.
pub(crate) struct Children<'e> {
    element: &'e Element,
    taken: Vec<bool>,
}

impl<'e> Children<'e> {
    pub(crate) fn new(element: &'e Element) -> Self {
        Self {
            element,
            taken: vec![false; element.children.len()],
        }
    }

    /// Every child with this name, in document order.
    pub(crate) fn all(&mut self, name: &str) -> Vec<&'e Element> {
        let mut found = Vec::new();
        for (child, taken) in self.element.children.iter().zip(self.taken.iter_mut()) {
            if child.name == name {
                *taken = true;
                found.push(child);
            }
        }
        found
    }

    /// The child with this name, if any; a second one is an error.
    pub(crate) fn one(&mut self, name: &str) -> Result<Option<&'e Element>, ReadError> {
        let found = self.all(name);
        if let Some(second) = found.get(1) {
            return Err(ReadError::new(
                second.line,
                ReadErrorKind::DuplicateElement {
                    element: self.element.name.clone(),
                    child: name.to_owned(),
                },
            ));
        }
        Ok(found.first().copied())
    }

    /// The child with this name, which must be there exactly once.
    pub(crate) fn required(&mut self, name: &str) -> Result<&'e Element, ReadError> {
        self.one(name)?.ok_or_else(|| {
            ReadError::new(
                self.element.line,
                ReadErrorKind::MissingElement {
                    element: self.element.name.clone(),
                    child: name.to_owned(),
                },
            )
        })
    }

    /// Fails on the first child nobody took.
    pub(crate) fn finish(self) -> Result<(), ReadError> {
        let leftover = self
            .element
            .children
            .iter()
            .zip(&self.taken)
            .find(|(_, taken)| !**taken);
        match leftover {
            Some((child, _)) => Err(ReadError::new(
                child.line,
                ReadErrorKind::UnknownElement {
                    element: self.element.name.clone(),
                    child: child.name.clone(),
                },
            )),
            None => Ok(()),
        }
    }
}
