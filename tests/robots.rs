//! Robots as description files: the docs' example robot (a holonomic base,
//! a torso lift and a pan/tilt head whose camera focusnbv adds) runs an
//! episode; made differential, its non-holonomic row holds in simulation; the built-ins'
//! descriptions load; bad descriptions name the file, the field and what the
//! model has instead.

mod common;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use focusnbv::control::nonholonomic::sideways_velocity;
use focusnbv::control::visibility::visibility_distances;
use focusnbv::control::{Controller, ControllerConfig, Task};
use focusnbv::episode::{self, EpisodeConfig, Method, Quiet};
use focusnbv::motion::{self, Watch};
use focusnbv::robot::{BaseKind, Robot, RobotRef, RobotSpec};
use focusnbv::sim::scene::{Obstacle, Scene};
use nalgebra::Point3;

/// A robot's motion set up as an episode's: its settings, its scene among
/// `obstacles` with the robot at `start` (or home), a controller of those
/// settings as `edit` leaves them, and a watch on the obstacles.
struct Motion {
    cfg: EpisodeConfig,
    scene: Scene,
    robot: Robot,
    controller: Controller,
    watch: Watch,
}

fn motion_of(
    spec: &RobotRef,
    obstacles: &[Obstacle],
    start: Option<&[f64]>,
    edit: impl Fn(&mut ControllerConfig),
) -> Motion {
    let cfg = episode::LoadedConfig::load(None, &[]).unwrap().for_robot(spec).unwrap().config;
    let (scene, robot) = motion::robot_scene(spec, obstacles, cfg.camera, start).unwrap();
    let mut controller_cfg = cfg.controller;
    edit(&mut controller_cfg);
    let solids = obstacles.iter().map(|o| o.solid()).collect();
    let controller = motion::controller_for(&robot, controller_cfg, solids, &cfg.camera).unwrap();
    let watch = Watch::new(&scene, obstacles.len());
    Motion { cfg, scene, robot, controller, watch }
}

/// The docs' example robot written into `dir` (its description, edited by
/// `edit`): the description's path.
fn tiny_robot(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    std::fs::write(dir.join("tiny_robot.xml"), common::robots_docs_block("<!-- tiny_robot.xml -->")).unwrap();
    let path = dir.join("tiny_robot.toml");
    std::fs::write(&path, edit(common::robots_docs_block("# tiny_robot.toml"))).unwrap();
    path
}

#[test]
fn the_docs_example_robot_runs_an_episode() {
    let dir = tempfile::tempdir().unwrap();
    let robot = RobotSpec::load(tiny_robot(dir.path(), |s| s).to_str().unwrap()).unwrap();
    assert_eq!(robot.name, "tiny");
    assert_eq!(robot.base_kind, BaseKind::Holonomic);
    let out = dir.path().join("ep");
    let opts = common::small_options(robot, Method::Focus, &out, &["nbvs=2".to_string()]);
    let r = episode::run(&opts, &mut Quiet, &AtomicBool::new(false)).unwrap();
    assert_eq!(r.robot, "tiny");
    assert_eq!(r.steps.len(), 3, "the initial view and two NBVs");
    assert!(r.coverage > r.steps[0].coverage, "the robot's moves added to the map: {:?}", r.steps);
    assert_eq!(r.robot_obstacle_contacts, 0);
    let converged = r.terminations.get("converged").copied().unwrap_or(0);
    assert!(converged >= 1, "segments: {:?}", r.terminations);
    assert!(out.join("result.json").is_file() && out.join("map.bt").is_file());
}

/// The differential base's row holds in MuJoCo: the base's measured
/// sideways velocity stays below 1 mm/s at every control step of a motion
/// towards a view 20 deg round the ring, where the same robot with a
/// holonomic base moves sideways.
/// The docs' robot's view 20 deg round the ring from home, looking at the axis.
fn view_20_deg_round_the_ring() -> Task {
    let a = 20f64.to_radians();
    let position = Point3::new(3.0 * a.cos(), 3.0 * a.sin(), 0.7);
    Task { position, direction: -position.coords.xy().push(0.0).normalize(), focus: None }
}

#[test]
fn a_differential_base_never_moves_sideways() {
    let dir = tempfile::tempdir().unwrap();
    let differential = |s: String| s.replace("kind = \"holonomic\"", "kind = \"differential\"");
    let spec = RobotSpec::load(tiny_robot(dir.path(), differential).to_str().unwrap()).unwrap();
    assert_eq!(spec.base_kind, BaseKind::Differential);
    let Motion { cfg, mut scene, robot, controller, watch } = motion_of(&spec, &[], None, |_| ());
    let mut task = view_20_deg_round_the_ring();
    let limits = focusnbv::motion::MotionLimits { time_limit_s: 120.0, ..cfg.motion };
    let start = robot.camera_pose(&scene).position;
    let (mut worst, mut steps) = (0.0f64, 0);
    let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &limits, &watch, |scene, _, _| {
        let qvel = scene.data.qvel();
        let v = [qvel[robot.dof_adr[0]], qvel[robot.dof_adr[1]]];
        let yaw = robot.q(scene)[2];
        worst = worst.max(sideways_velocity(yaw, &v).abs());
        steps += 1;
        Ok(())
    })
    .unwrap();
    assert!(steps > 20, "{steps} control steps");
    assert!(worst < 1e-3, "sideways base velocity up to {worst} m/s");
    // the view lies sideways of the base: the steering turns it, drives and
    // parks it (without it: stalled 1.13 m short, its base against the cylinder)
    assert!(stats.converged, "{:?} {:.3} m short", stats.termination, stats.final_position_error_m);
    let end = robot.camera_pose(&scene).position;
    assert!((end - start).norm() > 0.1, "the camera moved: {start} -> {end}");
    // the same task with the holonomic base moves sideways: the row is what held it
    let holo = RobotSpec::load(tiny_robot(dir.path(), |s| s).to_str().unwrap()).unwrap();
    let Motion { mut scene, robot, controller, .. } = motion_of(&holo, &[], None, |_| ());
    let mut task = view_20_deg_round_the_ring();
    let mut sideways = 0.0f64;
    motion::drive(&mut scene, &robot, &controller, &mut task, &limits, &watch, |scene, _, _| {
        let qvel = scene.data.qvel();
        let yaw = robot.q(scene)[2];
        sideways = sideways.max(sideways_velocity(yaw, &[qvel[robot.dof_adr[0]], qvel[robot.dof_adr[1]]]).abs());
        Ok(())
    })
    .unwrap();
    assert!(sideways > 0.01, "a holonomic base moves sideways on the same task ({sideways} m/s)");
}

/// TIAGo (differential) goes round the cluttered scene to the view across
/// the object: its grid's way leaves the corridor between the forbidden
/// cylinder and the obstacles where an obstacle narrows it below the robot's
/// reach (the cylinder at 140 deg), outside the obstacles and back, never
/// sideways; and it parks at a view between two of them. (Before the way:
/// stopped at the first obstacle, 3.9 m short.)
#[test]
fn tiago_goes_round_the_clutter_and_never_sideways() {
    let obstacles = focusnbv::sim::scene::cluttered();
    let spec = RobotSpec::load("tiago").unwrap();
    for (deg, outside) in [(180.0f64, true), (60.0, false)] {
        let Motion { cfg, mut scene, robot, controller, watch } = motion_of(&spec, &obstacles, None, |_| ());
        let a = deg.to_radians();
        let position = Point3::new(3.0 * a.cos(), 3.0 * a.sin(), spec.view_height_m);
        let mut task = Task { position, direction: -position.coords.xy().push(0.0).normalize(), focus: None };
        let (mut sideways, mut farthest) = (0.0f64, 0.0f64);
        let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &cfg.motion, &watch, |scene, _, _| {
            let (qvel, q) = (scene.data.qvel(), robot.q(scene));
            sideways = sideways.max(sideways_velocity(q[2], &[qvel[robot.dof_adr[0]], qvel[robot.dof_adr[1]]]).abs());
            farthest = farthest.max(q[0].hypot(q[1]));
            Ok(())
        })
        .unwrap();
        assert!(stats.converged, "{deg} deg: {:?} {:.3} m short", stats.termination, stats.final_position_error_m);
        assert_eq!(stats.robot_obstacle_contacts, 0, "{deg} deg: {:?}", stats.contact_pairs);
        assert!(sideways < 1e-3, "{deg} deg: sideways base velocity up to {sideways} m/s");
        // the obstacles' inner edges are 3.7-3.8 m from the axis, their outer 4.2-4.4 m
        assert_eq!(farthest > 4.4, outside, "{deg} deg: the base went {farthest:.2} m out");
    }
}

/// TIAGo's focus point, the first that the focus method's chair episode
/// computes, lies beside and behind a base that leaves home for the view
/// across the object round the forbidden cylinder: its head (pan +-75 deg)
/// cannot keep it in view all the way. The visibility rows act through the
/// head alone (a differential base's heading is its way's), so the base goes
/// its way and converges; whole-body rows turned the base towards the point
/// and held it there (stalled 6.0 m short after 53 s). Where the head can
/// reach, its rows keep the point in view longer than no rows do.
#[test]
fn tiago_keeps_a_focus_point_with_its_head_and_goes_its_way() {
    let spec = RobotSpec::load("tiago").unwrap();
    let focus = Point3::new(2.146, 0.741, 2.643);
    let mut in_view = vec![];
    for visibility in [true, false] {
        let Motion { cfg, mut scene, robot, controller, watch } =
            motion_of(&spec, &[], None, |c| c.constraints.visibility = visibility);
        let (hfov, vfov) = (cfg.camera.hfov_deg().to_radians(), cfg.camera.vfov_deg.to_radians());
        let position = Point3::new(-3.0, 0.0, spec.view_height_m);
        let mut task = Task { position, direction: nalgebra::Vector3::x(), focus: Some(focus) };
        let (mut steps, mut seen) = (0usize, 0usize);
        let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &cfg.motion, &watch, |scene, _, _| {
            let (d, _) = visibility_distances(&robot.state(scene), &focus, hfov, vfov, 0.0);
            steps += 1;
            seen += usize::from(d.iter().all(|&v| v >= 0.0));
            Ok(())
        })
        .unwrap();
        assert!(
            stats.converged,
            "visibility {visibility}: {:?} {:.3} m short",
            stats.termination, stats.final_position_error_m
        );
        in_view.push(seen as f64 / steps as f64);
    }
    assert!(in_view[0] > in_view[1] + 0.1, "in view with the head's rows {:.2}, without {:.2}", in_view[0], in_view[1]);
}

/// TIAGo chained through the clutter: a view next to the cylinder at 140 deg
/// ended with the base heading along the ring inside the way's circle and an
/// elbow's sphere on the forbidden cylinder. The way to the next view (144
/// deg) asks a clockwise turn on the spot, which swings that sphere inwards:
/// the forbidden row held it (0.01 of the 0.1 rad/s asked), the base crept
/// backwards along the ring and wedged at the box at 95 deg, 2.37 m short.
/// The held turn is told and taken the other way round: the base turns
/// counterclockwise and drives on to the view's side of the cylinder.
#[test]
fn tiago_turns_the_other_way_where_the_shorter_turn_is_held() {
    let obstacles = focusnbv::sim::scene::cluttered();
    let spec = RobotSpec::load("tiago").unwrap();
    let start = [-1.9754, 2.3652, 3.8421, 0.1135, 1.1242, 0.0];
    let Motion { cfg, mut scene, robot, controller, watch } = motion_of(&spec, &obstacles, Some(&start), |_| ());
    let position = Point3::new(-2.4271, 1.7634, spec.view_height_m);
    let mut task = Task { position, direction: nalgebra::Vector3::new(0.8090, -0.5878, 0.0), focus: None };
    let mut least_deg = f64::INFINITY;
    let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &cfg.motion, &watch, |scene, _, _| {
        let q = robot.q(scene);
        least_deg = least_deg.min(q[1].atan2(q[0]).to_degrees());
        Ok(())
    })
    .unwrap();
    assert_eq!(stats.robot_obstacle_contacts, 0, "{:?}", stats.contact_pairs);
    assert!(least_deg > 125.0, "the base went back along the ring to {least_deg:.1} deg");
    assert!(stats.final_position_error_m < 0.2, "{:?} {:.3} m short", stats.termination, stats.final_position_error_m);
}

#[test]
fn the_built_in_descriptions_load_and_resolve() {
    for name in focusnbv::robot::description::builtin_names() {
        // by a path relative to the working folder (the crate's): the models'
        // meshes are found all the same
        let spec = RobotSpec::load(&format!("models/robots/{name}.toml")).unwrap();
        let cfg = focusnbv::episode::LoadedConfig::load(None, &[]).unwrap().for_robot(&spec).unwrap().config;
        let (_, robot) = motion::robot_scene(&spec, &[], cfg.camera, None).unwrap();
        assert_eq!(robot.n, 3 + spec.arm_joints.len(), "{name}");
    }
    let e = RobotSpec::load("wheelie").unwrap_err().to_string();
    assert!(e.contains("unknown robot 'wheelie'") && e.contains("wheeled") && e.contains("b1_z1"), "{e}");
    let e = RobotSpec::load("no/such/robot.toml").unwrap_err().to_string();
    assert!(e.contains("no such description file"), "{e}");
}

/// Reads the description at `path` and resolves it in a scene of its robot.
fn load_and_resolve(path: &Path) -> focusnbv::Result<()> {
    let spec = RobotSpec::load(path.to_str().unwrap())?;
    let cfg = focusnbv::episode::LoadedConfig::load(None, &[])?.for_robot(&spec)?.config;
    motion::robot_scene(&spec, &[], cfg.camera, None).map(|_| ())
}

/// A description error: the message of loading and resolving the docs'
/// robot with `from` replaced by `to` in its description.
fn error_with(from: &str, to: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = tiny_robot(dir.path(), |s| {
        assert!(s.contains(from), "the docs' example has no {from}");
        s.replacen(from, to, 1)
    });
    let m = load_and_resolve(&path).expect_err(&format!("{from} -> {to} was accepted")).to_string();
    assert!(m.contains("tiny_robot.toml"), "the error does not name the description: {m}");
    m
}

#[test]
fn bad_descriptions_name_the_file_the_field_and_what_the_model_has() {
    let m = error_with("\"lift\", \"pan\"", "\"lfit\", \"pan\"");
    assert!(m.contains("arm.joints") && m.contains("'lfit'") && m.contains("nearest joints in the model: lift"), "{m}");
    let m = error_with("joints = [\"x\", \"y\", \"yaw\"]", "joints = [\"x\", \"yaw\", \"y\"]");
    assert!(m.contains("base.joints") && m.contains("'yaw'") && m.contains("slide"), "{m}");
    let m = error_with("joints = [\"x\", \"y\", \"yaw\"]", "joints = [\"y\", \"x\", \"yaw\"]");
    assert!(m.contains("base.joints") && m.contains("world axis"), "{m}");
    let m = error_with("body = \"head\"  ", "body = \"chassis_top\"  ");
    assert!(m.contains("camera.body") && m.contains("'chassis_top'"), "{m}");
    // a camera on the torso is not moved by the head's joints
    let m = error_with("body = \"head\"  ", "body = \"torso\"  ");
    assert!(m.contains("not moved by the controlled joint 'pan'"), "{m}");
    let m = error_with("radius = 0.12", "radius = 0.0");
    assert!(m.contains("camera.sphere.radius") && m.contains("> 0"), "{m}");
    let m = error_with("offset = [0.05, 0.0, 0.0], radius", "offset = [0.05, 0.0, 0.0], site = \"tip\", radius");
    assert!(m.contains("camera.sphere"), "{m}");
    let m = error_with(
        "home = [0.15, 0.0, 0.0]",
        "home = [0.15, 0.0, 0.0]\nlimits = [[0.0, 0.4], [1.0, -1.0], [-1.0, 1.0]]",
    );
    assert!(m.contains("arm.limits") && m.contains("'pan'") && m.contains("lower < upper"), "{m}");
    let m = error_with("home = [0.15, 0.0, 0.0]", "home = [0.6, 0.0, 0.0]");
    assert!(m.contains("arm.home") && m.contains("'lift'") && m.contains("outside its limits"), "{m}");
    let m = error_with("kv = [400.0, 5.0, 5.0]\n", "");
    assert!(m.contains("'lift' has no actuator") && m.contains("arm.kv"), "{m}");
    let m = error_with("spheres = [{ body = \"base\"", "spheres = [{ body = \"head\"");
    assert!(m.contains("base.spheres[0]") && m.contains("moves with the arm joint"), "{m}");
    let m = error_with("kind = \"holonomic\"", "kind = \"tracked\"");
    assert!(m.contains("kind") && m.contains("holonomic"), "{m}");
    let m = error_with("[defaults.controller]", "[defaults.controler]");
    assert!(m.contains("defaults") && m.contains("controler"), "{m}");
    let m = error_with("kind = \"holonomic\"", "kind = \"legged\"");
    assert!(m.contains("[gait]"), "{m}");
    let m = error_with("view_height_m = 0.7", "view_height_m = 0.7\ncolour = \"red\"");
    assert!(m.contains("colour"), "{m}");
    let m = error_with("home = [3.5, 0.0,", "home = [3500.0, 0.0,");
    assert!(m.contains("base.home") && m.contains("within 50 m"), "{m}");
    let hold = |h: &str| error_with("[defaults.controller]", &format!("[hold]\n{h}\n\n[defaults.controller]"));
    let m = hold("joints = [\"tilt\"]\npositions = [0.3]\nstiffness = 50.0");
    assert!(m.contains("hold.joints") && m.contains("'tilt' is driven already"), "{m}");
    let m = hold("joints = [\"tlit\"]\npositions = [0.3]\nstiffness = 50.0");
    assert!(m.contains("hold.joints") && m.contains("'tlit'") && m.contains("tilt"), "{m}");
    let m = hold("joints = [\"tlit\"]\npositions = [0.3, 0.1]\nstiffness = 50.0");
    assert!(m.contains("hold.positions has 2 values"), "{m}");
    let m = hold("joints = [\"tlit\"]\npositions = [0.3]\nstiffness = 0.0");
    assert!(m.contains("hold.stiffness = 0"), "{m}");
}

/// A joint outside the chain is held at its pose by its spring: the docs'
/// robot with its head's tilt held instead of controlled.
#[test]
fn a_held_joint_stays_at_its_pose_while_the_robot_moves() {
    let dir = tempfile::tempdir().unwrap();
    let held = |s: String| {
        s.replace("joints = [\"lift\", \"pan\", \"tilt\"]", "joints = [\"lift\", \"pan\"]")
            .replace("home = [0.15, 0.0, 0.0]", "home = [0.15, 0.0]")
            .replace("kv = [400.0, 5.0, 5.0]", "kv = [400.0, 5.0]")
            .replace(
                "[defaults.controller]",
                "[hold]\njoints = [\"tilt\"]\npositions = [0.3]\nstiffness = 50.0\ndamping = 2.0\n\n[defaults.controller]",
            )
    };
    let spec = RobotSpec::load(tiny_robot(dir.path(), held).to_str().unwrap()).unwrap();
    let cfg = focusnbv::episode::LoadedConfig::load(None, &[]).unwrap().for_robot(&spec).unwrap().config;
    let (mut scene, robot) = motion::robot_scene(&spec, &[], cfg.camera, None).unwrap();
    let j = scene.model.name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_JOINT, "tilt").unwrap();
    let tilt = scene.model.jnt_qposadr()[j] as usize;
    assert!((scene.data.qpos()[tilt] - 0.3).abs() < 1e-12, "home puts the held joint at its pose");
    let controller = motion::controller_for(&robot, cfg.controller, vec![], &cfg.camera).unwrap();
    let mut task = view_20_deg_round_the_ring();
    let limits = focusnbv::motion::MotionLimits { time_limit_s: 10.0, ..cfg.motion };
    let watch = Watch::new(&scene, 0);
    let mut worst = 0.0f64;
    motion::drive(&mut scene, &robot, &controller, &mut task, &limits, &watch, |scene, _, _| {
        worst = worst.max((scene.data.qpos()[tilt] - 0.3).abs());
        Ok(())
    })
    .unwrap();
    assert!(worst < 0.02, "the held tilt moved {worst} rad from its pose");
}

/// A scene with a built-in robot: marking the robot's geoms changes nothing
/// in the built-in models (they are written that way), and the docs' robot's
/// geoms end up in the robot's group (the depth camera does not render them).
#[test]
fn the_robots_geoms_are_the_robots_group_whatever_the_model_says() {
    let dir = tempfile::tempdir().unwrap();
    let spec = RobotSpec::load(tiny_robot(dir.path(), |s| s).to_str().unwrap()).unwrap();
    let cfg = focusnbv::episode::LoadedConfig::load(None, &[]).unwrap().for_robot(&spec).unwrap().config;
    let (scene, _) = motion::robot_scene(&spec, &[], cfg.camera, None).unwrap();
    let m = &*scene.model;
    for name in ["chassis", "mast", "neck", "head_box"] {
        let g = m.name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_GEOM, name).unwrap();
        assert_eq!(m.geom_group()[g] as usize, focusnbv::sim::scene::ROBOT_GEOM_GROUP, "{name}");
        assert_eq!((m.geom_contype()[g], m.geom_conaffinity()[g]), (2, 1), "{name}");
    }
}

/// A view above what the camera can reach is unreachable with the reason,
/// never a stall; the same robot reaches a view at its own height.
#[test]
fn a_view_out_of_the_cameras_reach_is_unreachable_not_a_stall() {
    let dir = tempfile::tempdir().unwrap();
    let spec = RobotSpec::load(tiny_robot(dir.path(), |s| s).to_str().unwrap()).unwrap();
    let opts = focusnbv::bench::SweepOptions { every: 100, ..Default::default() };
    let rows = focusnbv::bench::sweep(&spec, vec![], opts, &["views.height_m=1.3".into()], |_| {}).unwrap();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r.termination, focusnbv::motion::Termination::Unreachable, "{r:?}");
        let why = r.unreachable.as_deref().unwrap();
        assert!(why.contains("the view is at 1.300 m") && why.contains("the camera reaches"), "{why}");
    }
    let rows = focusnbv::bench::sweep(&spec, vec![], opts, &[], |_| {}).unwrap();
    assert!(rows.iter().all(|r| r.termination == focusnbv::motion::Termination::Converged), "{rows:?}");
}

/// The paper's Unitree B1 + Z1 from their own MJCF (robosuite_models 1.0.0,
/// fetched by `make setup`): the B1's free joint gives way to the planar
/// base and the trunk's joints, the Z1 sits on the B1's mount, focusnbv's
/// servos replace both models' torque motors, the meshes are drawn and the
/// collision geoms kept out of the pictures; a one-NBV episode runs.
#[test]
fn the_papers_b1_z1_is_assembled_from_its_own_models_and_runs() {
    use mujoco_rs::prelude::{MjtBias, MjtJoint, MjtObjBase, MjtTrn};
    let spec = RobotSpec::load("b1_z1").unwrap();
    let cfg = focusnbv::episode::LoadedConfig::load(None, &[]).unwrap().for_robot(&spec).unwrap().config;
    let (mut scene, robot) = motion::robot_scene(&spec, &[], cfg.camera, None).unwrap();
    let m = scene.model.clone();
    let njnt = m.ffi().njnt as usize;
    assert!((0..njnt).all(|j| m.jnt_type()[j] != MjtJoint::mjJNT_FREE), "no free joint is left");
    assert_eq!(m.ffi().nq, 3 + 3 + 6 + 12, "base, trunk, Z1 and legs");
    let servo_of = |joint: &str| -> Vec<String> {
        let j = m.name_to_id(MjtObjBase::mjOBJ_JOINT, joint).unwrap_or_else(|| panic!("no joint {joint}"));
        (0..m.ffi().nu as usize)
            .filter(|&a| m.actuator_trntype()[a] == MjtTrn::mjTRN_JOINT && m.actuator_trnid()[a][0] as usize == j)
            .map(|a| {
                assert_eq!(m.actuator_biastype()[a], MjtBias::mjBIAS_AFFINE, "{joint}: a servo, not a motor");
                m.id_to_name(MjtObjBase::mjOBJ_ACTUATOR, a).unwrap().to_string()
            })
            .collect()
    };
    for j in spec.base_joints.iter().chain(&spec.arm_joints) {
        assert_eq!(servo_of(j), [format!("{j}_vel_added")], "{j}");
    }
    for j in spec.gait.as_ref().unwrap().joints() {
        assert_eq!(servo_of(j), [format!("{j}_pos_added")], "{j}");
    }
    assert_eq!(m.ffi().nu as usize, 3 + 6 + 3 + 12, "the models' 18 torque motors are gone");
    // drawn with the models' meshes where a picture needs them, collided with
    // their collision geoms
    let geoms = |m: &mujoco_rs::prelude::MjModel| {
        let ngeom = m.ffi().ngeom as usize;
        let group = |g: usize| m.geom_group()[g] as usize;
        let colliding: Vec<usize> = (0..ngeom).filter(|&g| m.geom_contype()[g] == 2).collect();
        let meshes = (0..ngeom)
            .filter(|&g| m.geom_contype()[g] == 0 && group(g) == focusnbv::sim::scene::ROBOT_GEOM_GROUP)
            .count();
        // out of the pictures where the meshes draw the robot
        let hidden = if meshes > 0 {
            focusnbv::sim::scene::ROBOT_COLLISION_GROUP
        } else {
            focusnbv::sim::scene::ROBOT_GEOM_GROUP
        };
        assert!(colliding.iter().all(|&g| group(g) == hidden));
        (meshes, colliding.len())
    };
    // the B1's box, 4 x 4 leg primitives and the Z1's 7 collision meshes
    assert_eq!(geoms(&m), (0, 1 + 16 + 7), "visual and colliding geoms without a picture");
    let object = focusnbv::sim::objects::Object { name: "none".into(), parts: vec![] };
    let with_visuals = focusnbv::sim::scene::SceneSpec {
        object: &object,
        robot: Some(&spec),
        obstacles: vec![],
        camera: cfg.camera,
        scan_rig: false,
        robot_visuals: true,
    };
    let drawn = focusnbv::sim::scene::Scene::build(&with_visuals).unwrap();
    // and the B1's trunk and 4 x 3 leg meshes, the Z1's 7
    assert_eq!(geoms(&drawn.model), (1 + 12 + 7, 1 + 16 + 7), "visual and colliding geoms");
    // gravity compensation on every body of the robot
    let base = m.name_to_id(MjtObjBase::mjOBJ_BODY, "base").unwrap();
    let robot_bodies: Vec<usize> =
        (1..m.ffi().nbody as usize).filter(|&b| m.body_rootid()[b] as usize == base).collect();
    assert!(robot_bodies.len() > 20 && robot_bodies.iter().all(|&b| m.body_gravcomp()[b] == 1.0));
    // at home: the camera above the trunk, behind the object's axis, looking at it
    robot.set_home(&mut scene);
    let c = robot.camera_pose(&scene);
    assert!((0.85..0.95).contains(&c.position.z) && c.optical_axis().x < -0.99, "{c:?}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ep");
    // the view behind the object takes the trotting robot 100 s; its meshes stay out of an overview
    let sets = ["nbvs=1", "motion.time_limit_s=150", "log.overview=off"].map(String::from);
    let opts = common::small_options(spec, Method::Focus, &out, &sets);
    let r = episode::run(&opts, &mut Quiet, &AtomicBool::new(false)).unwrap();
    assert_eq!((r.robot.as_str(), r.steps.len()), ("b1_z1", 2));
    assert!(r.coverage > r.steps[0].coverage, "{:?}", r.steps);
    assert_eq!(r.robot_obstacle_contacts, 0);
    assert_eq!(r.terminations.get("converged").copied(), Some(1), "{:?}", r.terminations);
    // with its visual meshes (an overview draws them): the same episode
    let drawn = dir.path().join("drawn");
    let sets = ["nbvs=1", "motion.time_limit_s=150", "log.overview_period_s=60"].map(String::from);
    let opts = common::small_options(RobotSpec::load("b1_z1").unwrap(), Method::Focus, &drawn, &sets);
    episode::run(&opts, &mut Quiet, &AtomicBool::new(false)).unwrap();
    let map = |d: &Path| std::fs::read(d.join("map.bt")).unwrap();
    assert!(map(&out) == map(&drawn), "the visual meshes changed the episode");
    let strip = |d: &Path| {
        let mut v = common::result_without_wall_times(d, &[&["config", "log"]]);
        v.as_object_mut().unwrap().remove("video");
        v
    };
    assert_eq!(strip(&out), strip(&drawn));
}

/// `models/robots/b1_z1.toml` with its model paths made absolute and `from`
/// replaced by `to`: the message of loading and resolving it.
fn b1_z1_error_with(from: &str, to: &str) -> String {
    let builtin = focusnbv::robot::description::builtin_dir();
    let text = std::fs::read_to_string(builtin.join("b1_z1.toml")).unwrap();
    let text = text.replace("\"../thirdparty/", &format!("\"{}/../thirdparty/", builtin.display()));
    assert!(text.contains(from), "b1_z1.toml has no {from}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("b1_z1.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let m = load_and_resolve(&path).expect_err(&format!("{from} -> {to} was accepted")).to_string();
    assert!(m.contains("b1_z1.toml"), "the error does not name the description: {m}");
    m
}

#[test]
fn bad_compositions_name_the_field_and_what_the_models_have() {
    let m = b1_z1_error_with("to = \"support\"", "to = \"suport\"");
    assert!(m.contains("attach[0].to") && m.contains("'suport'") && m.contains("support"), "{m}");
    let m = b1_z1_error_with("body = \"base\"       # the Z1", "body = \"bse\"       # the Z1");
    assert!(m.contains("attach[0].body") && m.contains("'bse'") && m.contains("nearest: base"), "{m}");
    let m = b1_z1_error_with("prefix = \"z1_\"", "prefix = \"\"");
    // without its prefix the Z1's names are its own: the description's are not there
    assert!(m.contains("camera.body") && m.contains("'z1_link6'") && m.contains("nearest: link6"), "{m}");
    let m = b1_z1_error_with("body = \"base\"       # the B1", "body = \"FL_hip\"       # the B1");
    assert!(m.contains("base.body") && m.contains("'FL_hip'") && m.contains("free joint"), "{m}");
    let m = b1_z1_error_with("height_m = 0.588", "");
    assert!(m.contains("base") && m.contains("height_m"), "{m}");
    let m = b1_z1_error_with("trunk_gains = [[20000.0, 1000.0], [5000.0, 200.0], [8000.0, 400.0]]", "");
    assert!(m.contains("gait.trunk_gains"), "{m}");
    let m = b1_z1_error_with("leg_gains = [300.0, 10.0]", "leg_gains = [300.0, -10.0]");
    assert!(m.contains("gait.leg_gains") && m.contains("positive"), "{m}");
    let m = b1_z1_error_with("joints = [\"base_x\"", "joints = [\"FL_hip_leg_joint\"");
    assert!(m.contains("base.body") && m.contains("already has a joint named 'FL_hip_leg_joint'"), "{m}");
    let m = b1_z1_error_with("prefix = \"z1_\"", "prefix = \"z1\\u0000\"");
    assert!(m.contains("attach[0].prefix") && m.contains("NUL"), "{m}");
    let m = b1_z1_error_with("robots/z1/robot.xml", "robots/z2/robot.xml");
    assert!(m.contains("attach[0].model") && m.contains("make setup"), "{m}");
}

/// A model whose base has no joint at all (as robosuite ships its robots
/// without their bases): `base.body` gives it the planar joints, and the
/// docs' robot built that way reaches the view 20 deg round the ring as the
/// one with its own joints does.
#[test]
fn a_base_body_without_joints_gets_the_planar_joints() {
    let dir = tempfile::tempdir().unwrap();
    let joints = "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>\n      <joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>\n      <joint name=\"yaw\" type=\"hinge\" axis=\"0 0 1\"/>\n";
    let xml = common::robots_docs_block("<!-- tiny_robot.xml -->");
    assert!(xml.contains(joints), "the docs' robot's base joints");
    std::fs::write(dir.path().join("tiny_robot.xml"), xml.replace(joints, "")).unwrap();
    let toml = common::robots_docs_block("# tiny_robot.toml").replacen(
        "joints = [\"x\", \"y\", \"yaw\"]",
        "joints = [\"x\", \"y\", \"yaw\"]\nbody = \"base\"\nheight_m = 0.15",
        1,
    );
    let path = dir.path().join("tiny_robot.toml");
    std::fs::write(&path, toml).unwrap();
    let spec = RobotSpec::load(path.to_str().unwrap()).unwrap();
    let cfg = focusnbv::episode::LoadedConfig::load(None, &[]).unwrap().for_robot(&spec).unwrap().config;
    let (mut scene, robot) = motion::robot_scene(&spec, &[], cfg.camera, None).unwrap();
    assert_eq!(robot.n, 6);
    let controller = motion::controller_for(&robot, cfg.controller, vec![], &cfg.camera).unwrap();
    let mut task = view_20_deg_round_the_ring();
    let limits = focusnbv::motion::MotionLimits { time_limit_s: 60.0, ..cfg.motion };
    let watch = Watch::new(&scene, 0);
    let stats = motion::drive(&mut scene, &robot, &controller, &mut task, &limits, &watch, |_, _, _| Ok(())).unwrap();
    assert_eq!(stats.termination, focusnbv::motion::Termination::Converged, "{stats:?}");
    assert!((robot.camera_pose(&scene).position - task.position).norm() < 0.02);
}
