//! The rig's variables through the FMU: the `ActuatorModel` enumeration and its two
//! parameters, the figures with units and defaults, the outputs, and refused values.

// Test helpers outside #[test] functions may fail loudly too.
#![allow(clippy::unwrap_used)]

use fmi_export::instance::Instance;
use fmi_export::modeldesc;
use fmi_export::{Log, Model, model_description_xml};
use fmu_plant::QuarterCar;
use fmu_plant::model::{ActuatorModel, Rig};

fn instance() -> Instance<QuarterCar> {
    let guid = fmi_export::guid::<QuarterCar>();
    Instance::new("plant", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap()
}

fn vr(name: &str) -> u32 {
    QuarterCar::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .vr
}

#[test]
fn the_model_description_declares_the_rig() {
    let xml = model_description_xml::<QuarterCar>().unwrap();
    let md = modeldesc::read(&xml).unwrap();
    // The enumeration type with its two items, by value.
    assert!(xml.contains(r#"<SimpleType name="ActuatorModel""#), "{xml}");
    assert!(xml.contains(r#"<Item name="ideal" value="1""#));
    assert!(xml.contains(r#"<Item name="hydraulic" value="2""#));
    for (name, unit, start) in [
        ("supply_pressure", "Pa", Rig::DEFAULT.supply_pressure),
        ("piston_area", "m2", Rig::DEFAULT.piston_area),
        ("actuator_tau", "s", Rig::DEFAULT.actuator_tau),
        ("actuator_rate_max", "N/s", Rig::DEFAULT.actuator_rate_max),
        ("road_tau", "s", Rig::DEFAULT.road_tau),
        ("road_stroke", "m", Rig::DEFAULT.road_stroke),
        ("road_velocity_max", "m/s", Rig::DEFAULT.road_velocity_max),
    ] {
        let v = md.model_variables.iter().find(|v| v.name == name).unwrap();
        let text = format!("{v:?}");
        assert!(text.contains(&format!("{unit:?}")), "{name}: {text}");
        assert!(text.contains(&format!("{start:?}")), "{name}: {text}");
        assert!(v.description.as_deref().is_some_and(|d| !d.is_empty()));
    }
    for name in [
        "actuator_force",
        "load_pressure",
        "pan_position",
        "pan_velocity",
    ] {
        assert!(md.outputs().any(|(_, v)| v.name == name), "{name}");
    }
    // The rig's outputs come after the car's, so the car's outputs keep their order.
    assert!(vr("actuator_force") > vr("airborne_time"));
}

#[test]
fn hydraulic_by_enumeration_value_lags_the_force_and_the_pan() {
    let mut fmu = instance();
    fmu.set_integer(&[vr("actuator"), vr("road_actuator")], &[2, 2])
        .unwrap();
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.exit_initialization_mode().unwrap();
    assert_eq!(fmu.core.model.params().actuator, ActuatorModel::Hydraulic);
    fmu.set_real(&[vr("F"), vr("zr")], &[1000.0, 0.01]).unwrap();
    let mut out = [0.0; 3];
    let outs = [vr("actuator_force"), vr("pan_position"), vr("zs_ddot")];
    fmu.get_real(&outs, &mut out).unwrap();
    assert_eq!(out[..2], [0.0, 0.0], "nothing moved yet");
    assert_eq!(out[2], 0.0, "no force on the body yet");
    fmu.do_step(0.0, 0.01).unwrap();
    fmu.get_real(&outs, &mut out).unwrap();
    let tau = Rig::DEFAULT.actuator_tau;
    let expected = 1000.0 * (1.0 - (-0.01 / tau).exp());
    assert!(
        (out[0] - expected).abs() < 1e-9,
        "{} N vs {expected} N",
        out[0]
    );
    // 10 mm: within the velocity limit at 0.3 m/s, so a plain lag.
    let pan = 0.01 * (1.0 - (-0.01 / Rig::DEFAULT.road_tau).exp());
    assert!((out[1] - pan).abs() < 1e-12, "{} m vs {pan} m", out[1]);
    let mut back = [0];
    fmu.get_integer(&[vr("road_actuator")], &mut back).unwrap();
    assert_eq!(back, [2]);
}

#[test]
fn an_item_that_does_not_exist_is_refused_with_its_name() {
    let mut fmu = instance();
    let err = fmu.set_integer(&[vr("actuator")], &[3]).unwrap_err();
    let text = format!("{err:?}");
    assert!(text.contains("actuator = 3"), "{text}");
    assert_eq!(fmu.core.model.params().actuator, ActuatorModel::Ideal);
}

#[test]
fn a_bad_rig_figure_fails_initialisation_naming_it() {
    let mut fmu = instance();
    fmu.set_real(&[vr("piston_area")], &[0.0]).unwrap();
    fmu.setup_experiment(0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    let err = fmu.exit_initialization_mode().unwrap_err();
    assert!(format!("{err:?}").contains("piston_area"), "{err:?}");
}
