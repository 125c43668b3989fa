//! modelDescription.xml of FMI 3.0, from the same variable table as FMI 2.0's: the same names,
//! units, types, start values and dependencies, in FMI 3's element names (`Float64`, `Int32`,
//! `EnumerationType`, ModelStructure by value reference), with FMI 3's independent variable
//! `time` and the value references of [`super::references`].

use super::references::{self, TIME};
use crate::describe::{DescribeError, XmlError, describe};
use crate::guid::guid;
use crate::model::Model;
use crate::variables::{Causality, Initial, Kind, Variable};
use modeldesc::{Emitter, ModelDescription, SimpleType, SimpleTypeKind, Tag, Unit};

/// The document, unchecked; [`model_description_xml`] is what the packager writes.
pub fn describe_xml<M: Model>() -> Result<String, XmlError> {
    let shared = describe::<M>()?;
    let mut out = Emitter::new();
    out.open(root_tag::<M>(&shared));
    out.empty(co_simulation::<M>());
    if let Some(units) = shared.unit_definitions.as_deref() {
        out.list("UnitDefinitions", units, unit);
    }
    out.list(
        "TypeDefinitions",
        &shared.type_definitions,
        enumeration_type,
    );
    out.list("LogCategories", &shared.log_categories, category);
    out.empty(default_experiment::<M>());
    out.open(Tag::new("ModelVariables"));
    out.empty(
        Tag::new("Float64")
            .attr("name", &"time".to_owned())
            .attr("valueReference", &TIME)
            .attr("description", &"Simulation time".to_owned())
            .attr("causality", &Causality::Independent)
            .attr("variability", &modeldesc::Variability::Continuous),
    );
    for (position, v) in M::VARIABLES.iter().enumerate() {
        variable(&mut out, references::of_position(position), v);
    }
    out.close("ModelVariables");
    model_structure::<M>(&mut out)?;
    out.close("fmiModelDescription");
    out.finish().map_err(|e| XmlError::Write(e.to_string()))
}

/// modelDescription.xml of the FMI 3 FMU, refused if our own FMI 3 reader finds a problem in
/// it: an FMU we ship must pass our own importer's validation.
pub fn model_description_xml<M: Model>() -> Result<String, XmlError> {
    let xml = describe_xml::<M>()?;
    let read = modeldesc::fmi3::read(&xml).map_err(|e| XmlError::Invalid(e.to_string()))?;
    let problems: Vec<String> = modeldesc::fmi3::validate(&read)
        .iter()
        .map(ToString::to_string)
        .collect();
    if !problems.is_empty() {
        return Err(XmlError::Invalid(problems.join("\n")));
    }
    Ok(xml)
}

fn root_tag<M: Model>(shared: &ModelDescription) -> Tag {
    Tag::new("fmiModelDescription")
        .attr("fmiVersion", &"3.0".to_owned())
        .attr("modelName", &shared.model_name)
        .attr("instantiationToken", &guid::<M>())
        .opt("description", shared.description.as_ref())
        .opt("author", shared.author.as_ref())
        .opt("version", shared.version.as_ref())
        .opt("copyright", shared.copyright.as_ref())
        .opt("license", shared.license.as_ref())
        .opt("generationTool", shared.generation_tool.as_ref())
        .attr("variableNamingConvention", &"flat".to_owned())
}

/// What the export layer really implements, and nothing more: FMU state get/set and
/// serialization, directional derivatives where the model has them, variable step sizes; no
/// event mode, intermediate update, early return, adjoint derivatives or per-element
/// dependencies.
fn co_simulation<M: Model>() -> Tag {
    let caps = &M::INFO.capabilities;
    Tag::new("CoSimulation")
        .attr("modelIdentifier", &M::INFO.model_identifier.to_owned())
        .attr("canGetAndSetFMUState", &true)
        .attr("canSerializeFMUState", &true)
        .attr(
            "providesDirectionalDerivatives",
            &caps.provides_directional_derivative,
        )
        .attr(
            "canHandleVariableCommunicationStepSize",
            &caps.can_handle_variable_communication_step_size,
        )
        .attr("hasEventMode", &false)
}

fn unit(out: &mut Emitter, unit: &Unit) {
    out.open(Tag::new("Unit").attr("name", &unit.name));
    if let Some(base) = &unit.base_unit {
        let exponents = [
            ("kg", base.kg),
            ("m", base.m),
            ("s", base.s),
            ("A", base.a),
            ("K", base.k),
            ("mol", base.mol),
            ("cd", base.cd),
            ("rad", base.rad),
        ];
        let tag = exponents
            .into_iter()
            .fold(Tag::new("BaseUnit"), |tag, (name, exponent)| {
                tag.unless(name, &exponent, &0)
            })
            .unless("factor", &base.factor, &1.0)
            .unless("offset", &base.offset, &0.0);
        out.empty(tag);
    }
    for display in &unit.display_units {
        out.empty(
            Tag::new("DisplayUnit")
                .attr("name", &display.name)
                .unless("factor", &display.factor, &1.0)
                .unless("offset", &display.offset, &0.0),
        );
    }
    out.close("Unit");
}

fn enumeration_type(out: &mut Emitter, simple: &SimpleType) {
    let SimpleTypeKind::Enumeration(enumeration) = &simple.kind else {
        return;
    };
    out.open(
        Tag::new("EnumerationType")
            .attr("name", &simple.name)
            .opt("description", simple.description.as_ref()),
    );
    for item in &enumeration.items {
        out.empty(
            Tag::new("Item")
                .attr("name", &item.name)
                .attr("value", &item.value)
                .opt("description", item.description.as_ref()),
        );
    }
    out.close("EnumerationType");
}

fn category(out: &mut Emitter, category: &modeldesc::Category) {
    let description = category
        .description
        .as_ref()
        .map(|d| d.replace("fmi2", "fmi3"));
    out.empty(
        Tag::new("Category")
            .attr("name", &category.name)
            .opt("description", description.as_ref()),
    );
}

fn default_experiment<M: Model>() -> Tag {
    let experiment = &M::INFO.default_experiment;
    Tag::new("DefaultExperiment")
        .attr("startTime", &experiment.start_time)
        .attr("stopTime", &experiment.stop_time)
        .opt("tolerance", experiment.tolerance.as_ref())
        .attr("stepSize", &experiment.step_size)
}

/// One variable, as FMI 2's writer would write it but in FMI 3's element.
fn variable<M>(out: &mut Emitter, vr: u32, v: &Variable<M>) {
    let tag = Tag::new(references::type_name(&v.kind))
        .attr("name", &v.name.to_owned())
        .attr("valueReference", &vr)
        .opt("description", non_empty(v.description).as_ref())
        .attr("causality", &v.causality)
        .attr("variability", &v.variability)
        .opt("initial", v.initial.as_ref());
    match v.kind {
        Kind::Real(real, _) => out.empty(
            tag.opt("unit", non_empty(real.unit).as_ref())
                .opt("min", real.min.as_ref())
                .opt("max", real.max.as_ref())
                .opt("nominal", real.nominal.as_ref())
                .opt("start", real.start.as_ref()),
        ),
        Kind::Integer(integer, _) => out.empty(
            tag.opt("min", integer.min.as_ref())
                .opt("max", integer.max.as_ref())
                .opt("start", integer.start.as_ref()),
        ),
        Kind::Boolean(boolean, _) => out.empty(tag.opt("start", boolean.start.as_ref())),
        Kind::Enumeration(enumeration, _) => out.empty(
            tag.attr("declaredType", &enumeration.declared_type.name.to_owned())
                .opt("start", enumeration.start.as_ref()),
        ),
        Kind::String(text, _) => match text.start {
            Some(start) => {
                out.open(tag);
                out.empty(Tag::new("Start").attr("value", &start.to_owned()));
                out.close("String");
            }
            None => out.empty(tag),
        },
    }
}

fn non_empty(text: &str) -> Option<String> {
    (!text.is_empty()).then(|| text.to_owned())
}

/// Every output with its direct feedthrough (the value references of the inputs it depends
/// on), and the initial unknowns: the calculated outputs and the calculated parameters, as
/// for FMI 2.
fn model_structure<M: Model>(out: &mut Emitter) -> Result<(), DescribeError> {
    let input_vr = |output: &Variable<M>, name: &str| {
        M::VARIABLES
            .iter()
            .position(|v| v.name == name && v.causality == Causality::Input)
            .map(references::of_position)
            .ok_or_else(|| DescribeError::UnknownDependency {
                output: output.name.to_owned(),
                input: name.to_owned(),
            })
    };
    out.open(Tag::new("ModelStructure"));
    for (position, v) in M::VARIABLES.iter().enumerate() {
        if v.causality != Causality::Output {
            continue;
        }
        let dependencies = v
            .depends_on
            .iter()
            .map(|name| input_vr(v, name).map(|vr| vr.to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        out.empty(
            Tag::new("Output")
                .attr("valueReference", &references::of_position(position))
                .attr("dependencies", &dependencies.join(" ")),
        );
    }
    for (position, v) in M::VARIABLES.iter().enumerate() {
        let calculated = matches!(
            v.effective_initial(),
            Some(Initial::Calculated | Initial::Approx)
        );
        if (v.causality == Causality::Output && calculated)
            || v.causality == Causality::CalculatedParameter
        {
            out.empty(
                Tag::new("InitialUnknown")
                    .attr("valueReference", &references::of_position(position)),
            );
        }
    }
    out.close("ModelStructure");
    Ok(())
}
