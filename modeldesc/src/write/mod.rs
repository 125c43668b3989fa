//! Writing modelDescription.xml in the XSD's element order, defaults left implicit, and empty
//! list elements left out (the XSD forbids e.g. an empty `<Outputs/>`).

mod annotation;
pub use crate::error::write as error;
mod variables;

use crate::types::interface::{CoSimulation, ModelExchange, SourceFile};
use crate::types::model::{Category, DefaultExperiment, ModelDescription};
use crate::types::simple_type::{SimpleType, SimpleTypeKind};
use crate::types::structure::{ModelStructure, Unknown};
use crate::types::units::Unit;
use crate::xml::emit::{Emitter, Tag};
use annotation::tool;
pub use error::WriteError;

/// Writes a description as a pretty-printed UTF-8 document.
pub fn write(md: &ModelDescription) -> Result<String, WriteError> {
    let mut out = Emitter::new();
    out.open(root_tag(md));
    if let Some(me) = &md.model_exchange {
        model_exchange(&mut out, me);
    }
    if let Some(cs) = &md.co_simulation {
        co_simulation(&mut out, cs);
    }
    if let Some(units) = md.unit_definitions.as_deref().filter(|u| !u.is_empty()) {
        unit_definitions(&mut out, units);
    }
    out.list("TypeDefinitions", &md.type_definitions, simple_type);
    out.list("LogCategories", &md.log_categories, category);
    if let Some(experiment) = &md.default_experiment {
        default_experiment(&mut out, experiment);
    }
    out.list("VendorAnnotations", &md.vendor_annotations, tool);
    if md.model_variables.is_empty() {
        out.empty(Tag::new("ModelVariables"));
    } else {
        out.list(
            "ModelVariables",
            &md.model_variables,
            variables::scalar_variable,
        );
    }
    model_structure(&mut out, &md.model_structure);
    out.close("fmiModelDescription");
    out.finish()
}

fn root_tag(md: &ModelDescription) -> Tag {
    Tag::new("fmiModelDescription")
        .attr("fmiVersion", &md.fmi_version)
        .attr("modelName", &md.model_name)
        .attr("guid", &md.guid)
        .opt("description", md.description.as_ref())
        .opt("author", md.author.as_ref())
        .opt("version", md.version.as_ref())
        .opt("copyright", md.copyright.as_ref())
        .opt("license", md.license.as_ref())
        .opt("generationTool", md.generation_tool.as_ref())
        .opt(
            "generationDateAndTime",
            md.generation_date_and_time.as_ref(),
        )
        .opt(
            "variableNamingConvention",
            md.variable_naming_convention.as_ref(),
        )
        .opt(
            "numberOfEventIndicators",
            md.number_of_event_indicators.as_ref(),
        )
}

fn co_simulation(out: &mut Emitter, cs: &CoSimulation) {
    let tag = Tag::new("CoSimulation")
        .attr("modelIdentifier", &cs.model_identifier)
        .unless("needsExecutionTool", &cs.needs_execution_tool, &false)
        .unless(
            "canHandleVariableCommunicationStepSize",
            &cs.can_handle_variable_communication_step_size,
            &false,
        )
        .unless("canInterpolateInputs", &cs.can_interpolate_inputs, &false)
        .unless(
            "maxOutputDerivativeOrder",
            &cs.max_output_derivative_order,
            &0,
        )
        .unless("canRunAsynchronuously", &cs.can_run_asynchronuously, &false)
        .unless(
            "canBeInstantiatedOnlyOncePerProcess",
            &cs.can_be_instantiated_only_once_per_process,
            &false,
        )
        .unless(
            "canNotUseMemoryManagementFunctions",
            &cs.can_not_use_memory_management_functions,
            &false,
        )
        .unless(
            "canGetAndSetFMUstate",
            &cs.can_get_and_set_fmu_state,
            &false,
        )
        .unless("canSerializeFMUstate", &cs.can_serialize_fmu_state, &false)
        .unless(
            "providesDirectionalDerivative",
            &cs.provides_directional_derivative,
            &false,
        );
    interface(out, "CoSimulation", tag, &cs.source_files);
}

fn model_exchange(out: &mut Emitter, me: &ModelExchange) {
    let tag = Tag::new("ModelExchange")
        .attr("modelIdentifier", &me.model_identifier)
        .unless("needsExecutionTool", &me.needs_execution_tool, &false)
        .unless(
            "completedIntegratorStepNotNeeded",
            &me.completed_integrator_step_not_needed,
            &false,
        )
        .unless(
            "canBeInstantiatedOnlyOncePerProcess",
            &me.can_be_instantiated_only_once_per_process,
            &false,
        )
        .unless(
            "canNotUseMemoryManagementFunctions",
            &me.can_not_use_memory_management_functions,
            &false,
        )
        .unless(
            "canGetAndSetFMUstate",
            &me.can_get_and_set_fmu_state,
            &false,
        )
        .unless("canSerializeFMUstate", &me.can_serialize_fmu_state, &false)
        .unless(
            "providesDirectionalDerivative",
            &me.provides_directional_derivative,
            &false,
        );
    interface(out, "ModelExchange", tag, &me.source_files);
}

fn interface(out: &mut Emitter, name: &'static str, tag: Tag, files: &[SourceFile]) {
    if files.is_empty() {
        return out.empty(tag);
    }
    out.open(tag);
    out.list("SourceFiles", files, |out, file| {
        out.empty(Tag::new("File").attr("name", &file.name));
    });
    out.close(name);
}

fn unit_definitions(out: &mut Emitter, units: &[Unit]) {
    out.list("UnitDefinitions", units, |out, unit| {
        let tag = Tag::new("Unit").attr("name", &unit.name);
        if unit.base_unit.is_none() && unit.display_units.is_empty() {
            return out.empty(tag);
        }
        out.open(tag);
        if let Some(b) = &unit.base_unit {
            let exponents = [
                ("kg", b.kg),
                ("m", b.m),
                ("s", b.s),
                ("A", b.a),
                ("K", b.k),
                ("mol", b.mol),
                ("cd", b.cd),
                ("rad", b.rad),
            ];
            let tag = exponents
                .iter()
                .fold(Tag::new("BaseUnit"), |t, (k, v)| t.unless(k, v, &0));
            out.empty(
                tag.unless("factor", &b.factor, &1.0)
                    .unless("offset", &b.offset, &0.0),
            );
        }
        for d in &unit.display_units {
            let tag = Tag::new("DisplayUnit").attr("name", &d.name);
            out.empty(
                tag.unless("factor", &d.factor, &1.0)
                    .unless("offset", &d.offset, &0.0),
            );
        }
        out.close("Unit");
    });
}

fn simple_type(out: &mut Emitter, t: &SimpleType) {
    let tag = Tag::new("SimpleType")
        .attr("name", &t.name)
        .opt("description", t.description.as_ref());
    out.open(tag);
    match &t.kind {
        SimpleTypeKind::Real(r) => out.empty(
            Tag::new("Real")
                .opt("quantity", r.quantity.as_ref())
                .opt("unit", r.unit.as_ref())
                .opt("displayUnit", r.display_unit.as_ref())
                .unless("relativeQuantity", &r.relative_quantity, &false)
                .opt("min", r.min.as_ref())
                .opt("max", r.max.as_ref())
                .opt("nominal", r.nominal.as_ref())
                .unless("unbounded", &r.unbounded, &false),
        ),
        SimpleTypeKind::Integer(i) => out.empty(
            Tag::new("Integer")
                .opt("quantity", i.quantity.as_ref())
                .opt("min", i.min.as_ref())
                .opt("max", i.max.as_ref()),
        ),
        SimpleTypeKind::Boolean => out.empty(Tag::new("Boolean")),
        SimpleTypeKind::String => out.empty(Tag::new("String")),
        SimpleTypeKind::Enumeration(e) => {
            let tag = Tag::new("Enumeration").opt("quantity", e.quantity.as_ref());
            if e.items.is_empty() {
                out.empty(tag);
            } else {
                out.open(tag);
                for item in &e.items {
                    out.empty(
                        Tag::new("Item")
                            .attr("name", &item.name)
                            .attr("value", &item.value)
                            .opt("description", item.description.as_ref()),
                    );
                }
                out.close("Enumeration");
            }
        }
    }
    out.close("SimpleType");
}

fn category(out: &mut Emitter, c: &Category) {
    out.empty(
        Tag::new("Category")
            .attr("name", &c.name)
            .opt("description", c.description.as_ref()),
    );
}

fn default_experiment(out: &mut Emitter, e: &DefaultExperiment) {
    out.empty(
        Tag::new("DefaultExperiment")
            .opt("startTime", e.start_time.as_ref())
            .opt("stopTime", e.stop_time.as_ref())
            .opt("tolerance", e.tolerance.as_ref())
            .opt("stepSize", e.step_size.as_ref()),
    );
}

fn model_structure(out: &mut Emitter, s: &ModelStructure) {
    if s.outputs.is_empty() && s.derivatives.is_empty() && s.initial_unknowns.is_empty() {
        return out.empty(Tag::new("ModelStructure"));
    }
    out.open(Tag::new("ModelStructure"));
    out.list("Outputs", &s.outputs, unknown);
    out.list("Derivatives", &s.derivatives, unknown);
    out.list("InitialUnknowns", &s.initial_unknowns, unknown);
    out.close("ModelStructure");
}

fn unknown(out: &mut Emitter, u: &Unknown) {
    out.empty(
        Tag::new("Unknown")
            .attr("index", &u.index)
            .opt("dependencies", u.dependencies.as_ref())
            .opt("dependenciesKind", u.dependencies_kind.as_ref()),
    );
}
