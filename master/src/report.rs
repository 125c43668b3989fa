//! The written results of `qcar thesis`: `summary.csv` (one row of metrics per run) and
//! `report.md` (what was run, a table per experiment, the thesis's numbers beside ours, and
//! each conclusion of the thesis's Chapter 6 checked against our numbers).
//!
//! Every verdict is computed here from the metrics, never written by hand, so a change of
//! model or parameters that breaks a conclusion shows up in the report as "not confirmed".

use std::fmt::Write;
use std::path::Path;

use fmu_controller::laws::FullState;
use fmu_plant::model::Params;

use crate::metrics::RunMetrics;
use crate::metrics::run::WindowMetrics;

/// How long each lift detection of a nonlinear run acted (its output differed from its
/// input), s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    pub tire_clipped_time: f64,
    pub spring_clipped_time: f64,
}

/// One run as the report shows it.
#[derive(Debug, Clone, Copy)]
pub struct ReportRun<'a> {
    pub id: &'a str,
    /// Thesis section, "4.1" ...
    pub experiment: &'a str,
    pub label: &'a str,
    /// The experiment file's name under `experiments/`.
    pub file: &'a str,
    /// Road step height, m.
    pub height: f64,
    pub metrics: &'a RunMetrics,
    pub detection: Option<Detection>,
    /// s: the plant's own, event-located time without tire contact, if it reports one.
    pub airborne_time: Option<f64>,
}

/// A figure file pair (`stem`.png and `stem`.svg) and its thesis caption.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureEntry {
    pub number: &'static str,
    pub caption: &'static str,
    pub reconstructed: bool,
    pub stem: String,
}

/// The thesis's peak |zs''| at the 0.1 m down-step, m/s^2 (section 4.4).
pub const THESIS_PASSIVE_PEAK: f64 = 9.721;
pub const THESIS_SKYHOOK_PEAK: f64 = 6.86;

const HEADER: &[&str] = &[
    "run",
    "experiment",
    "label",
    "step_height_m",
    "peak_abs_zs_ddot_up_m_s2",
    "peak_abs_zs_ddot_down_m_s2",
    "rms_zs_ddot_m_s2",
    "wk_rms_zs_ddot_m_s2",
    "vdv_wk_zs_ddot_m_s1.75",
    "static_tire_load_N",
    "min_tire_force_N",
    "rms_dynamic_tire_force_N",
    "dynamic_tire_load_ratio_1",
    "min_tire_load_ratio_1",
    "time_unloaded_s",
    "airborne_time_plant_s",
    "unloaded_fraction_1",
    "peak_susp_travel_m",
    "rms_susp_travel_m",
    "settling_time_zs_up_s",
    "settling_time_zs_down_s",
    "overshoot_zs_down_m",
    "tire_detection_active_s",
    "spring_detection_active_s",
];

/// `summary.csv`: one row per run, one column per metric, units in the column names; an
/// empty field where a value does not exist (a settling time past the run's end, the
/// detections of a linear run).
pub fn summary_csv(runs: &[ReportRun]) -> String {
    let mut text = HEADER.join(",");
    text.push('\n');
    for run in runs {
        let m = run.metrics;
        let window = |i: usize| m.windows.get(i);
        let optional = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let fields = [
            run.id.to_owned(),
            run.experiment.to_owned(),
            format!("\"{}\"", run.label),
            run.height.to_string(),
            optional(window(0).map(|w| w.peak_abs_zs_ddot)),
            optional(window(1).map(|w| w.peak_abs_zs_ddot)),
            m.rms_zs_ddot.to_string(),
            m.wk_rms_zs_ddot.to_string(),
            m.vdv_zs_ddot.to_string(),
            m.static_tire_load.to_string(),
            m.min_tire_force.to_string(),
            m.rms_dynamic_tire_force.to_string(),
            m.dynamic_tire_load_ratio.to_string(),
            m.min_tire_load_ratio.to_string(),
            m.time_unloaded.to_string(),
            optional(run.airborne_time),
            m.unloaded_fraction.to_string(),
            m.peak_susp_travel.to_string(),
            m.rms_susp_travel.to_string(),
            optional(window(0).and_then(|w| w.settling_time_zs)),
            optional(window(1).and_then(|w| w.settling_time_zs)),
            optional(window(1).map(|w| w.overshoot_zs)),
            optional(run.detection.map(|d| d.tire_clipped_time)),
            optional(run.detection.map(|d| d.spring_clipped_time)),
        ];
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

/// `report.md`.
pub fn markdown(
    runs: &[ReportRun],
    figures: &[FigureEntry],
    plant: &Path,
    controller: &Path,
) -> String {
    let mut md = String::new();
    intro(&mut md, runs, plant, controller);
    for (section, title) in SECTIONS {
        experiment_table(&mut md, section, title, runs);
    }
    thesis_values(&mut md, runs);
    conclusions(&mut md, runs);
    figure_list(&mut md, figures);
    md
}

const SECTIONS: [(&str, &str); 5] = [
    ("4.1", "Passive linear vs nonlinear at 0.1 m"),
    ("4.2", "Full active linear vs nonlinear at 0.1 m"),
    (
        "4.3",
        "Full active at 0.1, 0.07, 0.04 and 0.01 m (passive nonlinear beside it)",
    ),
    ("4.4", "Passive nonlinear vs skyhook at 0.1 m"),
    (
        "4.5",
        "Skyhook gains: comfort vs handling (nonlinear as in the thesis, and linear)",
    ),
];

/// Which runs each section's table shows: its own and those it shares.
fn section_runs<'a>(section: &str, runs: &'a [ReportRun<'a>]) -> Vec<&'a ReportRun<'a>> {
    let shared: &[&str] = match section {
        "4.3" => &[
            "thesis_4_2_full_active_nonlinear",
            "thesis_4_1_passive_nonlinear",
        ],
        "4.4" => &["thesis_4_1_passive_nonlinear"],
        "4.5" => &["thesis_4_4_skyhook_nonlinear"],
        _ => &[],
    };
    let mut chosen: Vec<&ReportRun> = shared.iter().filter_map(|id| find(runs, id)).collect();
    chosen.extend(runs.iter().filter(|r| r.experiment == section));
    chosen
}

fn find<'a>(runs: &'a [ReportRun<'a>], id: &str) -> Option<&'a ReportRun<'a>> {
    runs.iter().find(|r| r.id == id)
}

fn intro(md: &mut String, runs: &[ReportRun], plant: &Path, controller: &Path) {
    let _ = writeln!(
        md,
        "# The thesis's Chapter 4, reproduced by `qcar thesis`\n"
    );
    let Params { vehicle: v, g, .. } = Params::default();
    let _ = writeln!(
        md,
        "What was run: {} runs of the five experiments of Chapter 4, each an experiment file \
         under `experiments/` (also runnable alone with `qcar run`), coupled by Gauss-Seidel at \
         a 1 ms communication step for 50 s. Road: a step up of h at 1 s and down of h at \
         25 s. Vehicle: the default parameters of the plant FMU (ms = {} kg, mu = {} kg, \
         ks = {} N/m, bs = {} N s/m, kt = {} N/m, bt = {} N s/m, g = {g} m/s^2); \
         the thesis's own parameter table is not public, so its numbers are anchors for order \
         and mechanism, not values to fit.\n",
        runs.len(),
        v.ms,
        v.mu,
        v.ks,
        v.bs,
        v.kt,
        v.bt,
    );
    let gains = FullState::DEFAULT;
    let _ = writeln!(
        md,
        "- Linear plant: tire_liftoff = spring_lift = false; nonlinear: both true (the road \
         only pushes, the coil can leave its seat).\n\
         - Full active: the controller's full_state law (thesis eq. 2-17) with its default \
         gains k1 = {} N/m, k2 = {} N s/m, k3 = {} N/m, k4 = {} N s/m (the LQR design \
         for the default vehicle, rounded).\n\
         - Skyhook: F = kb*zs' (eq. 2-18); experiment 4.4 uses kb = -15000 N s/m (the thesis \
         does not say which gain its figure 4-12 used; this is its largest).\n\
         - Passive: no controller, F = 0 N.\n\
         - FMUs: plant `{}`, controller `{}`.\n",
        gains.k1,
        gains.k2,
        gains.k3,
        gains.k4,
        plant.display(),
        controller.display()
    );
    let _ = writeln!(
        md,
        "Metrics: peak |zs''| in the up-step window [1 s, 25 s) and the down-step window \
         [25 s, 50 s]; RMS zs'', ISO 2631-1 Wk-weighted RMS and VDV over the whole run; \
         tire force minimum and RMS of its dynamic part (minus the static load, the force at \
         t = 0), also divided by the static load; time with a tire force <= 0 N (airborne in \
         the nonlinear plant, pulling in the linear one); peak suspension travel; settling \
         time of zs (within 2 % of h of its final value) after the down-step, and its \
         overshoot. Every run's full set is in `summary.csv`. The Wk weighting is built from \
         its definition in ISO 2631-1 Annex A / ISO 8041 (band limits 0.4 and 100 Hz, \
         a-v transition 12.5 Hz with Q = 0.63, upward step 2.37 and 3.35 Hz with Q = 0.91), \
         discretised by prewarped bilinear sections.\n"
    );
}

fn experiment_table(md: &mut String, section: &str, title: &str, runs: &[ReportRun]) {
    let _ = writeln!(md, "## Experiment {section}: {title}\n");
    let _ = writeln!(
        md,
        "| run | h (m) | peak zs'' up (m/s^2) | peak zs'' down (m/s^2) | RMS zs'' (m/s^2) | \
         Wk RMS (m/s^2) | VDV (m/s^1.75) | min Ft (N) | RMS dyn. Ft (N) | RMS dyn./static | \
         Ft <= 0 (s) | peak travel (m) | settling down (s) | overshoot down (m) |"
    );
    let _ = writeln!(md, "|{}", "---|".repeat(14));
    for run in section_runs(section, runs) {
        let m = run.metrics;
        let peak = |i: usize| m.windows.get(i).map_or(f64::NAN, |w| w.peak_abs_zs_ddot);
        let down = m.windows.get(1);
        let settling = down
            .and_then(|w| w.settling_time_zs)
            .map_or("not settled".to_owned(), |t| format!("{t:.2}"));
        let _ = writeln!(
            md,
            "| {} (`{}`) | {} | {:.3} | {:.3} | {:.4} | {:.4} | {:.3} | {:.1} | {:.1} | {:.3} | \
             {:.3} | {:.4} | {} | {:.4} |",
            run.label,
            run.file,
            run.height,
            peak(0),
            peak(1),
            m.rms_zs_ddot,
            m.wk_rms_zs_ddot,
            m.vdv_zs_ddot,
            m.min_tire_force,
            m.rms_dynamic_tire_force,
            m.dynamic_tire_load_ratio,
            m.time_unloaded,
            m.peak_susp_travel,
            settling,
            down.map_or(f64::NAN, |w| w.overshoot_zs),
        );
    }
    md.push('\n');
}

fn down_peak(runs: &[ReportRun], id: &str) -> f64 {
    find(runs, id)
        .and_then(|r| r.metrics.windows.get(1))
        .map_or(f64::NAN, |w| w.peak_abs_zs_ddot)
}

fn thesis_values(md: &mut String, runs: &[ReportRun]) {
    let passive = down_peak(runs, "thesis_4_1_passive_nonlinear");
    let skyhook = down_peak(runs, "thesis_4_4_skyhook_nonlinear");
    let _ = writeln!(md, "## The thesis's numbers beside ours\n");
    let _ = writeln!(md, "| peak zs'' at the 0.1 m down-step | thesis | ours |");
    let _ = writeln!(md, "|---|---|---|");
    let _ = writeln!(
        md,
        "| passive nonlinear (m/s^2) | {THESIS_PASSIVE_PEAK} | {passive:.3} |"
    );
    let _ = writeln!(
        md,
        "| skyhook (m/s^2) | {THESIS_SKYHOOK_PEAK} | {skyhook:.3} |"
    );
    let _ = writeln!(
        md,
        "| skyhook / passive | {:.3} | {:.3} |\n",
        THESIS_SKYHOOK_PEAK / THESIS_PASSIVE_PEAK,
        skyhook / passive
    );
    let _ = writeln!(
        md,
        "The vehicles differ (the thesis's Dixon sedan parameters are not public), so the \
         values are not expected to match; the order (skyhook below passive) and the size of \
         the reduction are what compare.\n"
    );
    let thesis_ratio = THESIS_SKYHOOK_PEAK / THESIS_PASSIVE_PEAK;
    let ratios: Vec<String> = NONLINEAR_GAINS
        .iter()
        .map(|(kb, id)| format!("{kb} N s/m: {:.3}", down_peak(runs, id) / passive))
        .collect();
    let _ = writeln!(
        md,
        "Our skyhook / passive ratio at each gain: {}; the thesis's {thesis_ratio:.3} lies \
         {}.\n",
        ratios.join(", "),
        bracket(runs, passive, thesis_ratio)
    );
}

/// Between which of our skyhook gains the thesis's peak ratio lies.
fn bracket(runs: &[ReportRun], passive: f64, ratio: f64) -> String {
    let ours: Vec<(&str, f64)> = NONLINEAR_GAINS
        .iter()
        .map(|(kb, id)| (*kb, down_peak(runs, id) / passive))
        .collect();
    ours.windows(2)
        .find(|p| (p[0].1 - ratio) * (p[1].1 - ratio) <= 0.0)
        .map_or("outside the range of our gains".to_owned(), |p| {
            format!("between our kb = {} and {} N s/m", p[0].0, p[1].0)
        })
}

/// A Chapter 6 conclusion, the evidence from our numbers, and whether it holds.
struct Verdict {
    claim: &'static str,
    evidence: String,
    confirmed: bool,
}

fn conclusions(md: &mut String, runs: &[ReportRun]) {
    let _ = writeln!(
        md,
        "## The thesis's conclusions (Chapter 6) against our numbers\n"
    );
    for (i, v) in verdicts(runs).iter().enumerate() {
        let word = if v.confirmed {
            "**confirmed**"
        } else {
            "**not confirmed**"
        };
        let _ = writeln!(md, "{}. *{}* {word}: {}\n", i + 1, v.claim, v.evidence);
    }
}

fn verdicts(runs: &[ReportRun]) -> Vec<Verdict> {
    vec![
        nonlinear_needed(runs),
        full_active_consistent(runs),
        active_reduces(runs),
        trade_off(runs, "nonlinear", NONLINEAR_GAINS),
        trade_off(runs, "linear", LINEAR_GAINS),
        spring_lift_idle(runs),
        settling_independent_of_height(runs),
        skyhook_settles_smoothly(runs),
    ]
}

fn down_window<T>(runs: &[ReportRun], id: &str, f: impl Fn(&WindowMetrics) -> T) -> Option<T> {
    find(runs, id).and_then(|r| r.metrics.windows.get(1)).map(f)
}

fn seconds(value: Option<f64>) -> String {
    value.map_or("not settled".to_owned(), |t| format!("{t:.2} s"))
}

fn settling_independent_of_height(runs: &[ReportRun]) -> Verdict {
    let times: Vec<Option<f64>> = HEIGHTS
        .iter()
        .map(|(_, id, _)| down_window(runs, id, |w| w.settling_time_zs).flatten())
        .collect();
    let settled: Vec<f64> = times.iter().flatten().copied().collect();
    let (low, high) = settled
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(l, h), t| (l.min(*t), h.max(*t)));
    let evidence = HEIGHTS
        .iter()
        .zip(&times)
        .map(|((h, _, _), t)| format!("{h}: {}", seconds(*t)))
        .collect::<Vec<_>>()
        .join(", ");
    Verdict {
        claim: "(Chapter 4.3) The full active model has a similar settling time for large and \
                small inputs.",
        evidence: format!(
            "settling time of zs after the down-step (2 % of h): {evidence}; the longest is \
             {:.0} % above the shortest (taken as similar below 20 %).",
            100.0 * (high / low - 1.0)
        ),
        confirmed: settled.len() == times.len() && high < 1.2 * low,
    }
}

fn skyhook_settles_smoothly(runs: &[ReportRun]) -> Verdict {
    let passive = "thesis_4_1_passive_nonlinear";
    let skyhook = "thesis_4_4_skyhook_nonlinear";
    let overshoot = |id| down_window(runs, id, |w| w.overshoot_zs).unwrap_or(f64::NAN);
    let settling = |id| down_window(runs, id, |w| w.settling_time_zs).flatten();
    let (po, so) = (overshoot(passive), overshoot(skyhook));
    let equal = match (settling(passive), settling(skyhook)) {
        (Some(p), Some(s)) if (s / p - 1.0).abs() < 0.2 => "holds too",
        _ => "does not hold (within 20 %)",
    };
    Verdict {
        claim: "(Chapter 4.4) The skyhook body settles on a smooth path while the passive one \
                oscillates (the thesis also saw roughly equal settling times).",
        evidence: format!(
            "after the 0.1 m down-step zs swings {:.1} mm past its final value with the \
             passive suspension and {:.1} mm with skyhook; settling times (2 % of h) {} passive, \
             {} skyhook: the equal settling time {equal}.",
            1e3 * po,
            1e3 * so,
            seconds(settling(passive)),
            seconds(settling(skyhook))
        ),
        confirmed: so < 0.1 * po,
    }
}

fn metric(runs: &[ReportRun], id: &str, f: impl Fn(&RunMetrics) -> f64) -> f64 {
    find(runs, id).map_or(f64::NAN, |r| f(r.metrics))
}

fn nonlinear_needed(runs: &[ReportRun]) -> Verdict {
    let pairs = [
        (
            "passive",
            "thesis_4_1_passive_linear",
            "thesis_4_1_passive_nonlinear",
        ),
        (
            "full active",
            "thesis_4_2_full_active_linear",
            "thesis_4_2_full_active_nonlinear",
        ),
    ];
    let mut evidence = Vec::new();
    let mut confirmed = true;
    for (name, linear, nonlinear) in pairs {
        let min_lin = metric(runs, linear, |m| m.min_tire_force);
        let min_nl = metric(runs, nonlinear, |m| m.min_tire_force);
        let (p_lin, p_nl) = (down_peak(runs, linear), down_peak(runs, nonlinear));
        let differ = (p_lin - p_nl).abs() / p_nl;
        confirmed &= min_lin < 0.0 && min_nl >= 0.0 && differ > 0.01;
        evidence.push(format!(
            "{name}: the linear tire force falls to {min_lin:.1} N (the road pulls the wheel), \
             the nonlinear one to {min_nl:.1} N; peak |zs''| at the down-step {p_lin:.3} m/s^2 \
             linear vs {p_nl:.3} m/s^2 nonlinear ({:.1} % apart)",
            100.0 * differ
        ));
    }
    Verdict {
        claim: "Nonlinear models with tire lift detection are essential for both passive and \
                active suspensions to give accurate results.",
        evidence: evidence.join("; ") + ".",
        confirmed,
    }
}

const HEIGHTS: [(&str, &str, &str); 4] = [
    (
        "0.1 m",
        "thesis_4_2_full_active_nonlinear",
        "thesis_4_1_passive_nonlinear",
    ),
    (
        "0.07 m",
        "thesis_4_3_full_active_nonlinear_0_07",
        "thesis_4_3_passive_nonlinear_0_07",
    ),
    (
        "0.04 m",
        "thesis_4_3_full_active_nonlinear_0_04",
        "thesis_4_3_passive_nonlinear_0_04",
    ),
    (
        "0.01 m",
        "thesis_4_3_full_active_nonlinear_0_01",
        "thesis_4_3_passive_nonlinear_0_01",
    ),
];

fn full_active_consistent(runs: &[ReportRun]) -> Verdict {
    let mut evidence = Vec::new();
    let mut lower = true;
    let mut previous = f64::INFINITY;
    let mut decreasing = true;
    for (h, active, passive) in HEIGHTS {
        let (a, p) = (down_peak(runs, active), down_peak(runs, passive));
        lower &= a < p;
        decreasing &= a < previous;
        previous = a;
        evidence.push(format!(
            "{h}: {a:.3} vs {p:.3} m/s^2 ({:+.1} %)",
            100.0 * (a / p - 1.0)
        ));
    }
    Verdict {
        claim: "The full active suspension behaved consistently in reducing sprung mass \
                acceleration for different inputs (and smaller inputs give smaller \
                accelerations).",
        evidence: format!(
            "peak |zs''| at the down-step, full active vs passive nonlinear: {}; full active \
             below passive at every height: {lower}; decreasing with the height: {decreasing}.",
            evidence.join(", ")
        ),
        confirmed: lower && decreasing,
    }
}

fn active_reduces(runs: &[ReportRun]) -> Verdict {
    let passive = down_peak(runs, "thesis_4_1_passive_nonlinear");
    let skyhook = down_peak(runs, "thesis_4_4_skyhook_nonlinear");
    Verdict {
        claim: "Active suspensions do effectively reduce sprung mass acceleration (skyhook vs \
                passive at the same input).",
        evidence: format!(
            "peak |zs''| at the 0.1 m down-step: passive nonlinear {passive:.3} m/s^2, skyhook \
             {skyhook:.3} m/s^2 ({:+.1} %; the thesis: {THESIS_PASSIVE_PEAK} -> \
             {THESIS_SKYHOOK_PEAK} m/s^2, {:+.1} %).",
            100.0 * (skyhook / passive - 1.0),
            100.0 * (THESIS_SKYHOOK_PEAK / THESIS_PASSIVE_PEAK - 1.0)
        ),
        confirmed: skyhook < passive,
    }
}

const NONLINEAR_GAINS: [(&str, &str); 4] = [
    ("-1000", "thesis_4_5_skyhook_nonlinear_kb1000"),
    ("-4000", "thesis_4_5_skyhook_nonlinear_kb4000"),
    ("-7000", "thesis_4_5_skyhook_nonlinear_kb7000"),
    ("-15000", "thesis_4_4_skyhook_nonlinear"),
];

const LINEAR_GAINS: [(&str, &str); 4] = [
    ("-1000", "thesis_4_5_skyhook_linear_kb1000"),
    ("-4000", "thesis_4_5_skyhook_linear_kb4000"),
    ("-7000", "thesis_4_5_skyhook_linear_kb7000"),
    ("-15000", "thesis_4_5_skyhook_linear_kb15000"),
];

/// Whether each value is below (`falling`) or above the one before it.
fn monotone(values: &[f64], falling: bool) -> bool {
    values
        .windows(2)
        .all(|p| if falling { p[1] < p[0] } else { p[1] > p[0] })
}

fn trade_off(runs: &[ReportRun], plant: &str, gains: [(&str, &str); 4]) -> Verdict {
    let comfort: Vec<f64> = gains
        .iter()
        .map(|(_, id)| metric(runs, id, |m| m.rms_zs_ddot))
        .collect();
    let weighted: Vec<f64> = gains
        .iter()
        .map(|(_, id)| metric(runs, id, |m| m.wk_rms_zs_ddot))
        .collect();
    let handling: Vec<f64> = gains
        .iter()
        .map(|(_, id)| metric(runs, id, |m| m.rms_dynamic_tire_force))
        .collect();
    let list = |values: &[f64], digits: usize| {
        gains
            .iter()
            .zip(values)
            .map(|((kb, _), v)| format!("{kb}: {v:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let comfort_better = monotone(&comfort, true);
    let handling_worse = monotone(&handling, false);
    Verdict {
        claim: if plant == "linear" {
            "There is a trade-off between handling and comfort: the larger the gain, the more \
             comfortable the ride but the less consistent the tire force (linear plant, \
             beyond the thesis)."
        } else {
            "There is a trade-off between handling and comfort: the larger the gain, the more \
             comfortable the ride but the less consistent the tire force (nonlinear plant, as \
             in the thesis)."
        },
        evidence: format!(
            "with kb (N s/m) growing in magnitude, RMS zs'' (m/s^2) {} (falling: \
             {comfort_better}); Wk RMS (m/s^2) {}; RMS dynamic tire force (N) {} (rising: \
             {handling_worse}).",
            list(&comfort, 4),
            list(&weighted, 4),
            list(&handling, 1)
        ),
        confirmed: comfort_better && handling_worse,
    }
}

fn spring_lift_idle(runs: &[ReportRun]) -> Verdict {
    let ids = [
        "thesis_4_1_passive_nonlinear",
        "thesis_4_2_full_active_nonlinear",
    ];
    let times: Vec<(f64, f64)> = ids
        .iter()
        .map(|id| {
            find(runs, id)
                .and_then(|r| r.detection)
                .map_or((f64::NAN, f64::NAN), |d| {
                    (d.tire_clipped_time, d.spring_clipped_time)
                })
        })
        .collect();
    let evidence = ids
        .iter()
        .zip(&times)
        .map(|(id, (tire, spring))| {
            format!(
                "{id}: tire lift detection active {tire:.3} s, spring lift detection {spring:.3} s"
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    Verdict {
        claim: "(Chapter 4, figures 4-2, 4-4, 4-7, 4-9) At 0.1 m the tire lift detection acts \
                and the spring lift detection never does.",
        evidence: evidence + ".",
        confirmed: times
            .iter()
            .all(|(tire, spring)| *tire > 0.0 && *spring == 0.0),
    }
}

fn figure_list(md: &mut String, figures: &[FigureEntry]) {
    let _ = writeln!(md, "## Figures\n");
    for f in figures {
        let note = if f.reconstructed {
            " (caption reconstructed: the thesis text lost it)"
        } else {
            ""
        };
        let _ = writeln!(
            md,
            "- Figure {} {}{note}: [{stem}.png]({stem}.png), [{stem}.svg]({stem}.svg)",
            f.number,
            f.caption,
            stem = f.stem
        );
    }
    let _ = writeln!(
        md,
        "\nThe captions are the thesis's. Figure 4-4's says \"tire vertical force\" and \
         shows the spring force; figure 4-7's says \"Passive\" in section 4.2 and shows the \
         full active model: ours plot what the sections describe. Tire forces are the force \
         of the road on the wheel, positive upward: the thesis's linear tire force \"crosses \
         over to the positive value\" in its opposite sign convention, ours falls below zero."
    );
}
