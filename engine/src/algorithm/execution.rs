//! The master loop: at each communication point t_n = start + n*h, execute the plan's exchanges,
//! show the values to the observers, then step every participant due at t_n.
//!
//! Time is computed from the step index, never accumulated, so no drift builds up over millions
//! of steps. A participant with multiple m is due at n = 0, m, 2m, ... (and at the last point),
//! takes steps of m*h (the last one shortened to end at the stop time), and is neither read nor
//! written in between: its inputs and outputs are held.

use crate::participant::{ParticipantError, StepOutcome};
use crate::system::System;

use super::observer::{Observer, RunInfo, Wanted};
use super::plan::Plan;
use super::{Method, RunError, Settings, Summary};
use super::{rollback, schedule};

/// Checks the settings and compiles the transfer plan (this is where an algebraic loop shows).
pub fn prepare(system: &System, settings: &Settings) -> Result<Plan, RunError> {
    steps_of(settings)?;
    if let Some(m) = settings.multiples.iter().find(|&&m| m == 0) {
        return Err(RunError::Settings(format!(
            "a step multiple of {m} is not allowed"
        )));
    }
    if settings.multiples.len() > system.participants().len() {
        return Err(RunError::Settings(format!(
            "{} step multiples for {} participants",
            settings.multiples.len(),
            system.participants().len()
        )));
    }
    if settings.rollback.is_some() {
        if settings.multiples.iter().any(|&m| m != 1) {
            let message = "rollback needs a single rate (every step multiple 1)".to_owned();
            return Err(RunError::Settings(message));
        }
        if let Some(p) = system.participants().iter().find(|p| !p.can_save_state()) {
            return Err(RunError::Settings(format!(
                "rollback needs every participant to save its state, and `{}` cannot",
                p.name()
            )));
        }
    }
    let exchanges = match settings.method {
        Method::GaussSeidel => schedule::gauss_seidel(system)?,
        Method::Jacobi => schedule::jacobi(system),
    };
    Ok(Plan::compile(system, &exchanges, None))
}

/// The outputs a run must read: every connected one, and those the observers want (`None`:
/// all, when an observer wants everything).
fn needed_outputs(
    system: &System,
    observers: &[&mut dyn Observer],
) -> Option<std::collections::HashSet<crate::system::PortId>> {
    let mut needed: std::collections::HashSet<_> =
        system.connections().iter().map(|c| c.from).collect();
    for observer in observers {
        match observer.wants() {
            Wanted::Everything => return None,
            Wanted::Only(names) => needed.extend(names.iter().filter_map(|n| system.find(n).ok())),
        }
    }
    Some(needed)
}

/// Number of base steps between start and stop.
fn steps_of(settings: &Settings) -> Result<u64, RunError> {
    let Settings {
        start, stop, step, ..
    } = *settings;
    if !(step.is_finite() && step > 0.0) {
        return Err(RunError::Settings(format!(
            "the step must be positive, not {step} s"
        )));
    }
    if !(start.is_finite() && stop.is_finite() && stop >= start) {
        return Err(RunError::Settings(format!(
            "the stop time {stop} s must not be before the start time {start} s"
        )));
    }
    let span = stop - start;
    let steps = (span / step).round();
    if (steps * step - span).abs() > 1e-9 * span.max(step) || steps > 9.0e15 {
        return Err(RunError::Settings(format!(
            "{span} s from start to stop is not a whole number of {step} s steps"
        )));
    }
    Ok(steps as u64)
}

/// Initialises the participants, runs from start to stop, terminates them. Observers are
/// finished, and participants terminated, also when the run fails, so results so far are kept.
pub fn run(
    system: &mut System,
    settings: &Settings,
    observers: &mut [&mut dyn Observer],
) -> Result<Summary, RunError> {
    let mut plan = prepare(system, settings)?;
    if let Some(needed) = needed_outputs(system, observers) {
        let exchanges = match settings.method {
            Method::GaussSeidel => schedule::gauss_seidel(system)?,
            Method::Jacobi => schedule::jacobi(system),
        };
        plan = Plan::compile(system, &exchanges, Some(&needed));
    }
    let steps = steps_of(settings)?;
    let outcome = initialize(system, settings).and_then(|()| {
        let info = RunInfo {
            start: settings.start,
            stop: settings.stop,
            step: settings.step,
            steps,
        };
        for observer in observers.iter_mut() {
            observer
                .started(&plan.layout, &info)
                .map_err(|source| RunError::Observer {
                    time: settings.start,
                    source,
                })?;
        }
        march(system, settings, steps, &mut plan, observers)
    });
    let finished = finish(observers);
    let last_time = match &outcome {
        Ok(summary) => summary.end_time,
        Err(RunError::Participant { time, .. } | RunError::Observer { time, .. }) => *time,
        Err(_) => settings.start,
    };
    let terminated = terminate(system, last_time);
    let summary = outcome?;
    finished.map_err(|source| RunError::Observer {
        time: summary.end_time,
        source,
    })?;
    terminated?;
    Ok(summary)
}

fn initialize(system: &mut System, settings: &Settings) -> Result<(), RunError> {
    for p in system.participants_mut() {
        p.initialize(settings.start, Some(settings.stop))
            .map_err(|source| participant_error(p.name(), "initialize", settings.start, source))?;
    }
    Ok(())
}

fn march(
    system: &mut System,
    settings: &Settings,
    steps: u64,
    plan: &mut Plan,
    observers: &mut [&mut dyn Observer],
) -> Result<Summary, RunError> {
    let multiples: Vec<u64> = (0..system.participants().len())
        .map(|i| settings.multiples.get(i).copied().unwrap_or(1))
        .collect();
    let due = |participant: usize, n: u64| {
        let m = multiples[participant];
        m == 1 || n.is_multiple_of(m) || n == steps
    };
    let mut values = plan.layout.values();
    let participants = system.participants_mut();
    for n in 0..=steps {
        let time = settings.start + n as f64 * settings.step;
        for stage in plan.stages.iter_mut() {
            if !due(stage.participant, n) {
                continue;
            }
            let p = &mut participants[stage.participant];
            stage
                .execute(p.as_mut(), &mut values)
                .map_err(|(call, source)| participant_error(p.name(), call, time, source))?;
        }
        for observer in observers.iter_mut() {
            observer
                .observed(n, time, &values)
                .map_err(|source| RunError::Observer { time, source })?;
        }
        if n == steps {
            break;
        }
        if let Some(halvings) = settings.rollback {
            let length = settings.step;
            let refused =
                rollback::advance(participants, plan, &mut values, time, length, halvings)?;
            if let Some(who) = refused {
                return Ok(discarded(n, time, who));
            }
            continue;
        }
        for (i, p) in participants.iter_mut().enumerate() {
            if !due(i, n) {
                continue;
            }
            let length = multiples[i].min(steps - n) as f64 * settings.step;
            let outcome = p
                .do_step(time, length)
                .map_err(|source| participant_error(p.name(), "do_step", time, source))?;
            if outcome == StepOutcome::Discarded {
                return Ok(discarded(n, time, p.name().to_owned()));
            }
        }
    }
    Ok(Summary {
        last_step: steps,
        end_time: settings.stop,
        discarded_by: None,
    })
}

fn discarded(last_step: u64, end_time: f64, by: String) -> Summary {
    Summary {
        last_step,
        end_time,
        discarded_by: Some(by),
    }
}

fn finish(observers: &mut [&mut dyn Observer]) -> Result<(), super::observer::ObserverError> {
    let mut first = Ok(());
    for observer in observers.iter_mut() {
        let result = observer.finished();
        if first.is_ok() {
            first = result;
        }
    }
    first
}

/// Terminates every participant; the first failure is reported, the others still terminate.
fn terminate(system: &mut System, time: f64) -> Result<(), RunError> {
    let mut first = Ok(());
    for p in system.participants_mut() {
        let result = p
            .terminate()
            .map_err(|source| participant_error(p.name(), "terminate", time, source));
        if first.is_ok() {
            first = result;
        }
    }
    first
}

pub(super) fn participant_error(
    participant: &str,
    call: &'static str,
    time: f64,
    source: ParticipantError,
) -> RunError {
    RunError::Participant {
        participant: participant.to_owned(),
        call,
        time,
        source: Box::new(source),
    }
}
