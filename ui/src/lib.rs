//! Felis operator console (issue 7): the egui app that replaces the wireless controller's mode
//! confirmations with buttons (paper V "Sim-to-Real") and shows the pipeline live (paper III-C, V:
//! cloud, clusters, slope, base-pose goal, contact points, push spline, force traces).
//!
//! Without features the crate is the console's logic only — [`state`] (what the stream says),
//! [`controls`] (buttons, their reasons, keys), [`camera`], [`geometry`] and [`scene3d`] (3D math and
//! the GPU view's vertex lists) — so CI tests it
//! cheaply. `--features gui` adds the eframe app (`app`, `panels`, `view3d` with its wgpu renderer
//! `view3d_gpu`, `net`), the native
//! binary and, on wasm32, the browser entry point (`web`).

pub mod camera;
pub mod controls;
pub mod framebench;
pub mod geometry;
pub mod scene3d;
pub mod state;

#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "gui")]
pub mod net;
#[cfg(feature = "gui")]
pub mod panels;
#[cfg(feature = "gui")]
pub mod view3d;
#[cfg(feature = "gui")]
pub mod view3d_gpu;
#[cfg(all(feature = "gui", target_arch = "wasm32"))]
pub mod web;

/// The acknowledgement a console sends after applying what it received (`ClientMsg::Ack`, the
/// server's flow control): the frames applied, when more than last acknowledged or none was sent
/// yet on this connection (the first, even of 0, turns the flow control on).
pub fn ack_due(applied: u64, acked: Option<u64>) -> Option<u64> {
    acked.is_none_or(|a| applied > a).then_some(applied)
}

/// `url` asking the server for flow control (`/ws?ack`: the console acknowledges what it applied).
pub fn with_ack(url: &str) -> String {
    if url.split_once('?').is_some_and(|(_, q)| q.split('&').any(|kv| kv == "ack")) {
        url.to_string()
    } else if url.contains('?') {
        format!("{url}&ack")
    } else {
        format!("{url}?ack")
    }
}

/// The WebSocket URL and the token (its `#token=` fragment) of a console URL as a person types it:
/// `http://host:port/#token=…` (what `felis serve` prints), `ws://host:port/ws`, or `host:port`.
pub fn parse_console_url(url: &str) -> (String, Option<String>) {
    let token = felis_shared::protocol::token_from_url(url);
    let base = url.split('#').next().unwrap_or("");
    let ws = if let Some(rest) = base.strip_prefix("http://") {
        ws_url(rest.split('/').next().unwrap_or(""), false)
    } else if let Some(rest) = base.strip_prefix("https://") {
        ws_url(rest.split('/').next().unwrap_or(""), true)
    } else if base.starts_with("ws://") || base.starts_with("wss://") {
        base.to_string()
    } else {
        ws_url(base.trim_end_matches('/'), false)
    };
    (ws, token)
}

/// The WebSocket URL of a server reachable at `host` (`host:port`).
pub fn ws_url(host: &str, secure: bool) -> String {
    format!("{}://{host}/ws", if secure { "wss" } else { "ws" })
}

#[cfg(test)]
mod tests {
    #[test]
    fn ws_url_from_host() {
        assert_eq!(super::ws_url("127.0.0.1:8480", false), "ws://127.0.0.1:8480/ws");
        assert_eq!(super::ws_url("felis.example", true), "wss://felis.example/ws");
    }

    #[test]
    fn console_urls_give_the_stream_and_the_token() {
        let (ws, token) = super::parse_console_url("http://127.0.0.1:8480/#token=abc");
        assert_eq!((ws.as_str(), token.as_deref()), ("ws://127.0.0.1:8480/ws", Some("abc")));
        assert_eq!(super::parse_console_url("ws://h:1/ws").0, "ws://h:1/ws");
        assert_eq!(super::parse_console_url("h:1"), ("ws://h:1/ws".to_string(), None));
    }

    #[test]
    fn the_console_asks_for_flow_control_once() {
        assert_eq!(super::with_ack("ws://h:1/ws"), "ws://h:1/ws?ack");
        assert_eq!(super::with_ack("ws://h:1/ws?ack"), "ws://h:1/ws?ack");
        assert_eq!(super::with_ack("ws://h:1/ws?x=1"), "ws://h:1/ws?x=1&ack");
    }

    #[test]
    fn acknowledges_new_frames_once() {
        assert_eq!(super::ack_due(0, None), Some(0), "the first, on opening");
        assert_eq!(super::ack_due(0, Some(0)), None, "nothing new applied");
        assert_eq!(super::ack_due(7, Some(0)), Some(7));
        assert_eq!(super::ack_due(7, Some(7)), None, "already acknowledged");
    }
}
