//! Mission settings (paper IV/V): reach thresholds, timings, the perception/affordance pipeline and
//! the policy files. Defaults follow the paper and go2_rl_ws where they give a number.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::affordance::{Strategy, PipelineConfig};
use crate::sim::scenario::assets_dir;


/// Every setting of a mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MissionConfig {
    /// The preset whose values stand where the file names none (`mission::preset`): `preset =
    /// "paper"` at the top of a mission TOML, or `--preset paper`.
    pub preset: Preset,
    /// Perception and pose affordance (contact strategy included).
    pub pipeline: PipelineConfig,
    /// Navigation policy (10 → 3).
    pub navigation_onnx: PathBuf,
    /// Locomotion policy (49 → 12, paper layout). Default: `policy::navigation::LOCOMOTION_ONNX`,
    /// the one the navigation policy was trained over.
    pub locomotion_onnx: PathBuf,
    /// Pedipulation policy (53 → 12).
    pub pedipulation_onnx: PathBuf,
    /// Confirmations are given automatically (`--auto`).
    pub auto_confirm: bool,
    /// A confirmation not given within this long fails the mission, s.
    pub confirm_timeout_s: f64,
    /// Scanning before the first perception (the cloud holds the last second), s.
    pub perceive_after_s: f64,
    /// No object after this long of scanning fails the mission, s.
    pub perceive_timeout_s: f64,
    /// The push executor's rule: exactly one object in view (go2-facts §1.7).
    pub require_single_object: bool,
    /// Clusters whose centroid is this close to the target's are fragments of it, m (a rock is at
    /// most 0.40 m across).
    pub same_object_within_m: f64,
    /// Goals farther than this fail as out of reach (navigation goals are trained to ±3 m), m.
    pub max_goal_distance_m: f64,
    /// Navigation ends within this distance of the goal, m.
    pub reach_position_m: f64,
    /// ... and this heading error, degrees.
    pub reach_yaw_deg: f64,
    /// Once within the reach thresholds, navigation goes on until within these finer ones (m,
    /// degrees) or for `converge_s` at most, docking (`dock`) or, with docking off, under the
    /// navigation policy: it stops closing the heading error some degrees short of the goal.
    pub fine_position_m: f64,
    pub fine_yaw_deg: f64,
    /// See `fine_position_m`, s (0: stop at the reach thresholds).
    pub converge_s: f64,
    /// The command that closes in from the reach thresholds to the fine ones (and holds the goal
    /// while Pedipulate is awaited), instead of the navigation policy.
    pub dock: super::dock::DockConfig,
    /// Intermediate navigation goals behind the goal and around the object (`mission::approach`).
    pub approach: super::approach::ApproachConfig,
    /// Navigation not done after this long fails, s.
    pub navigate_timeout_s: f64,
    /// Bound on each velocity command of the navigation policy (v_x, v_y in m/s, ω_z in rad/s), after
    /// its output scale (`policy::navigation::OUTPUT_SCALE`). go2_rl_ws clips at ±1.0 (`--preset
    /// paper`); ±0.6 kept the locomotion policy inside its joint limits on slopes (`docs/tuning.md`).
    pub navigation_clip: f64,
    /// Re-perceive this often while approaching, s.
    pub reperceive_every_s: f64,
    /// Re-plan the goal when the object's centre moved more than this since the plan, m.
    pub replan_shift_m: f64,
    /// ... but only while the object is at least this far from the base, m: nearer, the centre
    /// estimate's noise exceeds a rock's moves (`docs/tuning.md`).
    pub replan_min_range_m: f64,
    /// Zero velocity command at the goal at least this long, s.
    pub settle_s: f64,
    /// Settled once the planar speed is below this, m/s.
    pub settled_speed_mps: f64,
    /// Not settled after this long fails, s.
    pub settle_timeout_s: f64,
    /// Foot held at home after entering Pedipulation, s.
    pub pedipulate_hold_s: f64,
    /// Foot held at home after the spline, s.
    pub return_hold_s: f64,
    /// The whole mission's limit, sim s.
    pub max_mission_s: f64,
    /// Navigation policy period, locomotion steps (4 × 20 ms = 12.5 Hz).
    pub nav_decimation: usize,
    /// Replace the afforded pushing heading ψ by this world heading, degrees (Table I's baseline:
    /// goal poses given directly; Algorithm 1 then places the base for this ψ).
    pub push_heading_deg: Option<f64>,
    /// Which frame holds the push spline while it runs (go2_rl_ws' executor: the base's).
    pub push_frame: PushFrame,
    /// With `PushFrame::World`, the most a sample may be moved from where the body-fixed spline
    /// puts it, m (horizontal): the foot follows the rock through a few centimetres of base drift,
    /// but a base that keeps turning does not drag the target after it.
    pub push_max_shift_m: f64,
    /// Entering Pedipulate, the foot's command runs in a straight line from where the foot stands to
    /// Algorithm 2's home over this long, s, instead of jumping there (0: jump, as the executor's
    /// HOME_HOLD does; at most `pedipulate_hold_s`). Not in the paper or go2_rl_ws: after a jump the
    /// policy swings the leg and drops the trunk, and on cross slopes the FL calf then left its
    /// monitor limit (`docs/tuning.md`).
    pub home_ramp_s: f64,
}

/// Writes `over`'s keys into `base`, tables key by key, every other value replaced.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The frame Algorithm 2's spline is held in during the push. The spline is always built in the
/// command frame of the base pose at the trigger; `Base` sends its samples as they are (the robot
/// executor's way: they move with the base), `World` fixes them in the world at that pose and
/// re-expresses each sample in the base's command frame of the moment, so a base that drifts or
/// yaws while the leg reaches still sends the foot through the same points of the rock.
///
/// `World` is the default (`--preset felis`), a deviation from the executor: the pedipulation
/// policy's base drifts and turns while the leg reaches, which carries body-fixed targets away from
/// the rock; `push_max_shift_m` bounds the correction so a base that keeps turning does not drag the
/// target after it (`docs/tuning.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PushFrame {
    /// Body-fixed (the executor's).
    Base,
    /// Fixed in the world at the trigger pose.
    #[default]
    World,
}

impl Default for MissionConfig {
    fn default() -> Self {
        let policies = assets_dir().join("policies");
        Self {
            preset: Preset::Felis,
            pipeline: PipelineConfig::default(),
            navigation_onnx: policies.join("navigation.onnx"),
            // The navigation policy's partner: it was trained with this file frozen inside its env.
            locomotion_onnx: policies.join(crate::policy::navigation::LOCOMOTION_ONNX),
            pedipulation_onnx: policies.join("pedipulation.onnx"),
            auto_confirm: false,
            confirm_timeout_s: 30.0,
            perceive_after_s: 1.0,
            perceive_timeout_s: 3.0,
            require_single_object: true,
            same_object_within_m: 0.4,
            max_goal_distance_m: 3.0,
            reach_position_m: 0.10,
            reach_yaw_deg: 10.0,
            fine_position_m: 0.025,
            fine_yaw_deg: 2.0,
            converge_s: 4.0,
            dock: super::dock::DockConfig::default(),
            approach: super::approach::ApproachConfig::default(),
            navigate_timeout_s: 25.0,
            navigation_clip: 0.6,
            reperceive_every_s: 1.0,
            replan_shift_m: 0.15,
            replan_min_range_m: 0.6,
            settle_s: 0.5,
            settled_speed_mps: 0.10,
            settle_timeout_s: 3.0,
            pedipulate_hold_s: 1.0,
            return_hold_s: 1.0,
            max_mission_s: 90.0,
            nav_decimation: crate::policy::navigation::DECIMATION,
            push_heading_deg: None,
            push_frame: PushFrame::World,
            push_max_shift_m: 0.10,
            home_ramp_s: 0.5,
        }
    }
}

/// Why a mission config is refused.
#[derive(Debug, thiserror::Error)]
pub enum MissionConfigError {
    /// The file could not be read.
    #[error("{}: {cause}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// Not TOML, or a key or value the config does not have.
    #[error("{0}")]
    Parse(String),
    /// The file and the command line name different presets.
    #[error("the file names preset \"{file}\", the command line \"{cli}\"")]
    PresetClash {
        /// The file's.
        file: &'static str,
        /// The command line's.
        cli: &'static str,
    },
    /// A value out of its range (the message names the key).
    #[error("{0}")]
    Invalid(String),
    /// Any of these, in a file.
    #[error("{}: {cause}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        cause: Box<MissionConfigError>,
    },
}

impl MissionConfig {
    /// A mission config from a TOML file: every key optional (the preset the file or `preset`
    /// names fills the rest), unknown keys refused; the values checked. A file naming another
    /// preset than `preset` is refused.
    pub fn load(path: &std::path::Path, preset: Option<Preset>) -> Result<Self, MissionConfigError> {
        let text = std::fs::read_to_string(path).map_err(|cause| MissionConfigError::Read { path: path.to_path_buf(), cause })?;
        Self::from_toml_str(&text, preset).map_err(|e| MissionConfigError::InFile { path: path.to_path_buf(), cause: Box::new(e) })
    }

    /// As [`Self::load`], from the file's text.
    pub fn from_toml_str(text: &str, preset: Option<Preset>) -> Result<Self, MissionConfigError> {
        let parse = |e: toml::de::Error| MissionConfigError::Parse(e.message().to_string());
        let file: toml::Table = toml::from_str(text).map_err(parse)?;
        let named = match file.get("preset") {
            Some(v) => Some(v.clone().try_into::<Preset>().map_err(|e| MissionConfigError::Parse(format!("preset: {}", e.message())))?),
            None => None,
        };
        let preset = match (named, preset) {
            (Some(a), Some(b)) if a != b => return Err(MissionConfigError::PresetClash { file: a.name(), cli: b.name() }),
            (a, b) => a.or(b).unwrap_or_default(),
        };
        let mut merged = toml::Table::try_from(preset.config()).map_err(|e| MissionConfigError::Parse(e.to_string()))?;
        merge(&mut merged, file);
        let cfg: Self = toml::Value::Table(merged).try_into().map_err(parse)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The config of `preset`, or of the file when there is one (`Self::load`).
    pub fn resolve(file: Option<&std::path::Path>, preset: Option<Preset>) -> Result<Self, MissionConfigError> {
        match file {
            Some(p) => Self::load(p, preset),
            None => Ok(preset.unwrap_or_default().config()),
        }
    }

    /// The contact strategy whose point feeds the spline.
    pub fn strategy(&self) -> Strategy {
        self.pipeline.affordance.contact.strategy
    }

    /// Checks the values, naming the first bad one.
    pub fn validate(&self) -> Result<(), MissionConfigError> {
        let invalid = |m: String| Err(MissionConfigError::Invalid(m));
        let positive = [
            ("confirm_timeout_s", self.confirm_timeout_s),
            ("perceive_timeout_s", self.perceive_timeout_s),
            ("max_goal_distance_m", self.max_goal_distance_m),
            ("same_object_within_m", self.same_object_within_m),
            ("reach_position_m", self.reach_position_m),
            ("reach_yaw_deg", self.reach_yaw_deg),
            ("navigate_timeout_s", self.navigate_timeout_s),
            ("navigation_clip", self.navigation_clip),
            ("reperceive_every_s", self.reperceive_every_s),
            ("settle_timeout_s", self.settle_timeout_s),
            ("max_mission_s", self.max_mission_s),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return invalid(format!("mission.{k} = {v} must be a positive number"));
            }
        }
        for (k, v) in [("fine_position_m", self.fine_position_m), ("fine_yaw_deg", self.fine_yaw_deg), ("converge_s", self.converge_s), ("perceive_after_s", self.perceive_after_s), ("replan_min_range_m", self.replan_min_range_m), ("settle_s", self.settle_s), ("pedipulate_hold_s", self.pedipulate_hold_s), ("return_hold_s", self.return_hold_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return invalid(format!("mission.{k} = {v} must be ≥ 0"));
            }
        }
        if !(self.home_ramp_s.is_finite() && (0.0..=self.pedipulate_hold_s).contains(&self.home_ramp_s)) {
            return invalid(format!("mission.home_ramp_s = {} must lie in [0, pedipulate_hold_s = {}]", self.home_ramp_s, self.pedipulate_hold_s));
        }
        if self.push_heading_deg.is_some_and(|h| !h.is_finite()) {
            return invalid("mission.push_heading_deg must be finite".into());
        }
        self.approach.validate()?;
        if self.nav_decimation == 0 {
            return invalid("mission.nav_decimation must be at least 1".into());
        }
        self.pipeline.validate().map_err(|e| MissionConfigError::Invalid(e.to_string()))
    }
}

/// A named set of mission defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Our settings (the defaults).
    #[default]
    Felis,
    /// The paper's and go2_rl_ws' settings.
    Paper,
}

impl Preset {
    /// The name as written in TOML and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Felis => "felis",
            Preset::Paper => "paper",
        }
    }

}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_toml_file_overrides_some_keys_and_refuses_unknown_or_bad_ones() {
        let dir = std::env::temp_dir().join(format!("felis-mission-config-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ok = dir.join("ok.toml");
        std::fs::write(&ok, "reach_position_m = 0.05\n[approach]\nenabled = false\n").unwrap();
        let cfg = MissionConfig::load(&ok, None).unwrap();
        assert_eq!(cfg.reach_position_m, 0.05);
        assert!(!cfg.approach.enabled);
        assert_eq!(cfg.reach_yaw_deg, MissionConfig::default().reach_yaw_deg, "the rest are the defaults");
        let unknown = dir.join("unknown.toml");
        std::fs::write(&unknown, "reach_position = 0.05\n").unwrap();
        assert!(MissionConfig::load(&unknown, None).unwrap_err().to_string().contains("reach_position"));
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, "[approach]\npre_goal_m = -1.0\n").unwrap();
        assert!(MissionConfig::load(&bad, None).unwrap_err().to_string().contains("pre_goal_m"));
        let ramp = dir.join("ramp.toml");
        std::fs::write(&ramp, "home_ramp_s = 2.0\npedipulate_hold_s = 1.0\n").unwrap();
        assert!(MissionConfig::load(&ramp, None).unwrap_err().to_string().contains("home_ramp_s"), "a ramp longer than the hold");
        assert!(MissionConfig::load(&dir.join("missing.toml"), None).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_preset_fills_the_keys_a_file_leaves_out() {
        use super::Preset;
        // The file's preset, one key of its own over it.
        let cfg = MissionConfig::from_toml_str("preset = \"paper\"\nnavigation_clip = 0.8\n[pipeline.affordance.spline]\nz_cap_m = 0.1\n", None).unwrap();
        let paper = Preset::Paper.config();
        assert_eq!(cfg.preset, Preset::Paper);
        assert_eq!(cfg.navigation_clip, 0.8);
        assert_eq!(cfg.pipeline.affordance.spline.z_cap_m, 0.1);
        assert_eq!(cfg.pipeline.affordance.spline.duration_s, paper.pipeline.affordance.spline.duration_s, "the table's other keys stay the preset's");
        assert_eq!((cfg.push_frame, cfg.approach.enabled, cfg.replan_shift_m), (paper.push_frame, false, f64::INFINITY));
        // The command line's preset under a file without one; the same one twice is fine, two differ: refused.
        let cli = MissionConfig::from_toml_str("reach_position_m = 0.05\n", Some(Preset::Paper)).unwrap();
        assert_eq!(MissionConfig { reach_position_m: paper.reach_position_m, ..cli }, paper);
        assert!(MissionConfig::from_toml_str("preset = \"paper\"\n", Some(Preset::Paper)).is_ok());
        let clash = MissionConfig::from_toml_str("preset = \"paper\"\n", Some(Preset::Felis)).unwrap_err().to_string();
        assert!(clash.contains("paper") && clash.contains("felis"), "{clash}");
        assert!(MissionConfig::from_toml_str("preset = \"papr\"\n", None).unwrap_err().to_string().contains("preset"));
        // No file: the preset itself; an empty file: the defaults.
        assert_eq!(MissionConfig::resolve(None, Some(Preset::Paper)).unwrap(), paper);
        assert_eq!(MissionConfig::from_toml_str("", None).unwrap(), MissionConfig::default());
    }
}
