//! The V2I service: the map file behind HTTP (axum on tokio).
//!
//! | endpoint | answer |
//! |---|---|
//! | `POST /roads/{id}/passes` | 201 and a [`PassReceipt`](crate::PassReceipt) |
//! | `GET /roads/{id}/profile?from=&to=` | 200 and a [`Profile`](crate::Profile) |
//! | `GET /roads/{id}/passes` | 200 and the [`PassSummary`](crate::PassSummary) list |
//! | `GET /health` | 200 `{"status":"ok","schema_version":N}` |
//! | `GET /metrics` | 200, Prometheus text format |
//!
//! Every error is a JSON body `{"error": "..."}` naming the problem: 400 malformed JSON or
//! query, 404 unknown road or endpoint, 405 wrong method, 413 body over the limit, 422 a value
//! breaking a rule of the schema, 500 the store failed.
//!
//! Writes go through one connection behind a mutex (one writer, SQLite's own rule), reads
//! through another; the file is in WAL mode, so reads do not wait for a write. The blocking
//! SQLite calls run on tokio's blocking pool.

mod error;
mod handlers;
mod metrics;

use std::future::Future;
use std::net::SocketAddr;
use std::path::Path;
use std::sync::{Arc, Mutex};

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};

use crate::error::MapError;
use crate::store::{Options, Store};

pub use metrics::Metrics;

/// What the handlers share.
#[derive(Debug)]
pub struct ServerState {
    writer: Mutex<Store>,
    reader: Mutex<Store>,
    metrics: Metrics,
    options: Options,
}

impl ServerState {
    /// Opens the map at `path` for the server (two connections: the writer and a reader).
    pub fn open(path: &Path, options: &Options) -> Result<Arc<Self>, MapError> {
        let writer = Store::open_with(path, options)?;
        let reader = Store::open_with(path, options)?;
        Ok(Arc::new(Self {
            writer: Mutex::new(writer),
            reader: Mutex::new(reader),
            metrics: Metrics::default(),
            options: *options,
        }))
    }
}

/// The service's routes.
pub fn router(state: Arc<ServerState>) -> Router {
    let limit = state.options.limits.max_body_bytes;
    Router::new()
        .route(
            "/roads/{id}/passes",
            post(handlers::upload).get(handlers::passes),
        )
        .route("/roads/{id}/profile", get(handlers::profile))
        .route("/health", get(handlers::health))
        .route("/metrics", get(handlers::metrics))
        .fallback(handlers::no_endpoint)
        .method_not_allowed_fallback(handlers::wrong_method)
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            metrics::count,
        ))
        .layer(DefaultBodyLimit::max(limit))
        .with_state(state)
}

/// Serves `state` on `listener` until `shutdown` completes.
pub async fn serve(
    listener: tokio::net::TcpListener,
    state: Arc<ServerState>,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    axum::serve(listener, router(state))
        .with_graceful_shutdown(shutdown)
        .await
}

/// A server running on its own thread and runtime (for tests, demos and embedding).
#[derive(Debug)]
pub struct RunningServer {
    address: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<std::io::Result<()>>>,
}

impl RunningServer {
    /// Opens the map at `path` and serves it on `bind` (port 0: any free one).
    pub fn start(path: &Path, bind: SocketAddr, options: &Options) -> Result<Self, MapError> {
        let state = ServerState::open(path, options)?;
        let io = |source| MapError::Listen {
            address: bind.to_string(),
            source,
        };
        let listener = std::net::TcpListener::bind(bind).map_err(io)?;
        listener.set_nonblocking(true).map_err(io)?;
        let address = listener.local_addr().map_err(io)?;
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let thread = std::thread::spawn(move || {
            let runtime = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(2)
                .enable_all()
                .build()?;
            runtime.block_on(async move {
                let listener = tokio::net::TcpListener::from_std(listener)?;
                serve(listener, state, async {
                    let _ = stopped.await;
                })
                .await
            })
        });
        Ok(Self {
            address,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// `http://ADDRESS`.
    pub fn url(&self) -> String {
        format!("http://{}", self.address)
    }

    /// Stops the server after the requests in flight and waits for it.
    pub fn stop(mut self) -> std::io::Result<()> {
        self.shut_down()
    }

    fn shut_down(&mut self) -> std::io::Result<()> {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(std::io::Error::other("the server thread panicked")),
            None => Ok(()),
        }
    }
}

impl Drop for RunningServer {
    fn drop(&mut self) {
        let _ = self.shut_down();
    }
}
