//! QuarterCar.fmu against a careless importer: random FMI call sequences through the C
//! functions, damaged serialized states. Never a crash or an escaped panic; every illegal call
//! is fmi2Error with a message; after fmi2Reset the instance behaves as a new one.

use fmi_export::testkit::{Poison, foreign_states, fuzz};
use fmu_plant::QuarterCar;

#[test]
fn random_call_sequences_follow_the_fmi_state_table() {
    let poisons = [
        Poison::named::<QuarterCar>("ms", -300.0),
        Poison::named::<QuarterCar>("kt", 0.0),
    ];
    let tally = fuzz::<QuarterCar>(0..8, 13_000, &poisons, &foreign_states());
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
