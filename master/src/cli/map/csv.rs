//! The small CSV files of `qcar map`: numeric columns found by their header names.

use std::path::Path;

use anyhow::{Context, Result, bail};

/// The columns `names` of the CSV file at `path`, in that order, one Vec per column.
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        bail!("{}: the file is empty", path.display());
    };
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let index: Vec<usize> = names
        .iter()
        .map(|name| {
            header.iter().position(|h| h == name).with_context(|| {
                format!(
                    "{}: no column `{name}` (the header is {})",
                    path.display(),
                    header.join(",")
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut columns = vec![Vec::new(); names.len()];
    for (number, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        for (column, &i) in columns.iter_mut().zip(&index) {
            let cell = cells
                .get(i)
                .with_context(|| format!("{}:{}: too few columns", path.display(), number + 1))?;
            let value: f64 = cell.parse().with_context(|| {
                format!(
                    "{}:{}: `{cell}` in column {} is not a number",
                    path.display(),
                    number + 1,
                    header[i]
                )
            })?;
            column.push(value);
        }
    }
    Ok(columns)
}

/// A profile as CSV: `position_m,height_m,sigma_m,passes`.
pub fn profile_csv(profile: &roadmap::Profile) -> String {
    let mut out = String::from("position_m,height_m,sigma_m,passes\n");
    for i in 0..profile.positions.len() {
        out.push_str(&format!(
            "{},{},{},{}\n",
            profile.positions[i], profile.heights[i], profile.sigmas[i], profile.counts[i]
        ));
    }
    out
}
