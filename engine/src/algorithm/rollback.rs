//! Rollback on a discarded step: when a participant refuses a step (fmi2Discard), every
//! participant is restored to its state at the start of the step and the step is covered again
//! by two halves, with an exchange at the midpoint, down to a set number of halvings.
//!
//! This is a variable step inside the fixed communication grid: observers still see only the
//! points t_n = start + n*h, so results stay on the grid whatever the participants needed. It
//! needs every participant to save and restore its state (FMI canGetAndSetFMUstate), a state
//! that includes the inputs set before it was saved, as FMI states do, and a single rate.

use crate::participant::{Participant, Snapshot, StepOutcome};

use super::RunError;
use super::plan::Plan;
use super::values::Values;

/// Advances every participant from `time` by `length` (inputs already set at `time`). Returns
/// the participant that still discarded when no halving was left.
pub(super) fn advance(
    participants: &mut [Box<dyn Participant>],
    plan: &mut Plan,
    values: &mut Values,
    time: f64,
    length: f64,
    halvings_left: u32,
) -> Result<Option<String>, RunError> {
    let snapshots = save_all(participants, time)?;
    let Some(who) = step_all(participants, time, length)? else {
        return Ok(None);
    };
    if halvings_left == 0 {
        return Ok(Some(who));
    }
    restore_all(participants, &snapshots, time)?;
    let half = length / 2.0;
    if let Some(who) = advance(participants, plan, values, time, half, halvings_left - 1)? {
        return Ok(Some(who));
    }
    let middle = time + half;
    exchange(participants, plan, values, middle)?;
    advance(participants, plan, values, middle, half, halvings_left - 1)
}

/// Every stage of the plan at an intermediate time (single rate: everyone is due).
fn exchange(
    participants: &mut [Box<dyn Participant>],
    plan: &mut Plan,
    values: &mut Values,
    time: f64,
) -> Result<(), RunError> {
    for stage in plan.stages.iter_mut() {
        let p = &mut participants[stage.participant];
        stage
            .execute(p.as_mut(), values)
            .map_err(|(call, source)| RunError::participant(p.name(), call, time, source))?;
    }
    Ok(())
}

fn step_all(
    participants: &mut [Box<dyn Participant>],
    time: f64,
    length: f64,
) -> Result<Option<String>, RunError> {
    for p in participants.iter_mut() {
        let outcome = p
            .do_step(time, length)
            .map_err(|source| RunError::participant(p.name(), "do_step", time, source))?;
        // With rollback, a participant that ends the simulation ends the run as a refusal
        // does: at the last point every participant reached.
        if outcome != StepOutcome::Completed {
            return Ok(Some(p.name().to_owned()));
        }
    }
    Ok(None)
}

fn save_all(
    participants: &mut [Box<dyn Participant>],
    time: f64,
) -> Result<Vec<Snapshot>, RunError> {
    participants
        .iter_mut()
        .map(|p| {
            p.save_state()
                .map_err(|source| RunError::participant(p.name(), "save_state", time, source))
        })
        .collect()
}

fn restore_all(
    participants: &mut [Box<dyn Participant>],
    snapshots: &[Snapshot],
    time: f64,
) -> Result<(), RunError> {
    for (p, snapshot) in participants.iter_mut().zip(snapshots) {
        p.restore_state(snapshot)
            .map_err(|source| RunError::participant(p.name(), "restore_state", time, source))?;
    }
    Ok(())
}
