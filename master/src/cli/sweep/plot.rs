//! `qcar sweep-plot DIR --x METRIC --y METRIC [--color VAR] [--carpet A,B]`: the trade-off of
//! a study read off its table.
//!
//! The scatter has one dot per finished run, coloured by VAR's value (up to eight values; a
//! numeric VAR with more is cut into six equal ranges), and the Pareto front ringed and joined:
//! the runs no other run beats on both metrics, smaller being better on each (over all runs
//! plotted: to compare choices under one condition, plot a study of that condition). The carpet joins
//! the runs of equal A (ordered by B) and those of equal B (ordered by A): how two parameters
//! of a grid map onto the two metrics.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::plot::{Layer, Look, Text, XyChart};
use crate::sweep::{metric, pareto};

/// Arguments of `qcar sweep-plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The study's folder (the --output of `qcar sweep` or `sweep-merge`).
    pub study: PathBuf,
    /// The metric on the x axis (a column of runs.csv; the unit suffix may be left out).
    #[arg(long)]
    pub x: String,
    /// The metric on the y axis.
    #[arg(long)]
    pub y: String,
    /// Colour the dots by this column (a varied variable, e.g. road.class).
    #[arg(long, value_name = "VAR")]
    pub color: Option<String>,
    /// Draw the carpet of these two varied variables instead of the scatter.
    #[arg(long, value_name = "A,B", value_delimiter = ',')]
    pub carpet: Vec<String>,
    /// The figure, .png or .svg (default: DIR/Y_vs_X.png, or DIR/carpet_A_B.png).
    #[arg(long)]
    pub output: Option<PathBuf>,
}

/// The finished runs of a table.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    failed: usize,
}

impl Table {
    fn read(study: &Path) -> anyhow::Result<Self> {
        let path = study.join("runs.csv");
        let mut reader = csv::Reader::from_path(&path)
            .with_context(|| format!("cannot read {} (is it a study folder?)", path.display()))?;
        let header: Vec<String> = reader.headers()?.iter().map(str::to_owned).collect();
        let error = header.iter().position(|h| h == "error");
        let (mut rows, mut failed) = (Vec::new(), 0);
        for record in reader.records() {
            let record = record.with_context(|| format!("reading {}", path.display()))?;
            let row: Vec<String> = record.iter().map(str::to_owned).collect();
            if error.is_some_and(|i| !row[i].is_empty()) {
                failed += 1;
            } else {
                rows.push(row);
            }
        }
        Ok(Self {
            header,
            rows,
            failed,
        })
    }

    /// The index of column `name`, a metric also without its unit suffix.
    fn column(&self, name: &str) -> anyhow::Result<usize> {
        let canonical = metric::select(&[name.to_owned()])
            .ok()
            .and_then(|m| m.first().map(|m| m.column.to_owned()))
            .unwrap_or_else(|| name.to_owned());
        self.header
            .iter()
            .position(|h| *h == canonical)
            .with_context(|| {
                format!(
                    "the table has no column `{name}` (it has {})",
                    self.header.join(", ")
                )
            })
    }

    fn number(&self, row: usize, column: usize) -> f64 {
        self.rows[row][column].parse().unwrap_or(f64::NAN)
    }
}

/// The axis label of a column: a metric's unit from its description.
fn label(column: &str) -> Text {
    let unit = metric::ALL
        .iter()
        .find(|m| m.column == column)
        .and_then(|m| m.about.rsplit(", ").next())
        .filter(|u| *u != "1");
    match unit {
        Some(unit) => Text::plain(&format!("{column} ({unit})")),
        None => Text::plain(column),
    }
}

/// Runs `qcar sweep-plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let table = Table::read(&args.study)?;
    if table.rows.is_empty() {
        bail!(
            "{} has no finished run to plot",
            args.study.join("runs.csv").display()
        );
    }
    let (x, y) = (table.column(&args.x)?, table.column(&args.y)?);
    let (chart, default_name) = match args.carpet.as_slice() {
        [] => (
            scatter(&table, x, y, args.color.as_deref())?,
            format!("{}_vs_{}.png", table.header[y], table.header[x]),
        ),
        [a, b] => (
            carpet(&table, x, y, table.column(a)?, table.column(b)?),
            format!("carpet_{a}_{b}.png"),
        ),
        _ => bail!("--carpet takes two varied variables, A,B"),
    };
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.study.join(default_name));
    super::super::output_folder::ensure(&output)?;
    let known = output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("svg"));
    if !known {
        bail!(
            "{}: the figure is written as .png or .svg",
            output.display()
        );
    }
    chart.write(&output)?;
    crate::eprintln_or_drop!(
        "qcar sweep-plot: {} runs ({} failed, left out) in {}",
        table.rows.len(),
        table.failed,
        output.display()
    );
    Ok(())
}

fn base_chart(table: &Table, x: usize, y: usize, what: &str) -> XyChart {
    let mut notes = vec!["Smaller is better on both axes.".to_owned()];
    if table.failed > 0 {
        notes.push(format!("{} failed runs left out.", table.failed));
    }
    XyChart {
        title: Text::plain(&format!(
            "{what}: {} against {}, {} runs",
            table.header[y],
            table.header[x],
            table.rows.len()
        )),
        x_label: label(&table.header[x]),
        y_label: label(&table.header[y]),
        layers: Vec::new(),
        notes,
    }
}

fn scatter(table: &Table, x: usize, y: usize, color: Option<&str>) -> anyhow::Result<XyChart> {
    let mut chart = base_chart(table, x, y, "Design study");
    let points: Vec<(f64, f64)> = (0..table.rows.len())
        .map(|r| (table.number(r, x), table.number(r, y)))
        .collect();
    let groups = match color {
        Some(name) => groups(table, table.column(name)?),
        None => vec![(
            format!("runs ({})", points.len()),
            (0..points.len()).collect(),
        )],
    };
    for (colour, (name, members)) in groups.into_iter().enumerate() {
        chart.layers.push(Layer {
            label: Text::plain(&name),
            points: members.iter().map(|&r| points[r]).collect(),
            look: Look::Dots { colour },
        });
    }
    let front = pareto::front(&points);
    chart.layers.push(Layer {
        label: Text::plain(&format!("Pareto front ({} runs)", front.len())),
        points: front.iter().map(|&r| points[r]).collect(),
        look: Look::Rings,
    });
    Ok(chart)
}

/// The runs by the value of `column`: each value its group if there are at most eight, else
/// (for numbers) six ranges of equal width.
fn groups(table: &Table, column: usize) -> Vec<(String, Vec<usize>)> {
    let name = &table.header[column];
    let values = levels(table, column);
    let numeric: Option<Vec<f64>> = values.iter().map(|v| v.parse().ok()).collect();
    match numeric {
        Some(numbers) if values.len() > 8 => {
            let (lo, hi) = numbers
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let bins = 6;
            let width = (hi - lo) / bins as f64;
            (0..bins)
                .map(|i| {
                    let (from, to) = (lo + width * i as f64, lo + width * (i + 1) as f64);
                    let members = (0..table.rows.len())
                        .filter(|&r| {
                            let v = table.number(r, column);
                            let bin = (((v - lo) / width) as usize).min(bins - 1);
                            bin == i
                        })
                        .collect();
                    (format!("{name} {} to {}", short(from), short(to)), members)
                })
                .collect()
        }
        _ => values
            .iter()
            .map(|v| {
                let members = (0..table.rows.len())
                    .filter(|&r| table.rows[r][column] == *v)
                    .collect();
                (format!("{name} = {v}"), members)
            })
            .collect(),
    }
}

/// Four significant digits ("213.9", "-1.500e-3" as "-0.0015").
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = 3 - v.abs().log10().floor() as i32;
    let rounded = format!("{:.*}", decimals.max(0) as usize, v);
    rounded.parse::<f64>().map_or(rounded, |r| r.to_string())
}

/// The distinct values of `column`, numbers in order, words as they first appear.
fn levels(table: &Table, column: usize) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    for row in &table.rows {
        if !seen.contains(&row[column]) {
            seen.push(row[column].clone());
        }
    }
    let numbers: Option<Vec<f64>> = seen.iter().map(|v| v.parse::<f64>().ok()).collect();
    if let Some(numbers) = numbers {
        let mut pairs: Vec<(f64, String)> = numbers.into_iter().zip(seen).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        return pairs.into_iter().map(|(_, s)| s).collect();
    }
    seen
}

fn carpet(table: &Table, x: usize, y: usize, a: usize, b: usize) -> XyChart {
    let mut chart = base_chart(table, x, y, "Carpet");
    let (a_levels, b_levels) = (levels(table, a), levels(table, b));
    // The family with fewer lines is coloured and named; the other is thin grey.
    let (few, many, few_levels, many_levels) = if a_levels.len() <= b_levels.len() {
        (a, b, a_levels, b_levels)
    } else {
        (b, a, b_levels, a_levels)
    };
    let line = |fixed: usize, value: &str, along: usize, order: &[String]| -> Vec<(f64, f64)> {
        let mut members: Vec<usize> = (0..table.rows.len())
            .filter(|&r| table.rows[r][fixed] == value)
            .collect();
        members.sort_by_key(|&r| order.iter().position(|v| *v == table.rows[r][along]));
        members
            .iter()
            .map(|&r| (table.number(r, x), table.number(r, y)))
            .collect()
    };
    for value in &many_levels {
        chart.layers.push(Layer {
            label: Text::plain(""),
            points: line(many, value, few, &few_levels),
            look: Look::Thin,
        });
    }
    for (i, value) in few_levels.iter().enumerate() {
        let look = if few_levels.len() <= 8 {
            Look::Line { colour: i }
        } else {
            Look::Thin
        };
        chart.layers.push(Layer {
            label: Text::plain(&format!("{} = {value}", table.header[few])),
            points: line(few, value, many, &many_levels),
            look,
        });
    }
    if let (Some(first), Some(last)) = (many_levels.first(), many_levels.last()) {
        chart.notes.push(format!(
            "Grey lines: {} constant, {} values from {first} to {last}.",
            table.header[many],
            many_levels.len()
        ));
    }
    chart
}
