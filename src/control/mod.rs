//! The whole-body controller: the QP of the paper's eq. (control-law), solved
//! with clarabel at every control step.
//!
//! ```text
//! min_{qdot, kappa} ||J qdot + lambda x~||^2 + lambda_q ||qdot||^2 + lambda_kappa ||kappa||^2
//! s.t.  -grad D^T qdot            <= lambda_e D          end-effector VFI (obstacles)
//!       -grad D_b^T qdot_base     <= lambda_d D_b        base-sphere VFIs
//!       -F'(q)^T qdot             <= lambda F            forbidden cylinder (EE, base spheres)
//!       -T^T qdot_base            <= -beta(D_b)          circulation
//!       |qdot|                    <= qdot_lim            velocity limits
//!       -lambda_phi (q - q_l) <= qdot_arm <= -lambda_phi (q - q_u)
//!       -J_v qdot - kappa         <= lambda_v d~_v       soft visibility, kappa >= 0
//! ```
//! with `lambda_kappa = alpha ||p~||^gamma`. Every group can be switched off.

pub mod avoidance;
pub mod qp;
pub mod visibility;

use nalgebra::{DMatrix, DVector, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::Solid;
use crate::robot::KinematicState;
use avoidance::{circulation_row, combine, forbidden_distance, obstacle_distance, ConfigDistance};
use qp::{Qp, QpStatus};

/// Which constraint groups are in the QP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstraintSet {
    pub ee_obstacles: bool,
    pub base_obstacles: bool,
    pub forbidden_region: bool,
    pub circulation: bool,
    pub velocity_limits: bool,
    pub joint_limits: bool,
    pub visibility: bool,
}

impl Default for ConstraintSet {
    fn default() -> Self {
        Self {
            ee_obstacles: true,
            base_obstacles: true,
            forbidden_region: true,
            circulation: true,
            velocity_limits: true,
            joint_limits: true,
            visibility: true,
        }
    }
}

/// Controller parameters (paper Table I and DESIGN.md defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// Task gain lambda and damping lambda_q.
    pub lambda: f64,
    pub lambda_q: f64,
    /// Soft-visibility weight lambda_kappa = alpha ||p~||^gamma.
    pub alpha: f64,
    pub gamma: f64,
    /// Visibility threshold d_th (m) and gain lambda_v.
    pub d_th_m: f64,
    pub lambda_v: f64,
    /// VFI gains: end effector (lambda_e) and base (lambda_d).
    pub lambda_e: f64,
    pub lambda_d: f64,
    /// Joint-limit gain lambda_phi.
    pub lambda_phi: f64,
    /// smin / smax parameter h_m and offset delta (m).
    pub h_m: f64,
    pub delta_m: f64,
    /// Obstacles farther than this from a sphere are left out of its smooth
    /// minimum (and its VFI when none is nearer), m.
    pub influence_distance_m: f64,
    /// Circulation speed factor b (m/s) and activation distance D_0 (m).
    pub circulation_b: f64,
    pub circulation_d0_m: f64,
    /// The forbidden region also counts for the circulation of the base.
    pub circulate_forbidden: bool,
    /// Circulate in the sense that heads for the target (T or -T) instead of
    /// the fixed sense of the paper's Omega (which turns clockwise round obstacles).
    pub circulation_toward_target: bool,
    /// Radius of the forbidden vertical cylinder around the object axis (m).
    pub forbidden_radius_m: f64,
    /// Velocity limits: base x, y (m/s) and yaw (rad/s); arm joints (rad/s).
    pub base_velocity_limit: f64,
    pub arm_velocity_limit: f64,
    pub constraints: ConstraintSet,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            lambda: 5.0,
            lambda_q: 0.01,
            alpha: 2.0,
            gamma: 1.2,
            d_th_m: 0.75,
            lambda_v: 5.0,
            lambda_e: 1.0,
            lambda_d: 1.0,
            lambda_phi: 1.0,
            h_m: 0.03,
            delta_m: 0.05,
            influence_distance_m: 1.0,
            circulation_b: 0.044,
            circulation_d0_m: 0.14,
            circulate_forbidden: false,
            circulation_toward_target: false,
            forbidden_radius_m: 2.75,
            base_velocity_limit: 0.1,
            arm_velocity_limit: 0.1,
            constraints: ConstraintSet::default(),
        }
    }
}

impl ControllerConfig {
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("controller.lambda", self.lambda),
            ("controller.lambda_q", self.lambda_q),
            ("controller.alpha", self.alpha),
            ("controller.gamma", self.gamma),
            ("controller.lambda_v", self.lambda_v),
            ("controller.lambda_e", self.lambda_e),
            ("controller.lambda_d", self.lambda_d),
            ("controller.lambda_phi", self.lambda_phi),
            ("controller.h_m", self.h_m),
            ("controller.influence_distance_m", self.influence_distance_m),
            ("controller.circulation_d0_m", self.circulation_d0_m),
            ("controller.base_velocity_limit", self.base_velocity_limit),
            ("controller.arm_velocity_limit", self.arm_velocity_limit),
        ];
        for (k, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Input(format!("{k} = {v}: expected a positive number")));
            }
        }
        for (k, v) in [
            ("controller.d_th_m", self.d_th_m),
            ("controller.delta_m", self.delta_m),
            ("controller.circulation_b", self.circulation_b),
            ("controller.forbidden_radius_m", self.forbidden_radius_m),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::Input(format!("{k} = {v}: expected a number >= 0")));
            }
        }
        Ok(())
    }
}

/// The target of a motion: camera position and optical axis, and optionally a
/// focus point to keep in view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    pub position: Point3<f64>,
    pub direction: Vector3<f64>,
    pub focus: Option<Point3<f64>>,
}

/// Task error x~ = x - x_d (6-vector).
pub fn task_error(st: &KinematicState, task: &Task) -> DVector<f64> {
    let ep = st.camera.position - task.position;
    let el = st.l - task.direction;
    DVector::from_vec(vec![ep.x, ep.y, ep.z, el.x, el.y, el.z])
}

/// One control step's answer and what it saw.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlOutput {
    /// Joint velocities (zero when the QP failed).
    pub qdot: DVector<f64>,
    pub status: QpStatus,
    pub solve_s: f64,
    pub error: DVector<f64>,
    /// Visibility distances less d_th (left, right, top, bottom), when a focus point is set.
    pub visibility: Option<[f64; 4]>,
    /// D~ of the end effector and the smallest base-sphere D~ (obstacles).
    pub ee_distance: Option<f64>,
    pub base_distance: Option<f64>,
    /// The QP that was solved (for checks).
    pub qp: Qp,
}

/// The whole-body QP controller for one robot.
#[derive(Debug, Clone)]
pub struct Controller {
    pub cfg: ControllerConfig,
    pub obstacles: Vec<Solid>,
    /// Real camera FoV (radians) for the visibility planes.
    pub hfov: f64,
    pub vfov: f64,
    pub arm_limits: Vec<(f64, f64)>,
}

impl Controller {
    pub fn new(
        cfg: ControllerConfig,
        obstacles: Vec<Solid>,
        hfov: f64,
        vfov: f64,
        arm_limits: Vec<(f64, f64)>,
    ) -> Result<Self> {
        cfg.validate()?;
        Ok(Self { cfg, obstacles, hfov, vfov, arm_limits })
    }

    /// Builds the QP for a state and task.
    pub fn build(&self, st: &KinematicState, task: &Task) -> (Qp, ControlInfo) {
        let c = &self.cfg;
        let g = &c.constraints;
        let n = st.q.len();
        let nb = 3;
        let j = DMatrix::from_fn(6, n, |r, k| if r < 3 { st.jp[(r, k)] } else { 0.0 });
        let jl = st.jl();
        let mut jt = j;
        for r in 0..3 {
            for k in 0..n {
                jt[(r + 3, k)] = jl[(r, k)];
            }
        }
        let err = task_error(st, task);
        let vis = if g.visibility { task.focus } else { None };
        let nk = if vis.is_some() { 4 } else { 0 };
        let p_err = (st.camera.position - task.position).norm();
        let lambda_kappa = (c.alpha * p_err.powf(c.gamma)).max(1e-6);
        let mut qp = Qp::new(n + nk);
        // objective: (J qdot + lambda e)^T (J qdot + lambda e) + lambda_q |qdot|^2 + lambda_kappa |kappa|^2
        let jtj = jt.transpose() * &jt;
        let lin = jt.transpose() * &err * (2.0 * c.lambda);
        for a in 0..n {
            for b in 0..n {
                qp.p[(a, b)] = 2.0 * jtj[(a, b)] + if a == b { 2.0 * c.lambda_q } else { 0.0 };
            }
            qp.q[a] = lin[a];
        }
        for k in 0..nk {
            qp.p[(n + k, n + k)] = 2.0 * lambda_kappa;
        }
        let mut info = ControlInfo { error: err, ..Default::default() };
        let base_row = |grad: &DVector<f64>| {
            let mut r = vec![0.0; n + nk];
            for k in 0..nb {
                r[k] = -grad[k];
            }
            r
        };
        let arm_spheres: Vec<&crate::robot::Sphere> =
            std::iter::once(&st.ee_sphere).chain(st.arm_spheres.iter()).collect();
        let inf = c.influence_distance_m;
        // 1. end-effector (and arm) VFIs against obstacles
        if g.ee_obstacles {
            for s in &arm_spheres {
                if let Some(d) = obstacle_distance(s, &self.obstacles, c.h_m, c.delta_m, inf) {
                    let r = full_row(&d.gradient, n + nk);
                    qp.push(r, c.lambda_e * d.value, "ee_obstacles");
                    info.ee_distance = Some(info.ee_distance.map_or(d.value, |v: f64| v.min(d.value)));
                }
            }
        }
        // 2. base-sphere VFIs against obstacles
        let mut base_ds: Vec<ConfigDistance> = vec![];
        if g.base_obstacles || g.circulation {
            for s in &st.base_spheres {
                if let Some(d) = obstacle_distance(s, &self.obstacles, c.h_m, c.delta_m, inf) {
                    if g.base_obstacles {
                        qp.push(base_row(&d.gradient), c.lambda_d * d.value, "base_obstacles");
                    }
                    info.base_distance = Some(info.base_distance.map_or(d.value, |v: f64| v.min(d.value)));
                    base_ds.push(d);
                }
            }
        }
        // forbidden vertical cylinder around the object, for every sphere
        let mut base_forbidden = vec![];
        if c.forbidden_radius_m > 0.0 && (g.forbidden_region || (g.circulation && c.circulate_forbidden)) {
            for s in &st.base_spheres {
                let d = forbidden_distance(s, c.forbidden_radius_m);
                if g.forbidden_region {
                    qp.push(base_row(&d.gradient), c.lambda_d * d.value, "forbidden_region");
                }
                base_forbidden.push(d);
            }
            if g.forbidden_region {
                for s in &arm_spheres {
                    let d = forbidden_distance(s, c.forbidden_radius_m);
                    let r = full_row(&d.gradient, n + nk);
                    qp.push(r, c.lambda_e * d.value, "forbidden_region");
                }
            }
        }
        // 3. circulation of the base around what is near it
        if g.circulation {
            let mut all = base_ds.clone();
            if c.circulate_forbidden {
                all.extend(base_forbidden);
            }
            if let Some(d) = combine(&all, c.h_m) {
                let toward = c.circulation_toward_target.then(|| {
                    let v = task.position - st.camera.position;
                    [v.x, v.y]
                });
                if let Some((row, bound)) = circulation_row(&d, c.circulation_b, c.circulation_d0_m, toward) {
                    let mut r = vec![0.0; n + nk];
                    r[..3].copy_from_slice(&row);
                    qp.push(r, bound, "circulation");
                }
            }
        }
        // 4. velocity limits
        if g.velocity_limits {
            for k in 0..n {
                let lim = if k < nb { c.base_velocity_limit } else { c.arm_velocity_limit };
                let mut r = vec![0.0; n + nk];
                r[k] = 1.0;
                qp.push(r.clone(), lim, "velocity_limits");
                r[k] = -1.0;
                qp.push(r, lim, "velocity_limits");
            }
        }
        // 5. arm joint position limits
        if g.joint_limits {
            for (a, &(lo, hi)) in self.arm_limits.iter().enumerate() {
                let k = nb + a;
                let mut r = vec![0.0; n + nk];
                r[k] = 1.0;
                qp.push(r.clone(), -c.lambda_phi * (st.q[k] - hi), "joint_limits");
                r[k] = -1.0;
                qp.push(r, c.lambda_phi * (st.q[k] - lo), "joint_limits");
            }
        }
        // 6. soft visibility
        if let Some(f) = vis {
            let (d, jv) = visibility::visibility_distances(st, &f, self.hfov, self.vfov, c.d_th_m);
            for k in 0..4 {
                let mut r = vec![0.0; n + nk];
                for a in 0..n {
                    r[a] = -jv[(k, a)];
                }
                r[n + k] = -1.0;
                qp.push(r, c.lambda_v * d[k], "visibility");
                let mut s = vec![0.0; n + nk];
                s[n + k] = -1.0;
                qp.push(s, 0.0, "visibility_slack");
            }
            info.visibility = Some(d);
        }
        (qp, info)
    }

    /// One control step: the QP's joint velocities, or zero velocities when the
    /// solver does not report Solved or AlmostSolved. Never non-finite.
    pub fn compute(&self, st: &KinematicState, task: &Task) -> ControlOutput {
        let (qp, info) = self.build(st, task);
        let t = std::time::Instant::now();
        let sol = qp.solve();
        let solve_s = t.elapsed().as_secs_f64();
        let n = st.q.len();
        let (qdot, status) = match sol {
            Ok((x, status)) if status.accepted() && x.iter().take(n).all(|v| v.is_finite()) => {
                (DVector::from_iterator(n, x.iter().take(n).cloned()), status)
            }
            Ok((_, status)) => (DVector::zeros(n), status),
            Err(_) => (DVector::zeros(n), QpStatus::SetupFailed),
        };
        ControlOutput {
            qdot,
            status,
            solve_s,
            error: info.error,
            visibility: info.visibility,
            ee_distance: info.ee_distance,
            base_distance: info.base_distance,
            qp,
        }
    }
}

/// `[-grad; 0...]`: a VFI row over all joints, padded to the QP's size.
fn full_row(grad: &DVector<f64>, len: usize) -> Vec<f64> {
    let mut r: Vec<f64> = grad.iter().map(|g| -g).collect();
    r.resize(len, 0.0);
    r
}

/// What building the QP measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControlInfo {
    pub error: DVector<f64>,
    pub visibility: Option<[f64; 4]>,
    pub ee_distance: Option<f64>,
    pub base_distance: Option<f64>,
}
