//! The master loop: at each communication point t_n of the grid, execute the plan's exchanges,
//! show the values to the observers, then step every participant due at t_n.
//!
//! The first point is special: each participant is initialised just before its outputs are
//! first read, so the inputs the schedule sets before that are its initial inputs (an FMU takes
//! them in initialization mode, and starts from them, as `fmpy simulate` does with its input
//! file). A participant with multiple m is due at n = 0, m, 2m, ... (and at the last point),
//! takes steps of m*h (the last one cut at the stop time), and is neither read nor written in
//! between: its inputs and outputs are held.

use crate::pacer::Pace;
use crate::participant::StepOutcome;
use crate::system::System;

use super::grid::Grid;
use super::observer::{Observer, RunInfo, Wanted};
use super::plan::{Plan, Recorded};
use super::values::Values;
use super::{Method, RunError, Settings, Summary};
use super::{rollback, schedule};

/// Checks the settings and compiles the transfer plan (this is where an algebraic loop shows).
pub fn prepare(system: &System, settings: &Settings) -> Result<Plan, RunError> {
    prepare_for(system, settings, &Recorded::Outputs)
}

fn prepare_for(
    system: &System,
    settings: &Settings,
    recorded: &Recorded,
) -> Result<Plan, RunError> {
    grid_of(settings)?;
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
    Ok(Plan::compile(system, &exchanges, recorded))
}

fn grid_of(settings: &Settings) -> Result<Grid, RunError> {
    Grid::new(settings.start, settings.stop, settings.step)
}

/// The ports the observers record: every output when one of them wants everything.
fn recorded(system: &System, observers: &[&mut dyn Observer]) -> Recorded {
    let mut ports = std::collections::HashSet::new();
    for observer in observers {
        match observer.wants() {
            Wanted::Everything => return Recorded::Outputs,
            Wanted::Only(names) => ports.extend(names.iter().filter_map(|n| system.find(n).ok())),
        }
    }
    Recorded::Only(ports)
}

/// Initialises the participants, runs from start to stop, terminates them. Observers are
/// finished, and participants terminated, also when the run fails, so results so far are kept.
pub fn run(
    system: &mut System,
    settings: &Settings,
    observers: &mut [&mut dyn Observer],
) -> Result<Summary, RunError> {
    execute(system, settings, observers, None)
}

/// [`run`], each communication point held back until its wall-clock deadline.
pub fn run_paced(
    system: &mut System,
    settings: &Settings,
    observers: &mut [&mut dyn Observer],
    pacer: &mut dyn Pace,
) -> Result<Summary, RunError> {
    execute(system, settings, observers, Some(pacer))
}

fn execute(
    system: &mut System,
    settings: &Settings,
    observers: &mut [&mut dyn Observer],
    pacer: Option<&mut dyn Pace>,
) -> Result<Summary, RunError> {
    let mut plan = prepare_for(system, settings, &recorded(system, observers))?;
    let grid = grid_of(settings)?;
    let mut run = Run {
        grid,
        multiples: (0..system.participants().len())
            .map(|i| settings.multiples.get(i).copied().unwrap_or(1))
            .collect(),
        rollback: settings.rollback,
        values: plan.layout.values(),
        pacer,
    };
    let outcome = run.start(system, &mut plan, observers).and_then(|()| {
        let info = RunInfo {
            start: grid.start,
            stop: grid.stop,
            step: grid.step,
            steps: grid.steps,
        };
        for observer in observers.iter_mut() {
            observer
                .started(&plan.layout, &info)
                .map_err(|source| RunError::Observer {
                    time: grid.start,
                    source,
                })?;
        }
        run.march(system, &mut plan, observers)
    });
    let finished = finish(observers);
    let last_time = match &outcome {
        Ok(summary) => summary.end_time,
        Err(RunError::Participant { time, .. } | RunError::Observer { time, .. }) => *time,
        Err(_) => grid.start,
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

/// The state of one run.
struct Run<'p> {
    grid: Grid,
    /// Per participant: its step as a multiple of the base step.
    multiples: Vec<u64>,
    rollback: Option<u32>,
    values: Values,
    pacer: Option<&'p mut dyn Pace>,
}

impl Run<'_> {
    fn due(&self, participant: usize, n: u64) -> bool {
        let m = self.multiples[participant];
        m == 1 || n.is_multiple_of(m) || n == self.grid.steps
    }

    /// The exchanges of the first point, each participant initialised before its first read;
    /// the ones nobody reads are initialised after.
    fn start(
        &mut self,
        system: &mut System,
        plan: &mut Plan,
        observers: &[&mut dyn Observer],
    ) -> Result<(), RunError> {
        let start = self.grid.start;
        let stop = Some(self.grid.stop);
        let participants = system.participants_mut();
        let mut initialized = vec![false; participants.len()];
        if let Some(pacer) = self.pacer.as_deref_mut() {
            pacer.begin(start);
        }
        let sampled = observers.iter().any(|o| o.samples(0));
        for stage in plan.stages.iter_mut() {
            let p = &mut participants[stage.participant];
            if stage.is_get() && !initialized[stage.participant] {
                p.initialize(start, stop)
                    .map_err(|e| RunError::participant(p.name(), "initialize", start, e))?;
                initialized[stage.participant] = true;
            }
            if stage.record_only && !sampled {
                continue;
            }
            stage
                .execute(p.as_mut(), &mut self.values)
                .map_err(|(call, e)| RunError::participant(p.name(), call, start, e))?;
        }
        for (p, done) in participants.iter_mut().zip(initialized) {
            if !done {
                p.initialize(start, stop)
                    .map_err(|e| RunError::participant(p.name(), "initialize", start, e))?;
            }
        }
        Ok(())
    }

    /// The exchanges of point `n` (n > 0) with the participants due.
    fn exchange(
        &mut self,
        system: &mut System,
        plan: &mut Plan,
        n: u64,
        sampled: bool,
    ) -> Result<(), RunError> {
        let time = self.grid.time(n);
        let participants = system.participants_mut();
        for (i, p) in participants.iter_mut().enumerate() {
            if self.due(i, n) {
                p.communication_point(time);
            }
        }
        for stage in plan.stages.iter_mut() {
            if !self.due(stage.participant, n) || (stage.record_only && !sampled) {
                continue;
            }
            let p = &mut participants[stage.participant];
            stage
                .execute(p.as_mut(), &mut self.values)
                .map_err(|(call, e)| RunError::participant(p.name(), call, time, e))?;
        }
        Ok(())
    }

    fn march(
        &mut self,
        system: &mut System,
        plan: &mut Plan,
        observers: &mut [&mut dyn Observer],
    ) -> Result<Summary, RunError> {
        let steps = self.grid.steps;
        for n in 0..=steps {
            let time = self.grid.time(n);
            if n > 0 {
                if let Some(pacer) = self.pacer.as_deref_mut() {
                    pacer.wait(time);
                }
                let sampled = observers.iter().any(|o| o.samples(n));
                self.exchange(system, plan, n, sampled)?;
            }
            for observer in observers.iter_mut() {
                observer
                    .observed(n, time, &self.values)
                    .map_err(|source| RunError::Observer { time, source })?;
            }
            if n == steps {
                break;
            }
            match self.step(system, plan, n)? {
                None => {}
                Some(Stop::Discarded(who)) => {
                    return Ok(Summary {
                        last_step: n,
                        end_time: time,
                        discarded_by: Some(who),
                        terminated_by: None,
                    });
                }
                Some(Stop::Terminated(who, at)) => {
                    self.last_point(system, plan, observers, at)?;
                    return Ok(Summary {
                        last_step: n + 1,
                        end_time: at,
                        discarded_by: None,
                        terminated_by: Some(who),
                    });
                }
            }
        }
        Ok(Summary {
            last_step: steps,
            end_time: self.grid.stop,
            discarded_by: None,
            terminated_by: None,
        })
    }

    /// The point at which a participant ended the simulation: every output read and shown to
    /// the observers as the last point, as fmpy records it.
    fn last_point(
        &mut self,
        system: &mut System,
        plan: &mut Plan,
        observers: &mut [&mut dyn Observer],
        at: f64,
    ) -> Result<(), RunError> {
        let participants = system.participants_mut();
        for stage in plan.stages.iter_mut().filter(|s| s.is_get()) {
            let p = &mut participants[stage.participant];
            stage
                .execute(p.as_mut(), &mut self.values)
                .map_err(|(call, e)| RunError::participant(p.name(), call, at, e))?;
        }
        for observer in observers.iter_mut() {
            observer
                .observed(self.grid.steps, at, &self.values)
                .map_err(|source| RunError::Observer { time: at, source })?;
        }
        Ok(())
    }

    /// Steps every participant due at point `n`; says who stopped the run, if one did.
    fn step(
        &mut self,
        system: &mut System,
        plan: &mut Plan,
        n: u64,
    ) -> Result<Option<Stop>, RunError> {
        let time = self.grid.time(n);
        let participants = system.participants_mut();
        if let Some(halvings) = self.rollback {
            let length = self.grid.length(n, 1);
            let refused =
                rollback::advance(participants, plan, &mut self.values, time, length, halvings)?;
            return Ok(refused.map(Stop::Discarded));
        }
        for (i, p) in participants.iter_mut().enumerate() {
            if !self.due(i, n) {
                continue;
            }
            let length = self.grid.length(n, self.multiples[i]);
            let outcome = p
                .do_step(time, length)
                .map_err(|source| RunError::participant(p.name(), "do_step", time, source))?;
            match outcome {
                StepOutcome::Completed => {}
                StepOutcome::Discarded => return Ok(Some(Stop::Discarded(p.name().to_owned()))),
                StepOutcome::Terminated { at } => {
                    return Ok(Some(Stop::Terminated(p.name().to_owned(), at)));
                }
            }
        }
        Ok(None)
    }
}

/// Why a run ends before its stop time.
enum Stop {
    /// This participant refused its step.
    Discarded(String),
    /// This participant ended the simulation at this time.
    Terminated(String, f64),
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
            .map_err(|source| RunError::participant(p.name(), "terminate", time, source));
        if first.is_ok() {
            first = result;
        }
    }
    first
}
