//! `validate`: the reference description is clean, and each rule catches a description broken
//! in exactly the way that rule is about (and no other rule fires on it).

// The helpers outside #[test] functions are test code too: they may fail loudly.
#![allow(clippy::expect_used, clippy::panic)]

mod common;

use modeldesc::*;

/// The problems, after checking that every one of them is about `rule`.
fn only(md: &ModelDescription, rule: Rule) -> Vec<Problem> {
    let problems = validate(md);
    assert!(!problems.is_empty(), "no problem found, expected [{rule}]");
    for p in &problems {
        assert_eq!(p.rule, rule, "unexpected problem: {p}\nall: {problems:#?}");
    }
    problems
}

/// The problems, after checking that each is about one of `rules`.
fn among(md: &ModelDescription, rules: &[Rule]) -> Vec<Problem> {
    let problems = validate(md);
    assert!(
        problems.iter().all(|p| rules.contains(&p.rule)),
        "{problems:#?}"
    );
    problems
}

/// Asserts that some problem names this variable and says this.
fn names(problems: &[Problem], variable: &str, says: &str) {
    assert!(
        problems
            .iter()
            .any(|p| p.variable.as_deref() == Some(variable) && p.message.contains(says)),
        "no problem on \"{variable}\" saying \"{says}\": {problems:#?}"
    );
}

fn var<'m>(md: &'m mut ModelDescription, name: &str) -> &'m mut ScalarVariable {
    md.model_variables
        .iter_mut()
        .find(|v| v.name == name)
        .expect("fixture variable")
}

fn real<'m>(md: &'m mut ModelDescription, name: &str) -> &'m mut RealAttributes {
    match &mut var(md, name).kind {
        VariableKind::Real(r) => r,
        other => panic!("{name} is not a Real: {other:?}"),
    }
}

#[test]
fn the_reference_descriptions_are_clean() {
    assert_eq!(validate(&common::valid()), vec![]);
}

#[test]
fn fmi_version_must_be_2_0() {
    let mut md = common::valid();
    md.fmi_version = "3.0".into();
    let p = only(&md, Rule::FmiVersion);
    assert!(p[0].message.contains("\"3.0\""));
}

#[test]
fn guid_must_not_be_empty() {
    let mut md = common::valid();
    md.guid = "  ".into();
    only(&md, Rule::Guid);
}

#[test]
fn an_interface_must_be_declared() {
    let mut md = common::valid();
    md.co_simulation = None;
    only(&md, Rule::InterfaceType);
}

#[test]
fn model_identifier_must_be_a_c_identifier() {
    let mut md = common::valid();
    if let Some(cs) = md.co_simulation.as_mut() {
        cs.model_identifier = "quarter-car".into();
    }
    let p = only(&md, Rule::ModelIdentifier);
    assert!(p[0].message.contains("quarter-car"));
}

#[test]
fn causality_and_variability_must_be_a_legal_pair() {
    let mut md = common::valid();
    var(&mut md, "zr").variability = Some(Variability::Fixed); // a fixed input
    let p = only(&md, Rule::CausalityVariability);
    names(&p, "zr", "\"input\" with variability \"fixed\"");
}

#[test]
fn initial_must_be_allowed_for_the_pair() {
    let mut md = common::valid();
    var(&mut md, "mode").initial = Some(Initial::Approx); // parameters are exact only
    names(
        &only(&md, Rule::Initial),
        "mode",
        "initial \"approx\" is not allowed",
    );
    let mut md = common::valid();
    var(&mut md, "zr").initial = Some(Initial::Exact); // inputs have no initial
    names(&only(&md, Rule::Initial), "zr", "must not have an initial");
}

#[test]
fn a_wrong_initial_is_one_problem_not_two() {
    // A fixed parameter with its (required) start value, but initial="calculated": the fault
    // is the initial, and the start value must not be blamed as well.
    let mut md = common::valid();
    var(&mut md, "mode").initial = Some(Initial::Calculated);
    let problems = only(&md, Rule::Initial);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    names(&problems, "mode", "initial \"calculated\" is not allowed");
}

#[test]
fn start_values_where_required_and_only_there() {
    let mut md = common::valid();
    real(&mut md, "a_s").start = Some(1.0);
    names(
        &only(&md, Rule::StartValue),
        "a_s",
        "a calculated output must not have a start value",
    );
    let mut md = common::valid();
    real(&mut md, "zr").start = None;
    names(
        &only(&md, Rule::StartValue),
        "zr",
        "an input must have a start value",
    );
    let mut md = common::valid();
    real(&mut md, "m_s").start = None;
    names(
        &only(&md, Rule::StartValue),
        "m_s",
        "initial \"exact\" must have a start value",
    );
    let mut md = common::valid();
    real(&mut md, "time").start = Some(0.0);
    names(
        &only(&md, Rule::StartValue),
        "time",
        "independent variable must not have a start",
    );
}

#[test]
fn the_documented_display_form() {
    let mut md = common::valid();
    var(&mut md, "a_s").name = "zs_out".into();
    real(&mut md, "zs_out").start = Some(0.0);
    let text = only(&md, Rule::StartValue)[0].to_string();
    assert_eq!(
        text,
        "error [start-value] variable \"zs_out\": a calculated output must not have a start value"
    );
}

#[test]
fn only_reals_may_be_continuous() {
    let mut md = common::valid();
    var(&mut md, "n_steps").variability = Some(Variability::Continuous);
    names(&only(&md, Rule::ContinuousType), "n_steps", "Integer");
}

#[test]
fn multiple_set_flag_only_on_inputs() {
    let mut md = common::valid();
    var(&mut md, "zr").can_handle_multiple_set_per_time_instant = Some(false);
    assert_eq!(validate(&md), vec![]);
    var(&mut md, "zs").can_handle_multiple_set_per_time_instant = Some(true);
    names(
        &only(&md, Rule::MultipleSet),
        "zs",
        "only defined for inputs",
    );
}

#[test]
fn names_must_be_unique() {
    let mut md = common::valid();
    var(&mut md, "k_total").name = "zs".into();
    names(&only(&md, Rule::UniqueName), "zs", "4 and 8");
}

#[test]
fn value_references_are_unique_per_type_except_for_calculated_aliases() {
    // m_s (vr 1) and zr (vr 2) both set from outside: a clash.
    let mut md = common::valid();
    var(&mut md, "zr").value_reference = 1;
    names(
        &only(&md, Rule::ValueReference),
        "zr",
        "also used by \"m_s\"",
    );
    // a_s is calculated: an alias of the state zs is fine.
    let mut md = common::valid();
    var(&mut md, "a_s").value_reference = 3;
    assert_eq!(validate(&md), vec![]);
    // The same number for different base types is no clash (n_steps and mode are vr 0 too).
    assert_eq!(validate(&common::valid()).len(), 0);
}

#[test]
fn outputs_are_listed_exactly_once_and_only_outputs() {
    let mut md = common::valid();
    md.model_structure.outputs.remove(1);
    names(&only(&md, Rule::Outputs), "n_steps", "listed 0 times");
    let mut md = common::valid();
    let twice = md.model_structure.outputs[0].clone();
    md.model_structure.outputs.push(twice);
    names(&only(&md, Rule::Outputs), "a_s", "listed 2 times");
    let mut md = common::valid();
    var(&mut md, "n_steps").causality = Some(Causality::Local);
    // Also, correctly, no longer an initial unknown.
    let p = among(&md, &[Rule::Outputs, Rule::InitialUnknowns]);
    names(&p, "n_steps", "causality is \"local\"");
}

#[test]
fn structure_indices_must_be_in_range() {
    let mut md = common::valid();
    md.model_structure.derivatives.push(Unknown {
        index: 0,
        ..Default::default()
    });
    md.model_structure.derivatives.push(Unknown {
        index: 42,
        ..Default::default()
    });
    let p = only(&md, Rule::StructureIndex);
    assert_eq!(p.len(), 2);
    assert!(p[1].message.contains("42 outside 1..=9"), "{}", p[1]);
}

#[test]
fn derivatives_must_have_a_derivative_attribute() {
    let mut md = common::valid();
    real(&mut md, "der_zs").derivative = None;
    // der_zs is still listed in Derivatives; zs is no longer a state.
    let problems = among(
        &md,
        &[Rule::Derivatives, Rule::Dependencies, Rule::InitialUnknowns],
    );
    names(&problems, "der_zs", "no derivative attribute");
    // The converse is only suspicious: a derivative attribute not listed is a warning.
    let mut md = common::valid();
    md.model_structure.derivatives.clear();
    md.model_structure.initial_unknowns.remove(0);
    for u in &mut md.model_structure.outputs {
        u.dependencies = Some(vec![3]);
    }
    for u in &mut md.model_structure.initial_unknowns {
        if let Some(d) = u.dependencies.as_mut() {
            d.retain(|i| *i != 4);
        }
    }
    let p = only(&md, Rule::Derivatives);
    assert_eq!(p[0].severity, Severity::Warning);
    names(&p, "der_zs", "not listed");
}

#[test]
fn derivative_attributes_point_in_range_to_a_real() {
    let mut md = common::valid();
    real(&mut md, "der_zs").derivative = Some(99);
    let problems = among(
        &md,
        &[
            Rule::DerivativeAttribute,
            Rule::Dependencies,
            Rule::InitialUnknowns,
        ],
    );
    names(&problems, "der_zs", "outside 1..=9");
    let mut md = common::valid();
    real(&mut md, "der_zs").derivative = Some(7); // n_steps, an Integer
    let problems = among(
        &md,
        &[
            Rule::DerivativeAttribute,
            Rule::Dependencies,
            Rule::InitialUnknowns,
        ],
    );
    names(&problems, "der_zs", "of type Integer, not Real");
}

#[test]
fn initial_unknowns_are_exactly_the_required_set_in_order() {
    let mut md = common::valid();
    md.model_structure.initial_unknowns.remove(3);
    names(
        &only(&md, Rule::InitialUnknowns),
        "k_total",
        "must be listed",
    );
    let mut md = common::valid();
    md.model_structure.initial_unknowns.push(Unknown {
        index: 9,
        dependencies: Some(vec![]),
        ..Default::default()
    });
    names(
        &only(&md, Rule::InitialUnknowns),
        "mode",
        "not an initial unknown",
    );
    let mut md = common::valid();
    md.model_structure.initial_unknowns.swap(0, 1);
    let p = only(&md, Rule::InitialUnknowns);
    assert!(p[0].message.contains("ascending"));
}

#[test]
fn dependencies_in_range_and_on_knowns_only() {
    let mut md = common::valid();
    md.model_structure.outputs[0].dependencies = Some(vec![3, 10]);
    names(
        &only(&md, Rule::Dependencies),
        "a_s",
        "index 10 outside 1..=9",
    );
    // An output cannot depend on a parameter at run time...
    let mut md = common::valid();
    md.model_structure.outputs[0].dependencies = Some(vec![2, 3]);
    names(&only(&md, Rule::Dependencies), "a_s", "depends on \"m_s\"");
    // ...nor on another output, at initialization.
    let mut md = common::valid();
    md.model_structure.initial_unknowns[1].dependencies = Some(vec![7]);
    names(
        &only(&md, Rule::Dependencies),
        "a_s",
        "depends on \"n_steps\"",
    );
}

#[test]
fn dependencies_kind_must_match_dependencies() {
    let mut md = common::valid();
    md.model_structure.outputs[0].dependencies_kind = Some(vec![DependenciesKind::Dependent]);
    names(
        &only(&md, Rule::DependenciesKind),
        "a_s",
        "2 dependencies but 1 dependenciesKind",
    );
    let mut md = common::valid();
    md.model_structure.outputs[0].dependencies = None;
    md.model_structure.outputs[0].dependencies_kind = Some(vec![DependenciesKind::Dependent]);
    names(&only(&md, Rule::DependenciesKind), "a_s", "no dependencies");
}

#[test]
fn units_must_be_declared() {
    let mut md = common::valid();
    real(&mut md, "zs").unit = Some("furlong".into());
    names(&only(&md, Rule::Units), "zs", "\"furlong\"");
    let mut md = common::valid();
    real(&mut md, "zr").display_unit = Some("km".into());
    names(&only(&md, Rule::Units), "zr", "display unit \"km\"");
    // With no UnitDefinitions at all, every unit is undeclared: one error per variable.
    let mut md = common::valid();
    md.unit_definitions = None;
    let p = only(&md, Rule::Units);
    assert_eq!(
        p.iter()
            .filter(|p| p.message.contains("does not declare"))
            .count(),
        7
    );
}

#[test]
fn declared_types_must_exist_with_the_same_base_type() {
    let mut md = common::valid();
    real(&mut md, "zs").declared_type = Some("Position".into());
    names(
        &only(&md, Rule::DeclaredType),
        "zs",
        "\"Position\" is not defined",
    );
    let mut md = common::valid();
    real(&mut md, "zs").declared_type = Some("Mode".into());
    names(
        &only(&md, Rule::DeclaredType),
        "zs",
        "has base type Enumeration but the variable is of type Real",
    );
}

#[test]
fn bounds_must_be_ordered_and_contain_the_start() {
    let mut md = common::valid();
    real(&mut md, "m_s").start = Some(-1.0);
    names(&only(&md, Rule::Bounds), "m_s", "start -1 is below min 0");
    let mut md = common::valid();
    real(&mut md, "m_s").max = Some(-5.0);
    let p = only(&md, Rule::Bounds);
    names(&p, "m_s", "min 0 is greater than max -5");
    names(&p, "m_s", "start 400 is above max -5");
    // Bounds inherited from the declared type count too.
    let mut md = common::valid();
    md.type_definitions.push(SimpleType {
        name: "Small".into(),
        description: None,
        kind: SimpleTypeKind::Real(RealType {
            max: Some(1.0),
            ..Default::default()
        }),
    });
    real(&mut md, "m_s").declared_type = Some("Small".into());
    names(&only(&md, Rule::Bounds), "m_s", "above max 1");
}

#[test]
fn enumeration_start_must_be_an_item() {
    let mut md = common::valid();
    if let VariableKind::Enumeration(e) = &mut var(&mut md, "mode").kind {
        e.start = Some(3);
    }
    names(
        &only(&md, Rule::EnumerationStart),
        "mode",
        "3 is not an item of enumeration \"Mode\"",
    );
}

#[test]
fn all_problems_are_reported_not_just_the_first() {
    let mut md = common::valid();
    md.guid.clear();
    md.fmi_version = "1.0".into();
    real(&mut md, "a_s").start = Some(1.0);
    real(&mut md, "zs").unit = Some("furlong".into());
    let rules: Vec<Rule> = validate(&md).iter().map(|p| p.rule).collect();
    for rule in [Rule::Guid, Rule::FmiVersion, Rule::StartValue, Rule::Units] {
        assert!(rules.contains(&rule), "{rule} missing from {rules:?}");
    }
}

#[test]
fn rule_ids_are_kebab_case() {
    for rule in [
        Rule::CausalityVariability,
        Rule::DependenciesKind,
        Rule::InitialUnknowns,
    ] {
        let id = rule.to_string();
        assert!(
            id.chars().all(|c| c.is_ascii_lowercase() || c == '-'),
            "{id}"
        );
    }
}
