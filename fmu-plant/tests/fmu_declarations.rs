//! The FMU's variable table against the library defaults and the FMI rules.

// Test helpers outside #[test] functions may fail loudly too.
#![allow(clippy::unwrap_used)]

use fmi_export::instance::Instance;
use fmi_export::modeldesc;
use fmi_export::variables::{BaseType, Causality, Kind};
use fmi_export::{Log, Model, model_description_xml};
use fmu_plant::QuarterCar;
use fmu_plant::model::{Params, Plant, RealOutput};

#[test]
fn the_generated_model_description_passes_validation_and_reads_back() {
    let xml = model_description_xml::<QuarterCar>().unwrap();
    let back = modeldesc::read(&xml).unwrap();
    assert_eq!(back.model_variables.len(), QuarterCar::VARIABLES.len());
    assert_eq!(
        modeldesc::write(&back).unwrap(),
        xml,
        "read-then-write is lossless"
    );
    let outputs: Vec<&str> = back.outputs().map(|(_, v)| v.name.as_str()).collect();
    assert_eq!(
        outputs.len(),
        RealOutput::ALL.len() + 2,
        "every Real output and the two flags"
    );
}

fn instance() -> Instance<QuarterCar> {
    let guid = fmi_export::guid::<QuarterCar>();
    Instance::new("plant", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap()
}

/// The export layer applies the table's start values through the bindings; the result must be
/// the plant a library user gets from `Params::default()`.
#[test]
fn declared_start_values_are_the_library_defaults() {
    assert_eq!(*instance().core.model.params(), Params::default());
}

/// Every Real output, in the library's order, serves the library's value of its name: the
/// binding reads the output the name says, from the plant's own evaluation.
#[test]
fn each_real_output_reads_the_library_output_of_its_name() {
    let mut fmu = instance();
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    let zr = QuarterCar::VARIABLES
        .iter()
        .find(|v| v.name == "zr")
        .unwrap();
    fmu.set_real(&[zr.vr], &[0.05]).unwrap();
    fmu.do_step(0.0, 0.01).unwrap();
    let mut plant = Plant::new(Params::default(), 0.0).unwrap();
    plant.set_road(0.05).unwrap();
    plant.step(0.01).unwrap();
    let expected = plant.outputs();
    let outputs: Vec<_> = QuarterCar::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.kind.base_type() == BaseType::Real)
        .collect();
    let names: Vec<&str> = outputs.iter().map(|v| v.name).collect();
    let library: Vec<&str> = RealOutput::ALL.iter().map(|o| o.name()).collect();
    assert_eq!(names, library);
    for (v, output) in outputs.iter().zip(RealOutput::ALL) {
        let Kind::Real(_, access) = v.kind else {
            unreachable!()
        };
        let got = (access.get)(&fmu.core.model).unwrap();
        assert_eq!(got.to_bits(), expected.get(output).to_bits(), "{}", v.name);
    }
}

/// What the state machine lets a caller set, the binding takes; what it never does, the
/// binding has no setter for.
#[test]
fn settable_variables_and_setters_agree() {
    for v in QuarterCar::VARIABLES {
        let settable = v.causality == Causality::Parameter || v.causality == Causality::Input;
        assert_eq!(v.kind.is_settable(), settable, "{}", v.name);
    }
}
