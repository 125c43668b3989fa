//! The thesis's Chapter 4 findings, asserted from our own runs of its experiment files with
//! the FMUs packaged for this test process.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod thesis_support;

use engine::experiment::StartValue;
use master::cli::thesis::{RunResult, columns, experiment, run_all, run_def, run_experiment};
use master::metrics::{RunMetrics, Trace};

fn runs(ids: &[&str]) -> Vec<RunResult> {
    let defs: Vec<_> = ids.iter().map(|id| run_def(id).unwrap()).collect();
    run_all(&defs, thesis_support::fmus(), 2, None).unwrap()
}

fn down_peak(run: &RunResult) -> f64 {
    run.metrics.windows[1].peak_abs_zs_ddot
}

fn min_of(trace: &Trace, column: &str) -> f64 {
    trace
        .column(column)
        .unwrap()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn linear_tire_force_pulls_at_the_0_1_m_down_step_and_the_nonlinear_never_does() {
    let r = runs(&[
        "thesis_4_1_passive_linear",
        "thesis_4_1_passive_nonlinear",
        "thesis_4_2_full_active_linear",
        "thesis_4_2_full_active_nonlinear",
    ]);
    for pair in r.chunks(2) {
        let (linear, nonlinear) = (&pair[0], &pair[1]);
        assert!(
            min_of(&linear.trace, "plant.tire_force") < 0.0,
            "{}",
            linear.def.id
        );
        assert!(
            min_of(&nonlinear.trace, "plant.tire_force") >= 0.0,
            "{}",
            nonlinear.def.id
        );
        // Our sampled time without tire load against the plant's event-located clock: one
        // lift-off, so at most a step off at each end.
        let clock = nonlinear.trace.column("plant.airborne_time").unwrap();
        let clock = *clock.last().unwrap();
        assert!(clock > 0.1, "{}: airborne {clock} s", nonlinear.def.id);
        let unloaded = nonlinear.metrics.time_unloaded;
        assert!(
            (unloaded - clock).abs() <= 2e-3 + 1e-9,
            "{}: unloaded {unloaded} s, airborne {clock} s",
            nonlinear.def.id
        );
        // The linear model never clips: what it reports is its raw tire law.
        let raw = linear.trace.column("plant.tire_force_raw").unwrap();
        assert_eq!(linear.trace.column("plant.tire_force").unwrap(), raw);
        let (pl, pn) = (down_peak(linear), down_peak(nonlinear));
        assert!(
            (pl - pn).abs() > 0.1 * pn,
            "{}: peak |zs''| linear {pl} m/s^2, nonlinear {pn} m/s^2",
            linear.def.id
        );
    }
}

/// At 0.01 m the tire never unloads (its static deflection is (ms+mu) g / kt = 18.6 mm), so
/// without a tire damper the linear and nonlinear plants are the same system. With bt > 0 they
/// are not: the down-step's pulling impulse bt*dz reaches the linear wheel only.
#[test]
fn at_0_01_m_without_tire_damping_linear_and_nonlinear_are_identical() {
    let fmus = thesis_support::fmus();
    let trace = |linear: bool, bt: Option<f64>| {
        let mut e = experiment(run_def("thesis_4_3_passive_nonlinear_0_01").unwrap()).unwrap();
        let plant = e.participant_mut("plant").unwrap();
        for (name, value) in &mut plant.start {
            if name.value == "tire_liftoff" || name.value == "spring_lift" {
                *value = StartValue::Boolean(!linear);
            }
        }
        if let Some(bt) = bt {
            plant.set_start("bt", StartValue::Real(bt));
        }
        run_experiment(&e, &fmus.loader(), None).unwrap()
    };
    let largest_difference = |a: &Trace, b: &Trace| {
        let (x, y) = (
            a.column("plant.zs_ddot").unwrap(),
            b.column("plant.zs_ddot").unwrap(),
        );
        x.iter()
            .zip(y)
            .fold(0.0_f64, |d, (p, q)| d.max((p - q).abs()))
    };
    let (linear, nonlinear) = (trace(true, Some(0.0)), trace(false, Some(0.0)));
    assert!(min_of(&nonlinear, "plant.tire_force") > 0.0);
    assert!(largest_difference(&linear, &nonlinear) <= 1e-12);
    let metrics = |t: &Trace| RunMetrics::compute(t, &columns(), &[]).unwrap();
    assert_eq!(
        metrics(&linear).rms_zs_ddot,
        metrics(&nonlinear).rms_zs_ddot
    );

    let (linear, nonlinear) = (trace(true, None), trace(false, None));
    assert!(largest_difference(&linear, &nonlinear) > 1e-6);
}

#[test]
fn full_active_lowers_peak_acceleration_at_every_step_size_and_smaller_steps_give_less() {
    let r = runs(&[
        "thesis_4_2_full_active_nonlinear",
        "thesis_4_1_passive_nonlinear",
        "thesis_4_3_full_active_nonlinear_0_07",
        "thesis_4_3_passive_nonlinear_0_07",
        "thesis_4_3_full_active_nonlinear_0_04",
        "thesis_4_3_passive_nonlinear_0_04",
        "thesis_4_3_full_active_nonlinear_0_01",
        "thesis_4_3_passive_nonlinear_0_01",
    ]);
    let mut previous = f64::INFINITY;
    for pair in r.chunks(2) {
        let (active, passive) = (down_peak(&pair[0]), down_peak(&pair[1]));
        assert!(
            active < passive,
            "{}: {active} vs {passive} m/s^2",
            pair[0].def.id
        );
        assert!(active < previous, "{}: {active} m/s^2", pair[0].def.id);
        previous = active;
    }
}

#[test]
fn skyhook_lowers_peak_acceleration_at_the_0_1_m_down_step() {
    let r = runs(&[
        "thesis_4_1_passive_nonlinear",
        "thesis_4_4_skyhook_nonlinear",
    ]);
    let (passive, skyhook) = (down_peak(&r[0]), down_peak(&r[1]));
    assert!(
        skyhook < passive,
        "skyhook {skyhook} m/s^2, passive {passive} m/s^2"
    );
}

#[test]
fn on_the_linear_plant_more_skyhook_gain_buys_comfort_with_tire_load() {
    let r = runs(&[
        "thesis_4_5_skyhook_linear_kb1000",
        "thesis_4_5_skyhook_linear_kb4000",
        "thesis_4_5_skyhook_linear_kb7000",
        "thesis_4_5_skyhook_linear_kb15000",
    ]);
    for pair in r.windows(2) {
        let (low, high) = (&pair[0].metrics, &pair[1].metrics);
        assert!(high.rms_zs_ddot < low.rms_zs_ddot, "{}", pair[1].def.id);
        assert!(
            high.rms_dynamic_tire_force > low.rms_dynamic_tire_force,
            "{}",
            pair[1].def.id
        );
    }
}
