//! `felis serve`: runs the simulator, the 200 Hz control loop and whatever of the pipeline exists in
//! real time, and streams it to the operator console over a WebSocket (paper V "Sim-to-Real": the
//! console's buttons replace the wireless controller's mode confirmations; paper III-C, V: the
//! console draws the perception and affordance results live). Issue 7.
//!
//! Threads, none of which ever waits on a client:
//! - `sim_loop`: the world, the controller and the LiDAR on a wall clock (5 ms ticks); it drains
//!   console commands each tick, publishes telemetry at 50 Hz and hands each 10 Hz cloud on; on
//!   Start mission it ticks the mission orchestrator instead (`live_mission`), whose perception,
//!   plan and phase go to the console;
//! - `scene`: labels each cloud from the latest perception run (10 Hz) and, at `--perception-hz`,
//!   runs perception + the affordance on a low-priority thread; scene primitives go out on change;
//! - tokio (`http`, `ws`): the HTTP routes and one task pair per WebSocket client, fed by [`hub`]'s
//!   bounded per-client queues: a slow client drops frames (counted), a vanished one is removed;
//! - `watchdog`: marks the server unhealthy (`/api/health` 503) when the control loop stops
//!   ticking or its thread dies.
//!
//! The operator link (issue 33, [`link`], docs/operator-link.md): `/ws` checks the Origin, robot
//! commands need the token and the operator lease, Kill has its own lane, the deadman stops an
//! active robot whose operator's heartbeats stop, the loop's watchdog damps it on a stall, and
//! SIGTERM / SIGINT damp it before the server exits.

pub mod http;
pub mod hub;
pub mod link;
pub mod live_mission;
pub mod model;
pub mod replay;
pub mod scene;
pub mod session_record;
pub mod sim_loop;
pub mod ws;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::thread::JoinHandle;

use anyhow::{Context, Result};

pub use hub::Hub;
use hub::lock;

/// Arguments of `felis serve`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Address to listen on.
    #[arg(long, default_value = "127.0.0.1:8480")]
    pub bind: SocketAddr,
    /// Scenario name (assets/scenarios/NAME.toml) or path to a .toml file.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Seed of every random draw of the world.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Perception + affordance runs per second on the live cloud (0: off).
    #[arg(long, default_value_t = 1.0)]
    pub perception_hz: f64,
    /// Locomotion policy (ONNX, 49-D layout); default assets/policies/locomotion.onnx when present.
    #[arg(long)]
    pub policy: Option<PathBuf>,
    /// Folder of the console bundle.
    #[arg(long)]
    pub web_dir: Option<PathBuf>,
    /// Record the session as MCAP into this folder (one file per world, rows in DIR/trials.csv).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Live missions' defaults: `felis` (ours) or `paper` (`mission::preset`).
    #[arg(long, value_enum, default_value = "felis")]
    pub preset: crate::mission::Preset,
    /// Live missions' settings as TOML over the preset (`mission::MissionConfig`).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// The base state the controller's policy and live missions read.
    #[command(flatten)]
    pub state: crate::cli::StateArgs,
    /// The robot: the embedded simulator or a Go2 over DDS.
    #[command(flatten)]
    pub robot: crate::cli::RobotArgs,
    /// The link's options (token, origins, watchdog).
    #[command(flatten)]
    pub link: LinkArgs,
}

/// The operator link's options of `felis serve` and `felis replay --bind`.
#[derive(Debug, Clone, clap::Args)]
pub struct LinkArgs {
    /// Read the token from this file instead of drawing a fresh one (at least 16 printable
    /// characters; `felis ctl --token-file` reads the same file).
    #[arg(long, value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// Another origin whose pages may open /ws (scheme://host[:port]); repeatable. The server's
    /// own origin always may.
    #[arg(long, value_name = "URL")]
    pub allow_origin: Vec<String>,
    /// Watchdog: a control tick this much later than its deadline damps the robot and fails
    /// /api/health, ms.
    #[arg(long, default_value_t = link::STALL_MS)]
    pub stall_ms: f64,
    /// Deadman: the lease holder's heartbeats silent this long while the robot walks,
    /// pedipulates or a mission runs stop it, s. Raise it only for a console on a slow host
    /// (software-rendered browsers in the end-to-end tests heartbeat as they draw, 1-3 times a second).
    #[arg(long, default_value_t = felis_shared::protocol::DEADMAN_S)]
    pub deadman_s: f64,
}

impl LinkArgs {
    /// The link settings for a server bound to `bind`.
    pub fn resolve(&self, bind: SocketAddr) -> Result<link::LinkConfig> {
        let mut cfg = link::LinkConfig::new();
        if let Some(f) = &self.token_file {
            cfg.token = link::Token::from_file(f)?;
        }
        cfg.allowed_origins = self.allow_origin.iter().map(|o| link::normalise_origin(o)).collect::<Result<_, _>>()?;
        cfg.loopback = bind.ip().is_loopback();
        anyhow::ensure!(self.stall_ms.is_finite() && self.stall_ms > 0.0, "--stall-ms must be positive");
        cfg.stall_ms = self.stall_ms;
        anyhow::ensure!(self.deadman_s.is_finite() && self.deadman_s > 0.0, "--deadman-s must be positive");
        cfg.deadman_s = self.deadman_s;
        Ok(cfg)
    }
}

/// Everything a server needs, resolved.
#[derive(Debug, Clone)]
pub struct ServeConfig {
    /// Scenario name or path.
    pub scenario: String,
    /// World seed.
    pub seed: u64,
    /// Perception runs per second (0: off).
    pub perception_hz: f64,
    /// Locomotion policy file, if any.
    pub policy: Option<PathBuf>,
    /// Locomotion policy of live missions, when the operator chose one (`--policy`); `None`: the
    /// mission's own (`MissionConfig::locomotion_onnx`, the partner the navigation policy was
    /// trained over).
    pub mission_locomotion: Option<PathBuf>,
    /// Console bundle folder.
    pub web_dir: PathBuf,
    /// Frames queued per client before frames are dropped for it.
    pub client_queue: usize,
    /// Record the session into this folder (`--record`).
    pub record: Option<PathBuf>,
    /// Live missions' settings before the server's own (confirmations from the console, longer
    /// waits): the preset's, or a `--config` file's over it.
    pub mission: crate::mission::MissionConfig,
    /// The base state the loop's policy and live missions read (`--state`).
    pub state: crate::estimation::StateSource,
    /// The estimator's settings for `--state estimate`.
    pub estimator: crate::estimation::EstimatorConfig,
    /// Token, origins, lease, deadman, watchdog and limits.
    pub link: link::LinkConfig,
    /// A Go2 over DDS instead of the simulator (`--robot dds`).
    pub robot: Option<crate::dds::BridgeConfig>,
}

impl ServeConfig {
    /// Defaults for `scenario` and `seed` (bundle in `web/`, the shipped policy when present).
    pub fn new(scenario: &str, seed: u64) -> Self {
        let default_policy = crate::sim::scenario::assets_dir().join("policies/locomotion.onnx");
        Self {
            scenario: scenario.to_string(),
            seed,
            perception_hz: 1.0,
            policy: default_policy.exists().then_some(default_policy),
            mission_locomotion: None,
            web_dir: default_web_dir(),
            client_queue: 16,
            record: None,
            mission: crate::mission::MissionConfig::default(),
            state: crate::estimation::StateSource::Truth,
            estimator: crate::estimation::EstimatorConfig::default(),
            link: link::LinkConfig::new(),
            robot: None,
        }
    }
}

/// The control loop not ticking this long marks the server unhealthy, s (the loop's own
/// watchdog damps the robot when it wakes; a dead or hung loop cannot).
pub const WATCHDOG_SILENCE_S: f64 = 1.0;

/// The watchdog thread: every 50 ms, whether the control loop ticked since.
fn spawn_watchdog(hub: Arc<Hub>) -> Result<JoinHandle<()>> {
    Ok(std::thread::Builder::new().name("felis-watchdog".into()).spawn(move || {
        let mut last = (lock(&hub.loop_stats).ticks, std::time::Instant::now());
        while !hub.stopping() {
            std::thread::sleep(std::time::Duration::from_millis(50));
            let ticks = lock(&hub.loop_stats).ticks;
            if ticks != last.0 {
                last = (ticks, std::time::Instant::now());
            } else if ticks > 0 && last.1.elapsed().as_secs_f64() > WATCHDOG_SILENCE_S {
                hub.fault(format!("the control loop has not ticked for {:.1} s (tick {ticks})", last.1.elapsed().as_secs_f64()));
            }
        }
    })?)
}

/// The repository's `web/` folder.
pub fn default_web_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web")
}

/// A running server: its shared state and its threads. Dropping it stops the threads.
pub struct Server {
    /// Shared with every handler.
    pub hub: Arc<Hub>,
    threads: Vec<JoinHandle<()>>,
}

impl Server {
    /// Builds the world and starts the simulation and scene threads.
    pub fn start(cfg: ServeConfig) -> Result<Self> {
        let scenario = crate::sim::Scenario::load(&cfg.scenario).with_context(|| format!("scenario {}", cfg.scenario))?;
        let hub = Arc::new(Hub::new(cfg.clone()));
        let (cloud_tx, cloud_rx) = std::sync::mpsc::sync_channel(1);
        let sim = sim_loop::SimLoop::new(&cfg, scenario, hub.clone(), cloud_tx).context("building the simulation")?;
        let mut threads = Vec::new();
        let sim_hub = hub.clone();
        threads.push(std::thread::Builder::new().name("felis-sim".into()).spawn(move || {
            if let Err(panic) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| sim.run())) {
                let why = panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned()).unwrap_or_default();
                sim_hub.fault(format!("the control loop thread died: {why}"));
            }
        })?);
        threads.extend(scene::spawn(hub.clone(), cloud_rx, cfg.perception_hz)?);
        threads.push(spawn_watchdog(hub.clone())?);
        Ok(Self { hub, threads })
    }

    /// A server that replays a recording instead of running the simulator (`felis replay --bind`).
    pub fn replay(src: replay::ReplaySource, opts: replay::ReplayOptions, web_dir: Option<PathBuf>, client_queue: usize) -> Result<Self> {
        Self::replay_with(src, opts, web_dir, client_queue, link::LinkConfig::new())
    }

    /// [`Server::replay`] with these link settings (`felis replay --bind` off loopback).
    pub fn replay_with(src: replay::ReplaySource, opts: replay::ReplayOptions, web_dir: Option<PathBuf>, client_queue: usize, link: link::LinkConfig) -> Result<Self> {
        let mut cfg = ServeConfig::new(&src.scenario, src.seed);
        cfg.link = link;
        cfg.perception_hz = 0.0;
        cfg.policy = None;
        cfg.client_queue = client_queue;
        if let Some(d) = web_dir {
            cfg.web_dir = d;
        }
        let hub = Arc::new(Hub::new(cfg));
        let thread = replay::spawn(hub.clone(), src, opts)?;
        Ok(Self { hub, threads: vec![thread] })
    }

    /// The HTTP + WebSocket routes.
    pub fn router(&self) -> axum::Router {
        http::router(self.hub.clone())
    }

    /// Stops the threads and waits for them.
    pub fn stop(mut self) {
        self.stop_threads();
    }

    fn stop_threads(&mut self) {
        self.hub.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            if t.join().is_err() {
                tracing::error!("a server thread panicked");
            }
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop_threads();
    }
}

/// Kernel send buffer per client socket, bytes. Fixed (no autotuning to megabytes) so a slow
/// client's backlog sits in its bounded hub queue, where frames are dropped and counted, instead
/// of in the kernel, where it would only add seconds of latency.
pub const SEND_BUFFER_BYTES: usize = 256 * 1024;

/// Per-connection socket settings: no Nagle delay, a bounded send buffer.
pub fn tune_socket(tcp: &mut tokio::net::TcpStream) {
    if let Err(e) = tcp.set_nodelay(true) {
        tracing::debug!(error = %e, "TCP_NODELAY not set");
    }
    if let Err(e) = socket2::SockRef::from(&*tcp).set_send_buffer_size(SEND_BUFFER_BYTES) {
        tracing::debug!(error = %e, "SO_SNDBUF not set");
    }
}

/// Serves `router` on `listener` with [`tune_socket`] applied to every connection (each
/// request knows its peer's address).
pub async fn serve_on(listener: tokio::net::TcpListener, router: axum::Router) -> std::io::Result<()> {
    use axum::serve::ListenerExt;
    axum::serve(listener.tap_io(tune_socket), router.into_make_service_with_connect_info::<SocketAddr>()).await
}

/// `felis serve`.
pub fn run(args: Args) -> Result<()> {
    let mut cfg = ServeConfig::new(&args.scenario, args.seed);
    cfg.perception_hz = args.perception_hz;
    if args.policy.is_some() {
        cfg.mission_locomotion.clone_from(&args.policy);
        cfg.policy = args.policy;
    }
    if let Some(dir) = args.web_dir {
        cfg.web_dir = dir;
    }
    cfg.record = args.record;
    cfg.mission = crate::mission::MissionConfig::resolve(args.config.as_deref(), Some(args.preset))?;
    cfg.state = args.state.state;
    cfg.estimator = args.state.estimator()?;
    cfg.link = args.link.resolve(args.bind)?;
    if args.robot.robot == crate::cli::RobotKind::Dds {
        if args.state.state != crate::estimation::StateSource::Estimate {
            anyhow::bail!("--robot dds has no simulator truth to read: run it with --state estimate");
        }
        cfg.robot = Some(args.robot.bridge());
    }
    let server = Server::start(cfg)?;
    let robot = match args.robot.robot {
        crate::cli::RobotKind::Sim => "the simulator".to_string(),
        crate::cli::RobotKind::Dds => format!("a Go2 on DDS domain {} over {}{}", args.robot.domain, args.robot.iface, if args.robot.listen_only { " (listen only)" } else { "" }),
    };
    let banner = format!("{robot}, scenario {}, seed {}, {} mission preset, {:?} state", args.scenario, args.seed, args.preset.name(), args.state.state);
    serve_until_ctrl_c(server, args.bind, &banner)
}

/// The console URL with the token in its fragment (never sent to a server, kept out of logs).
pub fn console_url(addr: SocketAddr, token: &link::Token) -> String {
    format!("http://{addr}/#token={}", token.expose())
}

/// SIGINT (Ctrl-C) or SIGTERM.
async fn shutdown_signal() -> &'static str {
    #[cfg(unix)]
    {
        let mut term = match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(t) => t,
            Err(e) => {
                tracing::warn!(error = %e, "SIGTERM handler not installed");
                return match tokio::signal::ctrl_c().await {
                    Ok(()) => "SIGINT",
                    Err(_) => std::future::pending().await,
                };
            }
        };
        tokio::select! {
            r = tokio::signal::ctrl_c() => match r { Ok(()) => "SIGINT", Err(_) => std::future::pending().await },
            _ = term.recv() => "SIGTERM",
        }
    }
    #[cfg(not(unix))]
    {
        match tokio::signal::ctrl_c().await {
            Ok(()) => "SIGINT",
            Err(_) => std::future::pending().await,
        }
    }
}

/// Serves `server` on `bind` until SIGINT (Ctrl-C) or SIGTERM; then the control loop damps the
/// robot, the recording is closed, the threads stop.
pub fn serve_until_ctrl_c(server: Server, bind: SocketAddr, banner: &str) -> Result<()> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .thread_name("felis-http")
        .build()
        .context("starting the async runtime")?;
    let router = server.router();
    let hub = server.hub.clone();
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(bind).await.with_context(|| format!("binding {bind}"))?;
        let addr = listener.local_addr()?;
        eprintln!("felis: console at {}  ({banner}; Ctrl-C stops)", console_url(addr, &hub.cfg.link.token));
        if !hub.cfg.link.loopback {
            eprintln!("felis: bound off loopback ({addr}): every route and the stream need the token; open the URL with this machine's address");
        }
        use axum::serve::ListenerExt;
        axum::serve(listener.tap_io(tune_socket), router.into_make_service_with_connect_info::<SocketAddr>())
            .with_graceful_shutdown(async move {
                let sig = shutdown_signal().await;
                tracing::warn!(signal = sig, "stopping: the robot goes to Damping, the recording is closed");
                eprintln!("felis: {sig}: damping the robot, closing the recording");
                // The consoles' send loops close on it, so the graceful shutdown does not wait on them.
                hub.stop.store(true, Ordering::SeqCst);
            })
            .await
            .context("serving")
    })?;
    server.stop();
    Ok(())
}
