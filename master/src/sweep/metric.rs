//! The metric columns of a study's table: the thesis's figures of merit of one run, each named
//! with its unit (`wk_rms_m_s2` is m/s^2), computed by [`RunMetrics`] from the run's quarter-car
//! signals recorded at every communication point.

use crate::metrics::signal::peak_abs;
use crate::metrics::{Columns, MetricsError, RunMetrics, Trace};

/// One metric: its column name (with the unit) and what it is.
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    pub column: &'static str,
    /// What it means, with its unit spelled out (for `--help` and the README).
    pub about: &'static str,
    /// Its value from the run's metrics and the run's peak |zs''|.
    of: fn(&RunMetrics, f64) -> f64,
}

/// Every metric, in the order of the table.
pub const ALL: [Metric; 10] = [
    Metric {
        column: "peak_zs_ddot_m_s2",
        about: "largest |zs''| over the run, m/s^2",
        of: |_, peak| peak,
    },
    Metric {
        column: "rms_zs_ddot_m_s2",
        about: "RMS of zs'', m/s^2",
        of: |m, _| m.rms_zs_ddot,
    },
    Metric {
        column: "wk_rms_m_s2",
        about: "RMS of zs'' weighted by ISO 2631-1 Wk, m/s^2",
        of: |m, _| m.wk_rms_zs_ddot,
    },
    Metric {
        column: "vdv_m_s1_75",
        about: "vibration dose value of the Wk-weighted zs'', m/s^1.75",
        of: |m, _| m.vdv_zs_ddot,
    },
    Metric {
        column: "rms_dynamic_tire_load_n",
        about: "RMS of the tire force minus the static load, N",
        of: |m, _| m.rms_dynamic_tire_force,
    },
    Metric {
        column: "dynamic_tire_load_ratio",
        about: "rms_dynamic_tire_load_n over the static load, 1",
        of: |m, _| m.dynamic_tire_load_ratio,
    },
    Metric {
        column: "min_tire_force_n",
        about: "smallest tire force, N",
        of: |m, _| m.min_tire_force,
    },
    Metric {
        column: "time_unloaded_s",
        about: "time with a tire force <= 0, s",
        of: |m, _| m.time_unloaded,
    },
    Metric {
        column: "peak_travel_m",
        about: "largest |suspension deflection|, m",
        of: |m, _| m.peak_susp_travel,
    },
    Metric {
        column: "rms_travel_m",
        about: "RMS of the suspension deflection, m",
        of: |m, _| m.rms_susp_travel,
    },
];

/// The quarter car's signals the metrics need, as every experiment of `experiments/` names
/// them.
pub fn columns() -> Columns {
    Columns {
        zs_ddot: "plant.zs_ddot".to_owned(),
        zs: "plant.zs".to_owned(),
        tire_force: "plant.tire_force".to_owned(),
        susp_deflection: "plant.susp_deflection".to_owned(),
    }
}

/// The signals to record, in the order of [`columns`].
pub fn recorded() -> Vec<String> {
    let c = columns();
    vec![c.zs_ddot, c.zs, c.tire_force, c.susp_deflection]
}

/// `--metrics` names (with or without the unit suffix: `wk_rms` is `wk_rms_m_s2`) as metrics;
/// empty: all.
pub fn select(names: &[String]) -> Result<Vec<Metric>, String> {
    if names.is_empty() {
        return Ok(ALL.to_vec());
    }
    names
        .iter()
        .map(|name| {
            ALL.iter()
                .find(|m| m.column == name || m.column.starts_with(&format!("{name}_")))
                .copied()
                .ok_or_else(|| {
                    let known: Vec<&str> = ALL.iter().map(|m| m.column).collect();
                    format!("no metric `{name}` (the metrics: {})", known.join(", "))
                })
        })
        .collect()
}

/// The values of `metrics` for the run recorded in `trace`.
pub fn compute(trace: &Trace, metrics: &[Metric]) -> Result<Vec<f64>, MetricsError> {
    let columns = columns();
    let all = RunMetrics::compute(trace, &columns, &[])?;
    let peak = peak_abs(trace.column(&columns.zs_ddot)?);
    Ok(metrics.iter().map(|m| (m.of)(&all, peak)).collect())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn metrics_are_chosen_with_or_without_their_unit() {
        let names = ["wk_rms".to_owned(), "peak_travel_m".to_owned()];
        let chosen: Vec<&str> = select(&names).unwrap().iter().map(|m| m.column).collect();
        assert_eq!(chosen, ["wk_rms_m_s2", "peak_travel_m"]);
        assert!(
            select(&["comfort".to_owned()])
                .unwrap_err()
                .contains("wk_rms_m_s2")
        );
    }
}
