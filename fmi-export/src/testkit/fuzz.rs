//! The random call sequences, seed by seed, with the reset check between them.

use super::driver::{Driver, Poison, Tally};
use super::run::{instantiate, reference_run};
use super::state_table::S;
use crate::Model;
use crate::exports as x;

/// Steps of the run that tells a reset instance from a used one.
const REFERENCE_STEPS: usize = 10;

/// Drives `calls` random calls per seed; every `reset_every` calls, and at the end, resets the
/// instance and checks that it then behaves bit for bit as a new one.
pub fn fuzz<M: Model>(
    seeds: std::ops::Range<u64>,
    calls: u64,
    poisons: &[Poison],
    foreign: &[Vec<u8>],
) -> Tally {
    let fresh = {
        let c = instantiate::<M>("fresh");
        let bits = reference_run::<M>(c, REFERENCE_STEPS);
        // SAFETY: live component, not used afterwards.
        unsafe { x::free_instance::<M>(c) };
        bits
    };
    let mut total = Tally::default();
    for seed in seeds {
        let mut driver = Driver::<M>::new(seed, poisons, foreign.to_vec());
        let mut done = 0;
        while done < calls {
            driver.step_random();
            done += 1;
            if done % 5000 == 0 || done == calls {
                driver.reset();
                assert_eq!(
                    reference_run::<M>(driver.component(), REFERENCE_STEPS),
                    fresh,
                    "seed {seed}: after fmi2Reset"
                );
                driver.shadow.state = S::StepComplete;
                driver.shadow.time = (REFERENCE_STEPS - 1) as f64 * 1e-3 + 1e-3;
            }
        }
        let t = &driver.tally;
        total.calls += t.calls;
        total.illegal += t.illegal;
        total.steps += t.steps;
        total.discards += t.discards;
        total.restores += t.restores;
        total.resets += t.resets;
        total.error_states += t.error_states;
        driver.free();
    }
    total
}
