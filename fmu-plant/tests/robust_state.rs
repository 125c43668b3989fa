//! QuarterCar.fmu against damaged serialized FMU states (see `fmi_export::testkit::state`).

use fmi_export::testkit::state;
use fmu_plant::QuarterCar;

#[test]
fn every_truncation_and_every_bit_flip_is_refused() {
    state::every_truncation_and_every_bit_flip_is_refused::<QuarterCar>();
}

#[test]
fn payload_garbage_under_a_valid_checksum_is_refused_or_harmless() {
    state::payload_garbage_under_a_valid_checksum_is_refused_or_harmless::<QuarterCar>();
}
