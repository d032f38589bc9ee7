//! The robot in a loaded scene: its description ([`RobotSpec`], read from a
//! TOML file beside its MJCF model) resolved to MuJoCo ids by name and
//! checked against the model, and the kinematic state the controller needs,
//! read from MuJoCo here.

pub mod description;
pub mod gait;
pub mod spheres;

use mujoco_rs::prelude::*;
use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};

pub use description::{Anchor, BaseKind, CameraMount, RobotRef, RobotSpec, SphereSpec};
pub use gait::GaitSpec;

use crate::error::Result;
use crate::geometry::{optical_axis, rotation_from_mujoco, CameraPose};
use crate::sim::scene::Scene;

/// Base degrees of freedom: x, y, yaw (the controller's first three).
pub const BASE_DOF: usize = 3;

/// A collision sphere at the current state: centre, radius and the Jacobian of
/// its centre with respect to the controlled joints (3 x n).
#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    /// Centre, world frame (m).
    pub center: Point3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// Jacobian of the centre (3 x n; base spheres: 3 x 3, base joints only).
    pub jacobian: DMatrix<f64>,
}

/// What the controller needs of the robot's state.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicState {
    /// Controlled joints: base x, y, yaw, then the arm.
    pub q: DVector<f64>,
    /// The camera's pose.
    pub camera: CameraPose,
    /// Optical axis `l`.
    pub l: Vector3<f64>,
    /// Position Jacobian of the camera (3 x n): `p_dot = J_p qdot`.
    pub jp: DMatrix<f64>,
    /// Rotational Jacobian of the camera (3 x n): its angular velocity `w = J_r qdot`.
    pub jr: DMatrix<f64>,
    /// The end effector's collision sphere.
    pub ee_sphere: Sphere,
    /// The arm's further collision spheres.
    pub arm_spheres: Vec<Sphere>,
    /// The base's collision spheres (Jacobians over the 3 base joints).
    pub base_spheres: Vec<Sphere>,
}

impl KinematicState {
    /// `J_l = dl/dq = -[l]x J_r` (l turns with the camera's angular velocity).
    pub fn jl(&self) -> DMatrix<f64> {
        let s = crate::geometry::skew(&self.l);
        let m: DMatrix<f64> = DMatrix::from_fn(3, 3, |i, j| -s[(i, j)]);
        m * &self.jr
    }
}

/// Where a sphere's centre is in the compiled model.
#[derive(Debug, Clone, Copy, PartialEq)]
enum SphereAt {
    Site(usize),
    Body { body: usize, offset: [f64; 3] },
}

/// A collision sphere resolved: where its centre is, the body its Jacobian is taken on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ResolvedSphere {
    at: SphereAt,
    body: usize,
    radius: f64,
}

/// A robot resolved in a loaded scene.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The robot's description.
    pub spec: RobotRef,
    /// Number of controlled joints.
    pub n: usize,
    /// `qpos` address of each controlled joint.
    pub qpos_adr: Vec<usize>,
    /// DoF (`qvel`, Jacobian column) address of each controlled joint.
    pub dof_adr: Vec<usize>,
    /// Velocity actuator of each controlled joint.
    pub actuators: Vec<usize>,
    /// MuJoCo id of the depth camera.
    pub camera_id: usize,
    /// MuJoCo id of the body that carries the camera.
    pub camera_body_id: usize,
    ee_sphere: ResolvedSphere,
    arm_spheres: Vec<ResolvedSphere>,
    base_spheres: Vec<ResolvedSphere>,
    /// Arm joint limits (lower, upper), rad or m, from the model or the description.
    pub arm_limits: Vec<(f64, f64)>,
    /// Position actuators of the gait joints (legged robot; empty otherwise),
    /// in the order of [`GaitSpec::joints`].
    pub gait_actuators: Vec<usize>,
    /// `qpos` addresses of the same gait joints.
    pub gait_qpos: Vec<usize>,
    /// `qpos` address and pose of each held joint (`hold`).
    pub held_qpos: Vec<(usize, f64)>,
    /// The camera on the base with the robot at home: where a differential
    /// base's steering leaves the arm (the default for other bases).
    pub home_camera: crate::control::steering::HomeCamera,
}

/// MuJoCo's names of one kind of element, for "the model has ... instead".
fn names_of(m: &MjModel, kind: MjtObjBase, count: usize) -> Vec<String> {
    (0..count).filter_map(|i| m.id_to_name(kind, i).map(str::to_string)).filter(|n| !n.is_empty()).collect()
}

/// Resolves the description's names in a compiled model, with errors that
/// name the description file, its field and the model's nearest names.
struct Names<'a> {
    spec: &'a RobotSpec,
    m: &'a MjModel,
}

impl Names<'_> {
    fn find(&self, kind: MjtObjBase, what: &str, count: usize, field: &str, name: &str) -> Result<usize> {
        self.m.name_to_id(kind, name).ok_or_else(|| {
            let all = names_of(self.m, kind, count);
            let near = description::nearest(name, all.iter().map(String::as_str), 5);
            let had = if near.is_empty() {
                format!("the model has no {what}s")
            } else {
                format!("nearest {what}s in the model: {}", near.join(", "))
            };
            self.spec
                .error(field, format!("the model {} has no {what} named '{name}' ({had})", self.spec.model.display()))
        })
    }

    fn joint(&self, field: &str, name: &str) -> Result<usize> {
        self.find(MjtObjBase::mjOBJ_JOINT, "joint", self.m.ffi().njnt as usize, field, name)
    }

    fn body(&self, field: &str, name: &str) -> Result<usize> {
        self.find(MjtObjBase::mjOBJ_BODY, "body", self.m.ffi().nbody as usize, field, name)
    }

    fn site(&self, field: &str, name: &str) -> Result<usize> {
        self.find(MjtObjBase::mjOBJ_SITE, "site", self.m.ffi().nsite as usize, field, name)
    }

    fn camera(&self, field: &str, name: &str) -> Result<usize> {
        self.find(MjtObjBase::mjOBJ_CAMERA, "camera", self.m.ffi().ncam as usize, field, name)
    }

    fn sphere(&self, field: &str, s: &SphereSpec) -> Result<ResolvedSphere> {
        let (at, body) = match &s.at {
            Anchor::Site(name) => {
                let id = self.site(&format!("{field}.site"), name)?;
                (SphereAt::Site(id), self.m.site_bodyid()[id] as usize)
            }
            Anchor::Body { body, offset } => {
                let id = self.body(&format!("{field}.body"), body)?;
                (SphereAt::Body { body: id, offset: *offset }, id)
            }
        };
        Ok(ResolvedSphere { at, body, radius: s.radius })
    }

    /// The actuators that drive joint `jid` (joint transmissions).
    fn actuators_of(&self, jid: usize) -> Vec<usize> {
        let n = self.m.ffi().nu as usize;
        (0..n)
            .filter(|&a| {
                self.m.actuator_trntype()[a] == MjtTrn::mjTRN_JOINT && self.m.actuator_trnid()[a][0] as usize == jid
            })
            .collect()
    }

    /// The one actuator that drives joint `j` (`jid`), for `field`.
    fn actuator(&self, field: &str, j: &str, jid: usize, kv_field: &str) -> Result<usize> {
        match self.actuators_of(jid)[..] {
            [a] => Ok(a),
            [] => Err(self.spec.error(
                field,
                format!(
                    "'{j}' has no actuator in the model: give {kv_field} so that focusnbv adds a velocity actuator"
                ),
            )),
            ref many => Err(self.spec.error(
                field,
                format!(
                    "'{j}' is driven by {} actuators: expected one (where the model has its own, leave {kv_field} out)",
                    many.len()
                ),
            )),
        }
    }

    /// True when `ancestor` is `body` or one of its parents.
    fn moves(&self, ancestor: usize, mut body: usize) -> bool {
        loop {
            if body == ancestor {
                return true;
            }
            if body == 0 {
                return false;
            }
            body = self.m.body_parentid()[body] as usize;
        }
    }
}

impl Robot {
    /// Resolves the robot's joints, actuators, spheres and camera in `scene`
    /// by name and checks them against the model: joint types for their
    /// roles, limits, the camera downstream of every controlled joint. An
    /// error names the description file, the field and what the model has.
    pub fn resolve(scene: &Scene, spec: &RobotRef) -> Result<Self> {
        let m = &*scene.model;
        let names = Names { spec, m };
        let mut qpos_adr = vec![];
        let mut dof_adr = vec![];
        let mut actuators = vec![];
        let mut joint_bodies = vec![];
        let mut arm_limits = vec![];
        let all = spec
            .base_joints
            .iter()
            .map(|j| ("base.joints", j))
            .chain(spec.arm_joints.iter().map(|j| ("arm.joints", j)));
        for (k, (field, j)) in all.enumerate() {
            let jid = names.joint(field, j)?;
            let ty = m.jnt_type()[jid];
            let expected = match k {
                0 | 1 => Some((MjtJoint::mjJNT_SLIDE, "a slide joint (the base's x and y)")),
                2 => Some((MjtJoint::mjJNT_HINGE, "a hinge joint (the base's yaw)")),
                _ => None,
            };
            match expected {
                Some((want, what)) if ty != want => {
                    return Err(spec.error(field, format!("'{j}' is a {ty:?} joint in the model: expected {what}")))
                }
                None if !matches!(ty, MjtJoint::mjJNT_HINGE | MjtJoint::mjJNT_SLIDE) => {
                    return Err(spec.error(
                        field,
                        format!("'{j}' is a {ty:?} joint in the model: expected a hinge or slide joint"),
                    ))
                }
                _ => {}
            }
            if k < BASE_DOF {
                // world axes at the model's reference pose (the scene is built with `forward`)
                let axis = scene.data.xaxis()[jid];
                let want = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]][k];
                if (0..3).any(|i| (axis[i] - want[i]).abs() > 1e-6) {
                    return Err(spec.error(
                        field,
                        format!("'{j}' has the world axis {axis:?}: expected {want:?} (the base's joints are world x, y and yaw)"),
                    ));
                }
            } else {
                let lim = &spec.arm_limits[k - BASE_DOF];
                let range = match lim {
                    Some(r) => *r,
                    None if m.jnt_limited()[jid] => {
                        let r = m.jnt_range()[jid];
                        (r[0], r[1])
                    }
                    None => {
                        return Err(spec.error(
                            "arm.limits",
                            format!("'{j}' has no range in the model: give its [lower, upper] in arm.limits"),
                        ))
                    }
                };
                let home = spec.home_arm[k - BASE_DOF];
                if !(range.0..=range.1).contains(&home) {
                    return Err(spec.error(
                        "arm.home",
                        format!("'{j}' at {home} is outside its limits [{}, {}]", range.0, range.1),
                    ));
                }
                arm_limits.push(range);
            }
            qpos_adr.push(m.jnt_qposadr()[jid] as usize);
            dof_adr.push(m.jnt_dofadr()[jid] as usize);
            joint_bodies.push(m.jnt_bodyid()[jid] as usize);
            let act = names.actuator(field, j, jid, if k < BASE_DOF { "base.kv" } else { "arm.kv" })?;
            actuators.push(act);
        }
        let camera_id = names.camera("camera.name", spec.camera_name())?;
        let camera_body_id = m.cam_bodyid()[camera_id] as usize;
        for (k, &b) in joint_bodies.iter().enumerate() {
            if !names.moves(b, camera_body_id) {
                let j = if k < BASE_DOF { &spec.base_joints[k] } else { &spec.arm_joints[k - BASE_DOF] };
                let cam_body = m.id_to_name(MjtObjBase::mjOBJ_BODY, camera_body_id).unwrap_or("?");
                return Err(spec.error(
                    "camera",
                    format!("the camera's body '{cam_body}' is not moved by the controlled joint '{j}': the camera must be downstream of every controlled joint"),
                ));
            }
        }
        let ee_sphere = names.sphere("camera.sphere", &spec.ee_sphere)?;
        let arm_spheres = spec
            .arm_spheres
            .iter()
            .enumerate()
            .map(|(i, s)| names.sphere(&format!("arm.spheres[{i}]"), s))
            .collect::<Result<Vec<_>>>()?;
        let base_spheres = spec
            .base_spheres
            .iter()
            .enumerate()
            .map(|(i, s)| names.sphere(&format!("base.spheres[{i}]"), s))
            .collect::<Result<Vec<_>>>()?;
        // a base sphere moves with the base joints only (its Jacobian keeps their columns)
        for (i, s) in base_spheres.iter().enumerate() {
            if let Some(k) = joint_bodies[BASE_DOF..].iter().position(|&b| names.moves(b, s.body)) {
                return Err(spec.error(
                    &format!("base.spheres[{i}]"),
                    format!(
                        "its body moves with the arm joint '{}': a base sphere must be on the base",
                        spec.arm_joints[k]
                    ),
                ));
            }
        }
        let mut held_qpos = vec![];
        if let Some(h) = &spec.hold {
            for (j, &at) in h.joints.iter().zip(&h.positions) {
                held_qpos.push((m.jnt_qposadr()[names.joint("hold.joints", j)?] as usize, at));
            }
        }
        let mut gait_actuators = vec![];
        let mut gait_qpos = vec![];
        if let Some(g) = &spec.gait {
            for (j, stand) in g.joints().zip(g.standing()) {
                let jid = names.joint("gait", j)?;
                let r = m.jnt_range()[jid];
                if m.jnt_limited()[jid] && !(r[0]..=r[1]).contains(&stand) {
                    return Err(spec.error(
                        "gait.stand",
                        format!("'{j}' would stand at {stand}, outside its range [{}, {}]", r[0], r[1]),
                    ));
                }
                gait_qpos.push(m.jnt_qposadr()[jid] as usize);
                gait_actuators.push(match names.actuators_of(jid)[..] {
                    [a] => a,
                    _ => {
                        return Err(spec
                            .error("gait", format!("the gait joint '{j}' needs one (position) actuator in the model")))
                    }
                });
            }
        }
        let mut robot = Self {
            spec: spec.clone(),
            n: BASE_DOF + spec.arm_joints.len(),
            qpos_adr,
            dof_adr,
            actuators,
            camera_id,
            camera_body_id,
            ee_sphere,
            arm_spheres,
            base_spheres,
            arm_limits,
            gait_actuators,
            gait_qpos,
            held_qpos,
            home_camera: Default::default(),
        };
        // only a differential base's steering asks where the camera is at home
        if spec.base_kind == BaseKind::Differential {
            robot.home_camera = robot.camera_at_home(scene);
        }
        Ok(robot)
    }

    /// The camera on the base at home, on a copy of the scene's state.
    fn camera_at_home(&self, scene: &Scene) -> crate::control::steering::HomeCamera {
        let mut home = Scene { model: scene.model.clone(), data: MjData::new(scene.model.clone()) };
        self.set_home(&mut home);
        let st = self.state(&home);
        let [x, y, yaw] = self.spec.home_base;
        let l = st.l;
        let look_yaw = if l.x.hypot(l.y) > 1e-6 { crate::geometry::wrap_angle(l.y.atan2(l.x) - yaw) } else { 0.0 };
        let (dx, dy) = (st.camera.position.x - x, st.camera.position.y - y);
        let (c, s) = (yaw.cos(), yaw.sin());
        let offset = [c * dx + s * dy, -s * dx + c * dy];
        // the arm's least-norm joint rates that turn the look's azimuth at 1
        // rad/s move the camera at v = w x (camera - pivot): the pivot is v
        // turned back by 90 deg from the camera
        let n_arm = self.n - BASE_DOF;
        let jz: Vec<f64> = (0..n_arm).map(|k| st.jr[(2, BASE_DOF + k)]).collect();
        let norm2: f64 = jz.iter().map(|v| v * v).sum();
        let pivot = if norm2 > 1e-12 {
            let mut v = [0.0; 2];
            for (k, &z) in jz.iter().enumerate() {
                v[0] += st.jp[(0, BASE_DOF + k)] * z / norm2;
                v[1] += st.jp[(1, BASE_DOF + k)] * z / norm2;
            }
            // world to base frame, then camera - pivot = (v_y, -v_x)
            let (vx, vy) = (c * v[0] + s * v[1], -s * v[0] + c * v[1]);
            [offset[0] - vy, offset[1] + vx]
        } else {
            offset
        };
        // the same for a pitch of the look about the base's left axis: v = w (r_z, 0, -r_x)
        let left = [-s, c, 0.0];
        let jl: Vec<f64> =
            (0..n_arm).map(|k| (0..3).map(|i| left[i] * st.jr[(i, BASE_DOF + k)]).sum::<f64>()).collect();
        let norm2: f64 = jl.iter().map(|v| v * v).sum();
        let pitch_lever = if norm2 > 1e-12 {
            let mut v = [0.0; 3];
            for (k, &w) in jl.iter().enumerate() {
                for (i, vi) in v.iter_mut().enumerate() {
                    *vi += st.jp[(i, BASE_DOF + k)] * w / norm2;
                }
            }
            let ahead = c * v[0] + s * v[1];
            [-v[2], ahead]
        } else {
            [0.0, 0.0]
        };
        let look_pitch = l.z.clamp(-1.0, 1.0).asin();
        crate::control::steering::HomeCamera { look_yaw, look_pitch, offset, pivot, pitch_lever }
    }

    /// Base degrees of freedom (x, y, yaw).
    pub fn n_base(&self) -> usize {
        BASE_DOF
    }

    /// Arm joints.
    pub fn n_arm(&self) -> usize {
        self.n - BASE_DOF
    }

    /// Puts the robot at its home pose (legs standing) and computes the kinematics.
    pub fn set_home(&self, scene: &mut Scene) {
        let mut q = self.spec.home_base.to_vec();
        q.extend_from_slice(&self.spec.home_arm);
        self.set_q(scene, &q);
    }

    /// Sets the controlled joints (and the standing legs) and computes the kinematics.
    pub fn set_q(&self, scene: &mut Scene, q: &[f64]) {
        let stand = self.spec.gait.as_ref().map(GaitSpec::standing).unwrap_or_default();
        {
            let qpos = scene.data.qpos_mut();
            for (k, &a) in self.qpos_adr.iter().enumerate() {
                qpos[a] = q[k];
            }
            for (k, &a) in self.gait_qpos.iter().enumerate() {
                qpos[a] = stand[k];
            }
            for &(a, at) in &self.held_qpos {
                qpos[a] = at;
            }
        }
        let ctrl = scene.data.ctrl_mut();
        for (k, &a) in self.gait_actuators.iter().enumerate() {
            ctrl[a] = stand[k];
        }
        scene.data.qvel_mut().iter_mut().for_each(|v| *v = 0.0);
        scene.data.forward();
    }

    /// The controlled joints' positions: base x, y (m), yaw (rad), then the arm (rad).
    pub fn q(&self, scene: &Scene) -> DVector<f64> {
        let qpos = scene.data.qpos();
        DVector::from_iterator(self.n, self.qpos_adr.iter().map(|&a| qpos[a]))
    }

    /// The camera's current pose (positions must be current).
    pub fn camera_pose(&self, scene: &Scene) -> CameraPose {
        let p = scene.data.cam_xpos()[self.camera_id];
        let m = scene.data.cam_xmat()[self.camera_id];
        CameraPose { position: Point3::new(p[0], p[1], p[2]), rotation: rotation_from_mujoco(&m) }
    }

    /// Jacobians (3 x n, controlled columns) of a world point on a body.
    fn point_jacobian(
        &self,
        scene: &Scene,
        point: &Point3<f64>,
        body: usize,
        rot: bool,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let nv = scene.model.ffi().nv as usize;
        let (jp, jr) = scene.data.jac(true, rot, &[point.x, point.y, point.z], body);
        let pick = |v: &[f64]| {
            DMatrix::from_fn(3, self.n, |i, j| if v.is_empty() { 0.0 } else { v[i * nv + self.dof_adr[j]] })
        };
        (pick(&jp), pick(&jr))
    }

    fn sphere(&self, scene: &Scene, s: &ResolvedSphere, base_only: bool) -> Sphere {
        let center = match s.at {
            SphereAt::Site(id) => {
                let p = scene.data.site_xpos()[id];
                Point3::new(p[0], p[1], p[2])
            }
            SphereAt::Body { body, offset } => {
                let p = scene.data.xpos()[body];
                let r = scene.data.xmat()[body];
                let o = Vector3::from(offset);
                let rot = Matrix3::from_row_slice(&r);
                Point3::new(p[0], p[1], p[2]) + rot * o
            }
        };
        let (mut j, _) = self.point_jacobian(scene, &center, s.body, false);
        if base_only {
            j = j.columns(0, BASE_DOF).into_owned();
        }
        Sphere { center, radius: s.radius, jacobian: j }
    }

    /// The kinematic state (positions and Jacobians must be current:
    /// `forward` after a step).
    pub fn state(&self, scene: &Scene) -> KinematicState {
        let camera = self.camera_pose(scene);
        let (jp, jr) = self.point_jacobian(scene, &camera.position, self.camera_body_id, true);
        KinematicState {
            q: self.q(scene),
            l: optical_axis(&camera.rotation),
            camera,
            jp,
            jr,
            ee_sphere: self.sphere(scene, &self.ee_sphere, false),
            arm_spheres: self.arm_spheres.iter().map(|s| self.sphere(scene, s, false)).collect(),
            base_spheres: self.base_spheres.iter().map(|s| self.sphere(scene, s, true)).collect(),
        }
    }

    /// Sends joint velocities to the velocity actuators. Base velocities are
    /// those of the slide x, slide y and yaw joints, i.e. world-frame x, y and yaw rate.
    pub fn command(&self, scene: &mut Scene, qdot: &[f64]) {
        let ctrl = scene.data.ctrl_mut();
        for (k, &a) in self.actuators.iter().enumerate() {
            ctrl[a] = if qdot[k].is_finite() { qdot[k] } else { 0.0 };
        }
    }

    /// A differential base's commanded planar velocity turned to its heading
    /// now, its speed kept: called at every simulation step, as wheels keep
    /// driving along the base as it turns. The command holds for a control
    /// period (10 steps), and a world-frame velocity held while the base
    /// turns slid it sideways (up to 1.5 mm/s measured, TIAGo round the clutter).
    pub fn steer_base(&self, scene: &mut Scene) {
        if self.spec.base_kind != BaseKind::Differential {
            return;
        }
        let yaw = scene.data.qpos()[self.qpos_adr[2]];
        let (c, s) = (yaw.cos(), yaw.sin());
        let ctrl = scene.data.ctrl_mut();
        let (ax, ay) = (self.actuators[0], self.actuators[1]);
        let along = ctrl[ax] * c + ctrl[ay] * s;
        let speed = ctrl[ax].hypot(ctrl[ay]).copysign(along);
        ctrl[ax] = speed * c;
        ctrl[ay] = speed * s;
    }

    /// Sets the gait joints' targets at simulated time `t` (legged robot): a
    /// trot while `moving` (weight 0..1), standing otherwise.
    pub fn drive_gait(&self, scene: &mut Scene, t: f64, moving: f64) {
        let Some(g) = &self.spec.gait else { return };
        let targets = g.targets(t, moving);
        let ctrl = scene.data.ctrl_mut();
        for (k, &a) in self.gait_actuators.iter().enumerate() {
            ctrl[a] = targets[k];
        }
    }

    /// The heights (m) the camera can reach with the base at its height and
    /// the arm anywhere within its limits: the lowest and highest over a
    /// seeded sample of `samples` arm configurations and the limits' corners
    /// of each joint alone. The scene's state is restored.
    pub fn camera_height_range(&self, scene: &mut Scene, samples: usize) -> (f64, f64) {
        let saved = self.q(scene);
        let mut rng = crate::rng::Rng::new(0x5eed_ca3e);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut q: Vec<f64> = saved.iter().cloned().collect();
        let n_arm = self.n_arm();
        for k in 0..samples + 2 * n_arm {
            for (a, &(l, h)) in self.arm_limits.iter().enumerate() {
                q[BASE_DOF + a] = if k < 2 * n_arm {
                    // one joint at a limit, the others at home
                    if a == k / 2 {
                        [l, h][k % 2]
                    } else {
                        self.spec.home_arm[a]
                    }
                } else {
                    rng.range(l, h)
                };
            }
            self.set_q(scene, &q);
            let z = self.camera_pose(scene).position.z;
            lo = lo.min(z);
            hi = hi.max(z);
        }
        self.set_q(scene, saved.as_slice());
        (lo, hi)
    }

    /// Rotation of the camera as a matrix.
    pub fn camera_rotation(&self, scene: &Scene) -> Matrix3<f64> {
        self.camera_pose(scene).rotation.to_rotation_matrix().into_inner()
    }
}
