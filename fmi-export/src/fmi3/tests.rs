//! The FMI 3 functions driven as an importer would, on a model with every base type the export
//! layer has; the numbers against the exact solution, the refusals against their messages.

use super::exports::*;
use super::references;
use crate::logging::Log;
use crate::model::{Model, ModelInfo, ModelResult};
use crate::state_machine::Call;
use crate::variables::{
    Access, Boolean, Enumeration, EnumerationItem, EnumerationType, Kind, Real, Text, Variable,
    table,
};
use fmi_abi::fmi3::*;
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString};

/// x' = -k (x - u), exact over a step with u held; `mode` 2 doubles k; `frozen` holds x.
#[derive(Debug, Default, Clone, Serialize, Deserialize)]
struct Decay {
    k: f64,
    u: f64,
    x: f64,
    mode: i32,
    frozen: bool,
    label: String,
}

type V = Variable<Decay>;
const MODE: EnumerationType = EnumerationType {
    name: "Mode",
    description: "",
    items: &[
        EnumerationItem {
            name: "normal",
            value: 1,
            description: "",
        },
        EnumerationItem {
            name: "fast",
            value: 2,
            description: "",
        },
    ],
};

const VARIABLES: [V; 6] = table(&[&[
    V::parameter(
        "k",
        "",
        Kind::Real(Real::unit("").start(2.0), crate::field!(k)),
    ),
    V::input(
        "u",
        "",
        Kind::Real(Real::unit("").start(0.0), crate::field!(u)),
    ),
    V::output(
        "x",
        "",
        &[],
        Kind::Real(Real::unit(""), Access::read(|d| Ok(d.x))),
    ),
    V::parameter(
        "mode",
        "",
        Kind::Enumeration(
            Enumeration {
                declared_type: &MODE,
                start: Some(1),
            },
            crate::field!(mode),
        ),
    ),
    V::input(
        "frozen",
        "",
        Kind::Boolean(Boolean { start: Some(false) }, crate::field!(frozen)),
    ),
    V::parameter(
        "label",
        "",
        Kind::String(
            Text { start: Some("a") },
            Access::read_write(
                |d| Ok(d.label.clone()),
                |d, v| {
                    d.label = v;
                    Ok(())
                },
            ),
        ),
    ),
]]);

impl Model for Decay {
    const INFO: ModelInfo = crate::test_decay::DECAY_INFO;
    const VARIABLES: &'static [Variable<Self>] = &VARIABLES;

    fn initialize(&mut self, _start: f64, _log: &Log) -> ModelResult<()> {
        self.x = 1.0;
        Ok(())
    }
    fn do_step(&mut self, _time: f64, step: f64, _log: &Log) -> ModelResult<()> {
        if !self.frozen {
            let k = if self.mode == 2 { 2.0 * self.k } else { self.k };
            self.x = self.u + (self.x - self.u) * (-k * step).exp();
        }
        Ok(())
    }
}

/// The FMI 3 value reference of `name`.
fn vr(name: &str) -> u32 {
    let v = VARIABLES.iter().find(|v| v.name == name).unwrap();
    let position = Decay::VARIABLES
        .iter()
        .position(|w| w.name == v.name)
        .unwrap();
    references::of_position(position)
}

fn instantiate(token: &str, event_mode: bool) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    // SAFETY: valid strings, no callbacks, as an importer may pass them.
    unsafe {
        instantiate_co_simulation::<Decay>(
            c"decay".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            event_mode,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        )
    }
}

fn new_instance() -> fmi3Instance {
    let c = instantiate(&crate::guid::<Decay>(), false);
    assert!(!c.is_null());
    c
}

fn ok(status: fmi3Status) {
    assert_eq!(status, fmi3Status::OK);
}

fn messages(c: fmi3Instance) -> Vec<String> {
    // SAFETY: `c` is a live component of Decay.
    unsafe { crate::exports::log::<Decay>(c) }.unwrap().recent()
}

fn init(c: fmi3Instance) {
    // SAFETY: `c` is a live instance.
    unsafe {
        ok(enter_initialization_mode::<Decay>(
            c, false, 0.0, 0.0, true, 1.0,
        ));
        ok(simple::<Decay>(c, Call::ExitInitializationMode));
    }
}

fn get(c: fmi3Instance, vr: u32) -> f64 {
    let mut value = [f64::NAN];
    // SAFETY: one reference, one value.
    ok(unsafe { get_float64::<Decay>(c, &vr, 1, value.as_mut_ptr(), 1) });
    value[0]
}

/// One step; returns the status and the four outputs of fmi3DoStep.
fn step(c: fmi3Instance, time: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
    let mut flags = [true; 3];
    let mut last = f64::NAN;
    let [a, b, d] = &mut flags;
    // SAFETY: a live instance and valid output pointers.
    let status = unsafe { do_step::<Decay>(c, time, h, false, a, b, d, &mut last) };
    (status, flags, last)
}

#[test]
fn a_run_matches_the_exact_solution_and_do_step_reports_a_whole_step() {
    let c = new_instance();
    init(c);
    for n in 0..10 {
        let (status, flags, last) = step(c, n as f64 * 0.1, 0.1);
        ok(status);
        assert_eq!(
            flags, [false; 3],
            "no event, no termination, no early return"
        );
        assert_eq!(last, get(c, references::TIME));
    }
    assert!((get(c, vr("x")) - (-2.0f64).exp()).abs() < 1e-14);
    assert!((get(c, references::TIME) - 1.0).abs() < 1e-12);
    // SAFETY: live instance, freed once.
    unsafe {
        ok(simple::<Decay>(c, Call::Terminate));
        free_instance::<Decay>(c);
    }
}

#[test]
fn enumerations_travel_as_int64_booleans_as_bytes_and_strings_as_copies() {
    let c = new_instance();
    let (mode, frozen, label) = (vr("mode"), vr("frozen"), vr("label"));
    // SAFETY: one reference and one value per call, each pointer valid.
    unsafe {
        ok(set_int64::<Decay>(c, &mode, 1, &2, 1));
        assert_eq!(set_int64::<Decay>(c, &mode, 1, &3, 1), fmi3Status::ERROR);
        assert_eq!(
            set_int64::<Decay>(c, &mode, 1, &(1i64 << 40), 1),
            fmi3Status::ERROR
        );
        let value = c"b".as_ptr();
        ok(set_string::<Decay>(c, &label, 1, &value, 1));
        init(c);
        let mut got = [0i64];
        ok(get_int64::<Decay>(c, &mode, 1, got.as_mut_ptr(), 1));
        assert_eq!(got, [2]);
        let mut text: fmi3String = std::ptr::null();
        ok(get_string::<Decay>(c, &label, 1, &mut text, 1));
        assert_eq!(CStr::from_ptr(text).to_str().unwrap(), "b");
        ok(step(c, 0.0, 0.1).0);
        assert!(
            (get(c, vr("x")) - (-0.4f64).exp()).abs() < 1e-15,
            "mode fast: 2k"
        );
        // Any non-zero byte is true.
        let byte: u8 = 7;
        ok(set_boolean::<Decay>(
            c,
            &frozen,
            1,
            (&raw const byte).cast(),
            1,
        ));
        let before = get(c, vr("x"));
        ok(step(c, 0.1, 0.1).0);
        assert_eq!(get(c, vr("x")), before);
        let mut flag = [false];
        ok(get_boolean::<Decay>(c, &frozen, 1, flag.as_mut_ptr(), 1));
        assert_eq!(flag, [true]);
        free_instance::<Decay>(c);
    }
}

#[test]
fn a_call_of_the_wrong_type_or_shape_is_refused_with_a_message() {
    let c = new_instance();
    init(c);
    let (x, mode) = (vr("x"), vr("mode"));
    let mut int = [0i32];
    let mut float = [0f64; 2];
    // SAFETY: pointers valid for the lengths passed.
    unsafe {
        assert_eq!(
            get_int32::<Decay>(c, &mode, 1, int.as_mut_ptr(), 1),
            fmi3Status::ERROR
        );
        assert_eq!(
            get_float64::<Decay>(c, &x, 1, float.as_mut_ptr(), 2),
            fmi3Status::ERROR
        );
        assert_eq!(
            set_float64::<Decay>(c, &references::TIME, 1, &1.0, 1),
            fmi3Status::ERROR
        );
        assert_eq!(
            no_variables_of::<Decay>(c, Call::Get, "Float32", &x, 1),
            fmi3Status::ERROR
        );
        ok(no_variables_of::<Decay>(
            c,
            Call::Get,
            "Float32",
            std::ptr::null(),
            0,
        ));
        assert_eq!(
            not_applicable::<Decay>(c, "fmi3EnterStepMode", "no Event Mode"),
            fmi3Status::ERROR
        );
    }
    let log = messages(c).join("\n");
    for expected in [
        "value reference 4 is mode (Enumeration), not a Int32 variable",
        "2 values for 1 value references",
        "value reference 0 is time (Float64), not a Float64 variable",
        "value reference 3 is x (Float64), not a Float32 variable",
        "decay: fmi3EnterStepMode: no Event Mode",
    ] {
        assert!(log.contains(expected), "{expected:?} not in\n{log}");
    }
    // SAFETY: a wrong state is refused, not obeyed.
    assert_eq!(
        unsafe { enter_initialization_mode::<Decay>(c, false, 0.0, 0.0, false, 0.0) },
        fmi3Status::ERROR
    );
    assert!(
        messages(c).iter().any(
            |m| m.contains("fmi3EnterInitializationMode is not allowed in state Step Complete")
        )
    );
    // SAFETY: live instance.
    unsafe { free_instance::<Decay>(c) }
}

#[test]
fn a_wrong_token_event_mode_or_interface_gives_null() {
    assert!(instantiate("{wrong}", false).is_null());
    assert!(instantiate(&crate::guid::<Decay>(), true).is_null());
    // SAFETY: valid name, no logger.
    let me = unsafe {
        instantiate_other::<Decay>(
            "fmi3InstantiateModelExchange",
            "Model Exchange",
            c"me".as_ptr(),
            std::ptr::null_mut(),
            None,
        )
    };
    assert!(me.is_null());
}

#[test]
fn fmu_states_resume_bit_identically_and_the_stop_time_holds() {
    let c = new_instance();
    init(c);
    ok(step(c, 0.0, 0.1).0);
    let mut state: fmi3FMUState = std::ptr::null_mut();
    // SAFETY: a live instance and valid pointers throughout.
    unsafe {
        ok(get_fmu_state::<Decay>(c, &mut state));
        ok(step(c, 0.1, 0.1).0);
        let reference = get(c, vr("x"));
        let mut size = 0usize;
        ok(serialized_fmu_state_size::<Decay>(c, state, &mut size));
        let mut bytes = vec![0u8; size];
        ok(serialize_fmu_state::<Decay>(
            c,
            state,
            bytes.as_mut_ptr(),
            size,
        ));
        ok(set_fmu_state::<Decay>(c, state));
        assert_eq!(get(c, references::TIME), 0.1);
        ok(step(c, 0.1, 0.1).0);
        assert_eq!(get(c, vr("x")).to_bits(), reference.to_bits());
        let other = new_instance();
        let mut restored: fmi3FMUState = std::ptr::null_mut();
        ok(deserialize_fmu_state::<Decay>(
            other,
            bytes.as_ptr(),
            size,
            &mut restored,
        ));
        ok(set_fmu_state::<Decay>(other, restored));
        ok(step(other, 0.1, 0.1).0);
        assert_eq!(get(other, vr("x")).to_bits(), reference.to_bits());
        ok(free_fmu_state::<Decay>(c, &mut state));
        assert!(state.is_null());
        free_instance::<Decay>(other);
    }
    // The stop time of fmi3EnterInitializationMode (1 s) is not stepped past; the time the
    // FMU is at comes back as lastSuccessfulTime.
    let (status, _, last) = step(c, 0.2, 5.0);
    assert_eq!(status, fmi3Status::ERROR);
    assert_eq!(last, 0.2);
    // SAFETY: live instance.
    unsafe { free_instance::<Decay>(c) }
}

#[test]
fn the_description_is_fmi3_and_our_reader_accepts_it() {
    let xml = super::model_description_xml::<Decay>().unwrap();
    let read = modeldesc::fmi3::read(&xml).unwrap();
    assert_eq!(read.model.fmi_version, "3.0");
    assert_eq!(read.model.guid, crate::guid::<Decay>());
    let kinds: Vec<(String, u32, String)> = read
        .variables
        .iter()
        .map(|v| (v.name.clone(), v.value_reference, v.kind.to_string()))
        .collect();
    let expected = [
        ("time", 0, "Float64"),
        ("k", 1, "Float64"),
        ("u", 2, "Float64"),
        ("x", 3, "Float64"),
        ("mode", 4, "Enumeration"),
        ("frozen", 5, "Boolean"),
        ("label", 6, "String"),
    ];
    let expected: Vec<(String, u32, String)> = expected
        .iter()
        .map(|(n, vr, k)| ((*n).to_owned(), *vr, (*k).to_owned()))
        .collect();
    assert_eq!(kinds, expected);
    assert!(
        xml.contains("<Output valueReference=\"3\" dependencies=\"\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("<InitialUnknown valueReference=\"3\"/>"),
        "{xml}"
    );
    assert!(xml.contains("<Start value=\"a\"/>"), "{xml}");
    let cs = read.co_simulation.unwrap();
    assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state && !cs.has_event_mode);
}
