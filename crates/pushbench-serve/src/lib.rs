//! # pushbench-serve
//!
//! The local web app behind `pushbench serve`: play Push-T and the letters with the mouse
//! (the pointer is the action target, 10 Hz, the real world in the server), record the
//! episodes into datasets through `pushbench-demos`' writers, watch any controller play live,
//! and browse an `eval --out` folder with every episode replayable.
//!
//! The simulation never runs in JavaScript: each browser tab gets a session, a thread that
//! owns its own [`pushbench_harness::World`] (the planar world, or a Franka's or a UR5e's)
//! and streams states over a WebSocket; the page only draws them (an arm: shows the frames
//! the world's renderer made). Every step goes through the harness's step core, so an
//! episode ends as `pushbench eval`'s does. The page (HTML, JS, CSS) is embedded in the binary.
//!
//! Module map: [`config`] (what to serve, and its checks), [`limits`] (message sizes and
//! rates), [`protocol`] (the WebSocket messages), [`scene`] (what the page draws),
//! [`view`] (an arm's frames and the pointer's map onto its table),
//! [`episode`] (settings, the world, the controller side of a live step),
//! [`session`] (one tab's world: play and watch), [`recorder`] (appendable datasets),
//! [`browse`] (run folders: tables, safe files, replays), [`http`] (routes, guards),
//! [`ws`] (the socket ↔ session bridge), [`page`] (the embedded files).

pub mod browse;
pub mod config;
pub mod episode;
pub mod http;
pub mod limits;
pub mod page;
pub mod protocol;
pub mod recorder;
pub mod scene;
pub mod session;
pub mod view;
pub mod ws;

use std::net::SocketAddr;

use axum::serve::ListenerExt;
use std::sync::Arc;

use thiserror::Error;

pub use config::ServeConfig;

/// Everything that can stop the server from starting or running.
#[derive(Debug, Error)]
pub enum ServeError {
    /// A bad option.
    #[error("{0}")]
    Config(String),
    /// The `--run` folder is not a readable `eval --out` folder.
    #[error("run folder {path}: {message}")]
    Run {
        /// The folder given.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// Binding or serving failed.
    #[error("I/O: {0}")]
    Io(#[from] std::io::Error),
}

/// A server bound to its address, not yet serving.
pub struct BoundServer {
    listener: tokio::net::TcpListener,
    app: Arc<http::AppState>,
}

impl BoundServer {
    /// Binds `cfg.host:cfg.port` (port 0 picks a free one) and loads the run folder, if any.
    pub async fn bind(cfg: ServeConfig) -> Result<BoundServer, ServeError> {
        cfg.validate()?;
        let run = match &cfg.run_dir {
            Some(dir) => Some(Arc::new(browse::RunFolder::open(dir)?)),
            None => None,
        };
        let listener = tokio::net::TcpListener::bind((cfg.host, cfg.port)).await?;
        let addr = listener.local_addr()?;
        let app = Arc::new(http::AppState::new(cfg, addr, run));
        Ok(BoundServer { listener, app })
    }

    /// The address it listens on.
    pub fn local_addr(&self) -> SocketAddr {
        self.app.addr
    }

    /// The shared state (session count, for tests and status).
    pub fn state(&self) -> Arc<http::AppState> {
        self.app.clone()
    }

    /// Serves until the task is dropped or the listener fails.
    pub async fn run(self) -> Result<(), ServeError> {
        let router = http::router(self.app.clone());
        // Small messages (a pointer's target) go out at once, not held back by Nagle's
        // algorithm behind a frame still unacknowledged.
        let listener = self.listener.tap_io(|tcp| {
            let _ = tcp.set_nodelay(true);
        });
        axum::serve(listener, router).await?;
        Ok(())
    }
}

/// Runs the server on its own tokio runtime until it fails (the binary's entry point);
/// `on_ready` gets the bound address before the first request is served.
pub fn serve_blocking(
    cfg: ServeConfig,
    on_ready: impl FnOnce(SocketAddr),
) -> Result<(), ServeError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let server = BoundServer::bind(cfg).await?;
        on_ready(server.local_addr());
        server.run().await
    })
}

/// The page's address for a bound socket (a wildcard host is shown as loopback, which is
/// where a local browser reaches it).
pub fn page_url(addr: SocketAddr) -> String {
    let ip = match addr.ip() {
        std::net::IpAddr::V4(v4) if v4.is_unspecified() => std::net::Ipv4Addr::LOCALHOST.into(),
        std::net::IpAddr::V6(v6) if v6.is_unspecified() => std::net::Ipv6Addr::LOCALHOST.into(),
        ip => ip,
    };
    format!("http://{}/", SocketAddr::new(ip, addr.port()))
}

/// Opens `url` in the user's default browser (`--open`).
pub fn open_in_browser(url: &str) -> Result<(), String> {
    webbrowser::open(url).map_err(|e| format!("could not open a browser: {e}"))
}
