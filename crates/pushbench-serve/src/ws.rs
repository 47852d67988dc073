//! The WebSocket between a page and its session.
//!
//! Each accepted socket gets a [`crate::session`] thread (refused with an error frame past
//! `max_sessions`). Text messages are checked here — size (over `max_message_bytes`: an error
//! frame; over [`HARD_MESSAGE_BYTES`] the transport closes the socket without buffering
//! it), rate (a token bucket per socket), JSON shape — and anything refused gets an error
//! frame while the session goes on. A pointer message in Play is acknowledged here, as soon as
//! the session has it queued ([`crate::session::SessionHandle::takes_pointer`]). Closing
//! the socket drops the session's inbox, which ends its thread and frees its world.

use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::extract::WebSocketUpgrade;
use axum::extract::ws::{Message, WebSocket};
use axum::http::{HeaderMap, header};
use axum::response::Response;
use futures_util::{SinkExt, StreamExt};
use tokio::sync::mpsc;

use crate::http::AppState;
use crate::limits::TokenBucket;
use crate::protocol::{ClientMsg, ServerMsg, parse_client};
use crate::session;

/// Messages larger than this are never buffered: the socket is closed, bytes.
pub const HARD_MESSAGE_BYTES: usize = 1 << 20;
/// Messages queued toward the page before frames are dropped.
pub const OUTBOX: usize = 256;
/// Shortest interval between two rate-limit error frames.
const RATE_ERROR_EVERY: Duration = Duration::from_secs(1);

/// Whether a WebSocket request comes from this server's own page: a browser always sends
/// `Origin`, and it must be `http://` + the (already checked) `Host`. Clients that are not
/// browsers send none and are let through (they are not a cross-site threat).
pub fn origin_allowed(headers: &HeaderMap) -> bool {
    let Some(origin) = headers.get(header::ORIGIN) else {
        return true;
    };
    let host = headers.get(header::HOST).and_then(|h| h.to_str().ok());
    match (origin.to_str().ok(), host) {
        (Some(o), Some(h)) => o == format!("http://{h}"),
        _ => false,
    }
}

/// Accepts the upgrade and runs the socket.
pub fn upgrade(app: Arc<AppState>, upgrade: WebSocketUpgrade) -> Response {
    upgrade
        .max_message_size(HARD_MESSAGE_BYTES)
        .max_frame_size(HARD_MESSAGE_BYTES)
        .on_upgrade(move |socket| run(app, socket))
}

async fn run(app: Arc<AppState>, socket: WebSocket) {
    let (mut sink, mut stream) = socket.split();
    let Some(slot) = app.sessions.try_acquire() else {
        let msg = ServerMsg::error(format!(
            "the server is full ({} sessions); close a tab and reload",
            app.cfg.limits.max_sessions
        ));
        let _ = sink.send(Message::Text(msg.to_text().into())).await;
        let _ = sink.close().await;
        return;
    };
    let (out_tx, mut out_rx) = mpsc::channel::<ServerMsg>(OUTBOX);
    let session = match session::spawn(slot, out_tx.clone()) {
        Ok(s) => s,
        Err(e) => {
            let msg = ServerMsg::error(format!("cannot start a session: {e}"));
            let _ = sink.send(Message::Text(msg.to_text().into())).await;
            return;
        }
    };
    let writer = tokio::spawn(async move {
        while let Some(msg) = out_rx.recv().await {
            if sink
                .send(Message::Text(msg.to_text().into()))
                .await
                .is_err()
            {
                break;
            }
        }
        let _ = sink.close().await;
    });
    let limits = app.cfg.limits;
    let mut bucket = TokenBucket::new(limits.messages_per_s, limits.burst, Instant::now());
    let mut last_rate_error: Option<Instant> = None;
    let refuse = |m: String| {
        let _ = out_tx.try_send(ServerMsg::error(m));
    };
    while let Some(msg) = stream.next().await {
        let text = match msg {
            Ok(Message::Text(t)) => t,
            Ok(Message::Binary(_)) => {
                refuse("binary messages are not accepted (send JSON text)".into());
                continue;
            }
            Ok(Message::Ping(_) | Message::Pong(_)) => continue,
            Ok(Message::Close(_)) | Err(_) => break,
        };
        let now = Instant::now();
        if !bucket.allow(now) {
            if last_rate_error.is_none_or(|t| now.duration_since(t) >= RATE_ERROR_EVERY) {
                last_rate_error = Some(now);
                refuse(format!(
                    "too many messages (more than {} per second): some were dropped",
                    limits.messages_per_s
                ));
            }
            continue;
        }
        if text.len() > limits.max_message_bytes {
            refuse(format!(
                "message of {} bytes refused (at most {})",
                text.len(),
                limits.max_message_bytes
            ));
            continue;
        }
        match parse_client(text.as_str()) {
            Ok(m) => {
                // A pointer in Play is acknowledged once queued: the session takes it before
                // its next step, whatever it is busy with now.
                let ack = match m {
                    ClientMsg::Pointer { x, y, seq } if session.takes_pointer() => {
                        Some(ServerMsg::Target {
                            seq,
                            action: session::pointer_target(x, y),
                        })
                    }
                    _ => None,
                };
                if !session.send(m) {
                    refuse("the session is busy: message dropped".into());
                } else if let Some(ack) = ack {
                    let _ = out_tx.try_send(ack);
                }
            }
            Err(e) => refuse(e),
        }
    }
    // Dropping the handle ends the session thread, which drops its sender; the writer then
    // drains and closes.
    drop(session);
    drop(out_tx);
    let _ = writer.await;
}
