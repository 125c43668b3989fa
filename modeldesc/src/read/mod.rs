//! Reading modelDescription.xml: strict where the XSD is, tolerant of vendor content and of the
//! element order real tools produce.

mod annotation;
pub use crate::error::read as error;
mod structure;
mod type_definitions;
mod variables;

use crate::types::interface::{CoSimulation, ModelExchange, SourceFile};
use crate::types::model::{Category, DefaultExperiment, ModelDescription};
use crate::xml::access::{Attrs, Children};
use crate::xml::dom::{self, Element};
use annotation::tools;
use error::{ReadError, ReadErrorKind};

/// Parses a modelDescription.xml document.
pub fn read(xml: &str) -> Result<ModelDescription, ReadError> {
    let root = dom::parse(xml)?;
    if root.name != "fmiModelDescription" {
        return Err(ReadError::new(
            root.line,
            ReadErrorKind::WrongRoot(root.name),
        ));
    }
    model_description(&root)
}

fn model_description(element: &Element) -> Result<ModelDescription, ReadError> {
    let mut a = Attrs::new(element);
    let mut md = ModelDescription {
        fmi_version: a.required("fmiVersion")?,
        model_name: a.required("modelName")?,
        guid: a.required("guid")?,
        description: a.get("description")?,
        author: a.get("author")?,
        version: a.get("version")?,
        copyright: a.get("copyright")?,
        license: a.get("license")?,
        generation_tool: a.get("generationTool")?,
        generation_date_and_time: a.get("generationDateAndTime")?,
        variable_naming_convention: a.get("variableNamingConvention")?,
        number_of_event_indicators: a.get("numberOfEventIndicators")?,
        ..ModelDescription::default()
    };
    a.finish()?;
    let mut c = Children::new(element);
    md.model_exchange = c.one("ModelExchange")?.map(model_exchange).transpose()?;
    md.co_simulation = c.one("CoSimulation")?.map(co_simulation).transpose()?;
    md.unit_definitions = c
        .one("UnitDefinitions")?
        .map(type_definitions::units)
        .transpose()?;
    if let Some(types) = c.one("TypeDefinitions")? {
        md.type_definitions = type_definitions::simple_types(types)?;
    }
    if let Some(categories) = c.one("LogCategories")? {
        md.log_categories = log_categories(categories)?;
    }
    md.default_experiment = c
        .one("DefaultExperiment")?
        .map(default_experiment)
        .transpose()?;
    if let Some(annotations) = c.one("VendorAnnotations")? {
        md.vendor_annotations = tools(annotations)?;
    }
    md.model_variables = variables::model_variables(c.required("ModelVariables")?)?;
    md.model_structure = structure::model_structure(c.required("ModelStructure")?)?;
    c.finish()?;
    Ok(md)
}

fn co_simulation(element: &Element) -> Result<CoSimulation, ReadError> {
    let mut a = Attrs::new(element);
    let cs = CoSimulation {
        model_identifier: a.required("modelIdentifier")?,
        needs_execution_tool: a.flag("needsExecutionTool")?,
        can_handle_variable_communication_step_size: a
            .flag("canHandleVariableCommunicationStepSize")?,
        can_interpolate_inputs: a.flag("canInterpolateInputs")?,
        max_output_derivative_order: a.get("maxOutputDerivativeOrder")?.unwrap_or(0),
        can_run_asynchronuously: a.flag("canRunAsynchronuously")?,
        can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
        can_not_use_memory_management_functions: a.flag("canNotUseMemoryManagementFunctions")?,
        can_get_and_set_fmu_state: a.flag("canGetAndSetFMUstate")?,
        can_serialize_fmu_state: a.flag("canSerializeFMUstate")?,
        provides_directional_derivative: a.flag("providesDirectionalDerivative")?,
        source_files: source_files(element)?,
    };
    a.finish()?;
    Ok(cs)
}

fn model_exchange(element: &Element) -> Result<ModelExchange, ReadError> {
    let mut a = Attrs::new(element);
    let me = ModelExchange {
        model_identifier: a.required("modelIdentifier")?,
        needs_execution_tool: a.flag("needsExecutionTool")?,
        completed_integrator_step_not_needed: a.flag("completedIntegratorStepNotNeeded")?,
        can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
        can_not_use_memory_management_functions: a.flag("canNotUseMemoryManagementFunctions")?,
        can_get_and_set_fmu_state: a.flag("canGetAndSetFMUstate")?,
        can_serialize_fmu_state: a.flag("canSerializeFMUstate")?,
        provides_directional_derivative: a.flag("providesDirectionalDerivative")?,
        source_files: source_files(element)?,
    };
    a.finish()?;
    Ok(me)
}

/// The optional `<SourceFiles>` child, the only child an interface element may have.
fn source_files(interface: &Element) -> Result<Vec<SourceFile>, ReadError> {
    let mut c = Children::new(interface);
    let mut files = Vec::new();
    if let Some(list) = c.one("SourceFiles")? {
        Attrs::new(list).finish()?;
        let mut lc = Children::new(list);
        for file in lc.all("File") {
            let mut a = Attrs::new(file);
            files.push(SourceFile {
                name: a.required("name")?,
            });
            a.finish()?;
            Children::new(file).finish()?;
        }
        lc.finish()?;
    }
    c.finish()?;
    Ok(files)
}

fn log_categories(element: &Element) -> Result<Vec<Category>, ReadError> {
    Attrs::new(element).finish()?;
    let mut c = Children::new(element);
    let mut categories = Vec::new();
    for category in c.all("Category") {
        let mut a = Attrs::new(category);
        categories.push(Category {
            name: a.required("name")?,
            description: a.get("description")?,
        });
        a.finish()?;
        Children::new(category).finish()?;
    }
    c.finish()?;
    Ok(categories)
}

fn default_experiment(element: &Element) -> Result<DefaultExperiment, ReadError> {
    let mut a = Attrs::new(element);
    let experiment = DefaultExperiment {
        start_time: a.get("startTime")?,
        stop_time: a.get("stopTime")?,
        tolerance: a.get("tolerance")?,
        step_size: a.get("stepSize")?,
    };
    a.finish()?;
    Children::new(element).finish()?;
    Ok(experiment)
}
