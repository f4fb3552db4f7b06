//! The HTTP side: the pages, the JSON API and the WebSocket pushes, all assets embedded.
//!
//! Routes: `/` (range view), `/pad/{pad}` (one pad), `/assets/*` (CSS and JS), `/api/pads`
//! (JSON list), `/api/pads/{pad}` (one pad's page data), `/api/link` (the dashboard's own Zenoh
//! connection), `/ws` and `/ws/pad/{pad}` (pushes).
//! The pages carry no data: scripts fetch it and write it with `textContent`, and the
//! Content-Security-Policy forbids inline scripts, so a name that looks like markup stays text.
//!
//! [`router`] builds the routes and [`serve`] runs them on a listener: the one place a TLS
//! acceptor would be layered (issue 17).

use std::future::Future;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use axum::Router;
use axum::extract::ws::{Message, Utf8Bytes, WebSocket, WebSocketUpgrade};
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::serve::ListenerExt;
use tokio::net::TcpListener;
use tokio::sync::watch;
use tracing::debug;

use crate::hub::Hub;

/// Most WebSocket clients served at once; more get 503.
pub const MAX_CLIENTS: usize = 256;
/// A client that takes longer than this to accept one push is dropped.
pub const SEND_TIMEOUT: Duration = Duration::from_secs(10);
/// Largest message (and frame) a browser may send us (bytes). The pages send nothing; a close
/// or a ping is a few bytes. A larger one ends the connection instead of being buffered
/// (tungstenite's default would buffer 64 MiB).
pub const MAX_CLIENT_MESSAGE_BYTES: usize = 4 * 1024;
/// The read buffer of each WebSocket (bytes). tungstenite allocates it eagerly and zeroes up to
/// its size every time the socket is polled for reading: with its default of 128 KiB that
/// memset was 46 % of the dashboard's CPU in the load bench (the push loop polls the read side
/// after every push), and 6 MiB of RSS for 50 clients.
pub const READ_BUFFER_BYTES: usize = 4 * 1024;

/// The Content-Security-Policy of every response: our own scripts and styles only, no inline
/// script, connections back to this server only.
pub const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; \
     connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

const INDEX_HTML: &str = include_str!("assets/index.html");
const PAD_HTML: &str = include_str!("assets/pad.html");
const STYLE_CSS: &str = include_str!("assets/style.css");
const COMMON_JS: &str = include_str!("assets/common.js");
const RANGE_JS: &str = include_str!("assets/range.js");
const PAD_JS: &str = include_str!("assets/pad.js");
const ICON_SVG: &str = include_str!("assets/icon.svg");

#[derive(Clone, Debug)]
struct AppState {
    hub: Arc<Hub>,
    stop: watch::Receiver<bool>,
    clients: Arc<AtomicUsize>,
}

fn with_headers(content_type: &'static str, body: impl IntoResponse) -> Response {
    let mut r = body.into_response();
    let h = r.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    r
}

fn not_found(what: &str) -> Response {
    // `what` is never echoed: a path is hostile input.
    let mut r = with_headers("text/plain; charset=utf-8", format!("not found: {what}\n"));
    *r.status_mut() = StatusCode::NOT_FOUND;
    r
}

fn valid_pad(pad: &str) -> bool {
    tipoff_msgs::keys::validate_name("pad", pad).is_ok()
}

/// The routes of the dashboard over `hub`; pushes end when `stop` turns true.
pub fn router(hub: Arc<Hub>, stop: watch::Receiver<bool>) -> Router {
    let state = AppState {
        hub,
        stop,
        clients: Arc::new(AtomicUsize::new(0)),
    };
    Router::new()
        .route(
            "/",
            get(|| async { with_headers("text/html; charset=utf-8", INDEX_HTML) }),
        )
        .route("/pad/{pad}", get(pad_page))
        .route(
            "/assets/style.css",
            get(|| async { with_headers("text/css; charset=utf-8", STYLE_CSS) }),
        )
        .route(
            "/assets/common.js",
            get(|| async { with_headers("text/javascript; charset=utf-8", COMMON_JS) }),
        )
        .route(
            "/assets/range.js",
            get(|| async { with_headers("text/javascript; charset=utf-8", RANGE_JS) }),
        )
        .route(
            "/assets/pad.js",
            get(|| async { with_headers("text/javascript; charset=utf-8", PAD_JS) }),
        )
        .route(
            "/assets/icon.svg",
            get(|| async { with_headers("image/svg+xml", ICON_SVG) }),
        )
        .route("/api/pads", get(api_pads))
        .route("/api/pads/{pad}", get(api_pad))
        .route("/api/link", get(api_link))
        .route("/ws", get(ws_range))
        .route("/ws/pad/{pad}", get(ws_pad))
        .fallback(|| async { not_found("no such page") })
        .with_state(state)
}

async fn pad_page(Path(pad): Path<String>) -> Response {
    if valid_pad(&pad) {
        with_headers("text/html; charset=utf-8", PAD_HTML)
    } else {
        not_found("pad names are ASCII letters, digits and '_'")
    }
}

async fn api_pads(State(s): State<AppState>) -> Response {
    let views = s.hub.views(Instant::now());
    let body = serde_json::to_string(&views).expect("views serialize");
    with_headers("application/json", body)
}

async fn api_link(State(s): State<AppState>) -> Response {
    let body = serde_json::to_string(&s.hub.link(Instant::now())).expect("link serializes");
    with_headers("application/json", body)
}

async fn api_pad(State(s): State<AppState>, Path(pad): Path<String>) -> Response {
    if !valid_pad(&pad) {
        return not_found("pad names are ASCII letters, digits and '_'");
    }
    match s.hub.detail(&pad, Instant::now()) {
        Some(d) => with_headers(
            "application/json",
            serde_json::to_string(&d).expect("detail serializes"),
        ),
        None => not_found("no such pad heard from"),
    }
}

/// Counts a WebSocket client for as long as it lives.
struct ClientSlot(Arc<AtomicUsize>);

impl ClientSlot {
    fn take(clients: &Arc<AtomicUsize>) -> Option<Self> {
        let prev = clients.fetch_add(1, Ordering::SeqCst);
        if prev >= MAX_CLIENTS {
            clients.fetch_sub(1, Ordering::SeqCst);
            None
        } else {
            Some(Self(Arc::clone(clients)))
        }
    }
}

impl Drop for ClientSlot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

fn busy() -> Response {
    let mut r = with_headers("text/plain; charset=utf-8", "too many clients\n");
    *r.status_mut() = StatusCode::SERVICE_UNAVAILABLE;
    r
}

/// Every push socket's limits: a small read side (the browser sends nothing but close and ping).
fn configured(ws: WebSocketUpgrade) -> WebSocketUpgrade {
    ws.read_buffer_size(READ_BUFFER_BYTES)
        .max_message_size(MAX_CLIENT_MESSAGE_BYTES)
        .max_frame_size(MAX_CLIENT_MESSAGE_BYTES)
}

async fn ws_range(State(s): State<AppState>, ws: WebSocketUpgrade) -> Response {
    let Some(slot) = ClientSlot::take(&s.clients) else {
        return busy();
    };
    let rx = s.hub.subscribe_range();
    let stop = s.stop.clone();
    configured(ws).on_upgrade(move |socket| push(socket, rx, stop, slot))
}

async fn ws_pad(
    State(s): State<AppState>,
    Path(pad): Path<String>,
    ws: WebSocketUpgrade,
) -> Response {
    let Some(slot) = ClientSlot::take(&s.clients) else {
        return busy();
    };
    let Some(rx) = s.hub.subscribe_pad(&pad, Instant::now()) else {
        return not_found("pad names are ASCII letters, digits and '_'");
    };
    let stop = s.stop.clone();
    configured(ws).on_upgrade(move |socket| push(socket, rx, stop, slot))
}

/// Sends the latest value of `rx` whenever it changes: never a backlog, one message in flight
/// at most. Ends when the client closes, a send stalls past [`SEND_TIMEOUT`], or on stop.
async fn push(
    mut socket: WebSocket,
    mut rx: watch::Receiver<Utf8Bytes>,
    mut stop: watch::Receiver<bool>,
    _slot: ClientSlot,
) {
    rx.mark_changed();
    loop {
        tokio::select! {
            _ = stop.changed() => break,
            r = rx.changed() => {
                if r.is_err() {
                    break;
                }
                let msg = rx.borrow_and_update().clone();
                if msg.as_str().is_empty() {
                    continue;
                }
                match tokio::time::timeout(SEND_TIMEOUT, socket.send(Message::Text(msg))).await {
                    Ok(Ok(())) => {}
                    _ => break,
                }
            }
            m = socket.recv() => match m {
                None | Some(Err(_)) | Some(Ok(Message::Close(_))) => break,
                Some(Ok(_)) => {}
            },
        }
    }
    let _ = tokio::time::timeout(Duration::from_secs(1), socket.send(Message::Close(None))).await;
}

/// Serves `app` on `listener` until `shutdown` resolves. The one place the transport is chosen:
/// HTTPS when `tls` is given (the listener wrapped by [`crate::https::HttpsListener`]).
pub async fn serve(
    listener: TcpListener,
    app: Router,
    tls: Option<std::sync::Arc<tokio_rustls::rustls::ServerConfig>>,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    match tls {
        None => {
            // TCP_NODELAY: a push is one small frame; with Nagle's algorithm it waits for the
            // ACK of the previous one, which the browser delays by up to 40 ms (the load bench's
            // p99 was 47 ms with it, in release).
            let listener = listener.tap_io(|tcp| {
                if let Err(e) = tcp.set_nodelay(true) {
                    debug!(error = %e, "TCP_NODELAY refused");
                }
            });
            axum::serve(listener, app)
                .with_graceful_shutdown(shutdown)
                .await
        }
        Some(config) => {
            axum::serve(crate::https::HttpsListener::new(listener, config), app)
                .with_graceful_shutdown(shutdown)
                .await
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hub::Event;
    use crate::state::Limits;
    use futures_util::{SinkExt, StreamExt};
    use tipoff_msgs::WindSample;
    use tokio_tungstenite::tungstenite::Message as WsMessage;

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn push_socket_refuses_a_client_message_over_the_limit_and_keeps_a_small_one() {
        let limits = Limits {
            staleness_s: 10.0,
            lost_after_s: 1.5,
            site_limit_mps: None,
        };
        let hub = Hub::new("field", limits).expect("hub");
        let (_stop_tx, stop_rx) = watch::channel(false);
        let listener = TcpListener::bind("127.0.0.1:0").await.expect("bind");
        let addr = listener.local_addr().expect("addr");
        let app = router(Arc::clone(&hub), stop_rx);
        tokio::spawn(serve(listener, app, None, std::future::pending()));
        let url = format!("ws://{addr}/ws");
        let wait = Duration::from_secs(5);

        // A small message (a browser's ping-sized chatter) is read and ignored: pushes go on.
        let (mut ws, _) = tokio_tungstenite::connect_async(&url)
            .await
            .expect("connect");
        let first = tokio::time::timeout(wait, ws.next()).await.expect("a push");
        assert!(matches!(first, Some(Ok(WsMessage::Text(_)))), "{first:?}");
        ws.send(WsMessage::Text("hello".into()))
            .await
            .expect("send");
        hub.apply(
            "pad1",
            Event::Wind(WindSample::new(4.5, 90.0)),
            Instant::now(),
        );
        let next = tokio::time::timeout(wait, ws.next()).await.expect("a push");
        let Some(Ok(WsMessage::Text(t))) = next else {
            panic!("a push after a small message, got {next:?}");
        };
        assert!(t.as_str().contains("\"speed_mps\":4.5"), "{t}");

        // One byte over the limit ends the connection instead of being buffered.
        let big = "x".repeat(MAX_CLIENT_MESSAGE_BYTES + 1);
        ws.send(WsMessage::Text(big.into())).await.expect("send");
        let ended = tokio::time::timeout(wait, async {
            loop {
                match ws.next().await {
                    None | Some(Err(_)) | Some(Ok(WsMessage::Close(_))) => break,
                    Some(Ok(_)) => {}
                }
            }
        })
        .await;
        assert!(
            ended.is_ok(),
            "a {} byte message should end the connection within {wait:?}",
            MAX_CLIENT_MESSAGE_BYTES + 1
        );
    }
}
