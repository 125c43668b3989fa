//! `qcar plot RESULT.csv`: any result of `qcar run` or `qcar simulate` over time, as PNG or
//! SVG, with the thesis's plotter. Columns are grouped into one panel per unit ([`panels`]);
//! units come from the header, the experiment or the FMU ([`units`]).

pub mod panels;
pub mod result;
pub mod units;

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::plot::{Figure, Panel, Series, Text};
use panels::{Group, MAX_PANELS};
use result::{Column, ResultFile, Values};
use units::{Unit, Units};

/// Arguments of `qcar plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A result CSV of `qcar run` or `qcar simulate` (time first).
    pub result: PathBuf,
    /// Columns to plot, as the header names them (default: every numeric column but time).
    #[arg(long, num_args = 1.., value_name = "NAME")]
    pub variables: Vec<String>,
    /// The figure, .png or .svg (default: the CSV's path with .png).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The FMU whose variables the columns are, for their units (a `qcar simulate` result;
    /// default: NAME.fmu beside NAME.csv, if there is one). May be given more than once.
    #[arg(long, num_args = 1.., value_name = "FILE.fmu")]
    pub fmu: Vec<PathBuf>,
    /// The experiment file of a `qcar run` result, for the units of its `instance.variable`
    /// columns (default: NAME.toml beside NAME.csv, if there is one).
    #[arg(long, value_name = "FILE.toml")]
    pub experiment: Option<PathBuf>,
    /// The figure's title (default: the CSV's file name); `k_b` sets b as a subscript.
    #[arg(long)]
    pub title: Option<String>,
}

/// The figure formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

/// Runs `qcar plot`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let (output, format) = output(args)?;
    let result = ResultFile::read(&args.result)?;
    let selected = select(&result, &args.variables)?;
    let units = units(args)?;
    let column_units: Vec<Unit> = selected
        .iter()
        .map(|c| units.of(&c.name, c.unit.as_deref()))
        .collect();
    let mut groups = panels::group(&column_units);
    if groups.len() > MAX_PANELS {
        let left_out: Vec<&str> = groups[MAX_PANELS..]
            .iter()
            .flat_map(|g| g.members.iter().map(|m| selected[*m].name.as_str()))
            .collect();
        if !args.variables.is_empty() {
            bail!(
                "{} variables make {} panels, more than the {MAX_PANELS} a figure holds (at most \
                 8 series of one unit share a panel): plot fewer, e.g. without {}",
                selected.len(),
                groups.len(),
                left_out.join(", ")
            );
        }
        crate::eprintln_or_drop!(
            "qcar: a figure holds {MAX_PANELS} panels; not plotted: {} (choose with --variables)",
            left_out.join(", ")
        );
        groups.truncate(MAX_PANELS);
    }
    let unknown: Vec<&str> = selected
        .iter()
        .zip(&column_units)
        .filter(|(_, u)| **u == Unit::Unknown)
        .map(|(c, _)| c.name.as_str())
        .collect();
    if !unknown.is_empty() {
        crate::eprintln_or_drop!(
            "qcar: no unit known for {}: give the FMU (--fmu) or the experiment (--experiment)",
            unknown.join(", ")
        );
    }
    let figure = figure(args, &result, &selected, &groups);
    ensure_folder(&output)?;
    match format {
        Format::Png => figure.write_png(&output)?,
        Format::Svg => figure.write_svg(&output)?,
    }
    let (width, height) = figure.size();
    let plotted: usize = groups.iter().map(|g| g.members.len()).sum();
    let sources = if units.used.is_empty() {
        String::new()
    } else {
        format!("; units from {}", units.used.join(", "))
    };
    crate::eprintln_or_drop!(
        "qcar: plotted {plotted} variables in {} panels to {} ({width} x {height} px){sources}",
        groups.len(),
        output.display()
    );
    Ok(())
}

/// The figure file and its format, from `--output` or beside the CSV.
fn output(args: &Args) -> anyhow::Result<(PathBuf, Format)> {
    let path = args
        .output
        .clone()
        .unwrap_or_else(|| args.result.with_extension("png"));
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match extension.as_deref() {
        Some("png") => Format::Png,
        Some("svg") => Format::Svg,
        Some(other) => bail!(
            "cannot write {}: the extension `.{other}` is not supported; qcar plot writes .png \
             or .svg",
            path.display()
        ),
        None => bail!(
            "cannot write {}: name the figure .png or .svg",
            path.display()
        ),
    };
    Ok((path, format))
}

/// The columns to plot: those named, in the order named, else every numeric one.
fn select<'a>(result: &'a ResultFile, names: &[String]) -> anyhow::Result<Vec<&'a Column>> {
    if names.is_empty() {
        let numeric: Vec<&Column> = result
            .columns
            .iter()
            .filter(|c| matches!(c.values, Values::Numbers(_)))
            .collect();
        if numeric.is_empty() {
            bail!("the result has no numeric column besides time");
        }
        return Ok(numeric);
    }
    let mut selected: Vec<&Column> = Vec::new();
    for name in names {
        if name == "time" {
            bail!("`time` is the x axis of every plot; name the columns to plot against it");
        }
        let column = result.column(name).with_context(|| {
            format!(
                "unknown variable `{name}`: the result has {}",
                result.names().join(", ")
            )
        })?;
        if column.values == Values::Text {
            bail!("`{name}` holds text, not numbers: it cannot be plotted");
        }
        if !selected.iter().any(|c| c.name == column.name) {
            selected.push(column);
        }
    }
    Ok(selected)
}

/// The unit sources: the flags, else the files of the same name beside the CSV.
fn units(args: &Args) -> anyhow::Result<Units> {
    let mut units = Units::default();
    let explicit = args.experiment.is_some() || !args.fmu.is_empty();
    if let Some(experiment) = &args.experiment {
        for warning in units.with_experiment(experiment)? {
            crate::eprintln_or_drop!("qcar: {warning}");
        }
    }
    for fmu in &args.fmu {
        units.with_fmu(fmu)?;
    }
    if explicit {
        return Ok(units);
    }
    if let Some(experiment) = units::experiment_beside(&args.result) {
        match units.with_experiment(&experiment) {
            Ok(warnings) => {
                for warning in warnings {
                    crate::eprintln_or_drop!("qcar: {warning}");
                }
            }
            Err(error) => {
                crate::eprintln_or_drop!("qcar: no units from {}: {error:#}", experiment.display())
            }
        }
    }
    if let Some(fmu) = units::fmu_beside(&args.result)
        && let Err(error) = units.with_fmu(&fmu)
    {
        crate::eprintln_or_drop!("qcar: no units from {}: {error:#}", fmu.display());
    }
    Ok(units)
}

/// The figure: one panel per group, the series labelled with their column names.
fn figure(args: &Args, result: &ResultFile, selected: &[&Column], groups: &[Group]) -> Figure {
    let title = match &args.title {
        Some(title) => Text::markup(title),
        None => Text::plain(&args.result.file_name().map_or_else(
            || args.result.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )),
    };
    let panels = groups
        .iter()
        .map(|group| Panel {
            y_label: Text::plain(&panels::axis_label(&group.unit)),
            series: group
                .members
                .iter()
                .map(|m| series(result, selected[*m]))
                .collect(),
        })
        .collect();
    Figure {
        title,
        x_label: Text::plain("time (s)"),
        panels,
        x_range: None,
    }
}

fn series(result: &ResultFile, column: &Column) -> Series {
    let points = match &column.values {
        Values::Numbers(values) => result
            .time
            .iter()
            .copied()
            .zip(values.iter().copied())
            .collect(),
        Values::Text => Vec::new(),
    };
    Series {
        label: Text::plain(&column.name),
        points,
    }
}

/// Creates the figure's folder if it is missing, and says so.
fn ensure_folder(output: &Path) -> anyhow::Result<()> {
    if let Some(folder) = output.parent().filter(|f| !f.as_os_str().is_empty())
        && !folder.exists()
    {
        std::fs::create_dir_all(folder)
            .with_context(|| format!("cannot create the folder {}", folder.display()))?;
        crate::eprintln_or_drop!("qcar: created the folder {}", folder.display());
    }
    Ok(())
}
