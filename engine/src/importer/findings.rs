//! Which findings of the validator stop a run, and how the others are reported.
//!
//! FMUs from other tools often break rules that do not matter for running them: a derivative
//! that lists a parameter among its dependencies (the Reference FMUs' BouncingBall), states
//! without start values missing from InitialUnknowns. fmpy, fmusim and the vendors' tools run
//! them, so `qcar simulate` and `qcar run` do too: they refuse only what makes a run impossible
//! or meaningless, and report the rest as warnings, one line per rule. `qcar validate` reports
//! every finding as the standard grades it, and `--strict` refuses every error again.

use std::collections::HashMap;

use modeldesc::{ModelDescription, Problem, Rule, Severity, ValueType};

/// Whether a run of the FMU cannot go on with this finding: the wrong FMI version, no
/// Co-Simulation interface, or a value reference shared by variables of different causality
/// (setting a parameter would set an output, or reading an output read an input).
pub fn blocks_a_run(problem: &Problem, md: &ModelDescription) -> bool {
    if problem.severity != Severity::Error {
        return false;
    }
    match problem.rule {
        Rule::FmiVersion | Rule::InterfaceType => true,
        Rule::ValueReference => problem
            .variable
            .as_deref()
            .is_some_and(|name| shares_a_reference_across_causalities(md, name)),
        _ => false,
    }
}

/// Whether the value reference of `name` is also used by a variable of another causality.
fn shares_a_reference_across_causalities(md: &ModelDescription, name: &str) -> bool {
    let Some(variable) = md.variable_by_name(name) else {
        return false;
    };
    let key = |v: &modeldesc::ScalarVariable| (base(v.value_type()), v.value_reference);
    md.model_variables.iter().any(|other| {
        key(other) == key(variable) && other.effective_causality() != variable.effective_causality()
    })
}

/// Enumerations share the Integer references.
fn base(value_type: ValueType) -> ValueType {
    match value_type {
        ValueType::Enumeration => ValueType::Integer,
        other => other,
    }
}

/// Variables sharing a value reference with a variable of another causality, which the
/// standard's alias rule may allow (an input aliasing a calculated output) but no master can
/// drive: setting the one sets the other. One error per pair the validator did not report.
pub fn cross_causality_aliases(md: &ModelDescription, found: &[Problem]) -> Vec<Problem> {
    let reported = |name: &str| {
        found
            .iter()
            .any(|p| p.rule == Rule::ValueReference && p.variable.as_deref() == Some(name))
    };
    let mut problems = Vec::new();
    for (i, a) in md.model_variables.iter().enumerate() {
        for b in &md.model_variables[i + 1..] {
            let same = base(a.value_type()) == base(b.value_type())
                && a.value_reference == b.value_reference;
            if !same || a.effective_causality() == b.effective_causality() {
                continue;
            }
            if reported(&a.name) || reported(&b.name) {
                continue;
            }
            let message = format!(
                "{} value reference {} is also used by {} \"{}\": a master cannot set or read \
                 the one without the other",
                a.value_type(),
                a.value_reference,
                b.effective_causality(),
                b.name
            );
            problems.push(Problem::variable_error(
                Rule::ValueReference,
                &a.name,
                message,
            ));
        }
    }
    problems
}

/// One line per rule: its first finding, and how many more there are.
pub fn summarize<'a>(problems: impl IntoIterator<Item = &'a Problem>) -> Vec<String> {
    let mut by_rule: Vec<(Rule, &Problem, usize)> = Vec::new();
    let mut index: HashMap<Rule, usize> = HashMap::new();
    for problem in problems {
        match index.get(&problem.rule) {
            Some(&i) => by_rule[i].2 += 1,
            None => {
                index.insert(problem.rule, by_rule.len());
                by_rule.push((problem.rule, problem, 0));
            }
        }
    }
    by_rule
        .into_iter()
        .map(|(_, first, more)| {
            let line = first.clone().as_warning().to_string();
            match more {
                0 => line,
                1 => format!("{line} (and 1 more finding of this rule)"),
                n => format!("{line} (and {n} more findings of this rule)"),
            }
        })
        .collect()
}
