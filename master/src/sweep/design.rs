//! Which points of the space of the axes a study runs: the full grid, a Latin hypercube or
//! independent random samples.
//!
//! The samples come from ChaCha8 seeded with `--seed`, so a study is the same set of runs on
//! every machine and every shard: the plan is drawn in full before it is split.

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::spec::{Axis, SpecError, Value};

/// How the runs are chosen.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Design {
    /// Every combination of the axes' values, the first axis slowest.
    Grid,
    /// N samples, each axis cut into N equal strata hit once each (Latin hypercube).
    Lhs,
    /// N independent uniform samples.
    Random,
}

impl Design {
    /// As `--design` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Grid => "grid",
            Self::Lhs => "lhs",
            Self::Random => "random",
        }
    }
}

/// The values of every run, one row per run, in the order of `axes`.
pub fn points(
    design: Design,
    axes: &[Axis],
    samples: usize,
    seed: u64,
) -> Result<Vec<Vec<Value>>, SpecError> {
    match design {
        Design::Grid => grid(axes),
        Design::Lhs => Ok(lhs(axes, samples, seed)),
        Design::Random => Ok(random(axes, samples, seed)),
    }
}

fn grid(axes: &[Axis]) -> Result<Vec<Vec<Value>>, SpecError> {
    let values: Vec<Vec<Value>> = axes
        .iter()
        .map(Axis::grid_values)
        .collect::<Result<_, _>>()?;
    let mut rows: Vec<Vec<Value>> = vec![Vec::new()];
    for axis in &values {
        rows = rows
            .iter()
            .flat_map(|row| {
                axis.iter().map(move |v| {
                    let mut next = row.clone();
                    next.push(v.clone());
                    next
                })
            })
            .collect();
    }
    Ok(rows)
}

fn lhs(axes: &[Axis], samples: usize, seed: u64) -> Vec<Vec<Value>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = samples.max(1);
    let mut rows = vec![Vec::with_capacity(axes.len()); n];
    for axis in axes {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher-Yates: each run gets a different stratum of this axis.
        for i in (1..n).rev() {
            strata.swap(i, rng.random_range(0..=i));
        }
        for (row, stratum) in rows.iter_mut().zip(strata) {
            let u = (stratum as f64 + rng.random::<f64>()) / n as f64;
            row.push(axis.at(u));
        }
    }
    rows
}

fn random(axes: &[Axis], samples: usize, seed: u64) -> Vec<Vec<Value>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..samples.max(1))
        .map(|_| axes.iter().map(|a| a.at(rng.random::<f64>())).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn a_grid_is_the_product_with_the_first_axis_slowest() {
        let axes = [
            Axis::parse("c.kb=-2,-1").unwrap(),
            Axis::parse("road.class=A,B,C").unwrap(),
        ];
        let rows = points(Design::Grid, &axes, 0, 0).unwrap();
        assert_eq!(rows.len(), 6);
        assert_eq!(rows[0], [Value::Number(-2.0), Value::Text("A".into())]);
        assert_eq!(rows[5], [Value::Number(-1.0), Value::Text("C".into())]);
    }

    #[test]
    fn a_latin_hypercube_hits_every_stratum_of_every_axis_once() {
        let axes = [
            Axis::parse("c.kb=-15000:-1000").unwrap(),
            Axis::parse("p.ks=1e3..1e5:log").unwrap(),
        ];
        let rows = points(Design::Lhs, &axes, 50, 7).unwrap();
        let mut kb: Vec<usize> = rows
            .iter()
            .map(|r| ((r[0].as_number().unwrap() + 15000.0) / 14000.0 * 50.0) as usize)
            .collect();
        kb.sort_unstable();
        assert_eq!(kb, (0..50).collect::<Vec<_>>());
        let mut ks: Vec<usize> = rows
            .iter()
            .map(|r| ((r[1].as_number().unwrap().log10() - 3.0) / 2.0 * 50.0) as usize)
            .collect();
        ks.sort_unstable();
        assert_eq!(ks, (0..50).collect::<Vec<_>>());
        assert_eq!(rows, points(Design::Lhs, &axes, 50, 7).unwrap());
        assert_ne!(rows, points(Design::Lhs, &axes, 50, 8).unwrap());
    }
}
