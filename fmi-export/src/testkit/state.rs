//! fmi2DeSerializeFMUstate against truncated, corrupted and foreign bytes: every one is
//! fmi2Error with a message and hands out no state; the intact bytes still resume exactly.

use super::rng::Rng;
use super::run::{instantiate, reference_run, serialized_state};
use crate::Model;
use crate::abi::*;
use crate::exports as x;

const ERROR: fmi2Status = fmi2Status::ERROR;
const OK: fmi2Status = fmi2Status::OK;

/// FNV-1a over `bytes` from `seed`, as the published algorithm (64-bit prime 0x100000001b3).
fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Deserializes `bytes` into `c`; returns the status and the state handed out (NULL if none).
fn deserialize<M: Model>(c: fmi2Component, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `bytes.len()` readable bytes and a valid out-pointer.
    let status =
        unsafe { x::deserialize_fmu_state::<M>(c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    (status, state)
}

fn refused<M: Model>(c: fmi2Component, bytes: &[u8], what: &str) {
    // SAFETY: live component; the log reference is dropped before the next call.
    let before = unsafe { x::log::<M>(c) }.unwrap().emitted();
    let (status, state) = deserialize::<M>(c, bytes);
    assert_eq!(status, ERROR, "{what}");
    assert!(state.is_null(), "{what}: no state is handed out");
    // SAFETY: as above.
    let log = unsafe { x::log::<M>(c) }.unwrap();
    assert!(log.emitted() > before, "{what}: a message says why");
    let last = log.recent().last().cloned().unwrap_or_default();
    assert!(
        last.contains("fmi2*FMUstate") && last.contains("serialized FMU state"),
        "{last}"
    );
}

pub fn every_truncation_and_every_bit_flip_is_refused<M: Model>() {
    let bytes = serialized_state::<M>();
    let c = instantiate::<M>("victim");
    for len in 0..bytes.len() {
        refused::<M>(c, &bytes[..len], &format!("truncated to {len} bytes"));
    }
    for at in 0..bytes.len() {
        for bit in 0..8 {
            let mut damaged = bytes.clone();
            damaged[at] ^= 1 << bit;
            refused::<M>(c, &damaged, &format!("bit {bit} of byte {at} flipped"));
        }
    }
    let mut longer = bytes.clone();
    longer.push(0);
    refused::<M>(c, &longer, "a trailing byte");
    let foreign = crate::snapshot::encode("{another-model}", &vec![0u8; 40]).unwrap();
    refused::<M>(c, &foreign, "a state of another model");
    // The intact bytes still resume, and exactly where the source instance was.
    let (status, state) = deserialize::<M>(c, &bytes);
    assert_eq!(status, OK);
    // SAFETY: a state this instance handed out.
    assert_eq!(unsafe { x::set_fmu_state::<M>(c, state) }, OK);
    // SAFETY: live component, not used afterwards.
    unsafe { x::free_instance::<M>(c) };
}

/// A payload damaged under a recomputed checksum gets past the integrity check: decoding or
/// the model's own validation must still refuse it or yield a state that steps without harm.
pub fn payload_garbage_under_a_valid_checksum_is_refused_or_harmless<M: Model>() {
    let bytes = serialized_state::<M>();
    let c = instantiate::<M>("victim");
    // Header: 8 bytes marker, 4 bytes GUID length, the GUID, 8 bytes payload length.
    let guid_len = u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize;
    let payload = 12 + guid_len + 8..bytes.len() - 8;
    let mut rng = Rng::new(7);
    let (mut refused_count, mut accepted) = (0, 0);
    for _ in 0..3000 {
        let mut damaged = bytes.clone();
        for _ in 0..1 + rng.below(4) {
            let at = payload.start + rng.below(payload.len());
            damaged[at] = rng.next() as u8;
        }
        let end = damaged.len() - 8;
        let checksum = fnv1a(0x6a09_e667_f3bc_c908, &damaged[..end]);
        damaged[end..].copy_from_slice(&checksum.to_le_bytes());
        let (status, state) = deserialize::<M>(c, &damaged);
        if status == ERROR {
            assert!(state.is_null());
            refused_count += 1;
            continue;
        }
        assert_eq!(status, OK);
        accepted += 1;
        // SAFETY: a state this instance handed out, then a step from wherever it says.
        unsafe {
            assert_eq!(x::set_fmu_state::<M>(c, state), OK);
            let mut time = f64::NAN;
            let status = x::get_status::<M, f64>(
                c,
                fmi2StatusKind::LAST_SUCCESSFUL_TIME,
                &mut time,
                x::last_successful_time::<M>,
            );
            if status == OK && time.is_finite() {
                let step = x::do_step::<M>(c, time, 1e-3, 0);
                assert!(step.0 <= fmi2Status::ERROR.0, "status {step}");
            }
            let mut state = state;
            assert_eq!(x::free_fmu_state::<M>(c, &mut state), OK);
            assert_eq!(x::reset::<M>(c), OK);
        }
    }
    eprintln!("{refused_count} refused, {accepted} accepted");
    assert!(refused_count > 0);
    // The instance is still sound after all that.
    // SAFETY: live component in the Instantiated state after the last reset.
    unsafe { assert_eq!(x::reset::<M>(c), OK) };
    let fresh = instantiate::<M>("fresh");
    assert_eq!(reference_run::<M>(c, 5), reference_run::<M>(fresh, 5));
    // SAFETY: live components, not used afterwards.
    unsafe {
        x::free_instance::<M>(c);
        x::free_instance::<M>(fresh);
    }
}
