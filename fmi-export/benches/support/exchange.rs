//! The cost of the value exchange through the export layer, without the step: what a master
//! pays per communication point to set inputs and read outputs. Shared by the `exchange` benches
//! of the model crates (included with `#[path]`).
//!
//! The value references are looked up by name in the generated model description, so the bench
//! measures whatever table the model declares and reads the same before and after a change of
//! how the table is written.

// Each bench uses the helpers it needs.
#![allow(dead_code)]

use std::hint::black_box;

use criterion::Criterion;
use fmi_export::instance::Instance;
use fmi_export::{Log, Model, describe};

/// An initialised instance of `M`, as an importer leaves it after fmi2ExitInitializationMode.
pub fn running<M: Model>() -> Instance<M> {
    let guid = fmi_export::guid::<M>();
    let mut instance = Instance::<M>::new("bench", true, &guid, None, Log::detached())
        .map_err(|(_, message)| message)
        .unwrap();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

/// The value references of the named variables of `M`, in the order given.
pub fn references<M: Model>(names: &[&str]) -> Vec<u32> {
    let md = describe::<M>().unwrap();
    names
        .iter()
        .map(|name| md.variable_by_name(name).unwrap().value_reference)
        .collect()
}

/// The Real outputs of `M`, in table order.
pub fn real_outputs<M: Model>() -> Vec<u32> {
    let md = describe::<M>().unwrap();
    md.outputs()
        .filter(|(_, v)| matches!(v.kind, fmi_export::modeldesc::VariableKind::Real(_)))
        .map(|(_, v)| v.value_reference)
        .collect()
}

/// Benches fmi2SetReal of `set` (values changing a little each time, so nothing is cached
/// across iterations), fmi2GetReal of `get` after it, and fmi2GetReal of `get` alone.
pub fn exchange<M: Model>(c: &mut Criterion, model: &str, set: &[u32], get: &[u32]) {
    let mut instance = running::<M>();
    let mut values = vec![0.0; set.len()];
    let mut out = vec![0.0; get.len()];
    let mut k = 0u32;
    let mut next_values = move |values: &mut [f64]| {
        k = k.wrapping_add(1);
        let wobble = f64::from(k % 7) * 1e-4;
        for (i, v) in values.iter_mut().enumerate() {
            *v = 0.01 * (i as f64 + 1.0) + wobble;
        }
    };
    c.bench_function(&format!("{model}: fmi2SetReal of {}", set.len()), |b| {
        b.iter(|| {
            next_values(&mut values);
            instance
                .set_real(black_box(set), black_box(&values))
                .unwrap();
        })
    });
    c.bench_function(
        &format!(
            "{model}: fmi2SetReal of {}, then fmi2GetReal of {}",
            set.len(),
            get.len()
        ),
        |b| {
            b.iter(|| {
                next_values(&mut values);
                instance
                    .set_real(black_box(set), black_box(&values))
                    .unwrap();
                instance.get_real(black_box(get), &mut out).unwrap();
                black_box(out[0])
            })
        },
    );
    c.bench_function(
        &format!("{model}: fmi2GetReal of {} (unchanged inputs)", get.len()),
        |b| {
            b.iter(|| {
                instance.get_real(black_box(get), &mut out).unwrap();
                black_box(out[0])
            })
        },
    );
}
