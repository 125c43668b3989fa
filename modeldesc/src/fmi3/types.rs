//! What an FMI 3.0 description says beyond the FMI 2.0 types it is lowered into: the exact base
//! type of every variable (the C function that reads it), array shapes, the Co-Simulation
//! capabilities new in 3.0, and the clocks that make a run impossible here.

use crate::types::model::ModelDescription;

/// The base type of an FMI 3.0 variable: which fmi3Get/fmi3Set function moves its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fmi3Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    /// Enumerations travel through fmi3GetInt64/fmi3SetInt64.
    Enumeration,
    Clock,
}

impl Fmi3Type {
    /// Every type, in the order of the standard's element list.
    pub const ALL: [Fmi3Type; 15] = [
        Self::Float32,
        Self::Float64,
        Self::Int8,
        Self::UInt8,
        Self::Int16,
        Self::UInt16,
        Self::Int32,
        Self::UInt32,
        Self::Int64,
        Self::UInt64,
        Self::Boolean,
        Self::String,
        Self::Binary,
        Self::Enumeration,
        Self::Clock,
    ];

    /// The element name in ModelVariables (`Float64`, `Int8`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Float32 => "Float32",
            Self::Float64 => "Float64",
            Self::Int8 => "Int8",
            Self::UInt8 => "UInt8",
            Self::Int16 => "Int16",
            Self::UInt16 => "UInt16",
            Self::Int32 => "Int32",
            Self::UInt32 => "UInt32",
            Self::Int64 => "Int64",
            Self::UInt64 => "UInt64",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Binary => "Binary",
            Self::Enumeration => "Enumeration",
            Self::Clock => "Clock",
        }
    }

    /// The type of a ModelVariables element name.
    pub fn from_element(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.as_str() == name)
    }

    /// Whether values are integers (the Int and UInt types).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Self::Int8
                | Self::UInt8
                | Self::Int16
                | Self::UInt16
                | Self::Int32
                | Self::UInt32
                | Self::Int64
                | Self::UInt64
        )
    }

    /// Whether values are floating point.
    pub fn is_float(self) -> bool {
        matches!(self, Self::Float32 | Self::Float64)
    }

    /// The range of an integer type, as i128 so every type fits.
    pub fn integer_range(self) -> Option<(i128, i128)> {
        Some(match self {
            Self::Int8 => (i8::MIN.into(), i8::MAX.into()),
            Self::UInt8 => (0, u8::MAX.into()),
            Self::Int16 => (i16::MIN.into(), i16::MAX.into()),
            Self::UInt16 => (0, u16::MAX.into()),
            Self::Int32 => (i32::MIN.into(), i32::MAX.into()),
            Self::UInt32 => (0, u32::MAX.into()),
            Self::Int64 | Self::Enumeration => (i64::MIN.into(), i64::MAX.into()),
            Self::UInt64 => (0, u64::MAX.into()),
            _ => return None,
        })
    }
}

impl std::fmt::Display for Fmi3Type {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One variable as declared (before arrays are split into elements).
#[derive(Debug, Clone, PartialEq)]
pub struct Fmi3Variable {
    pub name: String,
    pub value_reference: u32,
    pub kind: Fmi3Type,
    /// The resolved size of each dimension; empty for a scalar.
    pub dimensions: Vec<u64>,
    /// The causality as written (`structuralParameter` included).
    pub causality: String,
}

impl Fmi3Variable {
    /// How many values the variable holds: the product of its dimensions, 1 for a scalar.
    pub fn size(&self) -> u64 {
        self.dimensions.iter().product()
    }
}

/// Where a lowered scalar lives in the FMU: the FMI 3 variable, and for an array element the
/// position in its row-major values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ElementRef {
    /// The FMI 3 value reference of the (array) variable.
    pub value_reference: u32,
    pub kind: Fmi3Type,
    /// 0-based position among the variable's values.
    pub offset: usize,
    /// How many values the variable has (1 for a scalar).
    pub count: usize,
}

/// `<CoSimulation>` of FMI 3.0: the capabilities that change how a master drives the FMU.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fmi3CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivatives: bool,
    pub provides_adjoint_derivatives: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub fixed_internal_step_size: Option<f64>,
    pub max_output_derivative_order: u32,
    pub recommended_intermediate_input_smoothness: Option<i32>,
    pub provides_intermediate_update: bool,
    pub might_return_early_from_do_step: bool,
    pub can_return_early_after_intermediate_update: bool,
    pub has_event_mode: bool,
    pub provides_evaluate_discrete_states: bool,
}

/// An FMI 3.0 model description: the shared FMI 2.0-shaped view every downstream user reads
/// (`model`), plus what only an FMI 3 importer needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Fmi3Description {
    /// The description lowered into the FMI 2.0 types: Float32/64 as Real, the integer types
    /// as Integer, Binary as String (hexadecimal), arrays as one scalar per element named
    /// `y[1]`, `A[1,2]`; `guid` holds the instantiationToken and `fmi_version` "3.0".
    pub model: ModelDescription,
    pub co_simulation: Option<Fmi3CoSimulation>,
    pub has_model_exchange: bool,
    pub has_scheduled_execution: bool,
    /// Every variable as declared, arrays whole.
    pub variables: Vec<Fmi3Variable>,
    /// Per lowered variable (same order as `model.model_variables`): where its value lives.
    pub elements: Vec<ElementRef>,
    /// What lowering could not carry over (values outside 32 bits, unknown references);
    /// [`super::validate`] reports them.
    pub lowering_problems: Vec<crate::validate::problem::Problem>,
}

impl Fmi3Description {
    /// The names of the Clock variables.
    pub fn clocks(&self) -> impl Iterator<Item = &str> {
        self.variables
            .iter()
            .filter(|v| v.kind == Fmi3Type::Clock)
            .map(|v| v.name.as_str())
    }

    /// Where the lowered variable with this value reference lives.
    pub fn element(&self, lowered_reference: u32) -> Option<ElementRef> {
        let position = self
            .model
            .model_variables
            .iter()
            .position(|v| v.value_reference == lowered_reference)?;
        self.elements.get(position).copied()
    }
}
