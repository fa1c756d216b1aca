//! The HTTP routes of `felis serve` (issue 7): `/` and its assets (the console bundle in `web/`, or a
//! page saying it is missing), `/ws`, `/api/health`, `/api/state`.
//!
//! `/api/*` take the token as `Authorization: Bearer …` (issue 33): required off loopback, and a
//! wrong one is refused (401) anywhere; on a loopback bind their `Host` must name loopback (403:
//! a DNS-rebinding page). `/api/health` answers 503 with the reason once the watchdog tripped.

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use axum::Json;
use axum::Router;
use axum::extract::{Path as UrlPath, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use serde::Serialize;

use super::hub::{Hub, lock};
use super::ws;

/// The routes.
pub fn router(hub: Arc<Hub>) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/ws", get(ws::ws_handler))
        .route("/api/health", get(health))
        .route("/api/state", get(state))
        .route("/{*path}", get(asset))
        .with_state(hub)
}

/// An HTTP error with its status.
#[derive(Debug)]
pub struct ApiError(StatusCode, String);

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.0, self.1).into_response()
    }
}

/// `/api/health`.
#[derive(Debug, Serialize)]
pub struct Health {
    /// "ok", or "fault" (answered with 503) once the watchdog tripped.
    pub status: &'static str,
    /// Why the server is unhealthy.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// `felis` version.
    pub version: &'static str,
    /// Console protocol version.
    pub protocol: u16,
}

/// Whether a `/api` request may be answered: `Err` with the status and why not.
pub fn authorize(hub: &Hub, headers: &HeaderMap) -> Result<(), ApiError> {
    let link = &hub.cfg.link;
    if link.loopback
        && let Some(h) = headers.get(header::HOST).and_then(|v| v.to_str().ok())
        && !super::link::is_loopback_host(h)
    {
        return Err(ApiError(StatusCode::FORBIDDEN, format!("Host {h:?} is not a loopback name on a loopback-bound server")));
    }
    let given = headers.get(header::AUTHORIZATION).and_then(|v| v.to_str().ok()).map(|v| super::link::bearer(v).unwrap_or(""));
    match given {
        Some(t) if link.token.matches(t) => Ok(()),
        Some(_) => Err(ApiError(StatusCode::UNAUTHORIZED, "wrong token".into())),
        None if link.loopback => Ok(()),
        None => Err(ApiError(StatusCode::UNAUTHORIZED, "this server is bound off loopback: send Authorization: Bearer TOKEN".into())),
    }
}

async fn health(State(hub): State<Arc<Hub>>, headers: HeaderMap) -> Result<Response, ApiError> {
    authorize(&hub, &headers)?;
    let fault = lock(&hub.health_fault).clone();
    let h = Health {
        status: if fault.is_some() { "fault" } else { "ok" },
        reason: fault.clone(),
        version: env!("CARGO_PKG_VERSION"),
        protocol: felis_shared::protocol::PROTOCOL_VERSION,
    };
    let code = if fault.is_some() { StatusCode::SERVICE_UNAVAILABLE } else { StatusCode::OK };
    Ok((code, Json(h)).into_response())
}

async fn state(State(hub): State<Arc<Hub>>, headers: HeaderMap) -> Result<Response, ApiError> {
    authorize(&hub, &headers)?;
    let s = lock(&hub.api_state).clone();
    match s {
        Some(s) => Ok(Json(s).into_response()),
        None => Err(ApiError(StatusCode::SERVICE_UNAVAILABLE, "the control loop has not ticked yet".into())),
    }
}

const MISSING_BUNDLE: &str = r#"<!doctype html><html><head><meta charset="utf-8"><title>Felis console</title>
<style>body{background:#111;color:#ddd;font:20px system-ui;margin:3em}code{color:#8cf}</style></head><body>
<h1>Felis console bundle missing</h1>
<p>The server runs (see <a href="/api/state" style="color:#8cf">/api/state</a>), but the console bundle (<code>felis_ui.js</code>) was not found in
<code>WEB_DIR</code>.</p><p>Build it with <code>scripts/build-web.sh</code>, or run the native console: <code>cargo run -p felis-ui --features gui --release</code>.</p>
</body></html>"#;

async fn index(State(hub): State<Arc<Hub>>, headers: HeaderMap) -> Response {
    let missing = || Html(MISSING_BUNDLE.replace("WEB_DIR", &hub.cfg.web_dir.display().to_string())).into_response();
    if !hub.cfg.web_dir.join("felis_ui.js").exists() {
        return missing();
    }
    serve_file(&hub.cfg.web_dir, "index.html", &headers).await.unwrap_or_else(|_| missing())
}

async fn asset(State(hub): State<Arc<Hub>>, UrlPath(path): UrlPath<String>, headers: HeaderMap) -> Result<Response, ApiError> {
    serve_file(&hub.cfg.web_dir, &path, &headers).await
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("css") => "text/css; charset=utf-8",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        Some("ico") => "image/x-icon",
        _ => "application/octet-stream",
    }
}

/// A path inside `root` for the URL path `rel`, or `None` when it tries to leave it.
pub fn resolve(root: &Path, rel: &str) -> Option<PathBuf> {
    let rel = Path::new(rel);
    if rel.components().all(|c| matches!(c, Component::Normal(_))) { Some(root.join(rel)) } else { None }
}

/// Serves `rel` from `root`; when only `rel.gz` exists it is served with `Content-Encoding: gzip`.
async fn serve_file(root: &Path, rel: &str, headers: &HeaderMap) -> Result<Response, ApiError> {
    let not_found = || ApiError(StatusCode::NOT_FOUND, format!("{rel}: not found"));
    let path = resolve(root, rel).ok_or_else(not_found)?;
    let ctype = HeaderValue::from_static(content_type(&path));
    if let Ok(body) = tokio::fs::read(&path).await {
        return Ok(([(header::CONTENT_TYPE, ctype), (header::CACHE_CONTROL, HeaderValue::from_static("no-cache"))], body).into_response());
    }
    let gz = PathBuf::from(format!("{}.gz", path.display()));
    let body = tokio::fs::read(&gz).await.map_err(|_| not_found())?;
    let accepts_gzip = headers.get(header::ACCEPT_ENCODING).and_then(|v| v.to_str().ok()).is_some_and(|v| v.contains("gzip"));
    if !accepts_gzip {
        return Err(ApiError(StatusCode::NOT_ACCEPTABLE, format!("{rel} is stored gzip-compressed; the client must accept gzip")));
    }
    Ok((
        [
            (header::CONTENT_TYPE, ctype),
            (header::CONTENT_ENCODING, HeaderValue::from_static("gzip")),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        ],
        body,
    )
        .into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_cannot_leave_the_bundle() {
        let root = Path::new("/srv/web");
        assert_eq!(resolve(root, "felis_ui.js"), Some(PathBuf::from("/srv/web/felis_ui.js")));
        assert_eq!(resolve(root, "a/b.wasm"), Some(PathBuf::from("/srv/web/a/b.wasm")));
        assert_eq!(resolve(root, "../etc/passwd"), None);
        assert_eq!(resolve(root, "/etc/passwd"), None);
        assert_eq!(resolve(root, "a/../../x"), None);
        assert_eq!(content_type(Path::new("x.wasm")), "application/wasm");
    }
}
