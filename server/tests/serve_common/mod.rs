//! Helpers of the `felis serve` tests: a server on port 0 and a console client over
//! tokio-tungstenite that decodes frames with the shared protocol.
#![allow(dead_code)]

pub mod channel;

use std::net::SocketAddr;
use std::time::Duration;

use felis_server::serve::{Server, ServeConfig};
use felis_shared::protocol::{self, ClientMsg, Command, Outcome, ServerMsg, Telemetry};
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
        cfg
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

/// A console connection.
pub struct Console {
    pub inner: WebSocketStream<MaybeTlsStream<TcpStream>>,
}

impl Console {
    pub async fn connect(addr: SocketAddr) -> Self {
        Self::connect_to(addr, "/ws").await
    }

    /// Connects to `path` (e.g. `/ws?ack`, the flow-controlled stream).
    pub async fn connect_to(addr: SocketAddr, path: &str) -> Self {
        let (inner, _) = tokio_tungstenite::connect_async(format!("ws://{addr}{path}")).await.expect("ws connects");
        Self { inner }
    }

    pub async fn send(&mut self, msg: &ClientMsg) {
        let frame = protocol::encode_client(msg).unwrap();
        self.inner.send(Message::Binary(frame.into())).await.expect("send");
    }

    pub async fn send_raw(&mut self, msg: Message) {
        self.inner.send(msg).await.expect("send");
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

/// GET `path`: (status, body).
pub async fn http_get(addr: SocketAddr, path: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    s.write_all(req.as_bytes()).await.unwrap();
    let mut buf = Vec::new();
    tokio::time::timeout(Duration::from_secs(10), s.read_to_end(&mut buf)).await.expect("http in time").unwrap();
    let text = String::from_utf8_lossy(&buf).into_owned();
    let status = text.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let body = text.split_once("\r\n\r\n").map(|(_, b)| b.to_string()).unwrap_or_default();
    (status, body)
}
