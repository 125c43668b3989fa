//! The endpoints.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use axum::Json;
use axum::body::Bytes;
use axum::extract::rejection::{BytesRejection, QueryRejection};
use axum::extract::{Path, Query, State};
use axum::http::{Method, StatusCode, Uri};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

use super::ServerState;
use super::error::ApiError;
use crate::error::MapError;
use crate::json;
use crate::pass::Pass;
use crate::store::Store;

/// Runs `work` on the store behind `lock` on the blocking pool.
async fn with_store<T: Send + 'static>(
    state: &Arc<ServerState>,
    pick: fn(&ServerState) -> &Mutex<Store>,
    work: impl FnOnce(&mut Store) -> Result<T, MapError> + Send + 'static,
) -> Result<T, ApiError> {
    let state = state.clone();
    tokio::task::spawn_blocking(move || {
        let mut store = pick(&state).lock().map_err(|_| {
            ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                "the store's lock is poisoned",
            )
        })?;
        work(&mut store).map_err(ApiError::from)
    })
    .await
    .map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("the store task failed: {e}"),
        )
    })?
}

fn writer(state: &ServerState) -> &Mutex<Store> {
    &state.writer
}

fn reader(state: &ServerState) -> &Mutex<Store> {
    &state.reader
}

/// `POST /roads/{id}/passes`.
pub async fn upload(
    State(state): State<Arc<ServerState>>,
    Path(road): Path<String>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let limit = state.options.limits.max_body_bytes;
    let body = body.map_err(|e| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(
                e.status(),
                format!("the body is larger than the limit of {limit} bytes"),
            )
        } else {
            ApiError::new(
                e.status(),
                format!("cannot read the body: {}", e.body_text()),
            )
        }
    })?;
    let pass: Pass = json::parse_object(&body)
        .map_err(|e| ApiError::new(StatusCode::BAD_REQUEST, e.to_string()))?;
    let started = Instant::now();
    let receipt = with_store(&state, writer, move |store| store.upload(&road, &pass)).await?;
    state
        .metrics
        .upload(&receipt, started.elapsed().as_secs_f64());
    Ok((StatusCode::CREATED, Json(receipt)).into_response())
}

/// The query of `GET /roads/{id}/profile`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeQuery {
    from: Option<f64>,
    to: Option<f64>,
}

/// `GET /roads/{id}/profile?from=&to=`.
pub async fn profile(
    State(state): State<Arc<ServerState>>,
    Path(road): Path<String>,
    query: Result<Query<RangeQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(query) = query.map_err(|e| {
        ApiError::new(
            StatusCode::BAD_REQUEST,
            format!("{} (the query takes from and to, in m)", e.body_text()),
        )
    })?;
    let range = match (query.from, query.to) {
        (Some(from), Some(to)) => Some((from, to)),
        (None, None) => None,
        _ => {
            return Err(ApiError::new(
                StatusCode::BAD_REQUEST,
                "give both from and to (m), or neither for the whole road",
            ));
        }
    };
    let profile = with_store(&state, reader, move |store| store.profile(&road, range)).await?;
    Ok(Json(profile).into_response())
}

/// `GET /roads/{id}/passes`.
pub async fn passes(
    State(state): State<Arc<ServerState>>,
    Path(road): Path<String>,
) -> Result<Response, ApiError> {
    let passes = with_store(&state, reader, move |store| store.passes(&road)).await?;
    Ok(Json(passes).into_response())
}

/// `GET /health`: the file answers.
pub async fn health(State(state): State<Arc<ServerState>>) -> Result<Response, ApiError> {
    let version = with_store(&state, reader, |store| store.schema_version()).await?;
    Ok(Json(serde_json::json!({ "status": "ok", "schema_version": version })).into_response())
}

/// `GET /metrics`.
pub async fn metrics(State(state): State<Arc<ServerState>>) -> Response {
    let stored = with_store(&state, reader, |store| store.totals())
        .await
        .ok();
    (
        [("content-type", "text/plain; version=0.0.4")],
        state.metrics.render(stored),
    )
        .into_response()
}

pub async fn no_endpoint(method: Method, uri: Uri) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        format!(
            "no endpoint {method} {}; the service has POST/GET /roads/{{id}}/passes, GET /roads/{{id}}/profile, GET /health, GET /metrics",
            uri.path()
        ),
    )
}

pub async fn wrong_method(method: Method, uri: Uri) -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        format!("{} does not take {method}", uri.path()),
    )
}
