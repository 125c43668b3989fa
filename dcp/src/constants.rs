//! The numbers DCP 1.0 puts on the wire: PDU types, states, operating modes, data types, scopes
//! and error codes, under the standard's names.

use std::fmt;

/// PDU type ids (the first byte of every PDU).
pub mod pdu_type {
    pub const STC_REGISTER: u8 = 0x01;
    pub const STC_DEREGISTER: u8 = 0x02;
    pub const STC_PREPARE: u8 = 0x03;
    pub const STC_CONFIGURE: u8 = 0x04;
    pub const STC_INITIALIZE: u8 = 0x05;
    pub const STC_RUN: u8 = 0x06;
    pub const STC_DO_STEP: u8 = 0x07;
    pub const STC_SEND_OUTPUTS: u8 = 0x08;
    pub const STC_STOP: u8 = 0x09;
    pub const STC_RESET: u8 = 0x0A;
    pub const CFG_TIME_RES: u8 = 0x20;
    pub const CFG_STEPS: u8 = 0x21;
    pub const CFG_INPUT: u8 = 0x22;
    pub const CFG_OUTPUT: u8 = 0x23;
    pub const CFG_CLEAR: u8 = 0x24;
    pub const CFG_TARGET_NETWORK_INFORMATION: u8 = 0x25;
    pub const CFG_SOURCE_NETWORK_INFORMATION: u8 = 0x26;
    pub const CFG_SCOPE: u8 = 0x2B;
    pub const INF_STATE: u8 = 0x80;
    pub const INF_ERROR: u8 = 0x81;
    pub const RSP_ACK: u8 = 0xB0;
    pub const RSP_NACK: u8 = 0xB1;
    pub const RSP_STATE_ACK: u8 = 0xB2;
    pub const RSP_ERROR_ACK: u8 = 0xB3;
    pub const NTF_STATE_CHANGED: u8 = 0xE0;
    pub const NTF_LOG: u8 = 0xE1;
    pub const DAT_INPUT_OUTPUT: u8 = 0xF0;
    pub const DAT_PARAMETER: u8 = 0xF1;

    /// Whether a slave treats `type_id` as a DCP request at all (DCPLib drops everything else
    /// without an answer): STC 0x01..=0x0A, CFG 0x20..=0x2B, INF 0x80..=0x82, DAT 0xF0..=0xF1.
    pub fn is_request(type_id: u8) -> bool {
        matches!(type_id, 0x01..=0x0A | 0x20..=0x2B | 0x80..=0x82 | 0xF0..=0xF1)
    }
}

/// The slave states of DCP 1.0, with their wire values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum State {
    Alive = 0x00,
    Configuration = 0x01,
    Preparing = 0x02,
    Prepared = 0x03,
    Configuring = 0x04,
    Configured = 0x05,
    Initializing = 0x06,
    Initialized = 0x07,
    SendingI = 0x08,
    Synchronizing = 0x09,
    Synchronized = 0x0A,
    Running = 0x0B,
    Computing = 0x0C,
    Computed = 0x0D,
    SendingD = 0x0E,
    Stopping = 0x0F,
    Stopped = 0x10,
    ErrorHandling = 0x11,
    ErrorResolved = 0x12,
}

impl State {
    const ALL: [State; 19] = [
        State::Alive,
        State::Configuration,
        State::Preparing,
        State::Prepared,
        State::Configuring,
        State::Configured,
        State::Initializing,
        State::Initialized,
        State::SendingI,
        State::Synchronizing,
        State::Synchronized,
        State::Running,
        State::Computing,
        State::Computed,
        State::SendingD,
        State::Stopping,
        State::Stopped,
        State::ErrorHandling,
        State::ErrorResolved,
    ];

    /// The state a wire value names, if any.
    pub fn from_u8(value: u8) -> Option<State> {
        Self::ALL.get(usize::from(value)).copied()
    }

    /// The standard's name (`CONFIGURATION`, `SENDING_D`, ...).
    pub fn name(self) -> &'static str {
        match self {
            State::Alive => "ALIVE",
            State::Configuration => "CONFIGURATION",
            State::Preparing => "PREPARING",
            State::Prepared => "PREPARED",
            State::Configuring => "CONFIGURING",
            State::Configured => "CONFIGURED",
            State::Initializing => "INITIALIZING",
            State::Initialized => "INITIALIZED",
            State::SendingI => "SENDING_I",
            State::Synchronizing => "SYNCHRONIZING",
            State::Synchronized => "SYNCHRONIZED",
            State::Running => "RUNNING",
            State::Computing => "COMPUTING",
            State::Computed => "COMPUTED",
            State::SendingD => "SENDING_D",
            State::Stopping => "STOPPING",
            State::Stopped => "STOPPED",
            State::ErrorHandling => "ERROR_HANDLING",
            State::ErrorResolved => "ERROR_RESOLVED",
        }
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Operating modes: hard, soft and non real time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum OpMode {
    Hrt = 0,
    Srt = 1,
    Nrt = 2,
}

impl OpMode {
    pub fn from_u8(value: u8) -> Option<OpMode> {
        match value {
            0 => Some(OpMode::Hrt),
            1 => Some(OpMode::Srt),
            2 => Some(OpMode::Nrt),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            OpMode::Hrt => "HRT",
            OpMode::Srt => "SRT",
            OpMode::Nrt => "NRT",
        }
    }
}

/// The data types of DCP values and their wire values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum DataType {
    Uint8 = 0,
    Uint16 = 1,
    Uint32 = 2,
    Uint64 = 3,
    Int8 = 4,
    Int16 = 5,
    Int32 = 6,
    Int64 = 7,
    Float32 = 8,
    Float64 = 9,
    String = 10,
    Binary = 11,
}

impl DataType {
    const ALL: [DataType; 12] = [
        DataType::Uint8,
        DataType::Uint16,
        DataType::Uint32,
        DataType::Uint64,
        DataType::Int8,
        DataType::Int16,
        DataType::Int32,
        DataType::Int64,
        DataType::Float32,
        DataType::Float64,
        DataType::String,
        DataType::Binary,
    ];

    pub fn from_u8(value: u8) -> Option<DataType> {
        Self::ALL.get(usize::from(value)).copied()
    }

    /// The element name in a dcpx (`Float64`, `Uint8`, ...).
    pub fn element(self) -> &'static str {
        match self {
            DataType::Uint8 => "Uint8",
            DataType::Uint16 => "Uint16",
            DataType::Uint32 => "Uint32",
            DataType::Uint64 => "Uint64",
            DataType::Int8 => "Int8",
            DataType::Int16 => "Int16",
            DataType::Int32 => "Int32",
            DataType::Int64 => "Int64",
            DataType::Float32 => "Float32",
            DataType::Float64 => "Float64",
            DataType::String => "String",
            DataType::Binary => "Binary",
        }
    }

    pub fn from_element(name: &str) -> Option<DataType> {
        Self::ALL.iter().copied().find(|t| t.element() == name)
    }

    /// Bytes on the wire for fixed-size types; `None` for String and Binary (a u32 length,
    /// then the bytes).
    pub fn size(self) -> Option<usize> {
        match self {
            DataType::Uint8 | DataType::Int8 => Some(1),
            DataType::Uint16 | DataType::Int16 => Some(2),
            DataType::Uint32 | DataType::Int32 | DataType::Float32 => Some(4),
            DataType::Uint64 | DataType::Int64 | DataType::Float64 => Some(8),
            DataType::String | DataType::Binary => None,
        }
    }

    /// Whether an input of this type accepts values sent as `source` (CFG_input's
    /// source_data_type): only conversions that lose nothing, as DCPLib allows them.
    pub fn accepts(self, source: DataType) -> bool {
        use DataType::*;
        match self {
            Uint8 => matches!(source, Uint8),
            Uint16 => matches!(source, Uint8 | Uint16),
            Uint32 => matches!(source, Uint8 | Uint16 | Uint32),
            Uint64 => matches!(source, Uint8 | Uint16 | Uint32 | Uint64),
            Int8 => matches!(source, Int8),
            Int16 => matches!(source, Uint8 | Int8 | Int16),
            Int32 => matches!(source, Uint8 | Uint16 | Int8 | Int16 | Int32),
            Int64 => matches!(
                source,
                Uint8 | Uint16 | Uint32 | Int8 | Int16 | Int32 | Int64
            ),
            Float32 => matches!(source, Uint8 | Uint16 | Int8 | Int16 | Float32),
            Float64 => matches!(
                source,
                Uint8 | Uint16 | Uint32 | Int8 | Int16 | Int32 | Float32 | Float64
            ),
            String => matches!(source, String),
            Binary => matches!(source, Binary),
        }
    }
}

/// CFG_scope values: which phases a data id is exchanged in.
pub mod scope {
    pub const INITIALIZATION_RUN_NON_REAL_TIME: u8 = 0;
    pub const INITIALIZATION: u8 = 1;
    pub const RUN_NON_REAL_TIME: u8 = 2;
}

/// Transport protocols of CFG_*_network_information.
pub const UDP_IPV4: u8 = 0;

/// A DCP error code (RSP_nack, RSP_error_ack).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ErrorCode(pub u16);

impl ErrorCode {
    pub const NONE: ErrorCode = ErrorCode(0x0000);
    pub const PROTOCOL_ERROR_GENERIC: ErrorCode = ErrorCode(0x1001);
    pub const PROTOCOL_ERROR_HEARTBEAT_MISSED: ErrorCode = ErrorCode(0x1002);
    pub const PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE: ErrorCode = ErrorCode(0x1003);
    pub const PROTOCOL_ERROR_PROPERTY_VIOLATED: ErrorCode = ErrorCode(0x1004);
    pub const INVALID_LENGTH: ErrorCode = ErrorCode(0x2001);
    pub const INVALID_MAJOR_VERSION: ErrorCode = ErrorCode(0x2005);
    pub const INVALID_MINOR_VERSION: ErrorCode = ErrorCode(0x2006);
    pub const INVALID_NETWORK_INFORMATION: ErrorCode = ErrorCode(0x2007);
    pub const INVALID_OP_MODE: ErrorCode = ErrorCode(0x2008);
    pub const INVALID_SCOPE: ErrorCode = ErrorCode(0x200A);
    pub const INVALID_SOURCE_DATA_TYPE: ErrorCode = ErrorCode(0x200B);
    pub const INVALID_START_TIME: ErrorCode = ErrorCode(0x200C);
    pub const INVALID_STATE_ID: ErrorCode = ErrorCode(0x200D);
    pub const INVALID_STEPS: ErrorCode = ErrorCode(0x200E);
    pub const INVALID_TIME_RESOLUTION: ErrorCode = ErrorCode(0x200F);
    pub const INVALID_TRANSPORT_PROTOCOL: ErrorCode = ErrorCode(0x2010);
    pub const INVALID_UUID: ErrorCode = ErrorCode(0x2011);
    pub const INVALID_VALUE_REFERENCE: ErrorCode = ErrorCode(0x2012);
    pub const INVALID_SEQUENCE_ID: ErrorCode = ErrorCode(0x2013);
    pub const INCOMPLETE_CONFIG_GAP_INPUT_POS: ErrorCode = ErrorCode(0x3001);
    pub const INCOMPLETE_CONFIG_GAP_OUTPUT_POS: ErrorCode = ErrorCode(0x3002);
    pub const INCOMPLETE_CONFIG_NW_INFO_INPUT: ErrorCode = ErrorCode(0x3004);
    pub const INCOMPLETE_CONFIG_NW_INFO_OUTPUT: ErrorCode = ErrorCode(0x3005);
    pub const INCOMPLETE_CONFIG_SCOPE: ErrorCode = ErrorCode(0x3007);
    pub const INCOMPLETE_CONFIG_STEPS: ErrorCode = ErrorCode(0x3008);
    pub const INCOMPLETE_CONFIG_TIME_RESOLUTION: ErrorCode = ErrorCode(0x3009);
    pub const NOT_SUPPORTED_PDU: ErrorCode = ErrorCode(0x4005);
    pub const NOT_SUPPORTED_PDU_SIZE: ErrorCode = ErrorCode(0x4006);

    /// The standard's name, or the number for codes this crate does not name.
    pub fn name(self) -> String {
        let name = match self {
            Self::NONE => "NONE",
            Self::PROTOCOL_ERROR_GENERIC => "PROTOCOL_ERROR_GENERIC",
            Self::PROTOCOL_ERROR_HEARTBEAT_MISSED => "PROTOCOL_ERROR_HEARTBEAT_MISSED",
            Self::PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE => {
                "PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE"
            }
            Self::PROTOCOL_ERROR_PROPERTY_VIOLATED => "PROTOCOL_ERROR_PROPERTY_VIOLATED",
            Self::INVALID_LENGTH => "INVALID_LENGTH",
            Self::INVALID_MAJOR_VERSION => "INVALID_MAJOR_VERSION",
            Self::INVALID_MINOR_VERSION => "INVALID_MINOR_VERSION",
            Self::INVALID_NETWORK_INFORMATION => "INVALID_NETWORK_INFORMATION",
            Self::INVALID_OP_MODE => "INVALID_OP_MODE",
            Self::INVALID_SCOPE => "INVALID_SCOPE",
            Self::INVALID_SOURCE_DATA_TYPE => "INVALID_SOURCE_DATA_TYPE",
            Self::INVALID_START_TIME => "INVALID_START_TIME",
            Self::INVALID_STATE_ID => "INVALID_STATE_ID",
            Self::INVALID_STEPS => "INVALID_STEPS",
            Self::INVALID_TIME_RESOLUTION => "INVALID_TIME_RESOLUTION",
            Self::INVALID_TRANSPORT_PROTOCOL => "INVALID_TRANSPORT_PROTOCOL",
            Self::INVALID_UUID => "INVALID_UUID",
            Self::INVALID_VALUE_REFERENCE => "INVALID_VALUE_REFERENCE",
            Self::INVALID_SEQUENCE_ID => "INVALID_SEQUENCE_ID",
            Self::INCOMPLETE_CONFIG_GAP_INPUT_POS => "INCOMPLETE_CONFIG_GAP_INPUT_POS",
            Self::INCOMPLETE_CONFIG_GAP_OUTPUT_POS => "INCOMPLETE_CONFIG_GAP_OUTPUT_POS",
            Self::INCOMPLETE_CONFIG_NW_INFO_INPUT => "INCOMPLETE_CONFIG_NW_INFO_INPUT",
            Self::INCOMPLETE_CONFIG_NW_INFO_OUTPUT => "INCOMPLETE_CONFIG_NW_INFO_OUTPUT",
            Self::INCOMPLETE_CONFIG_SCOPE => "INCOMPLETE_CONFIG_SCOPE",
            Self::INCOMPLETE_CONFIG_STEPS => "INCOMPLETE_CONFIG_STEPS",
            Self::INCOMPLETE_CONFIG_TIME_RESOLUTION => "INCOMPLETE_CONFIG_TIME_RESOLUTION",
            Self::NOT_SUPPORTED_PDU => "NOT_SUPPORTED_PDU",
            Self::NOT_SUPPORTED_PDU_SIZE => "NOT_SUPPORTED_PDU_SIZE",
            _ => return format!("0x{:04X}", self.0),
        };
        format!("{name} (0x{:04X})", self.0)
    }
}

impl fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}
