//! The FMU's variable table against the library defaults and the FMI rules.

#![allow(clippy::unwrap_used)]

use fmi_export::instance::Instance;
use fmi_export::modeldesc;
use fmi_export::variables::Causality;
use fmi_export::{Log, Model, model_description_xml};
use fmu_estimator::{EstimatorParams, RoadEstimator};

type M = RoadEstimator;

#[test]
fn the_generated_model_description_passes_validation_and_reads_back() {
    let xml = model_description_xml::<M>().unwrap();
    let back = modeldesc::read(&xml).unwrap();
    assert_eq!(back.model_variables.len(), M::VARIABLES.len());
    assert_eq!(
        modeldesc::write(&back).unwrap(),
        xml,
        "read-then-write is lossless"
    );
}

/// The table's start values, applied through the bindings, are the library defaults.
#[test]
fn declared_start_values_are_the_library_defaults() {
    let guid = fmi_export::guid::<M>();
    let fmu = Instance::<M>::new("estimator", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap();
    assert_eq!(*fmu.core.model.params(), EstimatorParams::default());
}

/// The names the issue and the README promise.
#[test]
fn the_public_variables_exist_with_their_causality() {
    let find = |name: &str| {
        M::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .causality
    };
    for name in [
        "zr_hat",
        "zr_sigma",
        "zr_smoothed",
        "zr_smoothed_sigma",
        "zr_smoothed_time",
    ] {
        assert_eq!(find(name), Causality::Output, "{name}");
    }
    for name in ["zs_ddot", "zu_ddot", "susp_deflection", "F"] {
        assert_eq!(find(name), Causality::Input, "{name}");
    }
    for name in [
        "ms",
        "mu",
        "ks",
        "bs",
        "kt",
        "bt",
        "speed",
        "smoother_lag",
        "road_class",
    ] {
        assert_eq!(find(name), Causality::Parameter, "{name}");
    }
}
