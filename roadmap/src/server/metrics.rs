//! Counters of the service, served at `/metrics` in the Prometheus text format.

use std::fmt::Write as _;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use axum::extract::{Request, State};
use axum::middleware::Next;
use axum::response::Response;

use super::ServerState;
use crate::pass::{PassReceipt, PassStatus};

/// Counters since the server started.
#[derive(Debug, Default)]
pub struct Metrics {
    requests: AtomicU64,
    answers_4xx: AtomicU64,
    answers_5xx: AtomicU64,
    passes: [AtomicU64; 4],
    cells_fused: AtomicU64,
    /// Upload time in microseconds, summed.
    upload_micros: AtomicU64,
}

const STATUSES: [PassStatus; 4] = [
    PassStatus::Reference,
    PassStatus::Aligned,
    PassStatus::Weak,
    PassStatus::NoOverlap,
];

impl Metrics {
    /// Counts one accepted upload that took `seconds`.
    pub fn upload(&self, receipt: &PassReceipt, seconds: f64) {
        if let Some(i) = STATUSES.iter().position(|&s| s == receipt.status) {
            self.passes[i].fetch_add(1, Ordering::Relaxed);
        }
        self.cells_fused
            .fetch_add(receipt.cells_fused, Ordering::Relaxed);
        self.upload_micros
            .fetch_add((seconds * 1e6) as u64, Ordering::Relaxed);
    }

    /// The text of `/metrics`; `stored` = (passes, cells) in the file.
    pub fn render(&self, stored: Option<(u64, u64)>) -> String {
        let mut text = String::new();
        let mut counter = |name: &str, help: &str, lines: &[(String, u64)]| {
            let _ = writeln!(text, "# HELP {name} {help}\n# TYPE {name} counter");
            for (labels, value) in lines {
                let _ = writeln!(text, "{name}{labels} {value}");
            }
        };
        let get = |a: &AtomicU64| a.load(Ordering::Relaxed);
        counter(
            "qcar_map_requests_total",
            "HTTP requests answered.",
            &[(String::new(), get(&self.requests))],
        );
        counter(
            "qcar_map_errors_total",
            "Requests answered with an error, by class.",
            &[
                ("{class=\"4xx\"}".to_owned(), get(&self.answers_4xx)),
                ("{class=\"5xx\"}".to_owned(), get(&self.answers_5xx)),
            ],
        );
        let passes: Vec<(String, u64)> = STATUSES
            .iter()
            .zip(&self.passes)
            .map(|(s, n)| (format!("{{status=\"{}\"}}", s.as_str()), get(n)))
            .collect();
        counter(
            "qcar_map_passes_total",
            "Passes stored, by what became of them.",
            &passes,
        );
        counter(
            "qcar_map_cells_fused_total",
            "Cell updates by fused passes.",
            &[(String::new(), get(&self.cells_fused))],
        );
        let seconds = get(&self.upload_micros) as f64 / 1e6;
        let _ = writeln!(
            text,
            "# HELP qcar_map_upload_seconds_total Time spent storing uploads, s.\n# TYPE qcar_map_upload_seconds_total counter\nqcar_map_upload_seconds_total {seconds}"
        );
        if let Some((p, c)) = stored {
            let _ = writeln!(
                text,
                "# HELP qcar_map_stored_passes Passes in the file.\n# TYPE qcar_map_stored_passes gauge\nqcar_map_stored_passes {p}\n# HELP qcar_map_stored_cells Cells in the file.\n# TYPE qcar_map_stored_cells gauge\nqcar_map_stored_cells {c}"
            );
        }
        text
    }
}

/// Middleware: counts every request and its answer's class.
pub async fn count(
    State(state): State<Arc<ServerState>>,
    request: Request,
    next: Next,
) -> Response {
    let response = next.run(request).await;
    let m = &state.metrics;
    m.requests.fetch_add(1, Ordering::Relaxed);
    if response.status().is_client_error() {
        m.answers_4xx.fetch_add(1, Ordering::Relaxed);
    } else if response.status().is_server_error() {
        m.answers_5xx.fetch_add(1, Ordering::Relaxed);
    }
    response
}
