//! `qcar info`: what an FMU is and offers, laid out like `fmpy info`.

use std::fmt::Write as _;
use std::path::PathBuf;

use modeldesc::{ModelDescription, ScalarVariable, VariableKind};

use engine::importer::Fmu;

/// Arguments of `qcar info`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The FMU: a .fmu archive or an unpacked FMU folder.
    pub fmu: PathBuf,
}

/// Runs `qcar info`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let fmu = Fmu::open(&args.fmu)?;
    print!("{}", describe(&fmu));
    Ok(())
}

/// The whole report as text.
pub fn describe(fmu: &Fmu) -> String {
    let md = fmu.description();
    let mut out = String::new();
    model_info(&mut out, md, &fmu.platforms());
    capabilities(&mut out, md);
    default_experiment(&mut out, md);
    variables(&mut out, md);
    out
}

fn row(out: &mut String, label: &str, value: &str) {
    let line = format!("  {label:<26}{value}");
    out.push_str(line.trim_end());
    out.push('\n');
}

fn model_info(out: &mut String, md: &ModelDescription, platforms: &[String]) {
    out.push_str("\nModel Info\n\n");
    row(out, "FMI Version", &md.fmi_version);
    let mut types = Vec::new();
    if md.co_simulation.is_some() {
        types.push("Co-Simulation");
    }
    if md.model_exchange.is_some() {
        types.push("Model Exchange");
    }
    row(out, "FMI Type", &types.join(", "));
    row(out, "Model Name", &md.model_name);
    if let Some(cs) = &md.co_simulation {
        row(out, "Model Identifier", &cs.model_identifier);
    }
    row(out, "GUID", &md.guid);
    row(out, "Description", md.description.as_deref().unwrap_or(""));
    row(out, "Platforms", &platforms.join(", "));
    row(
        out,
        "Continuous States",
        &md.model_structure.derivatives.len().to_string(),
    );
    let indicators = md.number_of_event_indicators.unwrap_or(0);
    row(out, "Event Indicators", &indicators.to_string());
    row(out, "Variables", &md.model_variables.len().to_string());
    row(
        out,
        "Generation Tool",
        md.generation_tool.as_deref().unwrap_or(""),
    );
    row(
        out,
        "Generation Date",
        md.generation_date_and_time.as_deref().unwrap_or(""),
    );
}

fn capabilities(out: &mut String, md: &ModelDescription) {
    let Some(cs) = &md.co_simulation else { return };
    out.push_str("\nCo-Simulation Capabilities\n\n");
    let flags = [
        (
            "canHandleVariableCommunicationStepSize",
            cs.can_handle_variable_communication_step_size,
        ),
        ("canInterpolateInputs", cs.can_interpolate_inputs),
        ("canRunAsynchronuously", cs.can_run_asynchronuously),
        (
            "canBeInstantiatedOnlyOncePerProcess",
            cs.can_be_instantiated_only_once_per_process,
        ),
        (
            "canNotUseMemoryManagementFunctions",
            cs.can_not_use_memory_management_functions,
        ),
        ("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state),
        ("canSerializeFMUstate", cs.can_serialize_fmu_state),
        (
            "providesDirectionalDerivative",
            cs.provides_directional_derivative,
        ),
        ("needsExecutionTool", cs.needs_execution_tool),
    ];
    for (name, value) in flags {
        let _ = writeln!(out, "  {name:<41}{value}");
    }
    let order = cs.max_output_derivative_order;
    let _ = writeln!(out, "  {:<41}{order}", "maxOutputDerivativeOrder");
}

fn default_experiment(out: &mut String, md: &ModelDescription) {
    let Some(de) = &md.default_experiment else {
        return;
    };
    out.push_str("\nDefault Experiment\n\n");
    let seconds = |v: f64| format!("{v} s");
    if let Some(v) = de.start_time {
        row(out, "Start Time", &seconds(v));
    }
    if let Some(v) = de.stop_time {
        row(out, "Stop Time", &seconds(v));
    }
    if let Some(v) = de.tolerance {
        row(out, "Tolerance", &format!("{v} (relative)"));
    }
    if let Some(v) = de.step_size {
        row(out, "Step Size", &seconds(v));
    }
}

/// The table of variables, columns as wide as their widest entry.
fn variables(out: &mut String, md: &ModelDescription) {
    out.push_str("\nVariables\n\n");
    let header = ["Name", "Causality", "Type", "Start", "Unit", "Description"].map(String::from);
    let mut rows = vec![header];
    rows.extend(md.model_variables.iter().map(|v| variable_row(md, v)));
    let widths: Vec<usize> = (0..6)
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    for r in &rows {
        let mut line = String::from(" ");
        for (cell, width) in r.iter().zip(&widths).take(5) {
            let _ = write!(line, " {cell:<width$} ");
        }
        line.push(' ');
        line.push_str(&r[5]);
        out.push_str(line.trim_end());
        out.push('\n');
    }
}

fn variable_row(md: &ModelDescription, v: &ScalarVariable) -> [String; 6] {
    let unit = v
        .unit()
        .map(str::to_owned)
        .or_else(|| declared_unit(md, v))
        .unwrap_or_default();
    [
        v.name.clone(),
        v.effective_causality().to_string(),
        v.value_type().to_string(),
        start_text(&v.kind),
        unit,
        v.description.clone().unwrap_or_default(),
    ]
}

/// The unit a Real inherits from its declared type.
fn declared_unit(md: &ModelDescription, v: &ScalarVariable) -> Option<String> {
    let declared = md.simple_type(v.kind.declared_type()?)?;
    match &declared.kind {
        modeldesc::SimpleTypeKind::Real(real) => real.unit.clone(),
        _ => None,
    }
}

fn start_text(kind: &VariableKind) -> String {
    match kind {
        VariableKind::Real(r) => r.start.map(|s| ryu::Buffer::new().format(s).to_owned()),
        VariableKind::Integer(i) => i.start.map(|s| s.to_string()),
        VariableKind::Boolean(b) => b.start.map(|s| s.to_string()),
        VariableKind::String(s) => s.start.as_ref().map(|s| format!("{s:?}")),
        VariableKind::Enumeration(e) => e.start.map(|s| s.to_string()),
    }
    .unwrap_or_default()
}
