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
    // The masses differ from vehicle to vehicle; against the same vehicle's lqr the learning shows.
    let lqr = select(rows, "lqr", first);
    let relative = |c: &str, g: f64| -> Vec<(f64, f64)> {
        select(rows, c, g)
            .iter()
            .filter_map(|r| {
                let l = lqr.iter().find(|l| l.vehicle == r.vehicle)?;
                Some((r.vehicle as f64, r.figures.wk_rms / l.figures.wk_rms))
            })
            .collect()
    };
    let mut ratios = vec![Series {
        label: Text::plain("preview_true"),
        points: relative("preview_true", first),
    }];
    for &g in gnss_levels {
        ratios.push(Series {
            label: Text::plain(&format!("preview_map, GNSS {g} m")),
            points: relative("preview_map", g),
        });
    }
    Figure {
        title: Text::plain("Learning the road: comfort of each vehicle of the fleet"),
        x_label: Text::plain("vehicle (it previews with the map of the vehicles before it)"),
        panels: vec![
            Panel {
                y_label: Text::plain("Wk RMS of zs'' (m/s²)"),
                series,
            },
            Panel {
                y_label: Text::plain("Wk RMS / its lqr's (1)"),
                series: ratios,
            },
        ],
        x_range: None,
    }
}

/// Wk RMS against RMS dynamic tire load: each baseline over the vehicles in order of body mass,
/// the learned map (first GNSS level) over vehicles 2..K in order, as it learns (vehicle 1 has
/// no map).
pub fn comfort_handling(rows: &[Row], gnss_levels: &[f64]) -> Figure {
    let first = gnss_levels.first().copied().unwrap_or(0.0);
    let curve = |controller: &str, skip_first: bool| {
        let mut picked: Vec<&Row> = select(rows, controller, first)
            .into_iter()
            .filter(|r| !(skip_first && r.vehicle == 1))
            .collect();
        // The baselines trace the fleet's masses; the learned map its learning, vehicle by
        // vehicle (sorted by mass it would zig-zag between early and late vehicles).
        if !skip_first {
            picked.sort_by(|a, b| a.ms.total_cmp(&b.ms));
        }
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
        label: Text::plain(&format!(
            "preview_map, GNSS {first} m, vehicles 2..K in order"
        )),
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
