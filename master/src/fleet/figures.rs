//! The fleet study's figures: the learning curve (Wk RMS against vehicle number per
//! controller) and comfort against handling (Wk RMS against RMS dynamic tire load).

use std::path::Path;

use anyhow::Context;

use super::summary::{Row, select};
use crate::plot::{Figure, Panel, Series, Text};

const BASELINES: [&str; 4] = ["passive", "skyhook", "lqr", "preview_true"];

/// Wk RMS against vehicle number: the four baselines and the learned map at every GNSS level.
pub fn learning_curve(rows: &[Row], gnss_levels: &[f64]) -> Figure {
    let first = gnss_levels.first().copied().unwrap_or(0.0);
    let mut series: Vec<Series> = BASELINES
        .iter()
        .map(|c| Series {
            label: Text::plain(c),
            points: select(rows, c, first)
                .iter()
                .map(|r| (r.vehicle as f64, r.figures.wk_rms))
                .collect(),
        })
        .collect();
    for &g in gnss_levels {
        series.push(Series {
            label: Text::plain(&format!("preview_map, GNSS {g} m")),
            points: select(rows, "preview_map", g)
                .iter()
                .map(|r| (r.vehicle as f64, r.figures.wk_rms))
                .collect(),
        });
    }
    Figure {
        title: Text::plain("Learning the road: comfort of each vehicle of the fleet"),
        x_label: Text::plain("vehicle (it previews with the map of the vehicles before it)"),
        panels: vec![Panel {
            y_label: Text::plain("Wk-weighted RMS body acceleration (m/s²)"),
            series,
        }],
        x_range: None,
    }
}

/// Wk RMS against RMS dynamic tire load, each controller's vehicles in order of body mass
/// (the learned map at the first GNSS level, vehicles 2..K: vehicle 1 has no map).
pub fn comfort_handling(rows: &[Row], gnss_levels: &[f64]) -> Figure {
    let first = gnss_levels.first().copied().unwrap_or(0.0);
    let curve = |controller: &str, skip_first: bool| {
        let mut picked: Vec<&Row> = select(rows, controller, first)
            .into_iter()
            .filter(|r| !(skip_first && r.vehicle == 1))
            .collect();
        picked.sort_by(|a, b| a.ms.total_cmp(&b.ms));
        picked
            .iter()
            .map(|r| (r.figures.rms_dynamic_tire_load, r.figures.wk_rms))
            .collect::<Vec<_>>()
    };
    let mut series: Vec<Series> = BASELINES
        .iter()
        .map(|c| Series {
            label: Text::plain(c),
            points: curve(c, false),
        })
        .collect();
    series.push(Series {
        label: Text::plain(&format!("preview_map, GNSS {first} m")),
        points: curve("preview_map", true),
    });
    Figure {
        title: Text::plain(
            "Comfort against handling, each controller over the fleet's body masses",
        ),
        x_label: Text::plain("RMS dynamic tire load (N)"),
        panels: vec![Panel {
            y_label: Text::plain("Wk-weighted RMS body acceleration (m/s²)"),
            series,
        }],
        x_range: None,
    }
}

/// Writes both figures as SVG and PNG into `dir`.
pub fn write(rows: &[Row], gnss_levels: &[f64], dir: &Path) -> anyhow::Result<()> {
    for (figure, name) in [
        (learning_curve(rows, gnss_levels), "learning_curve"),
        (comfort_handling(rows, gnss_levels), "comfort_handling"),
    ] {
        figure
            .write_svg(&dir.join(format!("{name}.svg")))
            .with_context(|| format!("drawing {name}.svg"))?;
        figure
            .write_png(&dir.join(format!("{name}.png")))
            .with_context(|| format!("drawing {name}.png"))?;
    }
    Ok(())
}
