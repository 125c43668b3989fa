//! `--only sweep` (issue 18, item 5): the `qcar sweep` command itself, a 10 s skyhook run per
//! row (kb over [-15000, -1000] N s/m), on 1 and 2 threads. Unlike item 4 (the bare thread
//! pool reducing one output), every run here records its quarter-car signals, computes the
//! thesis metrics (the Wk filter included) and writes its row to runs.csv; the table is then
//! rewritten in run order and as runs.parquet, as a user's study does.
//!
//! Each repetition writes a fresh study folder (`sh -c 'rm -rf DIR; exec qcar ...'`), since a
//! rerun into the same folder would skip every run. The rate is the one `qcar sweep` prints
//! (runs over the wall time of the runs, without the unpacking of the FMUs and the final
//! rewrite of the table); the cores are the process's CPU time over its wall time.

use anyhow::{Context, Result};

use super::measure::{Job, Sample, interleaved, median};
use super::table::{Row, Verdict};
use super::{Bench, Sizes, path, scenarios};

impl Bench {
    pub(super) fn sweep_command(&self) -> Result<Vec<Row>> {
        let Sizes {
            sweep_runs,
            sweep_stop,
            ..
        } = self.sizes;
        let experiment = scenarios::experiment(&self.scratch, &self.binaries, sweep_stop, false)?;
        let vary = format!("controller.kb=-15000:-1000:{sweep_runs}");
        let job = |threads: usize| {
            let out = self.scratch.join(format!("sweep-study-{threads}"));
            Job::new(
                "/bin/sh",
                &[
                    "-c",
                    "rm -rf \"$0\" && exec \"$@\"",
                    &path(&out),
                    &path(&self.binaries.qcar),
                    "sweep",
                    &path(&experiment),
                    "--vary",
                    &vary,
                    "--jobs",
                    &threads.to_string(),
                    "--output",
                    &path(&out),
                ],
            )
        };
        let samples = interleaved(&[job(1), job(2)], self.repeats, &self.scratch)?;
        let rate = |i: usize| median(&samples[i], runs_per_second);
        let cores = |i: usize| median(&samples[i], |s| Ok(s.cpu / s.wall.max(1e-9)));
        let (one, two) = (rate(0)?, rate(1)?);
        Ok(vec![
            Row {
                item: "18",
                figure: format!(
                    "`qcar sweep`, {sweep_runs} skyhook runs of {sweep_stop} s, metrics and table, 1 thread"
                ),
                measured: format!("{one:.1} runs/s on {:.2} cores", cores(0)?),
                comparison: String::new(),
                ratio: String::new(),
                target: String::new(),
                verdict: Verdict::Info,
            },
            Row {
                item: "18",
                figure: format!(
                    "`qcar sweep`, {sweep_runs} skyhook runs of {sweep_stop} s, metrics and table, 2 threads"
                ),
                measured: format!("{two:.1} runs/s on {:.2} cores", cores(1)?),
                comparison: format!("1 thread: {one:.1} runs/s"),
                ratio: format!("speedup {:.2}", two / one),
                target: String::new(),
                verdict: Verdict::Info,
            },
        ])
    }
}

/// The rate in `qcar sweep`'s summary: "... (12.34 runs/s on 2 threads) ...".
fn runs_per_second(sample: &Sample) -> Result<f64> {
    const MARK: &str = " runs/s on ";
    let end = sample
        .stderr
        .rfind(MARK)
        .with_context(|| format!("no rate in the summary of qcar sweep:\n{}", sample.stderr))?;
    let start = sample.stderr[..end].rfind('(').map_or(0, |i| i + 1);
    let text = &sample.stderr[start..end];
    text.parse()
        .with_context(|| format!("cannot read the rate {text:?} in:\n{}", sample.stderr))
}
