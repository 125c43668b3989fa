//! SuspensionController.fmu against a careless importer: random FMI call sequences through the
//! C functions (the export layer's test kit, as for the plant), damaged serialized states.

use fmi_export::testkit::{Poison, foreign_states, fuzz, state};
use fmu_controller::SuspensionController;

type M = SuspensionController;

#[test]
fn random_call_sequences_follow_the_fmi_state_table() {
    let poisons = [
        // Checked whatever the law (the LQR weights only when the LQR law is selected).
        Poison::named::<M>("kp", f64::INFINITY),
        Poison::named::<M>("alpha", 2.0),
    ];
    let tally = fuzz::<M>(0..8, 13_000, &poisons, &foreign_states());
    eprintln!("{tally:?}");
    assert!(tally.calls >= 100_000, "{tally:?}");
    assert!(tally.illegal >= 20_000, "{tally:?}");
    assert!(tally.steps >= 1_000, "{tally:?}");
    assert!(tally.restores >= 1_000 && tally.resets >= 500, "{tally:?}");
    assert!(
        tally.error_states >= 10,
        "the Error state was reached: {tally:?}"
    );
}

#[test]
fn every_truncation_and_every_bit_flip_is_refused() {
    state::every_truncation_and_every_bit_flip_is_refused::<M>();
}

#[test]
fn payload_garbage_under_a_valid_checksum_is_refused_or_harmless() {
    state::payload_garbage_under_a_valid_checksum_is_refused_or_harmless::<M>();
}
