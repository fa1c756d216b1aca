//! The mission's work within a tick (paper III-C, IV, V): the policies' actions, the perception
//! runs and the plan they give, the route and the docking command, the phase's activities, the
//! facts for [`transition::next`] and carrying its transition out, the trace and the report.

use super::*;

impl Mission {
    /// The policies' actions for the coming tick (every 4th tick, 50 Hz).
    pub(super) fn prepare_actions(&mut self, now: f64) {
        let state = self.robot.base_state();
        let walking_needed = self.nav_mode == NavigationMode::Policy
            && matches!(self.phase, Phase::Perceive | Phase::PlanBase | Phase::Navigate | Phase::Settle)
            && matches!(self.mode(), Mode::Standing | Mode::Walking);
        let docking = self.cfg.dock.enabled && ((self.phase == Phase::Navigate && self.route.reached_since_s.is_some()) || self.route.correcting);
        if docking && self.mode() == Mode::Walking {
            self.route.vel_cmd = self.dock_command(&state);
        } else if self.phase == Phase::Navigate && self.mode() == Mode::Walking {
            let k = self.tick / POLICY_DECIMATION as u64;
            if k.is_multiple_of(self.cfg.nav_decimation as u64) {
                self.navigation_step(&state);
            }
        }
        if walking_needed && self.injected != Some(InjectedFault::LocomotionSilent)
            && let Ok(loco) = &self.policies.locomotion
        {
            let obs = self.drivers.walker.observe(&state, &self.route.vel_cmd);
            let raw = loco.act(&obs);
            if let Some(rec) = &mut self.rec {
                rec.policy(now, "locomotion", &obs, raw.as_deref().ok());
            }
            let out = raw.map_err(|e| ActionError::Inference(e.to_string())).and_then(|raw| {
                self.drivers.walker.targets(&raw).map_err(|e| ActionError::Inference(format!("locomotion action refused: {e}")))
            });
            self.drivers.walk_src.0 = Some(out.map(|t| Action { time_s: now, targets: t.to_vec() }));
        }
        let pedi_needed = matches!(self.phase, Phase::Settle | Phase::Pedipulate | Phase::Push | Phase::ReturnHome);
        if pedi_needed && self.injected != Some(InjectedFault::PedipulationSilent)
            && let Ok(pedi) = &self.policies.pedipulation
        {
            let (target, _) = self.push.foot.command(now);
            let obs = self.drivers.pedipulator.observe(&state, &target, &IDENTITY_QUAT);
            let raw = pedi.act(&obs);
            if let Some(rec) = &mut self.rec {
                rec.policy(now, "pedipulation", &obs, raw.as_deref().ok());
            }
            let out = raw.map_err(|e| ActionError::Inference(e.to_string())).and_then(|raw| self.drivers.pedipulator.targets(&raw).map_err(|e| ActionError::Inference(e.to_string())));
            self.drivers.pedi_src.0 = Some(out.map(|t| Action { time_s: now, targets: t.to_vec() }));
        }
    }

    /// Settled at the goal and waiting for the operator's Pedipulate: the docking command keeps
    /// the base at the goal meanwhile, since the locomotion policy at a zero command creeps.
    fn holding_goal(&self) -> bool {
        self.phase == Phase::Settle
            && self.cfg.dock.enabled
            && self.nav_mode == NavigationMode::Policy
            && matches!(self.gate.awaiting, Some((Confirmation::EnterPedipulation, _)))
    }

    /// While holding the goal, the docking command steps in once the base is half the reach
    /// threshold off (position or yaw) and stands down again within a quarter of it; in between
    /// the command is zero, so a base that stays put is not walked about.
    fn update_goal_hold(&mut self, s: &BaseState) {
        if !self.holding_goal() {
            self.route.correcting = false;
            return;
        }
        let (d, yaw) = self.goal_error(s);
        let (d_max, yaw_max) = (self.cfg.reach_position_m, self.cfg.reach_yaw_deg.to_radians());
        let k = if self.route.correcting { 0.25 } else { 0.5 };
        self.route.correcting = d > k * d_max || yaw.abs() > k * yaw_max;
    }

    /// `dock::command` toward the goal from the base pose now.
    fn dock_command(&self, s: &BaseState) -> [f64; 3] {
        let Some(g) = self.route.p_goal_w else { return [0.0; 3] };
        let (d, yaw_err) = self.goal_error(s);
        if !d.is_finite() {
            return [0.0; 3];
        }
        let (sn, c) = s.yaw_rad.sin_cos();
        let (dx, dy) = (g[0] - s.p_base_w[0], g[1] - s.p_base_w[1]);
        crate::mission::dock::command([c * dx + sn * dy, -sn * dx + c * dy], yaw_err, &self.cfg.dock)
    }

    fn navigation_step(&mut self, s: &BaseState) {
        let (Some(p_goal_w), Ok(nav)) = (self.route.p_goal_w, &self.policies.navigation) else { return };
        // The next intermediate goal of the route, else the base-pose goal; its height is the
        // terrain's there now, so it stays in the frame of the base height the policy reads (an
        // estimate's ground moves with the estimate's vertical drift).
        let (goal_xy, yaw_goal_w) = match self.route.waypoints.first() {
            Some(w) => (w.p_w, w.yaw_w),
            None => ([p_goal_w[0], p_goal_w[1]], self.route.goal_yaw_w),
        };
        let goal = [goal_xy[0], goal_xy[1], self.robot.terrain_height_w(goal_xy[0], goal_xy[1]) + navigation::NOMINAL_HEIGHT_M];
        let obs = navigation::observe(&s.v_base_b, &s.g_proj_b, &s.p_base_w, s.yaw_rad, &goal, yaw_goal_w);
        let raw = nav.act(&obs);
        let now = self.now_s();
        if let Some(rec) = &mut self.rec {
            rec.policy(now, "navigation", &obs, raw.as_deref().ok());
        }
        match raw {
            Ok(raw) => self.route.vel_cmd = navigation::velocity_command(&raw, navigation::OUTPUT_SCALE, self.cfg.navigation_clip),
            Err(e) => {
                self.route.vel_cmd = [0.0; 3];
                self.fail_with(Failure::PolicyUnavailable { policy: "navigation".into(), reason: e.to_string() }, Stop::PolicyDriven);
            }
        }
    }

    /// One trace sample (every 4th tick). Table III measures the robot where it is: the
    /// simulator's truth when there is one (the base state itself on the simulator unestimated),
    /// else the robot's own state; the rock's forces and position are sim-only (zero and none on a
    /// real robot).
    pub(super) fn record(&mut self) {
        let truth = self.robot.sim().map(SimRobot::truth);
        let s = match (self.robot.sim(), &truth) {
            (Some(sim), Some(t)) => sim.base_state_of(t),
            _ => self.robot.base_state(),
        };
        let estimate = self.robot.estimation().map(|_| {
            let e = self.robot.base_state();
            [e.p_base_w[0], e.p_base_w[1], e.p_base_w[2], e.yaw_rad]
        });
        let foot_cmd_c = matches!(self.phase, Phase::Pedipulate | Phase::Push | Phase::ReturnHome).then(|| self.push.foot.command(self.now_s()).0);
        let fr_rock_force_n = truth.as_ref().map_or(0.0, |t| t.fr_rock_force_n);
        let m = &mut self.measures;
        self.trace.push(TraceSample {
            t_s: seconds(self.tick),
            phase: self.phase,
            p_base_w: s.p_base_w,
            yaw: s.yaw_rad,
            foot_c: Self::fr_foot_c(&s),
            foot_cmd_c,
            fr_foot_sensor_n: s.foot_force[go2::FR_FOOT],
            fr_foot_sensor_peak_n: m.fr_foot_sensor_peak_n.max(s.foot_force[go2::FR_FOOT]),
            fr_foot_rock_peak_n: m.fr_foot_rock_peak_n,
            fr_rock_force_n,
            fr_rock_peak_n: m.fr_rock_peak_n.max(fr_rock_force_n),
            p_rock_w: truth.and_then(|t| t.p_rock_w),
            estimate,
        });
        m.fr_rock_peak_n = 0.0;
        m.fr_foot_sensor_peak_n = 0.0;
        m.fr_foot_rock_peak_n = 0.0;
    }

    /// Runs the pipeline on the latest cloud from the base pose now; with a forced pushing
    /// heading the run's plan is Algorithm 1 for that heading (what the mission adopts).
    fn perceive(&mut self) -> Option<Result<PipelineRun, crate::affordance::spline::SplineError>> {
        let scan = self.perception.scan.as_ref()?;
        let raw: Vec<Point3<f64>> = scan.points_w.iter().map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        let (p_w, q_w) = self.robot.base_state().pose_w();
        let robot = RobotPose { p_w, q_w };
        self.perception.runs += 1;
        self.perception.last_s = self.now_s();
        let mut run = pipeline::run(&raw, &robot, &self.cfg.pipeline);
        if let (Some(deg), Ok(run)) = (self.cfg.push_heading_deg, &mut run)
            && let Some(plan) = &run.plan
        {
            run.plan = crate::affordance::plan::with_heading(&run.perception, plan, &robot, &self.cfg.pipeline.affordance, deg.to_radians()).or(run.plan.take());
        }
        let now = self.now_s();
        if let (Some(rec), Ok(run)) = (&mut self.rec, &run) {
            rec.perception(now, PerceptionSnapshot::from_run(run, "world"));
        }
        if let Ok(run) = &run {
            self.perception.last_run = Some(run.clone());
        }
        Some(run)
    }

    /// Adopts `plan`: its goal (on the terrain at the nominal height), the route there, the
    /// contact point.
    fn adopt_plan(&mut self, plan: Plan, run: &PipelineRun) {
        let g = plan.goal;
        let s = self.robot.base_state();
        let z = self.robot.terrain_height_w(g.p_goal_w.x, g.p_goal_w.y) + navigation::NOMINAL_HEIGHT_M;
        let r = &mut self.route;
        r.p_goal_w = Some([g.p_goal_w.x, g.p_goal_w.y, z]);
        r.goal_yaw_w = g.yaw_goal_w;
        let distance_m = (g.p_goal_w.x - s.p_base_w[0]).hypot(g.p_goal_w.y - s.p_base_w[1]);
        r.goal = Some(Goal { x_m: g.p_goal_w.x, y_m: g.p_goal_w.y, yaw_deg: g.yaw_goal_w.to_degrees(), distance_m });
        let cluster = &run.perception.clusters[plan.target];
        let b = &cluster.features.aabb;
        let r_obj = approach::footprint_radius([(b.max.x - b.min.x) / 2.0, (b.max.y - b.min.y) / 2.0]);
        let base_xy = [s.p_base_w[0], s.p_base_w[1]];
        r.waypoints = approach::route(base_xy, [g.p_goal_w.x, g.p_goal_w.y], g.yaw_goal_w, [cluster.centre.x, cluster.centre.y], r_obj, &self.cfg.approach);
        r.planned = r.waypoints.len();
        tracing::debug!(base = ?base_xy, goal = ?[g.p_goal_w.x, g.p_goal_w.y], yaw_goal = g.yaw_goal_w, r_obj, route = ?r.waypoints, "route to the goal");
        r.slope_rad = cluster.ground.map(|gr| gr.slope_rad());
        self.push.contact_w = plan.contact(plan.strategy);
        self.push.push_z_m = plan.p_push_b.z;
        r.plan = Some(plan);
    }

    /// The phase's activities after this tick, then its transition.
    pub(super) fn advance(&mut self, r: &TickReport) {
        let now = self.now_s();
        let s = self.robot.base_state();
        let mut perceived = Perceived::Nothing;
        let home = self.cfg.pipeline.affordance.spline.home;
        match self.phase {
            Phase::Perceive => {
                if transition::stood(r.prev_mode, r.mode, r.status.ramp_done, r.status.good_stand) && self.stood_since_s.is_none() {
                    self.stood_since_s = Some(now);
                }
                if self.stood_since_s.is_some() && now >= self.cfg.perceive_after_s && now - self.perception.last_s >= 0.5 {
                    perceived = match self.perceive() {
                        None => Perceived::Nothing,
                        Some(Err(e)) => Perceived::Error(e.to_string()),
                        Some(Ok(run)) => match target::decide_target(&run, self.cfg.require_single_object, self.cfg.same_object_within_m) {
                            Ok(Some(plan)) => {
                                self.adopt_plan(plan, &run);
                                Perceived::Plan
                            }
                            Ok(None) => Perceived::NoTarget,
                            Err(f) => Perceived::Refused(f),
                        },
                    };
                }
            }
            Phase::Navigate if r.mode == Mode::Walking => {
                if now - self.perception.last_s >= self.cfg.reperceive_every_s {
                    self.reperceive(&s);
                }
                if let Some(w) = self.route.waypoints.first()
                    && (w.p_w[0] - s.p_base_w[0]).hypot(w.p_w[1] - s.p_base_w[1]) <= self.cfg.approach.via_reach_m
                {
                    self.route.waypoints.remove(0);
                }
                // The goal counts once the route's intermediate goals are behind.
                let (d, yaw) = self.goal_error(&s);
                let reached = self.route.waypoints.is_empty() && d <= self.cfg.reach_position_m && yaw.abs() <= self.cfg.reach_yaw_deg.to_radians();
                if reached {
                    self.route.nav_arrival_s.get_or_insert(now);
                    self.route.reached_since_s.get_or_insert(now);
                } else {
                    self.route.reached_since_s = None;
                }
            }
            Phase::Settle => {
                self.update_goal_hold(&s);
                if !self.route.correcting {
                    self.route.vel_cmd = [0.0; 3];
                }
            }
            Phase::Pedipulate => {
                let from = self.push.foot_at_entry_c.unwrap_or(home);
                self.push.foot.set(foot_target::ramp(&from, &home, self.in_phase_s(), self.cfg.home_ramp_s), now);
            }
            Phase::Push => {
                if let Some(sp) = &self.push.spline {
                    let p: [f64; 3] = sp.sample(now, self.push.t_push_s).into();
                    let p = match (self.cfg.push_frame, self.push.anchor) {
                        (PushFrame::World, Some(anchor)) => foot_target::rebase_bounded(&p, &anchor, &(s.p_base_w, s.yaw_rad, s.ground_z_m), self.cfg.push_max_shift_m),
                        _ => p,
                    };
                    self.push.foot.set(p, now);
                }
            }
            Phase::ReturnHome if self.in_phase_s() < self.cfg.return_hold_s => self.push.foot.set(home, now),
            _ => {}
        }
        // Settled at the goal (once): the contact point from there. Held in Pedipulation: the spline.
        let (settled, held) = {
            let t = self.facts(r, &s, Perceived::Nothing);
            (self.phase == Phase::Settle && t.in_phase_s >= self.cfg.settle_s && transition::settled(&t), self.phase == Phase::Pedipulate && transition::pedipulation_held(&t))
        };
        if settled && self.gate.awaiting.is_none() && self.perception.last_s < self.phase_start_s {
            self.contact_from_goal();
        }
        let spline = match (held, &self.push.spline) {
            (false, _) => None,
            (true, Some(_)) => Some(Ok(())),
            (true, None) => Some(self.build_spline(&s)),
        };
        let t = Tick { spline, ..self.facts(r, &s, perceived) };
        let step = transition::next(self.phase, &t);
        let passed = self.passed_gate(&t);
        self.apply(step, passed, &s);
    }

    /// The facts of this tick for [`transition::next`].
    fn facts(&self, r: &TickReport, s: &BaseState, perceived: Perceived) -> Tick<'_> {
        let missing = |name: &'static str, slot: &super::super::policies::Slot| slot.as_ref().err().map(|e| (name, e.to_string()));
        Tick {
            now_s: self.now_s(),
            in_phase_s: self.in_phase_s(),
            mode: r.mode,
            good_stand: r.status.good_stand,
            ramp_done: r.status.ramp_done,
            stood_since_s: self.stood_since_s,
            perceived,
            confirmed: self.gate.confirmed,
            goal_distance_m: self.route.goal.map_or(f64::INFINITY, |g| g.distance_m),
            missing_walk_policy: missing("locomotion", &self.policies.locomotion).or_else(|| missing("navigation", &self.policies.navigation)),
            missing_pedipulation_policy: self.policies.pedipulation.as_ref().err().map(|e| e.to_string()),
            goal_error: self.goal_error(s),
            reached_since_s: self.route.reached_since_s,
            speed_mps: s.v_base_b[0].hypot(s.v_base_b[1]),
            holding_goal: self.holding_goal(),
            spline: None,
            since_push_s: self.now_s() - self.push.t_push_s,
            spline_duration_s: self.push.spline.as_ref().map_or(f64::INFINITY, PushSpline::duration_s),
            request_pending: self.requested.is_some(),
            nav_mode: self.nav_mode,
            cfg: &self.cfg,
        }
    }

    /// The confirmation this tick's transition passed, if any (it is used up).
    fn passed_gate(&self, t: &Tick) -> Option<Confirmation> {
        let gate = match self.phase {
            Phase::PlanBase => Confirmation::ArmNavigation,
            Phase::Settle => Confirmation::EnterPedipulation,
            Phase::Pedipulate => Confirmation::TriggerPush,
            _ => return None,
        };
        (self.cfg.auto_confirm || t.confirmed == Some(gate)).then_some(gate)
    }

    /// Carries out `step`: waits for a confirmation (failing after its timeout), asks the FSM,
    /// enters a phase with its entry actions, or fails.
    fn apply(&mut self, step: Transition, passed: Option<Confirmation>, s: &BaseState) {
        let now = self.now_s();
        if passed.is_some() && !matches!(step, Transition::Stay | Transition::Await(_)) {
            self.gate = Gate::default();
        }
        match step {
            Transition::Stay => {}
            Transition::Await(c) => {
                if self.gate.awaiting.is_none_or(|(w, _)| w != c) {
                    self.gate.awaiting = Some((c, now));
                }
                let since = self.gate.awaiting.map_or(now, |(_, since)| since);
                if now - since > self.cfg.confirm_timeout_s {
                    self.gate.awaiting = None;
                    self.fail(Failure::ConfirmationTimeout { what: c, waited_s: now - since });
                }
            }
            Transition::Ask(r) => self.request(r),
            Transition::Fail(f, stop) => {
                if stop == Stop::Stand {
                    self.route.vel_cmd = [0.0; 3];
                }
                self.fail_with(f, stop);
            }
            Transition::Enter(p) => {
                match (self.phase, p) {
                    (Phase::PlanBase, Phase::Settle) => self.teleport_to_goal(),
                    (Phase::PlanBase, Phase::Navigate) => {
                        self.drivers.walker.reset();
                        self.route.vel_cmd = [0.0; 3];
                        self.request(Request::Start);
                    }
                    (Phase::Navigate, Phase::Settle) => self.route.vel_cmd = [0.0; 3],
                    (Phase::Settle, Phase::Pedipulate) => {
                        self.route.vel_cmd = [0.0; 3];
                        self.route.correcting = false;
                        let s = self.robot.base_state();
                        let foot_c = Self::fr_foot_c(&s);
                        self.push.foot_at_entry_c = Some(foot_c);
                        let home = self.cfg.pipeline.affordance.spline.home;
                        self.push.foot.set(foot_target::ramp(&foot_c, &home, 0.0, self.cfg.home_ramp_s), now);
                        self.request(Request::Pedipulate);
                    }
                    (Phase::Pedipulate, Phase::Push) => {
                        self.request(Request::Push);
                        self.push.t_push_s = now;
                        self.push.anchor = Some((s.p_base_w, s.yaw_rad, s.ground_z_m));
                    }
                    _ => {}
                }
                self.enter(p);
            }
        }
    }

    /// The contact point from the goal pose: the cloud seen from there (Settle, once; not with a
    /// forced pushing heading).
    fn contact_from_goal(&mut self) {
        if let Some(Ok(run)) = self.perceive()
            && self.cfg.push_heading_deg.is_none()
            && let Some(plan) = &run.plan
            && let Some(c) = plan.contact(plan.strategy)
        {
            tracing::debug!(contact = ?c, push_b = ?plan.p_push_b, goal = ?plan.goal.p_goal_w, "contact point from the goal pose");
            self.push.contact_w = Some(c);
            self.push.push_z_m = plan.p_push_b.z;
        }
    }

    fn goal_error(&self, s: &BaseState) -> (f64, f64) {
        let Some(g) = self.route.p_goal_w else { return (f64::INFINITY, std::f64::consts::PI) };
        ((g[0] - s.p_base_w[0]).hypot(g[1] - s.p_base_w[1]), wrap_angle(self.route.goal_yaw_w - s.yaw_rad))
    }

    /// Re-perceives on the way; a single object whose centre moved more than `replan_shift_m` from
    /// the plan's, seen from at least `replan_min_range_m`, gets a new goal (Algorithm 1 again from
    /// here).
    fn reperceive(&mut self, s: &BaseState) {
        let Some(Ok(run)) = self.perceive() else { return };
        let Some(new) = run.plan.clone() else { return };
        if target::objects_in_view(&run, self.cfg.same_object_within_m) > 1 && self.cfg.require_single_object {
            return; // A spurious second cluster in a moving cloud does not stop a planned approach.
        }
        let Some(old) = &self.route.plan else { return };
        let c_old = old.contact(Strategy::Centre);
        let c_new = run.perception.clusters[new.target].centre;
        let shift = c_old.map_or(f64::INFINITY, |c| (c.xy() - c_new.xy()).norm());
        let range = (c_new.x - s.p_base_w[0]).hypot(c_new.y - s.p_base_w[1]);
        tracing::debug!(shift, centre = ?[c_new.x, c_new.y], range, "re-perceived");
        if shift > self.cfg.replan_shift_m && range >= self.cfg.replan_min_range_m {
            tracing::info!(shift, "object moved; new base-pose goal");
            self.perception.replans += 1;
            let keep_distance = self.route.goal.map(|g| g.distance_m);
            self.adopt_plan(new, &run);
            if let (Some(g), Some(d)) = (self.route.goal.as_mut(), keep_distance) {
                g.distance_m = d;
            }
        }
    }

    /// Algorithm 2 re-anchored at the base pose now (`spline::anchored`), its waypoints clamped
    /// into the executor's command box.
    fn build_spline(&mut self, s: &BaseState) -> Result<(), Failure> {
        let Some(c) = self.push.contact_w else { return Err(Failure::NoPlan { reason: "no contact point".into() }) };
        let cfg = &self.cfg.pipeline.affordance.spline;
        let p_c = foot_target::world_to_command(&[c.x, c.y, c.z], &s.p_base_w, s.yaw_rad, s.ground_z_m);
        let (p, sp) = spline::anchored(&Vector3::new(p_c[0], p_c[1], self.push.push_z_m), cfg).map_err(|e| Failure::NoPlan { reason: e.to_string() })?;
        self.push.waypoints_c = Some(sp.waypoints().map(|w| COMMAND_BOX.clamp(&w.into()).0));
        self.push.push_point_c = Some(p.into());
        self.push.spline = Some(sp);
        Ok(())
    }

    /// Sim-only (`NavigationMode::Teleport`): places the base at the goal pose, keeping its
    /// height above the terrain, joints and the rock as they are.
    fn teleport_to_goal(&mut self) {
        let Some(g) = self.route.p_goal_w else { return };
        let yaw = self.route.goal_yaw_w;
        let Some(sim) = self.robot.sim_mut() else { return };
        let t = sim.truth();
        let world = sim.world_mut();
        let h = t.p_base_w[2] - world.spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        let z = world.spec.ground_height(g[0], g[1]) + h;
        let ids = world.ids().clone();
        let data = world.data_mut();
        let qpos = data.qpos_mut();
        qpos[ids.base_qpos..ids.base_qpos + 3].copy_from_slice(&[g[0], g[1], z]);
        let (sn, c) = (0.5 * yaw).sin_cos();
        qpos[ids.base_qpos + 3..ids.base_qpos + 7].copy_from_slice(&[c, 0.0, 0.0, sn]);
        data.qvel_mut()[ids.base_dof..ids.base_dof + 6].fill(0.0);
        data.forward();
    }

    /// The report so far (final once finished); the world's slope and the rock are sim-only.
    pub fn report(&self) -> MissionReport {
        let r = &self.route;
        let targets = Targets { goal_w: r.p_goal_w.map(|g| ([g[0], g[1]], r.goal_yaw_w)), waypoints_c: self.push.waypoints_c, nav_arrival_t_s: r.nav_arrival_s };
        let spec = self.robot.sim().map(|sim| &sim.world().spec);
        MissionReport {
            scenario: self.scenario_name.clone(),
            seed: self.seed,
            strategy: self.cfg.strategy(),
            preset: self.cfg.preset,
            auto: self.cfg.auto_confirm,
            navigation: self.nav_mode,
            slope_deg: r.slope_rad.map(f64::to_degrees),
            slope_true_deg: spec.map_or(f64::NAN, |s| s.slope_rad.to_degrees()),
            table: metrics::table_row(&self.trace, &targets),
            phases: self.log.records.clone(),
            failure: self.failure.as_ref().map(|(phase, f)| FailureReport { phase: *phase, reason: f.to_string(), detail: f.clone() }),
            final_mode: self.mode().label().to_string(),
            sim_s: self.now_s(),
            goal: r.goal,
            push_point_c: self.push.push_point_c,
            perceptions: self.perception.runs,
            replans: self.perception.replans,
            body_on_rock_in: self.measures.body_on_rock_in,
            rock: spec.and_then(metrics::RockFacts::of),
            route_waypoints: r.planned,
            policies: self.policies.status().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        }
    }
}
