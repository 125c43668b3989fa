//! Rules of the causality x variability x initial table (FMI 2.0 section 2.2.7), per variable.

use crate::types::combinations::{allowed_initials, is_legal_combination};
use crate::types::enums::{Causality, Initial, ValueType, Variability};
use crate::types::model::ModelDescription;
use crate::types::variable::ScalarVariable;

use super::problem::{Problem, Rule};

pub(super) fn check(md: &ModelDescription, problems: &mut Vec<Problem>) {
    for v in &md.model_variables {
        let causality = v.effective_causality();
        let variability = v.effective_variability();
        if !is_legal_combination(causality, variability) {
            let message = format!(
                "causality \"{causality}\" with variability \"{variability}\" is not allowed"
            );
            problems.push(Problem::variable_error(
                Rule::CausalityVariability,
                &v.name,
                message,
            ));
            continue;
        }
        if variability == Variability::Continuous && v.value_type() != ValueType::Real {
            let message = format!(
                "only a Real can be continuous, this variable is of type {}",
                v.value_type()
            );
            problems.push(Problem::variable_error(
                Rule::ContinuousType,
                &v.name,
                message,
            ));
        }
        if v.can_handle_multiple_set_per_time_instant.is_some() && causality != Causality::Input {
            let message = "canHandleMultipleSetPerTimeInstant is only defined for inputs";
            problems.push(Problem::variable_error(Rule::MultipleSet, &v.name, message));
        }
        if check_initial(v, causality, variability, problems) {
            check_start(v, causality, problems);
        } else {
            // The start value's rules follow from `initial`, which is the fault here: judged by
            // a wrong `initial`, a correct start value would be reported as a second error.
            check_start_without_initial(v, causality, problems);
        }
    }
}

/// Whether `initial` is absent or allowed; a problem is pushed if not.
fn check_initial(
    v: &ScalarVariable,
    causality: Causality,
    variability: Variability,
    problems: &mut Vec<Problem>,
) -> bool {
    let Some(initial) = v.initial else {
        return true;
    };
    let allowed = allowed_initials(causality, variability);
    if allowed.contains(&initial) {
        return true;
    }
    let message = if allowed.is_empty() {
        format!("a {variability} {causality} must not have an initial attribute")
    } else {
        let names: Vec<&str> = allowed.iter().map(|i| i.as_str()).collect();
        format!(
            "initial \"{initial}\" is not allowed for a {variability} {causality} (allowed: {})",
            names.join(", ")
        )
    };
    problems.push(Problem::variable_error(Rule::Initial, &v.name, message));
    false
}

/// The start-value rules that do not depend on `initial`.
fn check_start_without_initial(
    v: &ScalarVariable,
    causality: Causality,
    problems: &mut Vec<Problem>,
) {
    let message = match (causality, v.kind.has_start()) {
        (Causality::Independent, true) => "the independent variable must not have a start value",
        (Causality::Input, false) => "an input must have a start value",
        _ => return,
    };
    problems.push(Problem::variable_error(Rule::StartValue, &v.name, message));
}

fn check_start(v: &ScalarVariable, causality: Causality, problems: &mut Vec<Problem>) {
    let has_start = v.kind.has_start();
    let initial = v.effective_initial();
    let message = match (causality, initial, has_start) {
        (Causality::Independent, _, true) => {
            "the independent variable must not have a start value".to_owned()
        }
        (Causality::Input, _, false) => "an input must have a start value".to_owned(),
        (_, Some(Initial::Calculated), true) => {
            format!("a calculated {causality} must not have a start value")
        }
        (_, Some(i @ (Initial::Exact | Initial::Approx)), false) => {
            format!("a {causality} with initial \"{i}\" must have a start value")
        }
        _ => return,
    };
    problems.push(Problem::variable_error(Rule::StartValue, &v.name, message));
}
