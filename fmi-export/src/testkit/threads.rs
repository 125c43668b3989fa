//! Many instances of one FMU stepped from two threads at once must give, bit for bit, what each
//! gives alone: no state shared between instances, no dependence on the interleaving.

use super::rng::Rng;
use super::run::instantiate;
use crate::abi::*;
use crate::exports as x;
use crate::state_machine::Call;
use crate::{Causality, Kind, Model, Real, Variability};
use std::marker::PhantomData;

const OK: fmi2Status = fmi2Status::OK;

/// One instance with its own parameters and input pattern, advanced one step at a time.
struct Run<M: Model> {
    c: fmi2Component,
    seed: u64,
    step: usize,
    outputs: Vec<u32>,
    inputs: Vec<u32>,
    bits: Vec<u64>,
    _model: PhantomData<M>,
}

// SAFETY: a component is driven by one thread at a time (it moves, it is never shared), which
// is what FMI 2.0 allows for an instance.
unsafe impl<M: Model> Send for Run<M> {}

impl<M: Model> Run<M> {
    fn new(seed: u64) -> Self {
        let c = instantiate::<M>(&format!("instance{seed}"));
        let mut rng = Rng::new(seed);
        // A few fixed parameters a little off their defaults, different for each instance.
        for v in M::VARIABLES {
            let Kind::Real(
                Real {
                    start: Some(start),
                    min,
                    max,
                    ..
                },
                _,
            ) = v.kind
            else {
                continue;
            };
            let fixed = v.causality == Causality::Parameter && v.variability == Variability::Fixed;
            if fixed && start.is_finite() && start != 0.0 && rng.chance(0.3) {
                let value = (start * (0.9 + 0.2 * rng.unit()))
                    .clamp(min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX));
                // SAFETY: one reference, one value, on a live component.
                assert_eq!(
                    unsafe { x::set_real::<M>(c, &v.vr, 1, &value) },
                    OK,
                    "{}",
                    v.name
                );
            }
        }
        // SAFETY: live component in the Instantiated state.
        unsafe {
            assert_eq!(x::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(x::simple::<M>(c, Call::EnterInitializationMode), OK);
            assert_eq!(x::simple::<M>(c, Call::ExitInitializationMode), OK);
        }
        let vrs = |causality: Causality| {
            M::VARIABLES
                .iter()
                .filter(|v| v.causality == causality && matches!(v.kind, Kind::Real(..)))
                .map(|v| v.vr)
                .collect()
        };
        Run {
            c,
            seed,
            step: 0,
            outputs: vrs(Causality::Output),
            inputs: vrs(Causality::Input),
            bits: Vec::new(),
            _model: PhantomData,
        }
    }

    fn advance(&mut self) {
        let h = 1e-3;
        for (k, vr) in self.inputs.iter().enumerate() {
            let phase = (self.seed as usize * 5 + self.step * 3 + k) % 17;
            let value = 0.004 * phase as f64 - 0.03;
            // SAFETY: one reference, one value, on a live component.
            assert_eq!(unsafe { x::set_real::<M>(self.c, vr, 1, &value) }, OK);
        }
        let mut out = vec![0.0; self.outputs.len()];
        // SAFETY: live component; arrays of the announced lengths.
        unsafe {
            assert_eq!(x::do_step::<M>(self.c, self.step as f64 * h, h, 0), OK);
            let status =
                x::get_real::<M>(self.c, self.outputs.as_ptr(), out.len(), out.as_mut_ptr());
            assert_eq!(status, OK);
        }
        self.bits.extend(out.iter().map(|v| v.to_bits()));
        self.step += 1;
    }

    fn finish(self) -> Vec<u64> {
        // SAFETY: live component, not used afterwards.
        unsafe { x::free_instance::<M>(self.c) };
        self.bits
    }
}

/// `instances` runs of `steps` steps: first one after the other, then all at once, each of two
/// threads stepping its half in turn. Returns both fingerprints, in instance order.
pub fn sequential_and_threaded<M: Model>(
    instances: u64,
    steps: usize,
) -> (Vec<Vec<u64>>, Vec<Vec<u64>>) {
    let sequential = (0..instances)
        .map(|seed| {
            let mut run = Run::<M>::new(seed);
            (0..steps).for_each(|_| run.advance());
            run.finish()
        })
        .collect();
    let half = |parity: u64| {
        std::thread::spawn(move || {
            let mut runs: Vec<Run<M>> = (0..instances)
                .filter(|s| s % 2 == parity)
                .map(Run::new)
                .collect();
            for _ in 0..steps {
                runs.iter_mut().for_each(Run::advance);
            }
            runs.into_iter()
                .map(|r| (r.seed, r.finish()))
                .collect::<Vec<_>>()
        })
    };
    let (even, odd) = (half(0), half(1));
    let mut threaded: Vec<(u64, Vec<u64>)> = even.join().unwrap();
    threaded.extend(odd.join().unwrap());
    threaded.sort_by_key(|(seed, _)| *seed);
    (
        sequential,
        threaded.into_iter().map(|(_, bits)| bits).collect(),
    )
}
