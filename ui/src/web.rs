//! The browser entry point (issue 7): starts the console on the page's `felis_canvas`, talking to
//! the server that served the page (`ws://<host>/ws`) with the token of the page URL's fragment
//! (`#token=…`, as `felis serve` prints it; a fragment never reaches a server), and publishes a small status object as
//! `window.felis_status` each frame (connected, mode, frames drawn, the newest telemetry's sim time,
//! button rectangles in CSS pixels:
//! the mode requests by name, `MissionStart`, `MissionAbort`) for the end-to-end browser tests.

use wasm_bindgen::{JsCast, prelude::*};

use crate::app::FelisApp;

/// Called by the generated JS once the module is loaded.
#[wasm_bindgen(start)]
pub fn start() -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let location = window.location();
    let host = location.host()?;
    let secure = location.protocol()? == "https:";
    let url = crate::ws_url(&host, secure);
    let token = felis_shared::protocol::token_from_url(&location.href()?);
    let canvas = window
        .document()
        .ok_or("no document")?
        .get_element_by_id("felis_canvas")
        .ok_or("no #felis_canvas in the page")?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    // The 3D view's depth buffer (view3d_gpu).
    let options = eframe::WebOptions { depth_buffer: crate::view3d_gpu::DEPTH_BITS, ..Default::default() };
    wasm_bindgen_futures::spawn_local(async move {
        let started = eframe::WebRunner::new()
            .start(canvas, options, Box::new(move |cc| Ok(Box::new(FelisApp::new(cc, url, token)))))
            .await;
        if let Err(e) = started {
            web_sys::console::error_1(&e);
        }
    });
    Ok(())
}

/// Writes `window.felis_status` (a JSON string).
pub fn publish_status(app: &FelisApp) {
    let Some(window) = web_sys::window() else { return };
    let buttons: Vec<String> = app
        .rects
        .iter()
        .map(|(r, rect, enabled)| {
            format!(
                "\"{r}\":{{\"x\":{:.1},\"y\":{:.1},\"w\":{:.1},\"h\":{:.1},\"enabled\":{enabled}}}",
                rect.min.x,
                rect.min.y,
                rect.width(),
                rect.height()
            )
        })
        .collect();
    let status = format!(
        "{{\"connected\":{},\"control\":\"{}\",\"mode\":\"{}\",\"renderer\":\"{}\",\"gpu_frames\":{},\"frames\":{},\"telemetry\":{},\"telemetry_time_s\":{:.3},\"frame_ms\":{:.2},\"buttons\":{{{}}}}}",
        app.connected(),
        app.control_label(),
        app.mode_label(),
        app.renderer(),
        app.gpu_frames(),
        app.frames(),
        app.telemetry_frames(),
        app.telemetry_time_s(),
        app.frame_ms,
        buttons.join(",")
    );
    js_sys::Reflect::set(&window, &JsValue::from_str("felis_status"), &JsValue::from_str(&status)).ok();
}
