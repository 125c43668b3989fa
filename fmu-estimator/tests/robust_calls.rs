//! RoadEstimator.fmu against a careless importer: random FMI call sequences through the C
//! functions (the export layer's test kit, as for the other FMUs), damaged serialized states,
//! and many instances on two threads.

use fmi_export::testkit::{Poison, foreign_states, fuzz, state};
use fmu_estimator::RoadEstimator;

type M = RoadEstimator;

#[test]
fn random_call_sequences_follow_the_fmi_state_table() {
    let poisons = [
        Poison::named::<M>("ms", 0.0),
        // Below n_min: the band is empty.
        Poison::named::<M>("n_max", 0.001),
    ];
    let tally = fuzz::<M>(0..4, 6_000, &poisons, &foreign_states());
    eprintln!("{tally:?}");
    assert!(tally.calls >= 20_000, "{tally:?}");
    assert!(tally.illegal >= 4_000, "{tally:?}");
    assert!(tally.steps >= 300, "{tally:?}");
    assert!(
        tally.error_states >= 2,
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

#[test]
fn sixteen_instances_on_two_threads_match_sequential_runs_bit_for_bit() {
    let (sequential, threaded) = fmi_export::testkit::threads::sequential_and_threaded::<M>(16, 40);
    assert!(
        sequential.windows(2).any(|w| w[0] != w[1]),
        "the instances differ"
    );
    for (n, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert!(a == b, "instance {n} differs when run on a thread");
    }
}
