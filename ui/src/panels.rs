//! The console's panels (issue 7): the top bar (connection, world, counters), the control panel
//! (mode and mission phase in large letters, the mode buttons with their reasons, world reset,
//! mission, last fault, event log) and the time plots (FR-foot force with the 25 N touch line,
//! foot-target error, base velocity against its command), the velocity pad (Walking only) and,
//! when the server replays a recording, the replay bar (REPLAY in large letters, play/pause, seek,
//! speed, the reader's warnings; issue 9). Each returns the commands it wants run; the app applies
//! them at the end of the frame.

use eframe::egui::{self, Color32, RichText, Ui, Vec2};
use egui_plot::{HLine, Legend, Line, LineStyle, Plot};
use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{Command, MAX_VELOCITY, MissionStage, ReplayControl};

use crate::controls::{self, Control, Teleop, VelocityKeys};
use crate::net::Link;
use crate::state::ConsoleState;

/// FR-foot touch threshold drawn on the force plot, N (paper V: contact above 25 N).
pub const TOUCH_N: f64 = 25.0;

/// What a panel asks for.
#[must_use]
#[derive(Debug, Clone, PartialEq)]
pub enum UiCommand {
    /// Send a command to the server.
    Send(Command),
    /// Send a velocity command (10 Hz while held; not logged).
    Velocity(Command),
    /// Open the kill confirmation.
    AskKill,
    /// Open the take-control confirmation.
    AskTakeControl,
    /// Hide the "link lost" banner of this deadman trip.
    DismissLinkLost(u32),
    /// Reconnect now.
    Reconnect,
}

/// Colour of a mode.
pub fn mode_color(m: Mode) -> Color32 {
    match m {
        Mode::Idle => Color32::from_rgb(160, 165, 180),
        Mode::Standing => Color32::from_rgb(90, 200, 255),
        Mode::Sitting | Mode::EmergencySitting => Color32::from_rgb(240, 200, 80),
        Mode::Walking => Color32::from_rgb(100, 230, 120),
        Mode::Pedipulation => Color32::from_rgb(255, 120, 220),
        Mode::Damping => Color32::from_rgb(255, 160, 60),
        Mode::Killed => Color32::from_rgb(255, 70, 70),
    }
}

/// Replay speeds offered.
pub const REPLAY_SPEEDS: [f32; 7] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0];
/// Colour of the REPLAY banner.
pub const REPLAY_COLOR: Color32 = Color32::from_rgb(255, 170, 40);

/// The replay bar (only when the server replays a recording). `seek` holds the slider's value
/// while it is dragged.
pub fn replay_bar(ui: &mut Ui, state: &ConsoleState, connected: bool, seek: &mut Option<f64>) -> Vec<UiCommand> {
    let mut out = Vec::new();
    let Some(r) = &state.replay else { return out };
    ui.horizontal(|ui| {
        ui.label(RichText::new("REPLAY").size(30.0).strong().color(Color32::BLACK).background_color(REPLAY_COLOR))
            .on_hover_text("this console shows a recording, not a robot: robot commands are disabled");
        ui.label(RichText::new(&r.file).size(18.0).strong());
        if !r.complete {
            ui.label(RichText::new("(cut / unfinished file)").color(Color32::from_rgb(255, 140, 120)));
        }
        ui.separator();
        let (caption, cmd) = if r.playing { ("⏸ Pause", ReplayControl::Pause) } else { ("▶ Play", ReplayControl::Play) };
        if ui.add_enabled(connected, egui::Button::new(RichText::new(caption).size(20.0)).min_size(Vec2::new(110.0, 36.0))).clicked() {
            out.push(UiCommand::Send(Command::Replay(cmd)));
        }
        let mut v = seek.unwrap_or(r.position_s);
        let width = (ui.available_width() - 330.0).max(120.0);
        ui.spacing_mut().slider_width = width;
        let resp = ui.add_enabled(connected, egui::Slider::new(&mut v, r.start_s..=r.end_s.max(r.start_s)).show_value(false));
        if resp.dragged() {
            *seek = Some(v);
        }
        if resp.drag_stopped() || (resp.changed() && !resp.dragged()) {
            *seek = None;
            out.push(UiCommand::Send(Command::Replay(ReplayControl::Seek { t_s: v })));
        }
        ui.label(RichText::new(format!("{:6.2} / {:.2} s", v, r.end_s)).monospace().size(17.0));
        egui::ComboBox::from_id_salt("replay_speed").selected_text(format!("{}×", r.speed)).width(70.0).show_ui(ui, |ui| {
            for x in REPLAY_SPEEDS {
                if ui.selectable_label(r.speed == x, format!("{x}×")).clicked() {
                    out.push(UiCommand::Send(Command::Replay(ReplayControl::Speed { x })));
                }
            }
        });
        if !r.warnings.is_empty() {
            ui.label(RichText::new(format!("⚠ {}", r.warnings.len())).color(Color32::from_rgb(255, 140, 120)).size(18.0))
                .on_hover_text(r.warnings.join("\n"));
        }
    });
    out
}

/// The velocity pad: speed per axis, hold-to-move arrows; returns the arrows held this frame.
/// `refusal` is why the server would refuse a command now (shown, and the pad greyed).
pub fn velocity_pad(ui: &mut Ui, teleop: &mut Teleop, refusal: Option<&str>) -> VelocityKeys {
    let mut held = VelocityKeys::default();
    ui.label(RichText::new("VELOCITY  ↑↓ ←→ · Shift+←→ sidestep · Space stop").size(15.0).color(Color32::GRAY))
        .on_hover_text("the wireless remote's sticks: commands go to the locomotion policy in Walking; the server checks mode and bounds again");
    let enabled = refusal.is_none();
    ui.horizontal(|ui| {
        let pad = Vec2::new(44.0, 36.0);
        let arrow = |ui: &mut Ui, text: &str| ui.add_enabled(enabled, egui::Button::new(RichText::new(text).size(20.0)).min_size(pad)).is_pointer_button_down_on();
        egui::Grid::new("vel_pad").spacing(Vec2::new(4.0, 4.0)).show(ui, |ui| {
            ui.label("");
            held.forward = arrow(ui, "▲");
            ui.label("");
            ui.end_row();
            held.left = arrow(ui, "⟲");
            ui.label("");
            held.right = arrow(ui, "⟳");
            ui.end_row();
            ui.label("");
            held.back = arrow(ui, "▼");
            ui.label("");
            ui.end_row();
        });
        ui.vertical(|ui| {
            let axes = [("vx", "m/s"), ("vy", "m/s"), ("wz", "rad/s")];
            for (k, (name, unit)) in axes.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.label(format!("{name} speed"));
                    ui.add(egui::DragValue::new(&mut teleop.speed[k]).range(0.0..=MAX_VELOCITY[k]).speed(0.01).suffix(format!(" {unit}")));
                });
            }
        });
    });
    teleop.clamp_speed();
    if let Some(why) = refusal {
        ui.label(RichText::new(why).size(14.0).color(Color32::from_rgb(150, 155, 170)));
    }
    held
}

/// Top bar.
pub fn top_bar(ui: &mut Ui, state: &ConsoleState, link: &Link, url: &str, frame_ms: f64) -> Vec<UiCommand> {
    let mut out = Vec::new();
    ui.horizontal(|ui| {
        ui.label(RichText::new("FELIS").strong().size(24.0).color(Color32::from_rgb(255, 170, 60)));
        ui.separator();
        let (dot, text) = match link {
            Link::Open => (Color32::from_rgb(90, 220, 110), "connected".to_string()),
            Link::Connecting => (Color32::from_rgb(240, 200, 80), "connecting…".to_string()),
            Link::Down(why) => (Color32::from_rgb(255, 80, 80), format!("disconnected ({why}); retrying")),
        };
        ui.label(RichText::new("●").color(dot).size(20.0));
        ui.label(text).on_hover_text(url);
        if ui.button("Reconnect").clicked() {
            out.push(UiCommand::Reconnect);
        }
        ui.separator();
        if let Some(h) = &state.hello {
            ui.label(format!("scenario {} · seed {} · felis {}", h.scenario, h.seed, h.server_version))
                .on_hover_text(h.capabilities.join("\n"));
        }
        if let Some(t) = &state.telemetry {
            ui.separator();
            ui.label(format!("t = {:.1} s", t.time_s));
        }
        ui.separator();
        ui.label(format!("frame {frame_ms:.1} ms")).on_hover_text("CPU time to build the last frame (projection, meshes, panels)");
        if let Some(s) = &state.stats {
            ui.separator();
            let rtt = state.rtt_ms.map_or(String::new(), |r| format!(" · rtt {r:.0} ms"));
            ui.label(format!("loop p99 {:.0} µs · dropped {} · clients {}{rtt}", s.lateness_p99_us, s.frames_dropped, s.clients))
                .on_hover_text(format!(
                    "control ticks {} (overruns {})\nframes to this console: {} sent, {} dropped (slow console)\nframes rejected from this console: {}\nclouds skipped by the labeller: {}",
                    s.ticks, s.overruns, s.frames_sent, s.frames_dropped, s.frames_rejected, s.clouds_skipped
                ));
        }
    });
    out
}

/// The deadman's banner: the link to the operator's console was lost and the robot was stopped.
pub fn link_lost_bar(ui: &mut Ui, message: &str, count: u32) -> Vec<UiCommand> {
    let mut out = Vec::new();
    ui.horizontal(|ui| {
        ui.label(RichText::new("LINK LOST").size(26.0).strong().color(Color32::from_rgb(255, 80, 80)));
        ui.label(RichText::new(message).size(16.0).color(Color32::from_rgb(255, 170, 170)));
        if ui.button("Dismiss").clicked() {
            out.push(UiCommand::DismissLinkLost(count));
        }
    });
    out
}

/// Height of the control (lease) block, points.
const LEASE_BLOCK_HEIGHT: f32 = 64.0;

/// Who holds control, with Take control / Release (issue 33). Fixed height: the mode buttons below
/// do not move.
fn lease_block(ui: &mut Ui, state: &ConsoleState, connected: bool) -> Vec<UiCommand> {
    let mut out = Vec::new();
    let top = ui.cursor().top();
    let control = state.control();
    let (text, color) = match &control {
        Control::Holder => ("CONTROL: this console".to_string(), Color32::from_rgb(90, 220, 110)),
        Control::Spectator(why) => (why.clone(), Color32::from_rgb(240, 200, 80)),
        Control::Unauthenticated(why) => (why.clone(), Color32::from_rgb(255, 110, 110)),
    };
    ui.add(egui::Label::new(RichText::new(text.clone()).size(16.0).strong().color(color)).truncate()).on_hover_text(text);
    ui.horizontal(|ui| {
        let replay = state.is_replay();
        match control {
            Control::Holder => {
                if ui.add_enabled(connected, egui::Button::new("Release control")).on_hover_text("become a spectator; another console may take control").clicked() {
                    out.push(UiCommand::Send(Command::ReleaseControl));
                }
            }
            Control::Spectator(_) => {
                let asking = state.lease.takeover.is_some();
                let ok = connected && !replay && !asking;
                let why = if asking { "another console is already asking" } else { "not connected, or a replay" };
                if ui.add_enabled(ok, egui::Button::new("Take control…")).on_hover_text("ask the holder; granted unless it refuses within a few seconds").on_disabled_hover_text(why).clicked() {
                    out.push(if state.lease.holder.is_some() { UiCommand::AskTakeControl } else { UiCommand::Send(Command::TakeControl) });
                }
            }
            Control::Unauthenticated(_) => {}
        }
    });
    let used = ui.cursor().top() - top;
    ui.add_space((LEASE_BLOCK_HEIGHT - used).max(0.0));
    out
}

/// Rectangle of each mode button drawn this frame (the browser test clicks them).
pub type ButtonRects = Vec<(String, egui::Rect, bool)>;

/// Height of the mode / mission status block above the buttons, points: the MODE caption, a mode
/// on two lines at 44 pt, the MISSION caption and phase, the awaited button and a one-line failure.
const STATUS_BLOCK_HEIGHT: f32 = 250.0;

/// The control panel.
pub fn control_panel(
    ui: &mut Ui,
    state: &ConsoleState,
    connected: bool,
    seed: &mut u64,
    rects: &mut ButtonRects,
    teleop: &mut Teleop,
    velocity_refusal: Option<&str>,
    pad: &mut VelocityKeys,
) -> Vec<UiCommand> {
    let mut out = Vec::new();
    let control = state.telemetry.as_ref().map(|t| &t.control).filter(|_| connected);
    let mode = control.map(|c| c.mode);
    ui.add_space(6.0);
    // The status block keeps one height whatever it says (a two-line mode, the awaited button, a
    // failure), so the buttons below never move under the operator's pointer: the mission's
    // "awaits Pedipulate" line appearing between a look and a click once put Emergency sit where
    // Pedipulate had been.
    let status_top = ui.cursor().top();
    ui.label(RichText::new("MODE").size(16.0).color(Color32::GRAY));
    match mode {
        Some(m) => ui.label(RichText::new(m.label()).size(44.0).strong().color(mode_color(m))),
        None => ui.label(RichText::new("—").size(44.0).color(Color32::GRAY)),
    };
    let phase = state.mission_stage();
    ui.label(RichText::new("MISSION").size(16.0).color(Color32::GRAY));
    ui.label(RichText::new(phase.label()).size(30.0).strong().color(if phase == MissionStage::Unavailable {
        Color32::from_rgb(120, 125, 140)
    } else {
        Color32::from_rgb(230, 230, 240)
    }));
    if let Some(m) = state.telemetry.as_ref().map(|t| &t.metrics) {
        if let Some(r) = m.awaiting {
            let what = controls::awaiting_text(r);
            ui.label(RichText::new(what).size(20.0).strong().color(Color32::from_rgb(255, 210, 80)));
        }
        if let Some(f) = &m.failure {
            ui.add(egui::Label::new(RichText::new(f).size(15.0).color(Color32::from_rgb(255, 110, 110))).truncate()).on_hover_text(f);
        }
    }
    let used = ui.cursor().top() - status_top;
    ui.add_space((STATUS_BLOCK_HEIGHT - used).max(0.0) + 8.0);
    ui.separator();
    out.extend(lease_block(ui, state, connected));
    ui.separator();

    let buttons = controls::buttons(control, &state.control());
    let width = (ui.available_width() - 8.0) / 2.0;
    egui::Grid::new("mode_buttons").num_columns(2).spacing(Vec2::new(8.0, 8.0)).show(ui, |ui| {
        for (i, b) in buttons.iter().enumerate() {
            let mut text = RichText::new(format!("{}  [{}]", b.label, b.key)).size(20.0);
            let mut button = egui::Button::new(text.clone()).min_size(Vec2::new(width, 54.0));
            if b.request == Request::Kill {
                text = text.color(Color32::WHITE).strong();
                button = egui::Button::new(text).min_size(Vec2::new(width, 54.0)).fill(Color32::from_rgb(150, 30, 30));
            }
            let r = ui.add_enabled(b.enabled, button).on_hover_text(&b.hover).on_disabled_hover_text(&b.hover);
            rects.push((format!("{:?}", b.request), r.rect, b.enabled));
            if r.clicked() {
                out.push(if b.confirm { UiCommand::AskKill } else { UiCommand::Send(Command::Request(b.request)) });
            }
            if i % 2 == 1 {
                ui.end_row();
            }
        }
    });
    ui.add_space(8.0);
    ui.separator();
    *pad = velocity_pad(ui, teleop, velocity_refusal);
    ui.separator();

    ui.horizontal(|ui| {
        let (start_why, abort_why) = controls::mission_refusals(phase, connected, state.is_replay(), &state.control());
        let start = egui::Button::new(RichText::new("Start mission").size(18.0));
        let hover = "a whole trial in a fresh copy of this world: perceive, plan (Algorithm 1), then Start / Pedipulate / Push confirm its steps";
        let (start_ok, abort_ok) = (start_why.is_none(), abort_why.is_none());
        let r = ui.add_enabled(start_ok, start).on_hover_text(hover).on_disabled_hover_text(start_why.unwrap_or_default());
        rects.push(("MissionStart".into(), r.rect, start_ok));
        if r.clicked() {
            out.push(UiCommand::Send(Command::MissionStart));
        }
        let abort = egui::Button::new(RichText::new("Abort mission").size(18.0));
        let r = ui.add_enabled(abort_ok, abort).on_hover_text("soft abort (Damping)").on_disabled_hover_text(abort_why.unwrap_or_default());
        rects.push(("MissionAbort".into(), r.rect, abort_ok));
        if r.clicked() {
            out.push(UiCommand::Send(Command::MissionAbort));
        }
    });
    ui.horizontal(|ui| {
        ui.label("seed");
        ui.add(egui::DragValue::new(seed).range(0..=u32::MAX as u64));
        let can_reset = connected && !state.is_replay() && state.control() == Control::Holder;
        if ui.add_enabled(can_reset, egui::Button::new("Reset world")).on_hover_text("rebuild the scenario's world with this seed").on_disabled_hover_text("not connected, a replay, or another console holds control").clicked() {
            out.push(UiCommand::Send(Command::ResetScenario { seed: Some(*seed) }));
        }
    });
    if let Some(t) = &state.telemetry {
        let m = &t.metrics;
        let fmt = |v: Option<f32>, unit: &str, k: f32| v.map_or("—".to_string(), |v| format!("{:.2} {unit}", v * k));
        egui::Grid::new("metrics").num_columns(2).show(ui, |ui| {
            ui.label("goal distance");
            ui.label(fmt(m.goal_distance_m, "m", 1.0));
            ui.end_row();
            ui.label("goal heading error");
            ui.label(fmt(m.goal_heading_err_rad, "°", 57.2958));
            ui.end_row();
            ui.label("rock moved");
            ui.label(fmt(m.rock_displacement_m, "m", 1.0));
            ui.end_row();
            ui.label("peak FR-foot force");
            ui.label(format!("{:.1} N", m.peak_fr_force_n));
            ui.end_row();
        });
    }
    if let Some(f) = state.telemetry.as_ref().and_then(|t| t.control.last_fault.as_ref()) {
        ui.separator();
        ui.label(RichText::new(format!("last fault at {:.2} s → {}", f.time_s, f.to.label())).color(Color32::from_rgb(255, 150, 80)));
        ui.label(RichText::new(&f.cause).color(Color32::from_rgb(255, 190, 150)));
    }
    ui.separator();
    egui::ScrollArea::vertical().stick_to_bottom(true).show(ui, |ui| {
        for l in &state.log {
            let col = if l.bad { Color32::from_rgb(255, 140, 120) } else { Color32::from_rgb(175, 180, 195) };
            ui.label(RichText::new(format!("{:6.1}  {}", l.at_s, l.text)).size(14.0).color(col));
        }
    });
    out
}

/// The three time plots, side by side.
pub fn plots(ui: &mut Ui, state: &ConsoleState) {
    // Every second sample (25 Hz over 30 s) is plenty on screen.
    let samples = || state.traces.iter().step_by(2);
    let force: Vec<[f64; 2]> = samples().map(|s| [s.time_s, s.fr_force_n as f64]).collect();
    let err: Vec<[f64; 2]> = samples().filter_map(|s| s.foot_target_err_m.map(|e| [s.time_s, e as f64])).collect();
    let vx: Vec<[f64; 2]> = samples().map(|s| [s.time_s, s.vx[0] as f64]).collect();
    let cmd: Vec<[f64; 2]> = samples().map(|s| [s.time_s, s.vx[1] as f64]).collect();
    let h = (ui.available_height() - 56.0).max(60.0);
    ui.columns(3, |cols| {
        cols[0].label(RichText::new("FR-foot force on the object, N").strong());
        Plot::new("force").height(h).include_y(0.0).include_y(TOUCH_N * 1.4).legend(Legend::default()).allow_scroll(false).show(&mut cols[0], |p| {
            p.hline(HLine::new("touch 25 N", TOUCH_N).color(Color32::from_rgb(255, 90, 90)).style(LineStyle::dashed_loose()));
            p.line(Line::new("force", force).color(Color32::from_rgb(255, 170, 60)).width(2.0));
        });
        cols[1].label(RichText::new("foot-target error, m").strong());
        if err.is_empty() {
            cols[1].label(RichText::new("no foot target yet: the error is drawn while the foot follows one (Pedipulation)").color(Color32::GRAY));
        }
        Plot::new("err").height(h - if err.is_empty() { 20.0 } else { 0.0 }).include_y(0.0).include_y(0.05).allow_scroll(false).show(&mut cols[1], |p| {
            p.line(Line::new("error", err).color(TRACE_COLOR).width(2.0));
        });
        cols[2].label(RichText::new("base forward velocity, m/s").strong());
        Plot::new("vel").height(h).include_y(-0.2).include_y(0.6).legend(Legend::default()).allow_scroll(false).show(&mut cols[2], |p| {
            p.line(Line::new("command", cmd).color(Color32::from_rgb(160, 160, 170)).style(LineStyle::dashed_dense()));
            p.line(Line::new("measured", vx).color(Color32::from_rgb(100, 230, 120)).width(2.0));
        });
    });
}

const TRACE_COLOR: Color32 = Color32::from_rgb(120, 255, 230);
