//! The HTTP server: the page's three embedded files, the WebSocket stream at `/ws`, 404 for
//! everything else. Requests whose `Host` is not an address or `localhost` are refused
//! (a DNS-rebinding site cannot reach the stream), and so is a WebSocket whose `Origin` is
//! not this server (other sites the user visits cannot read it).

use crate::frame::{Control, Message as ViewMessage};
use crate::hub::{run_hub, wire, FrameSink, Hub, Packet};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{RawQuery, Request, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::sync::Arc;

/// The address the view listens on unless told otherwise.
pub const DEFAULT_LISTEN: &str = "127.0.0.1:8080";
/// Controls from the pages that the source has not read yet, at most.
pub const CONTROL_CAPACITY: usize = 64;

/// The page's files, embedded in the binary: path, content type, body.
pub const FILES: [(&str, &str, &str); 3] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_str!("../static/index.html"),
    ),
    (
        "/view.js",
        "text/javascript; charset=utf-8",
        include_str!("../static/view.js"),
    ),
    (
        "/view.css",
        "text/css; charset=utf-8",
        include_str!("../static/view.css"),
    ),
];

/// Why the view cannot start.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The address cannot be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
    /// The server's threads cannot start.
    #[error("cannot start the view server: {0}")]
    Runtime(std::io::Error),
}

#[derive(Clone)]
struct App {
    hub: Arc<Hub>,
    controls: SyncSender<Control>,
}

/// How a [`ViewServer`] runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServeOptions {
    /// Nice value of the server's threads (`None`: as the caller's).
    pub nice: Option<i32>,
    /// Frames a second sent to the pages at most ([`crate::hub::send_rate`]).
    pub rate_hz: f64,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions {
            nice: None,
            rate_hz: crate::hub::SEND_RATE_HZ,
        }
    }
}

/// A running view server (on its own threads).
#[derive(Debug)]
pub struct ViewServer {
    /// The address bound (with the port chosen when 0 was asked for).
    pub addr: SocketAddr,
    /// Where the source publishes frames.
    pub sink: FrameSink,
    /// Controls from the pages (play, pause, seek, ...) for the source to act on.
    pub controls: Receiver<Control>,
    thread: std::thread::JoinHandle<()>,
}

impl ViewServer {
    /// Binds `addr` and serves on two background threads; the stream starts with `hello`.
    pub fn start(addr: SocketAddr, hello: ViewMessage) -> Result<ViewServer, ViewError> {
        Self::start_with(addr, hello, ServeOptions::default())
    }

    /// [`ViewServer::start`] with `options`: the pages' frame rate, and every thread of
    /// the server at a nice value (`sslplan_ssl::sched::lower_priority`), so that a live
    /// control loop's view does not compete with the loop. A refused nice value leaves
    /// the thread as it was.
    pub fn start_with(
        addr: SocketAddr,
        hello: ViewMessage,
        options: ServeOptions,
    ) -> Result<ViewServer, ViewError> {
        let ServeOptions { nice, rate_hz } = options;
        let lower = move || {
            if let Some(n) = nice {
                let _ = sslplan_ssl::sched::lower_priority(n);
            }
        };
        let listener =
            std::net::TcpListener::bind(addr).map_err(|source| ViewError::Bind { addr, source })?;
        let bound = listener
            .local_addr()
            .map_err(|source| ViewError::Bind { addr, source })?;
        listener.set_nonblocking(true).map_err(ViewError::Runtime)?;
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .thread_name("sslplan-view")
            .on_thread_start(lower)
            .enable_all()
            .build()
            .map_err(ViewError::Runtime)?;
        let w = wire(&hello);
        let (ctl_tx, ctl_rx) = std::sync::mpsc::sync_channel(CONTROL_CAPACITY);
        let app = App {
            hub: w.hub.clone(),
            controls: ctl_tx,
        };
        let listener = {
            let _guard = rt.enter();
            tokio::net::TcpListener::from_std(listener).map_err(ViewError::Runtime)?
        };
        let (hub, frames, field) = (w.hub, w.frames, w.field);
        let thread = std::thread::Builder::new()
            .name("sslplan-view".into())
            .spawn(move || {
                lower();
                rt.block_on(async move {
                    tokio::spawn(run_hub(hub, frames, field, rate_hz));
                    // Serving ends only with an I/O error of the listener; the view is
                    // then gone and the source keeps running without it.
                    if let Err(e) = axum::serve(listener, router(app)).await {
                        eprintln!("sslplan view: server stopped: {e}");
                    }
                });
            })
            .map_err(ViewError::Runtime)?;
        Ok(ViewServer {
            addr: bound,
            sink: w.sink,
            controls: ctl_rx,
            thread,
        })
    }

    /// Blocks until the server stops (normally never: the process is interrupted).
    pub fn wait(self) {
        let _ = self.thread.join();
    }
}

/// Whether `addr` is reachable from other machines (beyond loopback).
pub fn is_public(addr: &SocketAddr) -> bool {
    !addr.ip().is_loopback()
}

fn router(app: App) -> Router {
    let mut r = Router::new();
    for (path, mime, body) in FILES {
        r = r.route(
            path,
            get(move || async move { ([(header::CONTENT_TYPE, mime)], body) }),
        );
    }
    r.route("/ws", get(websocket))
        .fallback(|| async { (StatusCode::NOT_FOUND, "not found\n") })
        .layer(middleware::from_fn(check_host))
        .with_state(app)
}

/// The host part of a `Host` header value (`[::1]:8080` gives `::1`).
fn host_name(value: &str) -> &str {
    if let Some(rest) = value.strip_prefix('[') {
        return rest.split_once(']').map_or("", |(h, _)| h);
    }
    value.rsplit_once(':').map_or(value, |(h, _)| h)
}

/// Whether a `Host` header names this machine by address or as `localhost`.
pub fn host_allowed(value: &str) -> bool {
    let h = host_name(value);
    h.eq_ignore_ascii_case("localhost") || h.parse::<IpAddr>().is_ok()
}

/// Whether a WebSocket `Origin` is the page this server serves at `host`.
pub fn origin_allowed(origin: &str, host: &str) -> bool {
    origin
        .strip_prefix("http://")
        .is_some_and(|o| o.eq_ignore_ascii_case(host))
}

async fn check_host(req: Request, next: Next) -> Response {
    let ok = req
        .headers()
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .is_some_and(host_allowed);
    if ok {
        next.run(req).await
    } else {
        (StatusCode::FORBIDDEN, "forbidden host\n").into_response()
    }
}

async fn websocket(
    headers: HeaderMap,
    RawQuery(query): RawQuery,
    State(app): State<App>,
    ws: WebSocketUpgrade,
) -> Response {
    let text = |h| headers.get(h).and_then(|v| v.to_str().ok());
    let host = text(header::HOST).unwrap_or("");
    // Browsers always send an Origin; a client without one is no web page.
    if let Some(origin) = text(header::ORIGIN) {
        if !origin_allowed(origin, host) {
            return (StatusCode::FORBIDDEN, "foreign origin\n").into_response();
        }
    }
    let deflate = query.is_some_and(|q| q.split('&').any(|kv| kv == "deflate=1"));
    ws.on_upgrade(move |socket| client(socket, app, deflate))
}

fn packet_message(p: &Packet, deflate: bool) -> Message {
    if deflate {
        Message::Binary(p.deflated.clone().into())
    } else {
        Message::Text(p.text.clone().into())
    }
}

async fn client(mut socket: WebSocket, app: App, deflate: bool) {
    let mut stream = app.hub.stream.subscribe();
    for p in app.hub.greeting() {
        if socket.send(packet_message(&p, deflate)).await.is_err() {
            return;
        }
    }
    loop {
        tokio::select! {
            m = stream.recv() => match m {
                Ok(p) => {
                    if socket.send(packet_message(&p, deflate)).await.is_err() {
                        return;
                    }
                }
                // This page was too slow: the oldest frames are gone; go on with the rest.
                Err(tokio::sync::broadcast::error::RecvError::Lagged(_)) => continue,
                Err(tokio::sync::broadcast::error::RecvError::Closed) => return,
            },
            c = socket.recv() => match c {
                Some(Ok(Message::Text(t))) => {
                    if let Ok(c) = serde_json::from_str::<Control>(t.as_str()) {
                        control(&app, c);
                    }
                }
                Some(Ok(Message::Close(_))) | Some(Err(_)) | None => return,
                Some(Ok(_)) => {}
            },
        }
    }
}

fn control(app: &App, c: Control) {
    let s = &app.hub.settings;
    match c {
        Control::Heatmap { score } => {
            if let Ok(mut h) = s.heatmap.lock() {
                *h = score;
            }
        }
        Control::Realtime { on } => s.realtime.store(on, Ordering::Relaxed),
        c => {
            // A source that does not read controls (or is behind) loses them.
            if let Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) =
                app.controls.try_send(c)
            {
                eprintln!("sslplan view: a control from the page was dropped");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hosts_by_address_or_localhost_only() {
        for ok in [
            "127.0.0.1:8080",
            "localhost:80",
            "[::1]:8080",
            "10.0.0.2",
            "LOCALHOST",
        ] {
            assert!(host_allowed(ok), "{ok}");
        }
        for bad in ["evil.example:8080", "127.0.0.1.evil.example", "", "[::1"] {
            assert!(!host_allowed(bad), "{bad}");
        }
    }

    #[test]
    fn origin_must_be_this_server() {
        assert!(origin_allowed("http://127.0.0.1:8080", "127.0.0.1:8080"));
        assert!(!origin_allowed("http://evil.example", "127.0.0.1:8080"));
        assert!(!origin_allowed("https://127.0.0.1:8080", "127.0.0.1:8080"));
        assert!(!origin_allowed("http://127.0.0.1:8081", "127.0.0.1:8080"));
        assert!(!origin_allowed("null", "127.0.0.1:8080"));
    }
}
