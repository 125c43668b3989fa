//! The FMU's variable table against the library defaults and the FMI rules.

// Test helpers outside #[test] functions may fail loudly too.
#![allow(clippy::unwrap_used)]

use fmi_export::instance::Instance;
use fmi_export::modeldesc;
use fmi_export::variables::{BaseType, Causality, Kind};
use fmi_export::{Log, Model, model_description_xml};
use fmu_controller::SuspensionController;
use fmu_controller::controller::ControllerParams;

type M = SuspensionController;

#[test]
fn the_generated_model_description_passes_validation_and_reads_back() {
    let xml = model_description_xml::<M>().unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
    let back = modeldesc::read(&xml).unwrap();
    assert_eq!(back.model_variables.len(), M::VARIABLES.len());
    assert_eq!(
        modeldesc::write(&back).unwrap(),
        xml,
        "read-then-write is lossless"
    );
}

fn instance() -> Instance<M> {
    let guid = fmi_export::guid::<M>();
    Instance::new("controller", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap()
}

fn vr(name: &str) -> u32 {
    M::VARIABLES.iter().find(|v| v.name == name).unwrap().vr
}

/// The export layer applies the table's start values through the bindings; the result must be
/// the controller a library user gets from `ControllerParams::default()`.
#[test]
fn declared_start_values_are_the_library_defaults() {
    assert_eq!(*instance().core.model.params(), ControllerParams::default());
}

/// Each Real parameter reads back what was set through its binding, and sets its own field:
/// the parameters named below land where the library has them.
#[test]
fn each_real_parameter_is_bound_to_its_field() {
    let mut fmu = instance();
    let parameters: Vec<_> = M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.kind.base_type() == BaseType::Real)
        .collect();
    for (n, v) in parameters.iter().enumerate() {
        let Kind::Real(real, _) = v.kind else {
            unreachable!()
        };
        // Distinct values, inside every declared range (alpha is within [0, 1]).
        let value = real
            .max
            .map_or(1000.0 + n as f64, |max| max * 0.5 + n as f64 * 1e-3);
        fmu.set_real(&[v.vr], &[value]).unwrap();
        let mut back = [f64::NAN];
        fmu.get_real(&[v.vr], &mut back).unwrap();
        assert_eq!(back[0], value, "{}", v.name);
    }
    let mut fmu = instance();
    for (name, value) in [
        ("kb", -15000.0),
        ("kp", 123.0),
        ("ms", 250.0),
        ("tau", 0.02),
    ] {
        fmu.set_real(&[vr(name)], &[value]).unwrap();
    }
    let p = fmu.core.model.params();
    assert_eq!(
        (
            p.laws.skyhook.kb,
            p.laws.pid.kp,
            p.laws.lqr.vehicle.ms,
            p.actuator.tau
        ),
        (-15000.0, 123.0, 250.0, 0.02)
    );
}

/// What the state machine lets a caller set, the binding takes; what it never does, the
/// binding has no setter for.
#[test]
fn settable_variables_and_setters_agree() {
    for v in M::VARIABLES {
        let settable = v.causality == Causality::Parameter || v.causality == Causality::Input;
        assert_eq!(v.kind.is_settable(), settable, "{}", v.name);
    }
}
