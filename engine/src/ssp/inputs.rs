//! The system inputs (the roads) at every communication point, as qcar feeds them to the FMUs.

use crate::participant::Participant;

use super::{SspError, SspSystem};

/// Where the sampled inputs go in the archive.
pub const INPUTS_FILE: &str = "resources/inputs.csv";

/// The inputs as CSV: a quoted header (`"time","road.zr"`), then one row per communication point
/// `start + n*step`, n = 0 ..= steps, with round-trip precision. Each road is driven through the
/// same calls the master makes (initialize, then read and step at each point), so the values are
/// bit for bit the ones `qcar run` sets on the FMUs. `None` when the system has no inputs.
pub fn sample_inputs(system: &SspSystem) -> Result<Option<String>, SspError> {
    if system.inputs.is_empty() {
        return Ok(None);
    }
    let steps = ((system.stop - system.start) / system.step)
        .round()
        .max(0.0) as u64;
    let columns = system
        .inputs
        .iter()
        .map(|input| column(system, input, steps))
        .collect::<Result<Vec<_>, _>>()?;
    let mut text = String::from("\"time\"");
    for input in &system.inputs {
        text.push_str(",\"");
        text.push_str(&input.name.replace('"', "\"\""));
        text.push('"');
    }
    text.push('\n');
    for n in 0..=steps {
        let time = system.start + n as f64 * system.step;
        text.push_str(&modeldesc::lexical::format_f64(time));
        for column in &columns {
            text.push(',');
            text.push_str(&modeldesc::lexical::format_f64(column[n as usize]));
        }
        text.push('\n');
    }
    Ok(Some(text))
}

fn column(
    system: &SspSystem,
    input: &super::SystemInput,
    steps: u64,
) -> Result<Vec<f64>, SspError> {
    let failed = |source| SspError::Input {
        input: input.name.clone(),
        source: Box::new(source),
    };
    let mut road = input.road.clone();
    road.initialize(system.start, Some(system.stop))
        .map_err(failed)?;
    let mut values = Vec::with_capacity(steps as usize + 1);
    let mut value = [0.0];
    for n in 0..=steps {
        let time = system.start + n as f64 * system.step;
        road.get_real(&[input.reference], &mut value)
            .map_err(failed)?;
        values.push(value[0]);
        if n < steps {
            road.do_step(time, system.step).map_err(failed)?;
        }
    }
    Ok(values)
}
