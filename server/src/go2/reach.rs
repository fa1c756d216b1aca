//! Where the front-right foot can be (issue "Policies II", paper IV-A's command box): the forward
//! kinematics of the Go2's FR leg (assets/go2/go2.xml: hip at (0.1934, −0.0465, 0) in the base, the
//! thigh 0.0955 m to the right of it, thigh 0.213 m, foot at (−0.002, 0, −0.213) in the calf) and
//! its reachable set inside the joint-limit monitor's hard limits, which end a pedipulation episode.
//! The distance from a foot target to that set, with the trunk where it is, is the least error any
//! policy could have there: the evaluation reports it beside its foot error, so a reader can tell
//! geometry from tracking. Hand-written: a three-joint chain on a grid over joint space, each query
//! refined from its nearest grid points by a few damped Gauss–Newton steps held inside the limits
//! (the grid alone is a few mm off for a reachable target); the MuJoCo model is its check (tests).
//! The k-d tree is perception's.

use nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};

use crate::perception::tree::PointTree;

/// Hip joint centre in the base frame, m.
pub const FR_HIP_B: [f64; 3] = [0.1934, -0.0465, 0.0];
/// Thigh joint centre in the hip frame, m.
pub const FR_THIGH_H: [f64; 3] = [0.0, -0.0955, 0.0];
/// Thigh length (knee below the thigh joint), m.
pub const THIGH_M: f64 = 0.213;
/// Foot centre in the calf frame, m.
pub const FOOT_CALF: [f64; 3] = [-0.002, 0.0, -0.213];
/// Radius of the foot sphere, m: the foot's centre stays this high above the terrain.
pub const FOOT_RADIUS_M: f64 = 0.022;

/// The FR foot centre in the base frame for hip, thigh and calf angles, rad (hip about x, thigh and
/// calf about y).
pub fn fr_foot_b(q_hip: f64, q_thigh: f64, q_calf: f64) -> Vector3<f64> {
    let ry = |a: f64, v: Vector3<f64>| {
        let (s, c) = a.sin_cos();
        Vector3::new(c * v.x + s * v.z, v.y, -s * v.x + c * v.z)
    };
    let knee_to_foot = ry(q_calf, Vector3::from(FOOT_CALF));
    let thigh_to_foot = ry(q_thigh, Vector3::new(0.0, 0.0, -THIGH_M) + knee_to_foot);
    let hip_to_foot = Vector3::from(FR_THIGH_H) + thigh_to_foot;
    let (s, c) = q_hip.sin_cos();
    let rotated = Vector3::new(hip_to_foot.x, c * hip_to_foot.y - s * hip_to_foot.z, s * hip_to_foot.y + c * hip_to_foot.z);
    Vector3::from(FR_HIP_B) + rotated
}

/// The FR foot's reachable set in the base frame: the foot centres of a grid over the joints'
/// ranges, in a k-d tree.
pub struct FrontRightReach {
    points: Vec<Point3<f64>>,
    /// Joint angles (hip, thigh, calf) of each point, rad.
    angles: Vec<[f64; 3]>,
    lo: [f64; 3],
    hi: [f64; 3],
    tree: PointTree,
}

/// Grid points a query refines from (the nearest few: a target may lie nearer another branch).
const REFINE_FROM: usize = 4;
/// Damped Gauss–Newton steps per refinement.
const REFINE_STEPS: usize = 12;

/// Grid points per joint of [`FrontRightReach::shared`] (60³ foot positions, ~1 cm apart).
pub const SHARED_GRID_STEPS: usize = 60;

impl FrontRightReach {
    /// The monitor-limit set at [`SHARED_GRID_STEPS`], built once per process and shared (by the
    /// evaluation and by every training env that asks for it).
    pub fn shared() -> &'static Self {
        static SET: std::sync::OnceLock<FrontRightReach> = std::sync::OnceLock::new();
        SET.get_or_init(|| Self::monitor_limits(SHARED_GRID_STEPS))
    }

    /// The set inside go2_rl_ws' monitor hard limits (hip ±1.047, thigh [−0.35, 2.0], calf [−2.90,
    /// −0.84] rad), `steps` grid points per joint.
    pub fn monitor_limits(steps: usize) -> Self {
        let lo = &super::MONITOR_JOINT_MIN;
        let hi = &super::MONITOR_JOINT_MAX;
        Self::within([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]], steps)
    }

    /// The set of joint angles in `[lo, hi]` (hip, thigh, calf), `steps` ≥ 2 grid points per joint.
    pub fn within(lo: [f64; 3], hi: [f64; 3], steps: usize) -> Self {
        let n = steps.max(2);
        let at = |j: usize, i: usize| lo[j] + (hi[j] - lo[j]) * i as f64 / (n - 1) as f64;
        let mut points = Vec::with_capacity(n * n * n);
        let mut angles = Vec::with_capacity(n * n * n);
        for i in 0..n {
            for k in 0..n {
                for m in 0..n {
                    let q = [at(0, i), at(1, k), at(2, m)];
                    points.push(Point3::from(fr_foot_b(q[0], q[1], q[2])));
                    angles.push(q);
                }
            }
        }
        let tree = PointTree::new(&points);
        Self { points, angles, lo, hi, tree }
    }

    /// Distance from `p_b` (base frame) to the nearest point of the set, m: the nearest grid
    /// points, each refined inside the limits; never more than the grid's own distance.
    pub fn distance_b(&self, p_b: &Vector3<f64>) -> f64 {
        let mut out = Vec::with_capacity(REFINE_FROM);
        let q = Point3::from(*p_b);
        self.tree.nearest(&q, REFINE_FROM, &mut out);
        out.iter().map(|&i| self.refine(self.angles[i], &self.points[i], p_b)).fold(f64::INFINITY, f64::min)
    }

    /// The foot's distance to `p_b` after damped Gauss–Newton steps from joint angles `q0` (foot at
    /// `p0_b`), each clamped into the limits and kept only when it brings the foot nearer.
    fn refine(&self, q0: [f64; 3], p0_b: &Point3<f64>, p_b: &Vector3<f64>) -> f64 {
        let fk = |q: &[f64; 3]| fr_foot_b(q[0], q[1], q[2]);
        let clamp = |q: [f64; 3]| std::array::from_fn::<f64, 3, _>(|j| q[j].clamp(self.lo[j], self.hi[j]));
        let (mut q, mut r) = (q0, p_b - p0_b.coords);
        let mut damping = 1e-4;
        for _ in 0..REFINE_STEPS {
            let f = fk(&q);
            let h = 1e-6;
            let jac = Matrix3::from_columns(&std::array::from_fn::<Vector3<f64>, 3, _>(|j| {
                let mut qh = q;
                qh[j] += h;
                (fk(&qh) - f) / h
            }));
            let lhs = jac.transpose() * jac + Matrix3::identity() * damping;
            let Some(step) = lhs.try_inverse().map(|inv| inv * jac.transpose() * r) else { break };
            let next = clamp(std::array::from_fn(|j| q[j] + step[j]));
            let r_next = p_b - fk(&next);
            if r_next.norm() < r.norm() {
                (q, r) = (next, r_next);
                damping = (damping * 0.3).max(1e-9);
            } else {
                damping *= 10.0;
            }
            if r.norm() < 1e-7 {
                break;
            }
        }
        r.norm()
    }

    /// The least foot error at a world target `p_w` with the trunk at `p_base_w`, `r_wb`: the
    /// distance to the set, and at least how far `p_w` lies below the lowest the foot's centre can
    /// be over terrain at height `ground_z_at_target` sloped by `slope_rad` (the sphere's radius
    /// above it, measured along the terrain's normal).
    pub fn floor_w(&self, p_w: &[f64; 3], p_base_w: &[f64; 3], r_wb: &UnitQuaternion<f64>, ground_z_at_target: f64, slope_rad: f64) -> f64 {
        let p_b = r_wb.inverse_transform_vector(&(Vector3::from(*p_w) - Vector3::from(*p_base_w)));
        let below = (ground_z_at_target + FOOT_RADIUS_M - p_w[2]).max(0.0) * slope_rad.cos();
        self.distance_b(&p_b).max(below)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::go2;
    use crate::sim::scenario::WorldSpec;
    use crate::sim::world::World;

    #[test]
    fn the_kinematics_match_the_mujoco_model() {
        let mut world = World::new(WorldSpec::flat()).unwrap();
        for (h, t, c) in [(0.0, 0.8, -1.5), (0.3, -0.2, -0.9), (-0.5, 1.6, -2.6)] {
            let mut q = go2::STAND_POS;
            q[0..3].copy_from_slice(&[h, t, c]);
            world.reset_to(&[0.3, -0.2, 0.6], 0.4, &q);
            let truth = world.truth();
            let r_wb = world.base_rotation();
            let p_b = r_wb.inverse_transform_vector(&(Vector3::from(truth.p_feet_w[go2::FR_FOOT]) - Vector3::from(truth.p_base_w)));
            let fk = fr_foot_b(h, t, c);
            assert!((p_b - fk).norm() < 1e-6, "q ({h}, {t}, {c}): model {p_b:?}, kinematics {fk:?}");
        }
    }

    #[test]
    fn the_standing_foot_is_in_the_set_and_a_far_target_is_as_far_as_hand_numbers_say() {
        let reach = FrontRightReach::monitor_limits(40);
        // The pedipulation default pose is inside the limits: its foot is (nearly) a grid point.
        let stand = fr_foot_b(0.0, 0.8, -1.5);
        assert!(reach.distance_b(&stand) < 0.01, "{}", reach.distance_b(&stand));
        // Straight ahead of the hip at its height, 1 m out: the leg (thigh + calf 0.426 m, plus the
        // small offsets) ends at least 1 − 0.1934 − 0.43 m short of it; and surely less than 1 m.
        let far = Vector3::new(1.0, -0.142, 0.0);
        let d = reach.distance_b(&far);
        assert!(d > 1.0 - 0.1934 - 0.43 && d < 1.0, "{d}");
        // A target 0.05 m below where the standing foot's centre touches level terrain: the sphere's
        // radius sets the floor (0.05 m), as the leg itself reaches lower.
        let r = UnitQuaternion::identity();
        let base = [0.2, 0.0, 0.30];
        let target = [base[0] + stand.x, base[1] + stand.y, base[2] + stand.z - 0.05];
        let f = reach.floor_w(&target, &base, &r, base[2] + stand.z - FOOT_RADIUS_M, 0.0);
        assert!((f - 0.05).abs() < 1e-9, "{f}");
    }

    #[test]
    fn a_reachable_target_off_the_grid_is_at_distance_zero_and_an_unreachable_one_is_not() {
        // Joint angles between grid points, inside the limits: their foot is in the set, so its
        // distance is ~0 (the coarse grid's nearest point alone is millimetres off).
        let reach = FrontRightReach::monitor_limits(20);
        for q in [[0.11, 0.73, -1.43], [-0.6, 1.37, -2.21], [0.9, -0.2, -1.05], [0.03, 0.41, -0.95]] {
            let p = fr_foot_b(q[0], q[1], q[2]);
            let grid = reach.points.iter().map(|g| (g - Point3::from(p)).norm()).fold(f64::INFINITY, f64::min);
            let d = reach.distance_b(&p);
            assert!(d < 1e-4, "q {q:?}: {d} (grid alone {grid})");
            assert!(grid > 1e-3, "q {q:?} lies on the grid: no test");
        }
        // 0.05 m straight beyond the fully stretched leg's reach below the hip: about 0.05 m away.
        let hip = Vector3::from(FR_HIP_B) + Vector3::from(FR_THIGH_H);
        let stretched = fr_foot_b(0.0, 0.0, -0.84);
        let dir = (stretched - hip).normalize();
        let d = reach.distance_b(&(stretched + dir * 0.05));
        assert!(d > 0.03 && d < 0.06, "{d}");
    }

    #[test]
    fn forward_reach_at_a_low_height_is_about_0_48_m() {
        // The pedipulation card's figure: with the trunk level at 0.25 m the foot reaches ~0.46–0.48 m
        // ahead at z = 0.05 m. Bound by hand: the thigh at its −0.35 rad limit and the calf level
        // ahead of the knee, 0.1934 + 0.213 sin 0.35 + 0.213 + 0.002 = 0.481 m.
        let reach = FrontRightReach::monitor_limits(60);
        let x_max = reach.points.iter().filter(|p| (p.z + 0.25 - 0.05).abs() < 0.01).map(|p| p.x).fold(f64::MIN, f64::max);
        let bound = 0.1934 + 0.213 * 0.35_f64.sin() + 0.213 + 0.002;
        assert!(x_max <= bound + 1e-9 && x_max > bound - 0.02, "{x_max} vs {bound}");
    }
}
