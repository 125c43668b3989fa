//! Which requests a slave takes in which state (DCP 1.0's state machine, as DCPLib's table has
//! it). A request outside it gets RSP_nack PROTOCOL_ERROR_PDU_NOT_ALLOWED_IN_THIS_STATE; a DAT
//! outside it is dropped without an answer.

use crate::constants::State::{self, *};
use crate::constants::pdu_type as t;

/// Whether `type_id` is taken in `state`.
pub fn allowed(state: State, type_id: u8) -> bool {
    if type_id == t::INF_STATE {
        return true;
    }
    // DAT_input_output and DAT_parameter.
    let data = matches!(type_id, t::DAT_INPUT_OUTPUT | t::DAT_PARAMETER);
    match state {
        Alive => type_id == t::STC_REGISTER,
        Configuration => {
            matches!(type_id, t::STC_DEREGISTER | t::STC_PREPARE)
                || (0x20..=0x2B).contains(&type_id)
        }
        Preparing | Configuring => type_id == t::STC_STOP,
        Prepared => matches!(type_id, t::STC_CONFIGURE | t::STC_STOP),
        Configured => matches!(type_id, t::STC_INITIALIZE | t::STC_STOP | t::STC_RUN) || data,
        Initializing | SendingI | Computing => type_id == t::STC_STOP || data,
        Initialized => matches!(type_id, t::STC_SEND_OUTPUTS | t::STC_STOP) || data,
        Synchronizing => matches!(type_id, t::STC_DO_STEP | t::STC_STOP) || data,
        Synchronized => matches!(type_id, t::STC_RUN | t::STC_DO_STEP | t::STC_STOP) || data,
        Running => matches!(type_id, t::STC_DO_STEP | t::STC_STOP) || data,
        Computed => matches!(type_id, t::STC_SEND_OUTPUTS | t::STC_STOP) || data,
        SendingD | Stopping => data,
        Stopped => matches!(type_id, t::STC_DEREGISTER | t::STC_RESET) || data,
        ErrorHandling => type_id == t::INF_ERROR || data,
        ErrorResolved => matches!(type_id, t::STC_RESET | t::STC_DEREGISTER | t::INF_ERROR) || data,
    }
}
