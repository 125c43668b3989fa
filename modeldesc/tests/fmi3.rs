//! FMI 3.0 descriptions: the Modelica Association's FMI 3 Reference FMUs (their
//! modelDescription.xml, read from the archives in tests/data) read, lower and validate as the
//! standard has them; Clocks is refused by name.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::Read;
use std::path::PathBuf;

use modeldesc::fmi3::{self, Fmi3Type};
use modeldesc::{Causality, Severity, ValueType};

fn description(name: &str) -> String {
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
    let file = std::fs::File::open(&path).unwrap();
    let mut archive = zip::ZipArchive::new(file).unwrap();
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    xml
}

const RUNNABLE: [&str; 8] = [
    "BouncingBall",
    "Dahlquist",
    "Feedthrough",
    "Resource",
    "Roberts",
    "Stair",
    "StateSpace",
    "VanDerPol",
];

/// BouncingBall's der(v) lists the parameter g among its dependencies, as its FMI 2 version
/// does: the one error expected (a run grades it a warning, as for FMI 2).
#[test]
fn every_reference_fmu_but_clocks_reads_and_validates_without_errors() {
    let mut all = Vec::new();
    for name in RUNNABLE {
        let xml = description(name);
        assert_eq!(fmi3::fmi_version(&xml).as_deref(), Some("3.0"), "{name}");
        let d = fmi3::read(&xml).unwrap_or_else(|e| panic!("{name}: {e}"));
        let errors: Vec<String> = fmi3::validate(&d)
            .into_iter()
            .filter(|p| p.severity == Severity::Error)
            .map(|p| format!("{name}: {p}"))
            .collect();
        all.extend(errors);
        let cs = d.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, name);
        assert_eq!(d.model.model_variables.len(), d.elements.len());
    }
    assert_eq!(
        all,
        [
            "BouncingBall: error [dependencies] variable \"der(v)\": Derivatives entry 6 depends \
          on \"g\", which is not an input, a state or the independent variable"
        ]
    );
}

#[test]
fn clocks_is_refused_naming_its_clocks() {
    let d = fmi3::read(&description("Clocks")).unwrap();
    assert!(d.co_simulation.is_none());
    let problems = fmi3::validate(&d);
    let refusal = problems
        .iter()
        .find(|p| p.message.contains("Clock variables"))
        .expect("a refusal");
    assert_eq!(refusal.severity, Severity::Error);
    assert!(refusal.message.contains("inClock1"), "{refusal}");
}

/// Feedthrough has one input and one output of every FMI 3 type: each lowers to the shared
/// base type its values travel as, keeps its value reference, and the outputs' dependencies
/// (value references in FMI 3) become the inputs' 1-based indices.
#[test]
fn feedthrough_types_lower_to_the_shared_base_types() {
    let d = fmi3::read(&description("Feedthrough")).unwrap();
    let md = &d.model;
    let expect = [
        (
            "Float32_continuous_input",
            ValueType::Real,
            Fmi3Type::Float32,
        ),
        ("Int8_output", ValueType::Integer, Fmi3Type::Int8),
        ("UInt64_input", ValueType::Integer, Fmi3Type::UInt64),
        ("Boolean_output", ValueType::Boolean, Fmi3Type::Boolean),
        ("String_input", ValueType::String, Fmi3Type::String),
        ("Binary_input", ValueType::String, Fmi3Type::Binary),
        (
            "Enumeration_output",
            ValueType::Enumeration,
            Fmi3Type::Enumeration,
        ),
    ];
    for (name, shared, exact) in expect {
        let v = md.variable_by_name(name).unwrap();
        assert_eq!(v.value_type(), shared, "{name}");
        let element = d.element(v.value_reference).unwrap();
        assert_eq!(element.kind, exact, "{name}");
        assert_eq!(element.value_reference, v.value_reference);
    }
    let binary = md.variable_by_name("Binary_input").unwrap();
    assert_eq!(
        binary.kind,
        modeldesc::VariableKind::String(modeldesc::StringAttributes {
            declared_type: None,
            start: Some("666f6f".into())
        })
    );
    let out = md.index_of("Int32_output").unwrap();
    let input = md.index_of("Int32_input").unwrap();
    let listed = md
        .model_structure
        .outputs
        .iter()
        .find(|u| u.index == out)
        .unwrap();
    assert_eq!(listed.dependencies, Some(vec![input]));
    assert_eq!(md.guid, "{37B954F1-CC86-4D8F-B97F-C7C36F6670D2}");
    let cs = d.co_simulation.unwrap();
    assert!(cs.has_event_mode && cs.can_return_early_after_intermediate_update);
    assert_eq!(cs.fixed_internal_step_size, Some(0.1));
}

/// StateSpace's arrays take their sizes from the structural parameters m, n, r (3 each): A is
/// 3 x 3 in row-major elements A[1,1] .. A[3,3] with the start values in order, and the
/// derivative of x[i] is der(x)[i].
#[test]
fn statespace_arrays_expand_by_their_structural_parameters() {
    let d = fmi3::read(&description("StateSpace")).unwrap();
    let md = &d.model;
    let a: Vec<_> = md
        .model_variables
        .iter()
        .filter(|v| v.name.starts_with("A["))
        .collect();
    assert_eq!(a.len(), 9);
    assert_eq!(a[1].name, "A[1,2]");
    assert_eq!(a[4].real_start(), Some(1.0));
    assert_eq!(a[1].real_start(), Some(0.0));
    let y: Vec<_> = md.outputs().map(|(_, v)| v.name.clone()).collect();
    assert_eq!(y, ["y[1]", "y[2]", "y[3]"]);
    let der2 = md.variable_by_name("der(x)[2]").unwrap();
    assert_eq!(der2.derivative_of(), md.index_of("x[2]"));
    let m = md.variable_by_name("m").unwrap();
    assert_eq!(m.effective_causality(), Causality::Parameter);
    let e = d
        .element(md.variable_by_name("A[3,1]").unwrap().value_reference)
        .unwrap();
    assert_eq!((e.value_reference, e.offset, e.count), (4, 6, 9));
}
