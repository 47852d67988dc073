//! Shared by the integration tests: a server on a free loopback port (its own runtime
//! thread), raw HTTP requests (so paths reach the server exactly as written) and WebSocket
//! clients.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::time::Duration;

use futures_util::{SinkExt, StreamExt};
use pushbench_serve::{BoundServer, ServeConfig};
use serde_json::Value;
use tokio_tungstenite::tungstenite::Message;

/// A runtime for a test's client side.
pub fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap()
}

/// A streamed `[ax, ay, bx, by, θ]` state.
pub fn obs_of(v: &Value) -> [f64; 5] {
    let a: Vec<f64> = serde_json::from_value(v.clone()).unwrap();
    a.try_into().unwrap()
}

/// A running test server.
pub struct TestServer {
    pub addr: SocketAddr,
    pub state: std::sync::Arc<pushbench_serve::http::AppState>,
    pub dir: PathBuf,
    _runtime: tokio::runtime::Runtime,
}

impl Drop for TestServer {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pbserve-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Starts a server on 127.0.0.1:0 with `edit` applied to the default configuration (the
/// record root is inside the scratch folder).
pub fn start(name: &str, edit: impl FnOnce(&mut ServeConfig, &Path)) -> TestServer {
    let dir = scratch(name);
    let mut cfg = ServeConfig {
        port: 0,
        record_root: dir.join("recordings"),
        ..ServeConfig::default()
    };
    edit(&mut cfg, &dir);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let server = runtime.block_on(BoundServer::bind(cfg)).unwrap();
    let addr = server.local_addr();
    let state = server.state();
    runtime.spawn(server.run());
    TestServer {
        addr,
        state,
        dir,
        _runtime: runtime,
    }
}

/// A response: status code, headers (lower-case names), body.
#[derive(Debug)]
pub struct Resp {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Resp {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.text()))
    }
}

/// Sends `GET target` with the given extra header lines, exactly as written.
pub fn get_with(addr: SocketAddr, target: &str, host: Option<&str>, extra: &[&str]) -> Resp {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    let host_line = match host {
        Some(h) => format!("Host: {h}\r\n"),
        None => String::new(),
    };
    let mut req = format!("GET {target} HTTP/1.1\r\n{host_line}Connection: close\r\n");
    for h in extra {
        req.push_str(h);
        req.push_str("\r\n");
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).unwrap();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).unwrap();
    parse_response(&raw)
}

/// `GET target` with this server's own Host header.
pub fn get(addr: SocketAddr, target: &str) -> Resp {
    get_with(addr, target, Some(&addr.to_string()), &[])
}

fn parse_response(raw: &[u8]) -> Resp {
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a response head");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.lines();
    let status: u16 = lines
        .next()
        .unwrap()
        .split(' ')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut body = raw[split + 4..].to_vec();
    let chunked = headers
        .iter()
        .any(|(k, v)| k == "transfer-encoding" && v.contains("chunked"));
    if chunked {
        body = dechunk(&body);
    }
    Resp {
        status,
        headers,
        body,
    }
}

fn dechunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let Some(end) = b.windows(2).position(|w| w == b"\r\n") else {
            return out;
        };
        let size =
            usize::from_str_radix(std::str::from_utf8(&b[..end]).unwrap().trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&b[end + 2..end + 2 + size]);
        b = &b[end + 2 + size + 2..];
    }
}

pub type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// Opens the session socket (no Origin header, as a non-browser client).
pub async fn ws_connect(addr: SocketAddr) -> Ws {
    let (ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/ws"))
        .await
        .unwrap();
    ws
}

/// Sends a JSON message.
pub async fn ws_send(ws: &mut Ws, v: &Value) {
    ws.send(Message::Text(v.to_string().into())).await.unwrap();
}

/// The next JSON message (panics after 120 s, or if the socket closes).
pub async fn ws_next(ws: &mut Ws) -> Value {
    loop {
        let m = tokio::time::timeout(Duration::from_secs(120), ws.next())
            .await
            .expect("a message within 120 s")
            .expect("the socket is open")
            .expect("a frame");
        if let Message::Text(t) = m {
            return serde_json::from_str(t.as_str()).unwrap();
        }
    }
}

/// Reads messages until one of type `kind` arrives; returns it and the ones before it.
pub async fn ws_until(ws: &mut Ws, kind: &str) -> (Value, Vec<Value>) {
    let mut before = Vec::new();
    loop {
        let m = ws_next(ws).await;
        if m["type"] == kind {
            return (m, before);
        }
        before.push(m);
    }
}
