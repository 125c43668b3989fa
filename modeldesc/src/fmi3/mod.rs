//! FMI 3.0 modelDescription.xml: read, lowered into the FMI 2.0 types so everything downstream
//! (ports, `qcar info`, units, validation) is shared, with the FMI 3 facts an importer needs
//! alongside (exact base types, array shapes, the new Co-Simulation capabilities, clocks).
//!
//! ```
//! let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
//!   <CoSimulation modelIdentifier="M" hasEventMode="true"/>
//!   <ModelVariables>
//!     <Float32 name="u" valueReference="1" causality="input" start="0"/>
//!     <Int64 name="y" valueReference="2" causality="output"><Dimension start="2"/></Int64>
//!   </ModelVariables>
//!   <ModelStructure>
//!     <Output valueReference="2" dependencies="1"/>
//!     <InitialUnknown valueReference="2" dependencies="1"/>
//!   </ModelStructure>
//! </fmiModelDescription>"#;
//! assert_eq!(modeldesc::fmi3::fmi_version(xml).as_deref(), Some("3.0"));
//! let d = modeldesc::fmi3::read(xml).unwrap();
//! let names: Vec<&str> = d.model.model_variables.iter().map(|v| v.name.as_str()).collect();
//! assert_eq!(names, ["u", "y[1]", "y[2]"]);
//! assert_eq!(d.model.model_structure.outputs[1].dependencies, Some(vec![1]));
//! assert!(d.co_simulation.as_ref().is_some_and(|cs| cs.has_event_mode));
//! assert_eq!(modeldesc::fmi3::validate(&d), vec![]);
//! ```

mod lower;
mod read;
pub mod types;

pub use types::{ElementRef, Fmi3CoSimulation, Fmi3Description, Fmi3Type, Fmi3Variable};

use crate::error::read::{ReadError, ReadErrorKind};
use crate::types::enums::VariableNamingConvention;
use crate::types::interface::{CoSimulation, ModelExchange};
use crate::types::model::ModelDescription;
use crate::validate::problem::{Problem, Rule};
use crate::xml::dom;

/// The `fmiVersion` of a modelDescription.xml, without reading the rest; `None` when the
/// document is not XML or has no such attribute (the full reader then says why).
pub fn fmi_version(xml: &str) -> Option<String> {
    let root = dom::parse(xml).ok()?;
    read::header_text(&root, "fmiVersion")
}

/// Reads an FMI 3.0 modelDescription.xml (any 3.x `fmiVersion`).
pub fn read(xml: &str) -> Result<Fmi3Description, ReadError> {
    let root = dom::parse(xml)?;
    if root.name != "fmiModelDescription" {
        return Err(ReadError::new(
            root.line,
            ReadErrorKind::WrongRoot(root.name),
        ));
    }
    let fmi_version = read::required_text(&root, "fmiVersion")?;
    let mut md = ModelDescription {
        fmi_version,
        model_name: read::required_text(&root, "modelName")?,
        guid: read::required_text(&root, "instantiationToken")?,
        description: read::header_text(&root, "description"),
        author: read::header_text(&root, "author"),
        version: read::header_text(&root, "version"),
        copyright: read::header_text(&root, "copyright"),
        license: read::header_text(&root, "license"),
        generation_tool: read::header_text(&root, "generationTool"),
        generation_date_and_time: read::header_text(&root, "generationDateAndTime"),
        variable_naming_convention: read::header_text(&root, "variableNamingConvention")
            .as_deref()
            .and_then(VariableNamingConvention::from_xml),
        ..ModelDescription::default()
    };
    let co_simulation = read::child(&root, "CoSimulation")
        .map(read::co_simulation)
        .transpose()?;
    let model_exchange = read::child(&root, "ModelExchange");
    if let Some(me) = model_exchange {
        md.model_exchange = Some(ModelExchange {
            model_identifier: read::required_text(me, "modelIdentifier")?,
            ..ModelExchange::default()
        });
    }
    md.co_simulation = co_simulation.as_ref().map(shared_co_simulation);
    md.unit_definitions = read::child(&root, "UnitDefinitions")
        .map(read::units)
        .transpose()?;
    if let Some(types) = read::child(&root, "TypeDefinitions") {
        md.type_definitions = lower::simple_types(&read::type_definitions(types)?);
    }
    if let Some(categories) = read::child(&root, "LogCategories") {
        md.log_categories = read::log_categories(categories)?;
    }
    md.default_experiment = read::child(&root, "DefaultExperiment")
        .map(read::default_experiment)
        .transpose()?;
    let missing = |child: &str| {
        ReadError::new(
            root.line,
            ReadErrorKind::MissingElement {
                element: "fmiModelDescription".to_owned(),
                child: child.to_owned(),
            },
        )
    };
    let variables = read::model_variables(
        read::child(&root, "ModelVariables").ok_or_else(|| missing("ModelVariables"))?,
    )?;
    let unknowns = read::model_structure(
        read::child(&root, "ModelStructure").ok_or_else(|| missing("ModelStructure"))?,
    )?;
    let lowered = lower::lower(&variables, &unknowns);
    let model = lower::into_model(md, &lowered);
    let description = Fmi3Description {
        model,
        co_simulation,
        has_model_exchange: model_exchange.is_some(),
        has_scheduled_execution: read::child(&root, "ScheduledExecution").is_some(),
        variables: lowered.variables,
        elements: lowered.elements,
        lowering_problems: lowered.problems,
    };
    Ok(description)
}

/// The FMI 2.0-shaped `<CoSimulation>` the shared code reads (identifier and the capabilities
/// both versions have).
fn shared_co_simulation(cs: &Fmi3CoSimulation) -> CoSimulation {
    CoSimulation {
        model_identifier: cs.model_identifier.clone(),
        needs_execution_tool: cs.needs_execution_tool,
        can_handle_variable_communication_step_size: cs.can_handle_variable_communication_step_size,
        max_output_derivative_order: cs.max_output_derivative_order,
        can_be_instantiated_only_once_per_process: cs.can_be_instantiated_only_once_per_process,
        can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
        can_serialize_fmu_state: cs.can_serialize_fmu_state,
        provides_directional_derivative: cs.provides_directional_derivatives,
        ..CoSimulation::default()
    }
}

/// The rules of [`crate::validate()`] on the lowered description (the fmiVersion rule apart),
/// plus FMI 3's own: the version is 3.x, Clocks and Scheduled Execution are refused (qcar runs
/// Co-Simulation without clocks), and what lowering could not carry over.
pub fn validate(description: &Fmi3Description) -> Vec<Problem> {
    let md = &description.model;
    let mut problems: Vec<Problem> = crate::validate::validate(md)
        .into_iter()
        .filter(|p| p.rule != Rule::FmiVersion)
        // The FMI 3 interfaces are checked below, Scheduled Execution included.
        .filter(|p| p.rule != Rule::InterfaceType || md.co_simulation.is_some())
        .collect();
    if !md.fmi_version.starts_with("3.") {
        let message = format!("fmiVersion is \"{}\", expected \"3.0\"", md.fmi_version);
        problems.push(Problem::error(Rule::FmiVersion, message));
    }
    let clocks: Vec<&str> = description.clocks().collect();
    if !clocks.is_empty() {
        let message = format!(
            "the FMU has Clock variables ({}); qcar does not support FMI 3 clocks, so it refuses the FMU",
            clocks.join(", ")
        );
        problems.push(Problem::error(Rule::InterfaceType, message));
    }
    if description.co_simulation.is_none() {
        let offered = match (
            description.has_scheduled_execution,
            description.has_model_exchange,
        ) {
            (true, _) => "only Scheduled Execution",
            (false, true) => "only Model Exchange",
            (false, false) => "no interface",
        };
        let message = format!("the FMU offers {offered}; qcar imports FMI 3 Co-Simulation FMUs");
        problems.push(Problem::error(Rule::InterfaceType, message));
    }
    problems.extend(description.lowering_problems.iter().cloned());
    problems
}
