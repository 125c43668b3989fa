//! Components made and run as an importer would: the legal baseline the other checks compare
//! with.

use super::table::Table;
use crate::Model;
use crate::abi::*;
use crate::exports as x;
use crate::state_machine::Call;
use std::ffi::CString;

const OK: fmi2Status = fmi2Status::OK;

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// A new instance of `M` as an importer makes one, without a logger (messages are kept).
pub fn instantiate<M: Model>(name: &str) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(crate::guid::<M>()).unwrap();
    let callbacks = callbacks();
    // SAFETY: valid NUL-terminated strings and a valid callback struct.
    let c = unsafe {
        x::instantiate::<M>(
            name.as_ptr(),
            fmi2Type::CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate returned NULL");
    c
}

/// A fixed legal run (initialize, then steps with a pattern of input values), returning the
/// bits of every Real output after each step: the fingerprint of "behaves as a new instance".
pub fn reference_run<M: Model>(c: fmi2Component, steps: usize) -> Vec<u64> {
    let table = Table::<M>::of();
    let ok = |status: fmi2Status, what: &str| assert_eq!(status, OK, "{what}");
    let mut bits = Vec::new();
    // SAFETY: `c` is a live component in the Instantiated state; arrays match their lengths.
    unsafe {
        ok(x::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        ok(x::simple::<M>(c, Call::EnterInitializationMode), "enter");
        ok(x::simple::<M>(c, Call::ExitInitializationMode), "exit");
        for n in 0..steps {
            for (k, vr) in table.inputs.iter().enumerate() {
                let value = 0.01 * ((n * 7 + k * 3) % 11) as f64 - 0.05;
                ok(x::set_real::<M>(c, vr, 1, &value), "input");
            }
            ok(x::do_step::<M>(c, n as f64 * 1e-3, 1e-3, 0), "step");
            let mut out = vec![0.0; table.outputs.len()];
            ok(
                x::get_real::<M>(c, table.outputs.as_ptr(), out.len(), out.as_mut_ptr()),
                "get",
            );
            bits.extend(out.iter().map(|v| v.to_bits()));
        }
    }
    bits
}

/// A state of another model (its GUID differs), in the format our FMUs write.
pub fn foreign_states() -> Vec<Vec<u8>> {
    let guid = "{00000000-0000-0000-0000-000000000000}";
    vec![crate::snapshot::encode(guid, &(1.0f64, 2u32)).unwrap()]
}

/// A serialized state of `M` after a short run, for the other FMU to refuse as foreign.
pub fn serialized_state<M: Model>() -> Vec<u8> {
    let c = instantiate::<M>("foreign");
    reference_run::<M>(c, 3);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: live component and valid out-pointers.
    let bytes = unsafe {
        assert_eq!(x::get_fmu_state::<M>(c, &mut state), OK);
        assert_eq!(x::serialized_fmu_state_size::<M>(c, state, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            x::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        x::free_instance::<M>(c);
        bytes
    };
    bytes.into_iter().map(|b| b as u8).collect()
}
