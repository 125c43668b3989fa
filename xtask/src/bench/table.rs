//! The bench's result: one row per figure, with its comparison, the ratio, the target and
//! whether it was met, printed as text and as the Markdown table of BENCHMARKS.md.

use super::machine::Machine;

/// Whether a figure meets the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Met,
    Missed,
    /// No target: shown for the comparison.
    Info,
}

impl Verdict {
    pub fn of(met: bool) -> Self {
        if met { Verdict::Met } else { Verdict::Missed }
    }

    fn text(self) -> &'static str {
        match self {
            Verdict::Met => "met",
            Verdict::Missed => "MISSED",
            Verdict::Info => "",
        }
    }
}

/// One figure.
#[derive(Debug, Clone)]
pub struct Row {
    /// The item number (1-6).
    pub item: &'static str,
    pub figure: String,
    pub measured: String,
    pub comparison: String,
    pub ratio: String,
    pub target: String,
    pub verdict: Verdict,
}

/// A whole bench run.
#[derive(Debug, Clone)]
pub struct Table {
    pub machine: Machine,
    pub repeats: usize,
    pub rows: Vec<Row>,
    /// Load average when the run ended.
    pub load_end: String,
}

impl Table {
    /// The figures that missed their target.
    pub fn missed(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.verdict == Verdict::Missed)
    }

    fn header(&self) -> String {
        format!(
            "{}, {} cores; {}; load average {} at the start, {} at the end; median of {} \
             interleaved repetitions; CPU time is user + system (for qcar: of the run, as \
             qcar reports it)",
            self.machine.cpu,
            self.machine.cores,
            self.machine.date,
            self.machine.load,
            self.load_end,
            self.repeats
        )
    }

    pub fn markdown(&self) -> String {
        let mut out = format!("{}\n\n", self.header());
        out.push_str("| # | figure | measured | compared with | ratio | target | |\n");
        out.push_str("|---|---|---|---|---|---|---|\n");
        for r in &self.rows {
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                r.item,
                r.figure,
                r.measured,
                r.comparison,
                r.ratio,
                r.target,
                r.verdict.text()
            ));
        }
        out
    }

    pub fn text(&self) -> String {
        let mut out = format!("{}\n\n", self.header());
        for r in &self.rows {
            out.push_str(&format!(
                "{} {:<46} {:<30} vs {:<34} ratio {:<12} target {:<22} {}\n",
                r.item,
                r.figure,
                r.measured,
                r.comparison,
                r.ratio,
                r.target,
                r.verdict.text()
            ));
        }
        out
    }
}
