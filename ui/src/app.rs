//! `FelisApp`: the console's egui app (issue 7). Runtime parts (connection, console state, camera)
//! are kept apart from the few UI settings; panels return [`UiCommand`]s that `ui` applies at the
//! end of the frame. Keyboard shortcuts follow go2_rl_ws' keyboard node (see `controls`); Kill (b or
//! the button) asks for confirmation (Enter confirms, Escape cancels); the arrow keys and the
//! velocity pad drive [`Teleop`] (Walking only). A replay server adds the replay bar.
//!
//! The operator link (issue 33): the control block says who holds control; a spectator's
//! buttons are disabled with that reason (Kill stays, for any authenticated console); Take
//! control asks for confirmation here and the holder is asked on its console (Allow / Refuse,
//! granted unless refused within `TAKEOVER_WAIT_S`); a deadman trip shows a "link lost" banner.

use eframe::egui::{self, Color32, Key, RichText, Vec2};
use felis_shared::modes::Request;
use felis_shared::protocol::{ClientMsg, Command, TAKEOVER_WAIT_S, velocity_refusal};

use crate::controls::{self, Control, Teleop, VelocityKeys};
use crate::framebench::FrameBench;
use crate::net::{Connection, Link};
use crate::panels::{self, ButtonRects, UiCommand};
use crate::state::ConsoleState;
use crate::view3d::View3d;

/// The console.
pub struct FelisApp {
    state: ConsoleState,
    conn: Connection,
    view: View3d,
    /// Seed typed for "Reset world".
    seed: u64,
    confirm_kill: bool,
    /// The operator asked to take control: the confirmation is open.
    confirm_take: bool,
    last_ping_s: f64,
    teleop: Teleop,
    /// Replay slider value while dragged.
    seek_drag: Option<f64>,
    /// Mode buttons of the last frame (for the browser test hook).
    pub rects: ButtonRects,
    /// CPU time of the last `ui` call, ms (building the frame, not rendering it).
    pub frame_ms: f64,
    /// Set by `--bench-frames N`: redraw without pause, measure, print, quit.
    pub bench: Option<FrameBench>,
}

/// A monotonic clock, ms.
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        js_sys::Date::now()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
        START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1e3
    }
}

/// Readable-at-a-distance dark theme, whatever the system's: egui keeps one style per theme and
/// follows the system's by default, so the theme is pinned first (in a browser with a light system
/// theme, `set_visuals` alone darkened the dark style while egui drew with the light one).
pub fn apply_theme(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Dark);
    ctx.set_visuals(egui::Visuals::dark());
    ctx.all_styles_mut(|s| {
        use egui::{FontFamily, FontId, TextStyle};
        s.text_styles.insert(TextStyle::Body, FontId::new(17.0, FontFamily::Proportional));
        s.text_styles.insert(TextStyle::Button, FontId::new(18.0, FontFamily::Proportional));
        s.text_styles.insert(TextStyle::Heading, FontId::new(26.0, FontFamily::Proportional));
        s.text_styles.insert(TextStyle::Small, FontId::new(13.0, FontFamily::Proportional));
        s.spacing.item_spacing = Vec2::new(8.0, 6.0);
        s.spacing.button_padding = Vec2::new(10.0, 6.0);
    });
}

impl FelisApp {
    /// A console talking to `url` (ws://host:port/ws) with the server's `token` (none: it watches).
    pub fn new(cc: &eframe::CreationContext<'_>, url: String, token: Option<String>) -> Self {
        apply_theme(&cc.egui_ctx);
        let now = cc.egui_ctx.input(|i| i.time);
        let mut view = View3d::default();
        view.gpu = crate::view3d_gpu::Renderer3d::install(cc.wgpu_render_state.as_ref());
        Self {
            state: ConsoleState::default(),
            conn: Connection::new(url, token, if cfg!(target_arch = "wasm32") { "browser console" } else { "native console" }, now),
            frame_ms: 0.0,
            view,
            seed: 1,
            confirm_kill: false,
            confirm_take: false,
            last_ping_s: 0.0,
            teleop: Teleop::default(),
            seek_drag: None,
            rects: Vec::new(),
            bench: None,
        }
    }

    /// Mode label (for the browser test hook).
    pub fn mode_label(&self) -> &'static str {
        self.state.telemetry.as_ref().map_or("NONE", |t| t.control.mode.label())
    }

    /// What this console may command, in one word (for the browser test hook): holder,
    /// spectator, unauthenticated.
    pub fn control_label(&self) -> &'static str {
        match self.state.control() {
            Control::Holder => "holder",
            Control::Spectator(_) => "spectator",
            Control::Unauthenticated(_) => "unauthenticated",
        }
    }

    /// Connected.
    pub fn connected(&self) -> bool {
        self.conn.link == Link::Open
    }

    /// Frames drawn by the 3D view.
    pub fn frames(&self) -> u64 {
        self.view.frames
    }

    /// Which renderer draws the 3D view: "wgpu" (depth-tested, paint callback) or "egui-mesh".
    pub fn renderer(&self) -> &'static str {
        if self.view.gpu { "wgpu" } else { "egui-mesh" }
    }

    /// Frames the GPU renderer's paint callback drew.
    pub fn gpu_frames(&self) -> u64 {
        crate::view3d_gpu::GPU_FRAMES.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Telemetry frames received.
    pub fn telemetry_frames(&self) -> u64 {
        self.state.telemetry_frames
    }

    /// Sim time of the newest telemetry shown, s (-1 before the first).
    pub fn telemetry_time_s(&self) -> f64 {
        self.state.telemetry.as_ref().map_or(-1.0, |t| t.time_s)
    }

    fn keys(&self, ctx: &egui::Context) -> Vec<UiCommand> {
        if ctx.egui_wants_keyboard_input() {
            return Vec::new();
        }
        let table = [
            (Key::U, 'u'),
            (Key::D, 'd'),
            (Key::E, 'e'),
            (Key::S, 's'),
            (Key::X, 'x'),
            (Key::F, 'f'),
            (Key::F1, 'f'),
            (Key::A, 'a'),
            (Key::B, 'b'),
        ];
        let mut out = Vec::new();
        ctx.input(|i| {
            for (key, c) in table {
                if i.key_pressed(key)
                    && let Some(r) = controls::request_for_key(c)
                {
                    out.push(if r == Request::Kill { UiCommand::AskKill } else { UiCommand::Send(Command::Request(r)) });
                }
            }
        });
        out
    }

    /// Arrow keys held now (none while a text field has the keyboard); Space stops.
    fn velocity_keys(&self, ctx: &egui::Context) -> (VelocityKeys, bool) {
        if ctx.egui_wants_keyboard_input() {
            return (VelocityKeys::default(), false);
        }
        ctx.input(|i| {
            let keys = VelocityKeys {
                forward: i.key_down(Key::ArrowUp),
                back: i.key_down(Key::ArrowDown),
                left: i.key_down(Key::ArrowLeft),
                right: i.key_down(Key::ArrowRight),
                sidestep: i.modifiers.shift,
            };
            (keys, i.key_pressed(Key::Space))
        })
    }

    /// Why the server would refuse a velocity command now, if it would.
    fn velocity_refusal(&self) -> Option<String> {
        if self.state.is_replay() {
            return Some("replay of a recording: robot commands are disabled".into());
        }
        if let Some(why) = self.state.control().refusal() {
            return Some(why.to_string());
        }
        match self.state.telemetry.as_ref().filter(|_| self.connected()) {
            None => Some("not connected to the server".into()),
            Some(t) => velocity_refusal(t.control.mode, [0.0; 3]),
        }
    }

    fn teleop(&mut self, keys: VelocityKeys, pad: VelocityKeys, stop: bool, now_s: f64) -> Vec<UiCommand> {
        let held = VelocityKeys {
            forward: keys.forward || pad.forward,
            back: keys.back || pad.back,
            left: keys.left || pad.left,
            right: keys.right || pad.right,
            sidestep: keys.sidestep,
        };
        let v = if stop { [0.0; 3] } else { self.teleop.command(&held) };
        let commands = !self.state.is_replay() && self.state.control() == Control::Holder;
        let mode = if commands { self.state.telemetry.as_ref().filter(|_| self.connected()).map(|t| t.control.mode) } else { None };
        match self.teleop.tick(now_s, v, mode) {
            Ok(Some([vx, vy, wz])) => vec![UiCommand::Velocity(Command::Velocity { vx, vy, wz })],
            _ => Vec::new(),
        }
    }

    fn run(&mut self, cmds: Vec<UiCommand>, now_s: f64) {
        for c in cmds {
            match c {
                UiCommand::Send(cmd) => match self.conn.command(cmd) {
                    Some(id) => self.state.log(now_s, format!("#{id}: {}", describe(&cmd)), false),
                    None => self.state.log(now_s, format!("not sent (not connected): {}", describe(&cmd)), true),
                },
                // Velocity commands go out at 10 Hz while held: not logged one by one.
                UiCommand::Velocity(cmd) => {
                    self.conn.command(cmd);
                }
                UiCommand::AskKill => self.confirm_kill = true,
                UiCommand::AskTakeControl => self.confirm_take = true,
                UiCommand::DismissLinkLost(count) => self.state.link_lost_dismissed = count,
                UiCommand::Reconnect => self.conn.connect(now_s),
            }
        }
    }

    fn kill_dialog(&mut self, ctx: &egui::Context) -> Vec<UiCommand> {
        let mut out = Vec::new();
        if !self.confirm_kill {
            return out;
        }
        let (enter, escape) = ctx.input(|i| (i.key_pressed(Key::Enter), i.key_pressed(Key::Escape)));
        egui::Modal::new(egui::Id::unique("confirm_kill")).show(ctx, |ui| {
            ui.label(RichText::new("Kill the motors?").size(28.0).strong().color(Color32::from_rgb(255, 90, 90)));
            ui.label("Every motor goes limp: the robot collapses where it stands.\nOnly Stand or Sit re-engages them.");
            ui.add_space(10.0);
            ui.horizontal(|ui| {
                let kill = egui::Button::new(RichText::new("KILL  [Enter]").size(22.0).strong().color(Color32::WHITE))
                    .fill(Color32::from_rgb(170, 30, 30))
                    .min_size(Vec2::new(180.0, 50.0));
                if ui.add(kill).clicked() || enter {
                    out.push(UiCommand::Send(Command::Request(Request::Kill)));
                    self.confirm_kill = false;
                }
                if ui.add(egui::Button::new(RichText::new("Cancel  [Esc]").size(22.0)).min_size(Vec2::new(180.0, 50.0))).clicked() || escape {
                    self.confirm_kill = false;
                }
            });
        });
        out
    }
}

impl FelisApp {
    /// The requester's confirmation of a takeover, and the holder's answer to one.
    fn lease_dialogs(&mut self, ctx: &egui::Context) -> Vec<UiCommand> {
        let mut out = Vec::new();
        if self.confirm_take {
            let holder = self.state.lease.holder.as_ref().map_or("nobody".to_string(), |h| h.label());
            egui::Modal::new(egui::Id::unique("confirm_take")).show(ctx, |ui| {
                ui.label(RichText::new("Take control?").size(26.0).strong());
                ui.label(format!("{holder} holds control now. It is asked and may refuse within {TAKEOVER_WAIT_S:.0} s; otherwise control passes to this console."));
                ui.horizontal(|ui| {
                    if ui.button(RichText::new("Take control").size(20.0)).clicked() {
                        out.push(UiCommand::Send(Command::TakeControl));
                        self.confirm_take = false;
                    }
                    if ui.button(RichText::new("Cancel").size(20.0)).clicked() {
                        self.confirm_take = false;
                    }
                });
            });
        }
        let asking = self.state.lease.takeover.clone().filter(|_| self.state.control() == Control::Holder);
        if let Some(by) = asking {
            egui::Modal::new(egui::Id::unique("takeover_asked")).show(ctx, |ui| {
                ui.label(RichText::new("Another console asks for control").size(26.0).strong().color(Color32::from_rgb(255, 210, 80)));
                ui.label(format!("{} wants to take control. It gets it in {TAKEOVER_WAIT_S:.0} s unless you refuse.", by.label()));
                ui.horizontal(|ui| {
                    if ui.button(RichText::new("Refuse").size(20.0)).clicked() {
                        out.push(UiCommand::Send(Command::AnswerTakeover { allow: false }));
                    }
                    if ui.button(RichText::new("Hand over").size(20.0)).clicked() {
                        out.push(UiCommand::Send(Command::AnswerTakeover { allow: true }));
                    }
                });
            });
        }
        out
    }
}

fn describe(cmd: &Command) -> String {
    match cmd {
        Command::Request(r) => format!("request {r:?}"),
        Command::MissionStart => "mission start".into(),
        Command::MissionAbort => "mission abort".into(),
        Command::ResetScenario { seed } => format!("reset world (seed {seed:?})"),
        Command::Velocity { vx, vy, wz } => format!("velocity {vx:.2} {vy:.2} {wz:.2}"),
        Command::Replay(c) => format!("replay {c:?}"),
        Command::TakeControl => "take control".into(),
        Command::ReleaseControl => "release control".into(),
        Command::AnswerTakeover { allow } => if *allow { "hand control over".into() } else { "refuse the takeover".into() },
    }
}

impl eframe::App for FelisApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let started_ms = now_ms();
        let ctx = ui.ctx().clone();
        let now_s = ctx.input(|i| i.time);
        self.conn.poll(&mut self.state, now_s);
        if self.connected() && now_s - self.last_ping_s > 1.0 {
            self.last_ping_s = now_s;
            self.conn.send(&ClientMsg::Ping { client_ms: now_s * 1e3 });
        }
        let mut cmds = Vec::new();
        let connected = self.connected();
        egui::Panel::top("top").show(ui, |ui| {
            cmds.extend(panels::top_bar(ui, &self.state, &self.conn.link, &self.conn.url, self.frame_ms));
        });
        if let Some(lost) = self.state.link_lost_banner().map(str::to_string) {
            let count = self.state.lease.link_lost.as_ref().map_or(0, |l| l.count);
            egui::Panel::top("link_lost").show(ui, |ui| {
                cmds.extend(panels::link_lost_bar(ui, &lost, count));
            });
        }
        if self.state.is_replay() {
            egui::Panel::top("replay").show(ui, |ui| {
                cmds.extend(panels::replay_bar(ui, &self.state, connected, &mut self.seek_drag));
            });
        }
        self.rects.clear();
        let refusal = self.velocity_refusal();
        let mut pad = VelocityKeys::default();
        egui::Panel::right("control").exact_size(400.0).resizable(false).show(ui, |ui| {
            cmds.extend(panels::control_panel(ui, &self.state, connected, &mut self.seed, &mut self.rects, &mut self.teleop, refusal.as_deref(), &mut pad));
        });
        egui::Panel::bottom("plots").resizable(false).exact_size(250.0).show(ui, |ui| {
            panels::plots(ui, &self.state);
        });
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.checkbox(&mut self.view.follow, "follow robot");
                ui.checkbox(&mut self.view.show_cloud, "point cloud");
            });
            self.view.ui(ui, &self.state);
        });
        cmds.extend(self.keys(&ctx));
        let (keys, stop) = self.velocity_keys(&ctx);
        cmds.extend(self.teleop(keys, pad, stop, now_s));
        cmds.extend(self.kill_dialog(&ctx));
        cmds.extend(self.lease_dialogs(&ctx));
        self.run(cmds, now_s);
        self.frame_ms = now_ms() - started_ms;
        #[cfg(target_arch = "wasm32")]
        crate::web::publish_status(self);
        match &mut self.bench {
            Some(b) => {
                if b.record(started_ms, self.frame_ms) {
                    if let Some(r) = b.report() {
                        println!("{}", r.json(self.renderer()));
                    }
                    // Reported once: frames drawn while the window closes are not measured.
                    self.bench = None;
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                ctx.request_repaint();
            }
            None => ctx.request_repaint_after(std::time::Duration::from_millis(33)),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

#[cfg(test)]
mod tests {
    use eframe::egui;

    #[test]
    fn the_theme_stays_dark_under_a_light_system_theme() {
        let ctx = egui::Context::default();
        super::apply_theme(&ctx);
        let input = egui::RawInput { system_theme: Some(egui::Theme::Light), ..Default::default() };
        ctx.run_ui(input, |_| {}).textures_delta.clear();
        assert_eq!(ctx.theme(), egui::Theme::Dark);
        assert!(ctx.global_style().visuals.dark_mode, "egui draws with the light style");
        assert_eq!(ctx.global_style().text_styles[&egui::TextStyle::Body].size, 17.0);
    }
}
