//! The HTTP side: routes, the guards every request passes, and the Browse endpoints.
//!
//! Guards (all requests): on a loopback address the `Host` header must name this server
//! (`127.0.0.1`, `localhost`, `[::1]` or the bound address, with its port), which defeats
//! DNS rebinding;
//! requests a browser marks `Sec-Fetch-Site: cross-site` are refused except a plain
//! navigation to the page itself, so another site can neither read the API nor make the
//! server re-simulate; the WebSocket also checks `Origin` ([`crate::ws`]). Every response
//! carries `nosniff`, no-referrer and frame-denying headers; the page a strict
//! Content-Security-Policy (its own scripts, styles and sockets only). Only GET is routed.

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};

use axum::Router;
use axum::extract::{Path, Query, Request, State, WebSocketUpgrade};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use serde::Deserialize;
use serde_json::json;

use crate::browse::files::{Refusal, content_type, resolve};
use crate::browse::{RunFolder, replay};
use crate::config::ServeConfig;
use crate::page;
use crate::session::SessionContext;

/// Largest run-folder file served, bytes.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The page's Content-Security-Policy.
pub const PAGE_CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; \
    img-src 'self' data:; connect-src 'self'; base-uri 'none'; form-action 'none'; \
    frame-ancestors 'none'";

type ReplayKey = (Option<char>, u64);

/// What every handler shares.
pub struct AppState {
    /// The configuration.
    pub cfg: ServeConfig,
    /// The bound address.
    pub addr: SocketAddr,
    /// The run folder, when browsing.
    pub run: Option<Arc<RunFolder>>,
    /// Sessions and the recorder.
    pub sessions: Arc<SessionContext>,
    replays: Mutex<VecDeque<(ReplayKey, Arc<String>)>>,
    replay_gate: tokio::sync::Semaphore,
}

impl AppState {
    /// The state of a server bound to `addr`.
    pub fn new(cfg: ServeConfig, addr: SocketAddr, run: Option<Arc<RunFolder>>) -> AppState {
        AppState {
            sessions: Arc::new(SessionContext::new(cfg.clone())),
            cfg,
            addr,
            run,
            replays: Mutex::new(VecDeque::new()),
            replay_gate: tokio::sync::Semaphore::new(1),
        }
    }

    /// Whether a request's `Host` header names this server (always true when exposed with
    /// `--host`: the names it is reached by are not known).
    pub fn host_allowed(&self, headers: &HeaderMap) -> bool {
        if !self.cfg.is_loopback() {
            return true;
        }
        let Some(host) = headers.get(header::HOST).and_then(|h| h.to_str().ok()) else {
            return false;
        };
        let (name, port) = split_host(host);
        let port_ok = match port {
            Some(p) => p == self.addr.port().to_string(),
            None => self.addr.port() == 80,
        };
        let own = match self.addr.ip() {
            std::net::IpAddr::V4(ip) => ip.to_string(),
            std::net::IpAddr::V6(ip) => format!("[{ip}]"),
        };
        port_ok && (matches!(name, "127.0.0.1" | "localhost" | "[::1]") || name == own)
    }
}

/// `name:port` → (`name`, `Some(port)`); IPv6 names keep their brackets.
fn split_host(host: &str) -> (&str, Option<&str>) {
    if let Some(end) = host.strip_prefix('[').and_then(|_| host.find(']')) {
        let (name, rest) = host.split_at(end + 1);
        return (name, rest.strip_prefix(':'));
    }
    match host.rsplit_once(':') {
        Some((n, p)) => (n, Some(p)),
        None => (host, None),
    }
}

/// The router of a server.
pub fn router(app: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(index))
        .route(
            "/app.js",
            get(|| async { asset(page::APP_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/app.css",
            get(|| async { asset(page::APP_CSS, "text/css; charset=utf-8") }),
        )
        .route("/api/info", get(info))
        .route("/api/status", get(status))
        .route("/api/run", get(run_table))
        .route("/api/run/replay", get(run_replay))
        .route("/run/files/{*path}", get(run_file))
        .route("/ws", get(socket))
        .layer(middleware::from_fn_with_state(app.clone(), guard))
        .with_state(app)
}

fn plain(status: StatusCode, text: impl Into<String>) -> Response {
    (
        status,
        [(header::CONTENT_TYPE, "text/plain; charset=utf-8")],
        text.into(),
    )
        .into_response()
}

fn json_error(status: StatusCode, message: impl Into<String>) -> Response {
    (status, axum::Json(json!({"error": message.into()}))).into_response()
}

async fn guard(State(app): State<Arc<AppState>>, req: Request, next: Next) -> Response {
    if !app.host_allowed(req.headers()) {
        return plain(
            StatusCode::MISDIRECTED_REQUEST,
            "unexpected Host header: this server answers only to 127.0.0.1, localhost and [::1]",
        );
    }
    let site = req
        .headers()
        .get("sec-fetch-site")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("none");
    let navigation = req.uri().path() == "/"
        && req
            .headers()
            .get("sec-fetch-mode")
            .and_then(|v| v.to_str().ok())
            == Some("navigate");
    if matches!(site, "cross-site" | "same-site") && !navigation {
        return plain(StatusCode::FORBIDDEN, "cross-site requests are refused");
    }
    let mut resp = next.run(req).await;
    let h = resp.headers_mut();
    h.insert(
        "x-content-type-options",
        HeaderValue::from_static("nosniff"),
    );
    h.insert("referrer-policy", HeaderValue::from_static("no-referrer"));
    h.insert("x-frame-options", HeaderValue::from_static("DENY"));
    h.insert(
        "cross-origin-resource-policy",
        HeaderValue::from_static("same-origin"),
    );
    h.entry(header::CACHE_CONTROL)
        .or_insert(HeaderValue::from_static("no-store"));
    resp
}

async fn index() -> Response {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CONTENT_SECURITY_POLICY, PAGE_CSP),
        ],
        page::INDEX,
    )
        .into_response()
}

fn asset(body: &'static str, kind: &'static str) -> Response {
    ([(header::CONTENT_TYPE, kind)], body).into_response()
}

async fn info(State(app): State<Arc<AppState>>) -> Response {
    let cfg = &app.cfg;
    axum::Json(json!({
        "version": env!("CARGO_PKG_VERSION"),
        "controllers": cfg.controller_names(),
        "formats": ["lerobot", "lerobot-v2.1", "zarr"],
        "tasks": ["push-t", "alphabet"],
        "visibilities": ["full", "shape", "blind"],
        "worlds": [{"name": "nominal", "available": true}, {"name": "perturbed", "available": false}],
        "embodiments": pushbench_harness::Embodiment::ALL
            .map(|e| json!({"name": e.name(), "available": true})),
        "arm_max_speed": crate::session::ARM_MAX_SPEED,
        "record_root": cfg.record_root.display().to_string(),
        "run": app.run.is_some(),
        "limits": {
            "max_message_bytes": cfg.limits.max_message_bytes,
            "messages_per_s": cfg.limits.messages_per_s,
            "max_sessions": cfg.limits.max_sessions,
        },
        "control_period_ms": crate::session::CONTROL_PERIOD_MS,
        "grab_radius_px": crate::session::GRAB_RADIUS_PX,
    }))
    .into_response()
}

async fn status(State(app): State<Arc<AppState>>) -> Response {
    axum::Json(json!({"sessions": app.sessions.active()})).into_response()
}

fn the_run(app: &AppState) -> Result<&Arc<RunFolder>, Response> {
    app.run.as_ref().ok_or_else(|| {
        json_error(
            StatusCode::NOT_FOUND,
            "no run folder: start with `pushbench serve --run DIR` (an `eval --out` folder)",
        )
    })
}

async fn run_table(State(app): State<Arc<AppState>>) -> Response {
    let run = match the_run(&app) {
        Ok(r) => r,
        Err(resp) => return resp,
    };
    axum::Json(json!({
        "folder": run.root.display().to_string(),
        "summary": run.summary,
        "episodes": run.listing(),
        "figures": run.figures,
        "videos": run.videos,
        "replayable": app.cfg.controller_allowed(&run.setup.controller),
    }))
    .into_response()
}

/// `?letter=B&seed=7`.
#[derive(Debug, Deserialize)]
struct ReplayQuery {
    #[serde(default)]
    letter: Option<String>,
    seed: u64,
}

async fn run_replay(
    State(app): State<Arc<AppState>>,
    query: Result<Query<ReplayQuery>, axum::extract::rejection::QueryRejection>,
) -> Response {
    let run = match the_run(&app) {
        Ok(r) => r.clone(),
        Err(resp) => return resp,
    };
    let Ok(Query(q)) = query else {
        return json_error(StatusCode::BAD_REQUEST, "expected ?seed=N[&letter=L]");
    };
    let letter = match q.letter.as_deref() {
        None | Some("") => None,
        Some(l) if l.len() == 1 && l.as_bytes()[0].is_ascii_uppercase() => l.chars().next(),
        Some(l) => return json_error(StatusCode::BAD_REQUEST, format!("bad letter {l:?}")),
    };
    let key = (letter, q.seed);
    if run.episode(letter, q.seed).is_none() {
        return json_error(StatusCode::NOT_FOUND, "the run has no such episode");
    }
    let cached = |app: &AppState| {
        let cache = app.replays.lock().unwrap_or_else(|p| p.into_inner());
        cache
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.clone())
    };
    if let Some(body) = cached(&app) {
        return json_body(body);
    }
    // One re-simulation at a time: the machine's cores belong to the sessions first.
    let Ok(_permit) = app.replay_gate.acquire().await else {
        return json_error(StatusCode::SERVICE_UNAVAILABLE, "shutting down");
    };
    if let Some(body) = cached(&app) {
        return json_body(body);
    }
    let app2 = app.clone();
    let result = tokio::task::spawn_blocking(move || {
        replay::replay(&run, letter, q.seed, &|name| {
            app2.cfg.controller_allowed(name)
        })
        .map(|t| serde_json::to_string(&t).unwrap_or_default())
    })
    .await;
    match result {
        Ok(Ok(text)) => {
            let body = Arc::new(text);
            let mut cache = app.replays.lock().unwrap_or_else(|p| p.into_inner());
            if cache.len() >= app.cfg.limits.replay_cache {
                cache.pop_front();
            }
            cache.push_back((key, body.clone()));
            json_body(body)
        }
        Ok(Err(e)) => json_error(StatusCode::UNPROCESSABLE_ENTITY, e),
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, e.to_string()),
    }
}

fn json_body(body: Arc<String>) -> Response {
    (
        [(header::CONTENT_TYPE, "application/json")],
        body.as_ref().clone(),
    )
        .into_response()
}

async fn run_file(State(app): State<Arc<AppState>>, Path(rel): Path<String>) -> Response {
    let run = match the_run(&app) {
        Ok(r) => r,
        Err(resp) => return resp,
    };
    let path = match resolve(&run.root, &rel) {
        Ok(p) => p,
        Err(Refusal::Forbidden(m)) => return plain(StatusCode::FORBIDDEN, m),
        Err(Refusal::NotFound) => return plain(StatusCode::NOT_FOUND, "no such file"),
    };
    match tokio::fs::metadata(&path).await {
        Ok(m) if m.len() <= MAX_FILE_BYTES => {}
        Ok(_) => return plain(StatusCode::PAYLOAD_TOO_LARGE, "file too large"),
        Err(_) => return plain(StatusCode::NOT_FOUND, "no such file"),
    }
    match tokio::fs::read(&path).await {
        Ok(bytes) => ([(header::CONTENT_TYPE, content_type(&path))], bytes).into_response(),
        Err(_) => plain(StatusCode::NOT_FOUND, "no such file"),
    }
}

async fn socket(
    State(app): State<Arc<AppState>>,
    headers: HeaderMap,
    upgrade: Result<WebSocketUpgrade, axum::extract::ws::rejection::WebSocketUpgradeRejection>,
) -> Response {
    let Ok(upgrade) = upgrade else {
        return plain(StatusCode::BAD_REQUEST, "expected a WebSocket upgrade");
    };
    if !crate::ws::origin_allowed(&headers) {
        return plain(
            StatusCode::FORBIDDEN,
            "WebSocket from another origin refused",
        );
    }
    crate::ws::upgrade(app, upgrade)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_names_split_with_ports() {
        assert_eq!(split_host("127.0.0.1:8000"), ("127.0.0.1", Some("8000")));
        assert_eq!(split_host("[::1]:80"), ("[::1]", Some("80")));
        assert_eq!(split_host("localhost"), ("localhost", None));
        assert_eq!(split_host("[::1]"), ("[::1]", None));
    }
}
