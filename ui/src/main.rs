//! `felis-ui`: the operator console as a native window (issue 7).
//!
//! `felis-ui [ws://HOST:PORT/ws]` (default ws://127.0.0.1:8480/ws, the default of `felis serve`).

fn main() -> eframe::Result {
    let url = std::env::args().nth(1).unwrap_or_else(|| felis_ui::ws_url("127.0.0.1:8480", false));
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1500.0, 950.0]).with_title("Felis console"),
        ..Default::default()
    };
    eframe::run_native("Felis console", options, Box::new(move |cc| Ok(Box::new(felis_ui::app::FelisApp::new(cc, url)))))
}
