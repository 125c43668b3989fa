//! The FMI 3 importer on the Modelica Association's FMI 3 Reference FMUs
//! (`tests/data/reference-fmus/fmi3`): FMU state saved and restored (the run after a restore
//! repeats the run after the save bit for bit), types and ranges across the port types, and the
//! errors naming the FMU, the call and the time.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

use engine::importer::{Fmu, InstanceOptions};
use engine::participant::{Participant, PortType, StepOutcome};

fn open(name: &str) -> Fmu {
    let path: PathBuf = [
        env!("CARGO_MANIFEST_DIR"),
        "..",
        "tests",
        "data",
        "reference-fmus",
        "fmi3",
    ]
    .iter()
    .collect::<PathBuf>()
    .join(format!("{name}.fmu"));
    Fmu::open(&path).unwrap()
}

fn reference(p: &dyn Participant, name: &str) -> u32 {
    p.ports()
        .iter()
        .find(|port| port.name == name)
        .unwrap()
        .reference
}

#[test]
fn a_restored_state_repeats_the_run_bit_for_bit() {
    let fmu = open("VanDerPol");
    assert_eq!(fmu.description().fmi_version, "3.0");
    let mut p = fmu
        .instantiate_participant("vdp", &InstanceOptions::default())
        .unwrap();
    assert!(p.can_save_state());
    let x0 = reference(&*p, "x0");
    p.initialize(0.0, Some(20.0)).unwrap();
    let h = 0.01;
    let mut t = 0.0;
    for _ in 0..50 {
        assert_eq!(p.do_step(t, h).unwrap(), StepOutcome::Completed);
        t += h;
    }
    let saved = p.save_state().unwrap();
    let run = |p: &mut Box<dyn Participant>, mut t: f64| {
        let mut values = Vec::new();
        for _ in 0..50 {
            p.do_step(t, h).unwrap();
            t += h;
            let mut x = [0.0];
            p.get_real(&[x0], &mut x).unwrap();
            values.push(x[0].to_bits());
        }
        values
    };
    let first = run(&mut p, t);
    p.restore_state(&saved).unwrap();
    let again = run(&mut p, t);
    assert_eq!(first, again);
    // The state moved on: the restored run is not a constant.
    assert_ne!(first[0], first[49]);
    p.terminate().unwrap();
}

/// Feedthrough copies each input to its output: every FMI 3 type round-trips through the port
/// types (the largest Int8 and UInt16, a negative Int64, a Float32 rounded), and a value its
/// type cannot hold is refused with the call, the FMU and the time.
#[test]
fn every_type_round_trips_through_the_ports_and_ranges_are_checked() {
    let fmu = open("Feedthrough");
    let mut p = fmu
        .instantiate_participant("ft", &InstanceOptions::default())
        .unwrap();
    p.initialize(0.0, Some(1.0)).unwrap();
    let set_int = |p: &mut Box<dyn Participant>, name: &str, v: i32| {
        let r = reference(&**p, name);
        p.set_integer(&[r], &[v])
    };
    set_int(&mut p, "Int8_input", 127).unwrap();
    set_int(&mut p, "UInt16_input", 65535).unwrap();
    set_int(&mut p, "Int64_input", -5).unwrap();
    let f32_in = reference(&*p, "Float32_continuous_input");
    p.set_real(&[f32_in], &[0.1]).unwrap();
    let binary_in = reference(&*p, "Binary_input");
    p.set_string(&[binary_in], &["00ff10"]).unwrap();
    let bool_in = reference(&*p, "Boolean_input");
    p.set_boolean(&[bool_in], &[true]).unwrap();
    p.do_step(0.0, 0.1).unwrap();
    let outs = ["Int8_output", "UInt16_output", "Int64_output"].map(|n| reference(&*p, n));
    let mut ints = [0; 3];
    p.get_integer(&outs, &mut ints).unwrap();
    assert_eq!(ints, [127, 65535, -5]);
    let mut real = [0.0];
    p.get_real(&[reference(&*p, "Float32_continuous_output")], &mut real)
        .unwrap();
    assert_eq!(real[0], f64::from(0.1f32));
    let mut text = [String::new()];
    p.get_string(&[reference(&*p, "Binary_output")], &mut text)
        .unwrap();
    assert_eq!(text[0], "00ff10");
    let mut flag = [false];
    p.get_boolean(&[reference(&*p, "Boolean_output")], &mut flag)
        .unwrap();
    assert!(flag[0]);
    let error = set_int(&mut p, "UInt8_input", 256).unwrap_err().to_string();
    assert_eq!(
        error,
        "ft: fmi3SetUInt8: 256 does not fit the variable's type UInt8 (FMU Feedthrough, t = 0.1 s)"
    );
    let error = p
        .set_string(&[binary_in], &["xyz"])
        .unwrap_err()
        .to_string();
    assert!(error.contains("is not hexadecimal"), "{error}");
    let kinds: Vec<PortType> = p
        .ports()
        .iter()
        .filter(|port| port.name.starts_with("Binary"))
        .map(|port| port.kind)
        .collect();
    assert_eq!(kinds, [PortType::String, PortType::String]);
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn the_binary_comes_from_the_platform_tuple_folder() {
    let fmu = open("Dahlquist");
    let binary = fmu.binary_path().unwrap();
    assert!(
        binary.ends_with("binaries/x86_64-linux/Dahlquist.so"),
        "{}",
        binary.display()
    );
}
