//! Writing vendor annotations: `<Tool>` elements, their content verbatim.

use crate::types::annotation::Tool;
use crate::xml::emit::{Emitter, Tag};

/// One `<Tool>` element.
pub(super) fn tool(out: &mut Emitter, t: &Tool) {
    out.verbatim(Tag::new("Tool").attr("name", &t.name), &t.content, &t.name);
}
