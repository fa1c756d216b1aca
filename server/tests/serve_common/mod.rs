//! Helpers of the `felis serve` tests: a server on port 0 and a console client over
//! tokio-tungstenite that decodes frames with the shared protocol.
#![allow(dead_code)]

pub mod channel;

use std::net::SocketAddr;
use std::time::Duration;

use std::sync::Arc;

use felis_server::serve::{Server, ServeConfig};
use felis_shared::protocol::{self, ClientMsg, Command, Outcome, ServerMsg, Telemetry};
use futures_util::stream::{SplitSink, SplitStream};
use futures_util::{SinkExt, StreamExt};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

/// A server and its HTTP task.
pub struct TestServer {
    pub server: Server,
    pub addr: SocketAddr,
    task: tokio::task::JoinHandle<()>,
}

impl TestServer {
    /// The default scenario, seed 1, perception at 1 Hz, `queue` frames per client.
    pub async fn start(queue: usize) -> Self {
        Self::start_with(Self::config(queue)).await
    }

    /// The configuration `start` uses.
    pub fn config(queue: usize) -> ServeConfig {
        let mut cfg = ServeConfig::new("default", 1);
        cfg.perception_hz = 1.0;
        cfg.client_queue = queue;
        cfg.policy = None;
        // The loop's watchdog at 20 ms would trip on a loaded 2-core test machine; the watchdog
        // test sets its own.
        cfg.link.stall_ms = 60_000.0;
        cfg
    }

    /// The server's token.
    pub fn token(&self) -> String {
        self.server.hub.cfg.link.token.expose().to_string()
    }

    /// A console that authenticated, holds the lease and sends heartbeats.
    pub async fn operator(&self) -> Console {
        let mut c = Console::connect(self.addr).await;
        c.take_control(&self.token()).await;
        c
    }

    /// A console that authenticated but holds no lease.
    pub async fn spectator(&self) -> Console {
        let mut c = Console::connect(self.addr).await;
        c.authenticate(&self.token()).await;
        c
    }

    /// A server with this configuration.
    pub async fn start_with(cfg: ServeConfig) -> Self {
        Self::serve(Server::start(cfg).expect("server starts")).await
    }

    /// Serves an already started server (a live one or a replay) on port 0.
    pub async fn serve(server: Server) -> Self {
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let router = server.router();
        let task = tokio::spawn(async move {
            felis_server::serve::serve_on(listener, router).await.ok();
        });
        Self { server, addr, task }
    }

    pub fn stop(self) {
        self.task.abort();
        self.server.stop();
    }
}

type Ws = WebSocketStream<MaybeTlsStream<TcpStream>>;

/// A console connection.
pub struct Console {
    sink: Arc<tokio::sync::Mutex<SplitSink<Ws, Message>>>,
    pub inner: SplitStream<Ws>,
    heartbeats: Option<tokio::task::JoinHandle<()>>,
}

impl Console {
    pub async fn connect(addr: SocketAddr) -> Self {
        Self::connect_to(addr, "/ws").await
    }

    /// Connects to `path` (e.g. `/ws?ack`, the flow-controlled stream).
    pub async fn connect_to(addr: SocketAddr, path: &str) -> Self {
        let (ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}{path}")).await.expect("ws connects");
        let (sink, inner) = ws.split();
        Self { sink: Arc::new(tokio::sync::Mutex::new(sink)), inner, heartbeats: None }
    }

    /// Sends the token and waits for the session's verdict (`true`: authenticated).
    pub async fn try_authenticate(&mut self, token: &str) -> bool {
        self.send(&ClientMsg::Auth { token: token.into(), name: "test console".into() }).await;
        match self.next_where(|m| matches!(m, ServerMsg::Session(s) if s.authenticated || s.message.contains("wrong"))).await {
            ServerMsg::Session(s) => s.authenticated,
            _ => unreachable!(),
        }
    }

    pub async fn authenticate(&mut self, token: &str) {
        assert!(self.try_authenticate(token).await, "the token is accepted");
    }

    /// Authenticates, takes the lease (nobody holds it) and starts heartbeats.
    pub async fn take_control(&mut self, token: &str) {
        self.authenticate(token).await;
        assert!(matches!(self.command(900_000, Command::TakeControl).await, Outcome::Accepted(_)), "control granted");
        self.start_heartbeats();
    }

    /// Heartbeats every `HEARTBEAT_PERIOD_S` from a task of their own until [`Console::stop_heartbeats`].
    pub fn start_heartbeats(&mut self) {
        let sink = self.sink.clone();
        self.heartbeats = Some(tokio::spawn(async move {
            let frame = protocol::encode_client(&ClientMsg::Heartbeat).unwrap();
            loop {
                if sink.lock().await.send(Message::Binary(frame.clone().into())).await.is_err() {
                    return;
                }
                tokio::time::sleep(Duration::from_secs_f64(protocol::HEARTBEAT_PERIOD_S)).await;
            }
        }));
    }

    /// The console goes silent (a hung page): no more heartbeats, the connection stays.
    pub fn stop_heartbeats(&mut self) {
        if let Some(h) = self.heartbeats.take() {
            h.abort();
        }
    }

    /// Closes the connection.
    pub async fn close(mut self) {
        self.stop_heartbeats();
        self.sink.lock().await.close().await.ok();
    }

    pub async fn send(&mut self, msg: &ClientMsg) {
        let frame = protocol::encode_client(msg).unwrap();
        self.sink.lock().await.send(Message::Binary(frame.into())).await.expect("send");
    }

    pub async fn send_raw(&mut self, msg: Message) {
        self.sink.lock().await.send(msg).await.expect("send");
    }

    /// The next server message matching `pred`, within `limit`.
    pub async fn next_where_for(&mut self, limit: Duration, pred: impl Fn(&ServerMsg) -> bool) -> ServerMsg {
        let fut = async {
            loop {
                match self.inner.next().await {
                    Some(Ok(Message::Binary(b))) => {
                        let msg = protocol::decode_server(&b).expect("server frames decode");
                        if pred(&msg) {
                            return msg;
                        }
                    }
                    Some(Ok(_)) => {}
                    other => panic!("connection ended: {other:?}"),
                }
            }
        };
        tokio::time::timeout(limit, fut).await.expect("message in time")
    }

    pub async fn next_where(&mut self, pred: impl Fn(&ServerMsg) -> bool) -> ServerMsg {
        self.next_where_for(Duration::from_secs(10), pred).await
    }

    pub async fn telemetry(&mut self) -> Telemetry {
        match self.next_where(|m| matches!(m, ServerMsg::Telemetry(_))).await {
            ServerMsg::Telemetry(t) => t,
            _ => unreachable!(),
        }
    }

    pub async fn error(&mut self) -> String {
        match self.next_where(|m| matches!(m, ServerMsg::Error { .. })).await {
            ServerMsg::Error { message } => message,
            _ => unreachable!(),
        }
    }

    /// Sends a command and waits for its reply.
    pub async fn command(&mut self, id: u32, cmd: Command) -> Outcome {
        self.send(&ClientMsg::Command { id, cmd }).await;
        match self.next_where(|m| matches!(m, ServerMsg::Reply(r) if r.id == id)).await {
            ServerMsg::Reply(r) => r.outcome,
            _ => unreachable!(),
        }
    }
}

impl Drop for Console {
    fn drop(&mut self) {
        self.stop_heartbeats();
    }
}

/// GET `path`: (status, body).
pub async fn http_get(addr: SocketAddr, path: &str) -> (u16, String) {
    http_get_with(addr, path, "").await
}

/// GET `path` with extra header lines (each ending in CRLF): (status, body).
pub async fn http_get_with(addr: SocketAddr, path: &str, headers: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\n{headers}Connection: close\r\n\r\n");
    s.write_all(req.as_bytes()).await.unwrap();
    let mut buf = Vec::new();
    tokio::time::timeout(Duration::from_secs(10), s.read_to_end(&mut buf)).await.expect("http in time").unwrap();
    let text = String::from_utf8_lossy(&buf).into_owned();
    let status = text.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let body = text.split_once("\r\n\r\n").map(|(_, b)| b.to_string()).unwrap_or_default();
    (status, body)
}
