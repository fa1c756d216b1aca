//! `felis-ui`: the operator console as a native window (issue 7).
//!
//! `felis-ui [--bench-frames N] [--token T] [URL]`: URL is what `felis serve` prints
//! (`http://HOST:PORT/#token=…`, the token in the fragment), `ws://HOST:PORT/ws` or `HOST:PORT`
//! (default ws://127.0.0.1:8480/ws, the default of `felis serve`); the token comes from `--token`,
//! else `FELIS_TOKEN`, else the URL's fragment; without one the console only watches. `--bench-frames N` redraws without pause (no vsync), prints the frame times of N
//! frames as one JSON line and quits (`felis_ui::framebench`; `scripts/bench-ui.sh`).

fn main() -> eframe::Result {
    let mut url = felis_ui::ws_url("127.0.0.1:8480", false);
    let mut token = None;
    let mut bench = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--bench-frames" {
            match args.next().and_then(|n| n.parse::<usize>().ok()) {
                Some(n) if n > 0 => bench = Some(n),
                _ => {
                    eprintln!("felis-ui: --bench-frames needs a positive number of frames");
                    std::process::exit(2);
                }
            }
        } else if a == "--token" {
            token = args.next();
        } else {
            let (ws, t) = felis_ui::parse_console_url(&a);
            url = ws;
            token = token.or(t);
        }
    }
    let token = token.or_else(|| std::env::var("FELIS_TOKEN").ok().filter(|t| !t.is_empty()));
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1500.0, 950.0]).with_title("Felis console"),
        // The 3D view's depth buffer (view3d_gpu).
        depth_buffer: felis_ui::view3d_gpu::DEPTH_BITS,
        wgpu_options: eframe::egui_wgpu::WgpuConfiguration {
            surface: eframe::egui_wgpu::SurfaceConfig {
                present_mode: if bench.is_some() { eframe::wgpu::PresentMode::AutoNoVsync } else { eframe::wgpu::PresentMode::AutoVsync },
                desired_maximum_frame_latency: None,
            },
            ..Default::default()
        },
        ..Default::default()
    };
    eframe::run_native(
        "Felis console",
        options,
        Box::new(move |cc| {
            let mut app = felis_ui::app::FelisApp::new(cc, url, token);
            app.bench = bench.map(felis_ui::framebench::FrameBench::new);
            Ok(Box::new(app))
        }),
    )
}
