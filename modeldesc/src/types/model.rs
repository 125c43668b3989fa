//! The root element, fmiModelDescription, and the small elements that hang off it directly.

use super::annotation::Tool;
use super::enums::{Causality, ValueType, VariableNamingConvention};
use super::interface::{CoSimulation, ModelExchange};
use super::simple_type::SimpleType;
use super::structure::ModelStructure;
use super::units::Unit;
use super::variable::ScalarVariable;

/// `<fmiModelDescription>`: everything modelDescription.xml says about an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// Always "2.0" for the FMUs this crate describes; kept as text to report others faithfully.
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub variable_naming_convention: Option<VariableNamingConvention>,
    pub number_of_event_indicators: Option<u32>,
    pub model_exchange: Option<ModelExchange>,
    pub co_simulation: Option<CoSimulation>,
    /// `None`: no `<UnitDefinitions>` element (an empty one is not allowed by the XSD).
    pub unit_definitions: Option<Vec<Unit>>,
    pub type_definitions: Vec<SimpleType>,
    pub log_categories: Vec<Category>,
    pub default_experiment: Option<DefaultExperiment>,
    pub vendor_annotations: Vec<Tool>,
    pub model_variables: Vec<ScalarVariable>,
    pub model_structure: ModelStructure,
}

impl Default for ModelDescription {
    fn default() -> Self {
        Self {
            fmi_version: "2.0".to_owned(),
            model_name: String::new(),
            guid: String::new(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            generation_tool: None,
            generation_date_and_time: None,
            variable_naming_convention: None,
            number_of_event_indicators: None,
            model_exchange: None,
            co_simulation: None,
            unit_definitions: None,
            type_definitions: Vec::new(),
            log_categories: Vec::new(),
            default_experiment: None,
            vendor_annotations: Vec::new(),
            model_variables: Vec::new(),
            model_structure: ModelStructure::default(),
        }
    }
}

/// `<DefaultExperiment>`: the run the FMU's author suggests.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// `<Category>` of LogCategories: a logging category the FMU honours in fmi2SetDebugLogging.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Category {
    pub name: String,
    pub description: Option<String>,
}

impl ModelDescription {
    /// The variable with this 1-based ModelVariables index, as ModelStructure counts.
    pub fn variable(&self, index: u32) -> Option<&ScalarVariable> {
        let position = usize::try_from(index).ok()?.checked_sub(1)?;
        self.model_variables.get(position)
    }

    /// The variable with this name (names are unique in a valid description).
    pub fn variable_by_name(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.iter().find(|v| v.name == name)
    }

    /// The 1-based index of the variable with this name.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        let position = self.model_variables.iter().position(|v| v.name == name)?;
        u32::try_from(position + 1).ok()
    }

    /// The variable with this base type and value reference (the first one, for aliases).
    pub fn variable_by_reference(&self, kind: ValueType, vr: u32) -> Option<&ScalarVariable> {
        self.model_variables
            .iter()
            .find(|v| v.value_type() == kind && v.value_reference == vr)
    }

    /// Every variable with its 1-based index.
    pub fn indexed_variables(&self) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        (1u32..).zip(self.model_variables.iter())
    }

    /// The variables listed in ModelStructure/Outputs, with their 1-based indices, in listed
    /// order; entries whose index is out of range are skipped (`validate` reports them).
    pub fn outputs(&self) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        self.model_structure
            .outputs
            .iter()
            .filter_map(|u| Some((u.index, self.variable(u.index)?)))
    }

    /// The variables listed in ModelStructure/Derivatives, with their 1-based indices.
    pub fn derivatives(&self) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        let listed = self.model_structure.derivatives.iter();
        listed.filter_map(|u| Some((u.index, self.variable(u.index)?)))
    }

    /// The variables with this causality (after defaults), with their 1-based indices.
    pub fn with_causality(
        &self,
        causality: Causality,
    ) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        self.indexed_variables()
            .filter(move |(_, v)| v.effective_causality() == causality)
    }

    /// The inputs, with their 1-based indices.
    pub fn inputs(&self) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        self.with_causality(Causality::Input)
    }

    /// The parameters (causality parameter), with their 1-based indices.
    pub fn parameters(&self) -> impl Iterator<Item = (u32, &ScalarVariable)> {
        self.with_causality(Causality::Parameter)
    }

    /// The unit definition with this name.
    pub fn unit(&self, name: &str) -> Option<&Unit> {
        self.unit_definitions
            .as_deref()?
            .iter()
            .find(|u| u.name == name)
    }

    /// The type definition with this name.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions.iter().find(|t| t.name == name)
    }
}
