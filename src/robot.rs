//! The robots, each described once: joint groups, camera, collision spheres,
//! velocity and position limits, home pose, resolved from MJCF names (never
//! from hard-coded indices). The kinematic state the controller needs is read
//! from MuJoCo here.

use mujoco_rs::prelude::*;
use nalgebra::{DMatrix, DVector, Matrix3, Point3, Vector3};

use crate::error::{Error, Result};
use crate::geometry::{optical_axis, rotation_from_mujoco, CameraPose};
use crate::sim::scene::{RobotKind, Scene};

/// A collision sphere on the robot, centred on an MJCF site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereSpec {
    /// MJCF site at the sphere's centre.
    pub site: &'static str,
    /// Radius (m).
    pub radius: f64,
}

/// The trunk motion of the legged robot's gait (the controller does not know it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSpec {
    /// Trot frequency, Hz (one cycle: both diagonal pairs step once).
    pub frequency_hz: f64,
    /// Amplitude of the trunk's height oscillation (m), at twice the trot frequency.
    pub height_amplitude_m: f64,
    /// Amplitude of the trunk's roll (rad).
    pub roll_amplitude_rad: f64,
    /// Amplitude of the trunk's pitch (rad), at twice the trot frequency.
    pub pitch_amplitude_rad: f64,
    /// Thigh swing amplitude about the standing angle (rad).
    pub thigh_swing_rad: f64,
    /// Knee lift amplitude (rad): the calf bends this much more at the top of a swing.
    pub knee_lift_rad: f64,
    /// Base speed (m/s) from which the robot trots at full amplitude.
    pub full_trot_speed_m_s: f64,
    /// Base turn rate (rad/s) from which the robot trots at full amplitude.
    pub full_trot_turn_rad_s: f64,
    /// Fraction of the way to the commanded amplitude per control step (the
    /// trot eases in and out over about a second at 0.05 s steps).
    pub ease_per_step: f64,
}

impl GaitSpec {
    /// The trot's amplitude (0..1) for a base command (vx, vy, yaw rate).
    pub fn amplitude_for(&self, vx: f64, vy: f64, yaw_rate: f64) -> f64 {
        (vx.hypot(vy) / self.full_trot_speed_m_s + yaw_rate.abs() / self.full_trot_turn_rad_s).min(1.0)
    }
}

/// Base degrees of freedom: x, y, yaw (the controller's first three).
pub const BASE_DOF: usize = 3;
/// Gait joints that move the trunk (z, roll, pitch) before the legs' joints.
const TRUNK_GAIT_JOINTS: usize = 3;
/// Joints of one leg (hip, thigh, calf).
const LEG_JOINTS: usize = 3;

/// Everything focusnbv needs to know about a robot model.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// Which robot model this is.
    pub kind: RobotKind,
    /// Planar holonomic base: x, y (world frame) and yaw.
    pub base_joints: [&'static str; 3],
    /// Arm joints, base to end effector. Velocity actuators are named
    /// `<joint>_vel`, for these and the base joints.
    pub arm_joints: &'static [&'static str],
    /// MJCF name of the depth camera.
    pub camera: &'static str,
    /// MJCF body that carries the camera (its Jacobians are taken there).
    pub camera_body: &'static str,
    /// Collision sphere of the end effector around the camera (VFIs, forbidden cylinder).
    pub ee_sphere: SphereSpec,
    /// More spheres on the arm, constrained like the end effector's.
    pub arm_spheres: &'static [SphereSpec],
    /// Collision spheres of the base: their VFIs and circulation move only the base joints.
    pub base_spheres: &'static [SphereSpec],
    /// Default height of the candidate views for this robot's camera.
    pub view_height_m: f64,
    /// Home pose of the base: x, y (m) and yaw (rad).
    pub home_base: [f64; 3],
    /// Home pose of the arm joints (rad); also the posture term's target.
    pub home_arm: &'static [f64],
    /// The legged robot's trot; None for the wheeled robot.
    pub gait: Option<GaitSpec>,
    /// Whether the base's circulation constraint is on by default (both: the
    /// paper circulates the base in clutter).
    pub circulation: bool,
    /// Default of `controller.circulate_forbidden`: whether the base also
    /// circulates round the forbidden cylinder. Off for the legged robot:
    /// with it, the trunk dithered round the cylinder (chained 139 deg trips
    /// in the cluttered scene, 182 of 200 with 18 time limits); without any
    /// circulation it stalled behind obstacles (192 of 200; 10-NBV clutter
    /// episodes over three layouts 98 of 120 segments, sampling 15 of 30);
    /// circulating round obstacles only, 196 of 200 and 113 of 120 (issue 9).
    pub circulate_forbidden: bool,
    /// Default of the controller's task speed limit (m/s;
    /// `controller.task_speed_limit_m_s`), measured by `bench sweep`.
    pub task_speed_limit_m_s: f64,
}

/// The wheeled mobile manipulator (`wheeled_manipulator.xml`): a holonomic base and a 5-DoF arm.
pub const WHEELED: RobotSpec = RobotSpec {
    kind: RobotKind::Wheeled,
    base_joints: ["base_x", "base_y", "base_yaw"],
    arm_joints: &["arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5"],
    camera: "depth_camera",
    camera_body: "end_effector",
    ee_sphere: SphereSpec { site: "camera_site", radius: 0.12 },
    arm_spheres: &[],
    base_spheres: &[SphereSpec {
        site: "base_center",
        radius: 0.4, // encloses the 0.58 x 0.38 m base and wheels (half diagonal 0.35) with a margin
    }],
    view_height_m: 0.45,
    // camera at about (3.0, 0, 0.45) looking at the axis
    home_base: [3.5, 0.0, std::f64::consts::PI],
    home_arm: &[0.0, std::f64::consts::FRAC_PI_6, 0.4957, 0.5515, 0.0],
    gait: None,
    circulation: true,
    circulate_forbidden: true,
    task_speed_limit_m_s: 0.2,
};

/// Trunk legs of the legged robot: (hip, thigh, calf) joints per leg, front
/// left, front right, rear left, rear right.
pub const LEGS: [[&str; 3]; 4] = [
    ["FL_hip_joint", "FL_thigh_joint", "FL_calf_joint"],
    ["FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"],
    ["RL_hip_joint", "RL_thigh_joint", "RL_calf_joint"],
    ["RR_hip_joint", "RR_thigh_joint", "RR_calf_joint"],
];
/// Standing thigh angle (rad): with [`STAND_CALF`], feet under the hips and the trunk at 0.5 m.
pub const STAND_THIGH: f64 = 0.854;
/// Standing calf angle (rad), with [`STAND_THIGH`].
pub const STAND_CALF: f64 = -1.708;

/// The legged manipulator (`legged_manipulator.xml`): a quadruped trunk, controlled as a
/// planar holonomic base, with a Z1 6-DoF arm.
pub const LEGGED: RobotSpec = RobotSpec {
    kind: RobotKind::Legged,
    base_joints: ["base_x", "base_y", "base_yaw"],
    arm_joints: &["z1_joint1", "z1_joint2", "z1_joint3", "z1_joint4", "z1_joint5", "z1_joint6"],
    camera: "depth_camera",
    camera_body: "end_effector",
    ee_sphere: SphereSpec { site: "camera_site", radius: 0.12 },
    // the Z1's forearm is at obstacle height when the arm points forward
    arm_spheres: &[SphereSpec { site: "forearm_center", radius: 0.15 }],
    // the trunk, hips and swinging feet, with a margin; the rear knees (up to
    // 0.30 m behind their hips over the gait, and 0.21 m to the side) sit 0.44 m
    // from the rear sphere's centre, so they get their own: 0.28 m from its
    // centre with the thigh's radius, 0.06 m inside it
    base_spheres: &[
        SphereSpec { site: "sphere_front", radius: 0.36 },
        SphereSpec { site: "sphere_middle", radius: 0.36 },
        SphereSpec { site: "sphere_rear", radius: 0.36 },
        SphereSpec { site: "sphere_rear_knees", radius: 0.34 },
    ],
    view_height_m: 0.8,
    // camera at about (3.0, 0, 0.8) looking at the axis
    home_base: [3.8, 0.0, std::f64::consts::PI],
    home_arm: &[0.0, 2.6, -2.1, -0.5, 0.0, 0.0],
    gait: Some(GaitSpec {
        frequency_hz: 2.0,
        height_amplitude_m: 0.012,
        roll_amplitude_rad: 0.025,
        pitch_amplitude_rad: 0.015,
        thigh_swing_rad: 0.15,
        knee_lift_rad: 0.35,
        full_trot_speed_m_s: 0.02,
        full_trot_turn_rad_s: 0.05,
        ease_per_step: 0.2,
    }),
    circulation: true,
    circulate_forbidden: false,
    task_speed_limit_m_s: 0.4,
};

impl RobotKind {
    /// The robot's description ([`WHEELED`] or [`LEGGED`]).
    pub fn spec(&self) -> &'static RobotSpec {
        match self {
            RobotKind::Wheeled => &WHEELED,
            RobotKind::Legged => &LEGGED,
        }
    }
}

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

/// A robot resolved in a loaded scene.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The robot's description.
    pub spec: &'static RobotSpec,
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
    ee_site: usize,
    arm_sites: Vec<(usize, usize)>,
    base_sites: Vec<usize>,
    site_bodies: Vec<usize>,
    /// Arm joint limits (lower, upper), rad, from the model.
    pub arm_limits: Vec<(f64, f64)>,
    /// Position actuators of the gait joints (legged robot; empty otherwise):
    /// trunk z, roll, pitch and the twelve leg joints.
    pub gait_actuators: Vec<usize>,
    /// `qpos` addresses of the same gait joints.
    pub gait_qpos: Vec<usize>,
}

fn id(model: &MjModel, kind: MjtObjBase, what: &str, name: &str) -> Result<usize> {
    model.name_to_id(kind, name).ok_or_else(|| Error::Mujoco(format!("the robot model has no {what} named '{name}'")))
}

impl Robot {
    /// Resolves the robot's joints, actuators, sites and camera in `scene` by name;
    /// a MuJoCo error names the first one missing.
    pub fn resolve(scene: &Scene, kind: RobotKind) -> Result<Self> {
        let spec = kind.spec();
        let m = &*scene.model;
        let names: Vec<&str> = spec.base_joints.iter().chain(spec.arm_joints.iter()).cloned().collect();
        let mut qpos_adr = vec![];
        let mut dof_adr = vec![];
        let mut actuators = vec![];
        for j in &names {
            let jid = id(m, MjtObjBase::mjOBJ_JOINT, "joint", j)?;
            qpos_adr.push(m.jnt_qposadr()[jid] as usize);
            dof_adr.push(m.jnt_dofadr()[jid] as usize);
            actuators.push(id(m, MjtObjBase::mjOBJ_ACTUATOR, "actuator", &format!("{j}_vel"))?);
        }
        let mut arm_limits = vec![];
        for j in spec.arm_joints {
            let jid = id(m, MjtObjBase::mjOBJ_JOINT, "joint", j)?;
            if !m.jnt_limited()[jid] {
                return Err(Error::Mujoco(format!("arm joint '{j}' has no range")));
            }
            let r = m.jnt_range()[jid];
            arm_limits.push((r[0], r[1]));
        }
        let site = |s: &str| id(m, MjtObjBase::mjOBJ_SITE, "site", s);
        let ee_site = site(spec.ee_sphere.site)?;
        let arm_sites = spec
            .arm_spheres
            .iter()
            .map(|s| site(s.site).map(|id| (id, m.site_bodyid()[id] as usize)))
            .collect::<Result<Vec<_>>>()?;
        let base_sites = spec.base_spheres.iter().map(|s| site(s.site)).collect::<Result<Vec<_>>>()?;
        let site_bodies =
            std::iter::once(ee_site).chain(base_sites.iter().cloned()).map(|s| m.site_bodyid()[s] as usize).collect();
        let mut gait_actuators = vec![];
        let mut gait_qpos = vec![];
        if spec.gait.is_some() {
            let joints = ["trunk_z", "trunk_roll", "trunk_pitch"].into_iter().chain(LEGS.iter().flatten().cloned());
            for j in joints {
                let jid = id(m, MjtObjBase::mjOBJ_JOINT, "joint", j)?;
                gait_qpos.push(m.jnt_qposadr()[jid] as usize);
                let act = j.strip_suffix("_joint").unwrap_or(j);
                gait_actuators.push(id(m, MjtObjBase::mjOBJ_ACTUATOR, "actuator", &format!("{act}_pos"))?);
            }
        }
        Ok(Self {
            spec,
            n: names.len(),
            qpos_adr,
            dof_adr,
            actuators,
            camera_id: id(m, MjtObjBase::mjOBJ_CAMERA, "camera", spec.camera)?,
            camera_body_id: id(m, MjtObjBase::mjOBJ_BODY, "body", spec.camera_body)?,
            ee_site,
            arm_sites,
            base_sites,
            site_bodies,
            arm_limits,
            gait_actuators,
            gait_qpos,
        })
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
        q.extend_from_slice(self.spec.home_arm);
        self.set_q(scene, &q);
    }

    /// Sets the controlled joints (and the standing legs) and computes the kinematics.
    pub fn set_q(&self, scene: &mut Scene, q: &[f64]) {
        {
            let qpos = scene.data.qpos_mut();
            for (k, &a) in self.qpos_adr.iter().enumerate() {
                qpos[a] = q[k];
            }
            for (k, &a) in self.gait_qpos.iter().enumerate() {
                qpos[a] = stand_target(k);
            }
        }
        let ctrl = scene.data.ctrl_mut();
        for (k, &a) in self.gait_actuators.iter().enumerate() {
            ctrl[a] = stand_target(k);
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

    /// The kinematic state (positions and Jacobians must be current:
    /// `forward` after a step).
    pub fn state(&self, scene: &Scene) -> KinematicState {
        let camera = self.camera_pose(scene);
        let (jp, jr) = self.point_jacobian(scene, &camera.position, self.camera_body_id, true);
        let sites = scene.data.site_xpos();
        let sphere = |site: usize, body: usize, radius: f64, base_only: bool| {
            let s = sites[site];
            let center = Point3::new(s[0], s[1], s[2]);
            let (mut j, _) = self.point_jacobian(scene, &center, body, false);
            if base_only {
                j = j.columns(0, 3).into_owned();
            }
            Sphere { center, radius, jacobian: j }
        };
        let ee_sphere = sphere(self.ee_site, self.site_bodies[0], self.spec.ee_sphere.radius, false);
        let arm_spheres = self
            .arm_sites
            .iter()
            .enumerate()
            .map(|(k, &(s, b))| sphere(s, b, self.spec.arm_spheres[k].radius, false))
            .collect();
        let base_spheres = self
            .base_sites
            .iter()
            .enumerate()
            .map(|(k, &s)| sphere(s, self.site_bodies[k + 1], self.spec.base_spheres[k].radius, true))
            .collect();
        KinematicState {
            q: self.q(scene),
            l: optical_axis(&camera.rotation),
            camera,
            jp,
            jr,
            ee_sphere,
            arm_spheres,
            base_spheres,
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

    /// Sets the gait joints' targets at simulated time `t` (legged robot): a
    /// trot while `moving` (weight 0..1), standing otherwise.
    pub fn drive_gait(&self, scene: &mut Scene, t: f64, moving: f64) {
        let Some(g) = self.spec.gait else { return };
        let w = std::f64::consts::TAU * g.frequency_hz * t;
        let m = moving.clamp(0.0, 1.0);
        let ctrl = scene.data.ctrl_mut();
        let targets = [
            g.height_amplitude_m * m * (2.0 * w).sin(),
            g.roll_amplitude_rad * m * w.sin(),
            g.pitch_amplitude_rad * m * (2.0 * w + 0.5).sin(),
        ];
        for (k, &a) in self.gait_actuators.iter().enumerate() {
            ctrl[a] = if k < TRUNK_GAIT_JOINTS {
                targets[k]
            } else {
                let leg = (k - TRUNK_GAIT_JOINTS) / LEG_JOINTS;
                let joint = (k - TRUNK_GAIT_JOINTS) % LEG_JOINTS;
                // diagonal pairs FL+RR and FR+RL in anti-phase
                let phase = if leg == 0 || leg == 3 { w } else { w + std::f64::consts::PI };
                let swing = phase.sin();
                match joint {
                    0 => 0.0,
                    1 => STAND_THIGH + m * g.thigh_swing_rad * swing,
                    _ => STAND_CALF - m * g.knee_lift_rad * swing.max(0.0),
                }
            };
        }
    }

    /// Rotation of the camera as a matrix.
    pub fn camera_rotation(&self, scene: &Scene) -> Matrix3<f64> {
        self.camera_pose(scene).rotation.to_rotation_matrix().into_inner()
    }
}

/// Standing target of gait joint `k` (trunk z, roll, pitch, then legs).
fn stand_target(k: usize) -> f64 {
    if k < TRUNK_GAIT_JOINTS {
        0.0
    } else {
        match (k - TRUNK_GAIT_JOINTS) % LEG_JOINTS {
            0 => 0.0,
            1 => STAND_THIGH,
            _ => STAND_CALF,
        }
    }
}
