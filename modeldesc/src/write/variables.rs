//! Writing ModelVariables.

use crate::types::variable::{RealAttributes, ScalarVariable, VariableKind};
use crate::xml::emit::{Emitter, Tag};

use super::annotation::tool;

pub(super) fn scalar_variable(out: &mut Emitter, v: &ScalarVariable) {
    out.open(
        Tag::new("ScalarVariable")
            .attr("name", &v.name)
            .attr("valueReference", &v.value_reference)
            .opt("description", v.description.as_ref())
            .opt("causality", v.causality.as_ref())
            .opt("variability", v.variability.as_ref())
            .opt("initial", v.initial.as_ref())
            .opt(
                "canHandleMultipleSetPerTimeInstant",
                v.can_handle_multiple_set_per_time_instant.as_ref(),
            ),
    );
    out.empty(kind(&v.kind));
    out.list("Annotations", &v.annotations, tool);
    out.close("ScalarVariable");
}

fn kind(kind: &VariableKind) -> Tag {
    match kind {
        VariableKind::Real(r) => real(r),
        VariableKind::Integer(i) => Tag::new("Integer")
            .opt("declaredType", i.declared_type.as_ref())
            .opt("quantity", i.quantity.as_ref())
            .opt("min", i.min.as_ref())
            .opt("max", i.max.as_ref())
            .opt("start", i.start.as_ref()),
        VariableKind::Boolean(b) => Tag::new("Boolean")
            .opt("declaredType", b.declared_type.as_ref())
            .opt("start", b.start.as_ref()),
        VariableKind::String(s) => Tag::new("String")
            .opt("declaredType", s.declared_type.as_ref())
            .opt("start", s.start.as_ref()),
        VariableKind::Enumeration(e) => Tag::new("Enumeration")
            .attr("declaredType", &e.declared_type)
            .opt("quantity", e.quantity.as_ref())
            .opt("min", e.min.as_ref())
            .opt("max", e.max.as_ref())
            .opt("start", e.start.as_ref()),
    }
}

fn real(r: &RealAttributes) -> Tag {
    Tag::new("Real")
        .opt("declaredType", r.declared_type.as_ref())
        .opt("quantity", r.quantity.as_ref())
        .opt("unit", r.unit.as_ref())
        .opt("displayUnit", r.display_unit.as_ref())
        .opt("relativeQuantity", r.relative_quantity.as_ref())
        .opt("min", r.min.as_ref())
        .opt("max", r.max.as_ref())
        .opt("nominal", r.nominal.as_ref())
        .opt("unbounded", r.unbounded.as_ref())
        .opt("start", r.start.as_ref())
        .opt("derivative", r.derivative.as_ref())
        .opt("reinit", r.reinit.as_ref())
}
