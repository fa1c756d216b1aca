//! The committed console bundle (issue 7): `web/` matches the ui + shared sources it was built from
//! (`scripts/build-web.sh --check`, a hash over the sources: milliseconds, no wasm toolchain), and
//! `felis serve` serves it: the page, the JS glue, and the wasm gzip-compressed with its MIME type.

mod serve_common;

use std::process::Command;
use std::time::Duration;

use serve_common::TestServer;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn committed_bundle_matches_the_sources() {
    let out = Command::new("bash").arg("scripts/build-web.sh").arg("--check").current_dir(repo()).output().expect("bash runs");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// GET with `Accept-Encoding: gzip`: (status line + headers, body bytes).
async fn get(addr: std::net::SocketAddr, path: &str) -> (String, Vec<u8>) {
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nAccept-Encoding: gzip\r\nConnection: close\r\n\r\n");
    s.write_all(req.as_bytes()).await.unwrap();
    let mut buf = Vec::new();
    tokio::time::timeout(Duration::from_secs(20), s.read_to_end(&mut buf)).await.expect("in time").unwrap();
    let split = buf.windows(4).position(|w| w == b"\r\n\r\n").expect("headers end");
    (String::from_utf8_lossy(&buf[..split]).to_lowercase(), buf[split + 4..].to_vec())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn server_serves_the_bundle() {
    let server = TestServer::start(16).await;
    let (head, body) = get(server.addr, "/").await;
    assert!(head.starts_with("http/1.1 200"), "{head}");
    assert!(String::from_utf8_lossy(&body).contains("felis_canvas"));
    let (head, body) = get(server.addr, "/felis_ui.js").await;
    assert!(head.starts_with("http/1.1 200") && head.contains("text/javascript"), "{head}");
    assert!(String::from_utf8_lossy(&body).contains("felis_ui_bg.wasm"));
    let (head, body) = get(server.addr, "/felis_ui_bg.wasm").await;
    assert!(head.starts_with("http/1.1 200"), "{head}");
    assert!(head.contains("content-type: application/wasm") && head.contains("content-encoding: gzip"), "{head}");
    assert_eq!(&body[..2], &[0x1f, 0x8b], "gzip magic");
    assert!(body.len() > 500_000, "{} bytes", body.len());
    server.stop();
}
