//! Scene assembly: robot + object + obstacles + floor + lights (+ a free
//! "scan rig" camera for teleported scans), composed into one MuJoCo model.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use mujoco_rs::prelude::*;

use crate::config::CameraConfig;
use crate::error::{Error, Result};
use mujoco_rs::wrappers::mj_editing::MjSpec;

use crate::robot::RobotSpec;
use crate::sim::objects::Object;
use crate::sim::robot_model::robot_spec;

/// Geom group of robot geoms: not rendered into depth images.
pub const ROBOT_GEOM_GROUP: usize = 2;
/// Geom group of a robot's colliding geoms where its model draws itself with
/// separate visual meshes: rendered by neither the depth camera nor the
/// overview (nor, by default, MuJoCo's viewer).
pub const ROBOT_COLLISION_GROUP: usize = 3;

/// Whether geom group `g` holds robot geoms.
pub fn is_robot_group(g: i32) -> bool {
    g == ROBOT_GEOM_GROUP as i32 || g == ROBOT_COLLISION_GROUP as i32
}

/// Name of the mocap body that carries the teleportable camera used by `scan`.
pub const SCAN_RIG_BODY: &str = "scan_rig";
/// Name of the scan rig's camera.
pub const SCAN_CAMERA: &str = "scan_camera";

/// A static obstacle (a box or a vertical cylinder standing on the floor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    /// A box.
    Box {
        /// Centre (m); a box stands on the floor, so z is half its height.
        center: [f64; 3],
        /// Half extents along its own axes (m).
        half: [f64; 3],
        /// Rotation about the vertical (rad).
        yaw_rad: f64,
    },
    /// A vertical cylinder from the floor up.
    Cylinder {
        /// Axis position x, y (m).
        center_xy: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
}

/// What goes into a scene.
#[derive(Debug, Clone)]
pub struct SceneSpec<'a> {
    /// The object to reconstruct.
    pub object: &'a Object,
    /// The robot, if any.
    pub robot: Option<&'a RobotSpec>,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The depth camera's settings: its vertical FoV goes to the robot's and the
    /// rig's cameras, its image size to the offscreen buffer (at least 640 x 480).
    pub camera: CameraConfig,
    /// Adds the teleportable scan camera.
    pub scan_rig: bool,
    /// Compiles the robot's visual-only meshes, which only the overview
    /// draws: without them a model with detailed meshes loads in a fraction
    /// of the time, and simulates and senses the same.
    pub robot_visuals: bool,
}

/// The directory of the MJCF models (`models/` of the source tree, or
/// `FOCUSNBV_MODELS` when set).
pub fn models_dir() -> PathBuf {
    if let Ok(d) = std::env::var("FOCUSNBV_MODELS") {
        return PathBuf::from(d);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models")
}

fn obstacle_geoms(obstacles: &[Obstacle]) -> String {
    let mut s = String::new();
    for (i, o) in obstacles.iter().enumerate() {
        let _ = match o {
            Obstacle::Box { center: c, half: h, yaw_rad } => writeln!(
                s,
                "<geom name=\"obstacle_{i}\" type=\"box\" size=\"{} {} {}\" pos=\"{} {} {}\" quat=\"{} 0 0 {}\" \
                 contype=\"1\" conaffinity=\"2\" group=\"0\" rgba=\"0.45 0.5 0.6 1\"/>",
                h[0],
                h[1],
                h[2],
                c[0],
                c[1],
                c[2],
                (yaw_rad / 2.0).cos(),
                (yaw_rad / 2.0).sin()
            ),
            Obstacle::Cylinder { center_xy: c, radius, height } => writeln!(
                s,
                "<geom name=\"obstacle_{i}\" type=\"cylinder\" size=\"{radius} {}\" pos=\"{} {} {}\" \
                 contype=\"1\" conaffinity=\"2\" group=\"0\" rgba=\"0.45 0.5 0.6 1\"/>",
                height / 2.0,
                c[0],
                c[1],
                height / 2.0
            ),
        };
    }
    s
}

/// The scene without its robot as MJCF text: the robot is attached to its
/// world by [`Scene::build`] (and by an exported file's `<attach>`).
pub fn scene_xml(spec: &SceneSpec) -> Result<String> {
    scene_xml_with(spec, "")
}

/// The scene's MJCF with `robot` (MJCF elements) at the end of its world body.
fn scene_xml_with(spec: &SceneSpec, robot: &str) -> Result<String> {
    spec.camera.validate()?;
    let (w, h) = (spec.camera.width.max(640), spec.camera.height.max(480));
    let rig = if spec.scan_rig {
        format!(
            "<body name=\"{SCAN_RIG_BODY}\" mocap=\"true\" pos=\"3 0 0.45\">\
             <camera name=\"{SCAN_CAMERA}\" fovy=\"{}\"/></body>",
            spec.camera.vfov_deg
        )
    } else {
        String::new()
    };
    // Everything the scene writes is unit-free (quaternions); the robot's
    // model keeps its own compiler settings when it is attached.
    // Depth is rendered with near = znear * extent and far = zfar * extent:
    // extent 1 gives a 1 cm near plane and a 50 m far plane.
    Ok(format!(
        r#"<mujoco model="focusnbv_scene">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast"/>
  <statistic extent="1" center="0 0 1"/>
  <visual>
    <global offwidth="{w}" offheight="{h}"/>
    <quality offsamples="0" shadowsize="0"/>
    <map znear="0.01" zfar="50"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>
  <asset>
{assets}  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 8" dir="0 0 -1" castshadow="false"/>
    <geom name="floor" type="plane" size="30 30 0.1" contype="0" conaffinity="0" rgba="0.55 0.55 0.55 1"/>
{object}{obstacles}    {rig}
{robot}  </worldbody>
</mujoco>
"#,
        assets = spec.object.mjcf_assets(),
        object = spec.object.mjcf_geoms(),
        obstacles = obstacle_geoms(&spec.obstacles),
    ))
}

/// The scene's MJCF as a spec.
fn parse_scene(xml: &str) -> Result<MjSpec> {
    MjSpec::from_xml_string(xml).map_err(|e| Error::Mujoco(format!("scene does not parse: {e}")))
}

/// The robot of `spec` (`r`) assembled for `scene`, whose options it takes
/// (MuJoCo, and its viewer, would warn about each difference).
fn robot_in(scene: &MjSpec, spec: &SceneSpec, r: &RobotSpec, visuals: bool) -> Result<MjSpec> {
    let mut robot = robot_spec(r, spec.camera.vfov_deg, visuals)?;
    *robot.option_mut() = scene.option().clone();
    Ok(robot)
}

/// The robot's root body in its assembled model: the body of its first base joint's tree.
fn robot_root(robot: &mut MjSpec, r: &RobotSpec) -> Result<String> {
    let model = robot.compile().map_err(|e| {
        r.error("model", format!("the robot's model ({}) does not compile in MuJoCo: {e}", r.model.display()))
    })?;
    let Some(j) = model.name_to_id(MjtObjBase::mjOBJ_JOINT, &r.base_joints[0]) else {
        return Err(r.error("base.joints", format!("the model has no joint named '{}'", r.base_joints[0])));
    };
    let root = model.body_rootid()[model.jnt_bodyid()[j] as usize] as usize;
    Ok(model.id_to_name(MjtObjBase::mjOBJ_BODY, root).unwrap_or("").to_string())
}

/// Writes the scene of `spec` for MuJoCo's own tools (`simulate`, the
/// Python viewer): `dir/scene.xml`, the object's meshes beside it as OBJ
/// files, and a keyframe `start` holding `state`'s `qpos` (the robot at
/// home). Returns the model file.
pub fn export(spec: &SceneSpec, state: &Scene, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let robot = match spec.robot {
        Some(r) => {
            let mut robot = robot_in(&parse_scene(&scene_xml(spec)?)?, spec, r, true)?;
            let root = robot_root(&mut robot, r)?;
            let xml = robot
                .save_xml_string(1 << 24)
                .map_err(|e| Error::Mujoco(format!("cannot save the robot's model: {e}")))?;
            crate::util::write_atomic(&dir.join("robot.xml"), xml.as_bytes())?;
            format!("    <attach model=\"robot\" body=\"{root}\" prefix=\"\"/>\n")
        }
        None => String::new(),
    };
    let xml = scene_xml_with(spec, &robot)?;
    let xml = if spec.robot.is_some() {
        xml.replacen("  <asset>\n", "  <asset>\n    <model name=\"robot\" file=\"robot.xml\"/>\n", 1)
    } else {
        xml
    };
    let inline = spec.object.mjcf_assets();
    let files = spec.object.mjcf_assets_in_files(dir)?;
    let xml = if inline.is_empty() { xml } else { xml.replacen(&inline, &files, 1) };
    let qpos: Vec<String> = state.data.qpos().iter().map(|v| format!("{v}")).collect();
    let key = format!("  <keyframe>\n    <key name=\"start\" qpos=\"{}\"/>\n  </keyframe>\n</mujoco>", qpos.join(" "));
    let end = xml.rfind("</mujoco>").ok_or_else(|| Error::Runtime("scene without </mujoco>".into()))?;
    let xml = format!("{}{}{}", &xml[..end], key, &xml[end + "</mujoco>".len()..]);
    let path = dir.join("scene.xml");
    crate::util::write_atomic(&path, xml.as_bytes())?;
    Ok(path)
}

/// Every geom of the robot (the bodies under the base's first joint's root
/// body) into [`ROBOT_GEOM_GROUP`], which the depth camera does not render,
/// and its colliding geoms into the robot's collision classes (contype 2,
/// conaffinity 1: with obstacles and the object, not with itself or the
/// floor), whatever the model's own groups. A model that draws itself with
/// visual-only meshes has its colliding geoms in [`ROBOT_COLLISION_GROUP`]
/// instead, out of the pictures. Returns how many values changed.
/// A model without the base joint is left as it is (the robot's resolution
/// reports the missing name).
fn mark_robot_geoms(model: &mut MjModel, robot: &RobotSpec) -> usize {
    let Some(joint) = model.name_to_id(MjtObjBase::mjOBJ_JOINT, &robot.base_joints[0]) else { return 0 };
    let root = model.body_rootid()[model.jnt_bodyid()[joint] as usize];
    let ngeom = model.ffi().ngeom as usize;
    let robot_geoms: Vec<usize> =
        (0..ngeom).filter(|&g| model.body_rootid()[model.geom_bodyid()[g] as usize] == root).collect();
    let collides = |m: &MjModel, g: usize| m.geom_contype()[g] != 0 || m.geom_conaffinity()[g] != 0;
    let visual_meshes =
        robot_geoms.iter().any(|&g| !collides(model, g) && model.geom_type()[g] as i32 == MjtGeom::mjGEOM_MESH as i32);
    let mut changed = 0;
    for &g in &robot_geoms {
        let collides = collides(model, g);
        let mut set = |v: &mut i32, to: i32| {
            changed += (*v != to) as usize;
            *v = to;
        };
        let group = if collides && visual_meshes { ROBOT_COLLISION_GROUP } else { ROBOT_GEOM_GROUP };
        set(&mut model.geom_group_mut()[g], group as i32);
        if collides {
            set(&mut model.geom_contype_mut()[g], 2);
            set(&mut model.geom_conaffinity_mut()[g], 1);
        }
    }
    changed
}

/// The scene of `spec` compiled: its MJCF with the robot's assembled model
/// attached to the world.
fn compile(spec: &SceneSpec) -> Result<MjModel> {
    let xml = scene_xml(spec)?;
    let mut scene = parse_scene(&xml)?;
    if let Some(r) = spec.robot {
        let mut robot = robot_in(&scene, spec, r, spec.robot_visuals)?;
        scene.world_body_mut().attach_by_deep_copy(&mut robot, "", "").map_err(|e| {
            r.error("model", format!("MuJoCo refuses to attach the robot ({}) to the scene: {e}", r.model.display()))
        })?;
    }
    scene.compile().map_err(|e| match spec.robot {
        Some(r) => Error::input_file(
            &r.description,
            format!("the scene with this robot (model {}) does not load: {e}", r.model.display()),
        ),
        None => Error::Mujoco(format!("scene does not load: {e}")),
    })
}

/// A loaded scene: the MuJoCo model and its data.
pub struct Scene {
    /// The compiled MuJoCo model.
    pub model: Rc<MjModel>,
    /// The simulation state.
    pub data: MjData<Rc<MjModel>>,
}

impl Scene {
    /// Composes and loads the scene of `spec`, kinematics computed.
    pub fn build(spec: &SceneSpec) -> Result<Self> {
        let mut model = compile(spec)?;
        if let Some(r) = spec.robot {
            mark_robot_geoms(&mut model, r);
        }
        let model = Rc::new(model);
        let mut data = MjData::new(model.clone());
        data.forward();
        Ok(Self { model, data })
    }

    /// The id of the camera `name` (a MuJoCo error when there is none).
    pub fn camera_id(&self, name: &str) -> Result<usize> {
        self.model
            .name_to_id(MjtObjBase::mjOBJ_CAMERA, name)
            .ok_or_else(|| Error::Mujoco(format!("no camera named '{name}' in the scene")))
    }

    /// The id of the body `name` (a MuJoCo error when there is none).
    pub fn body_id(&self, name: &str) -> Result<usize> {
        self.model
            .name_to_id(MjtObjBase::mjOBJ_BODY, name)
            .ok_or_else(|| Error::Mujoco(format!("no body named '{name}' in the scene")))
    }
}

impl Obstacle {
    /// The obstacle as a solid for the controller's distance functions.
    pub fn solid(&self) -> crate::geometry::Solid {
        use nalgebra::{Point3, Vector3};
        match *self {
            Obstacle::Box { center, half, yaw_rad } => crate::geometry::Solid::Box {
                center: Point3::new(center[0], center[1], center[2]),
                half: Vector3::new(half[0], half[1], half[2]),
                yaw: yaw_rad,
            },
            Obstacle::Cylinder { center_xy, radius, height } => crate::geometry::Solid::Cylinder {
                center: Point3::new(center_xy[0], center_xy[1], 0.0),
                radius,
                z_min: 0.0,
                z_max: height,
            },
        }
    }
}

/// A scene file (TOML): boxes and cylinders standing on the floor.
///
/// ```toml
/// [[box]]
/// center = [3.4, 1.2]      # x, y (m); the box stands on the floor
/// size = [0.6, 0.6, 1.0]   # full x, y, z size (m)
/// yaw_deg = 30             # optional
///
/// [[cylinder]]
/// center = [2.0, -2.9]
/// radius = 0.25
/// height = 1.2
/// ```
#[derive(Debug, Clone, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default, rename = "box")]
    boxes: Vec<BoxEntry>,
    #[serde(default, rename = "cylinder")]
    cylinders: Vec<CylinderEntry>,
}

#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxEntry {
    center: [f64; 2],
    size: [f64; 3],
    #[serde(default)]
    yaw_deg: f64,
}

#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CylinderEntry {
    center: [f64; 2],
    radius: f64,
    height: f64,
}

/// The built-in cluttered scene: boxes and cylinders around the view ring,
/// across the straight paths between neighbouring views (the paper's Fig. 8 kind).
pub fn cluttered() -> Vec<Obstacle> {
    let at = |deg: f64, r: f64| {
        let a = deg.to_radians();
        [r * a.cos(), r * a.sin()]
    };
    let bx = |deg: f64, r: f64, size: [f64; 3], yaw_deg: f64| {
        let c = at(deg, r);
        Obstacle::Box {
            center: [c[0], c[1], size[2] / 2.0],
            half: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
            yaw_rad: yaw_deg.to_radians(),
        }
    };
    let cyl = |deg: f64, r: f64, radius: f64, height: f64| Obstacle::Cylinder { center_xy: at(deg, r), radius, height };
    // Just outside the ring the bases travel on (camera at 3 m, base about 0.5 m
    // behind it): each one reaches into the straight base paths between
    // neighbouring views, so the base has to swerve round it.
    vec![
        bx(15.0, 4.05, [0.5, 0.5, 1.0], 15.0),
        cyl(52.0, 4.0, 0.25, 1.2),
        bx(95.0, 4.1, [0.6, 0.4, 0.9], 95.0),
        cyl(140.0, 4.0, 0.3, 1.0),
        bx(195.0, 4.05, [0.5, 0.7, 1.1], 195.0),
        cyl(235.0, 3.95, 0.25, 1.3),
        bx(280.0, 4.1, [0.6, 0.5, 0.8], 280.0),
        cyl(320.0, 4.0, 0.25, 1.1),
    ]
}

/// A seeded cluttered layout (`cluttered:N`, N >= 1): eight obstacles of the
/// built-in scene's kinds, sizes and orientation (boxes with a face towards
/// the axis), one in each of eight equal sectors
/// between 15 and 345 deg (the robots' home poses are at 0 deg), at least
/// 20 deg apart, each with its inner edge 3.7-3.8 m from the axis as the
/// built-in's: they reach into the bases' straight paths between views and
/// leave the corridor outside the forbidden cylinder (bases up to 3.3-3.4 m
/// out) open, as the built-in scene does.
pub fn cluttered_seeded(seed: u64) -> Vec<Obstacle> {
    let mut rng = crate::rng::Rng::new(seed);
    let sector = (345.0 - 15.0) / 8.0;
    (0..8)
        .map(|k| {
            let deg: f64 = 15.0 + sector * (k as f64 + rng.range(0.25, 0.75));
            let inner = rng.range(3.7, 3.8);
            let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
            if rng.uniform() < 0.5 {
                let size = [rng.range(0.4, 0.7), rng.range(0.3, 0.7), rng.range(0.8, 1.3)];
                // a face towards the axis, as the built-in's boxes (a corner towards
                // it would narrow the corridor: the distance bound is smaller at corners)
                let r = inner + size[0] / 2.0;
                Obstacle::Box {
                    center: [r * c, r * s, size[2] / 2.0],
                    half: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                    yaw_rad: deg.to_radians(),
                }
            } else {
                let radius = rng.range(0.2, 0.32);
                let r = inner + radius;
                Obstacle::Cylinder { center_xy: [r * c, r * s], radius, height: rng.range(0.9, 1.4) }
            }
        })
        .collect()
}

/// How far from the object's axis (m) a scene file's obstacles may reach, in
/// centre and in size.
pub const SCENE_EXTENT_M: f64 = 50.0;

/// True for the scenes built into the program: `free`, `cluttered`, `cluttered:N`.
pub fn is_builtin(spec: &str) -> bool {
    matches!(spec, "free" | "cluttered")
        || spec.strip_prefix("cluttered:").is_some_and(|n| n.parse::<u64>().is_ok_and(|s| s >= 1))
}

/// Obstacles of `free`, `cluttered`, `cluttered:N` (a seeded layout, see
/// [`cluttered_seeded`]) or a TOML scene file.
pub fn load_obstacles(spec: &str) -> Result<Vec<Obstacle>> {
    match spec {
        "free" => return Ok(vec![]),
        "cluttered" => return Ok(cluttered()),
        _ => {}
    }
    if let Some(n) = spec.strip_prefix("cluttered:") {
        return match n.parse::<u64>() {
            Ok(seed) if seed >= 1 => Ok(cluttered_seeded(seed)),
            _ => Err(Error::Input(format!(
                "scene '{spec}': expected cluttered:N with N a whole number >= 1 (the layout's seed)"
            ))),
        };
    }
    let path = Path::new(spec);
    if !path.exists() {
        return Err(Error::Input(format!(
            "scene '{spec}': expected free, cluttered, cluttered:N or a path to a TOML scene file"
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::input_file(path, format!("cannot read: {e}")))?;
    let file: SceneFile = toml::from_str(&text).map_err(|e| Error::input_file(path, format!("invalid scene: {e}")))?;
    let mut out = vec![];
    // the steering's grid spans every obstacle: one far away would ask for gigabytes
    let within = |v: &f64| v.is_finite() && v.abs() <= SCENE_EXTENT_M;
    for (i, b) in file.boxes.iter().enumerate() {
        if b.size.iter().any(|v| !(within(v) && *v > 0.0)) || !b.center.iter().all(within) || !b.yaw_deg.is_finite() {
            return Err(Error::input_file(
                path,
                format!(
                    "box {i}: size {:?}, center {:?}, yaw_deg {}: expected sizes in 0..{SCENE_EXTENT_M} m, a \
                     center within {SCENE_EXTENT_M} m of the object's axis and a finite yaw",
                    b.size, b.center, b.yaw_deg
                ),
            ));
        }
        out.push(Obstacle::Box {
            center: [b.center[0], b.center[1], b.size[2] / 2.0],
            half: [b.size[0] / 2.0, b.size[1] / 2.0, b.size[2] / 2.0],
            yaw_rad: b.yaw_deg.to_radians(),
        });
    }
    for (i, c) in file.cylinders.iter().enumerate() {
        if ![c.radius, c.height].iter().all(|v| within(v) && *v > 0.0) || !c.center.iter().all(within) {
            return Err(Error::input_file(
                path,
                format!(
                    "cylinder {i}: radius {}, height {}, center {:?}: expected a radius and a height in \
                     0..{SCENE_EXTENT_M} m and a center within {SCENE_EXTENT_M} m of the object's axis",
                    c.radius, c.height, c.center
                ),
            ));
        }
        out.push(Obstacle::Cylinder { center_xy: c.center, radius: c.radius, height: c.height });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xy(o: &Obstacle) -> [f64; 2] {
        match o {
            Obstacle::Box { center, .. } => [center[0], center[1]],
            Obstacle::Cylinder { center_xy, .. } => *center_xy,
        }
    }

    /// The models built for focusnbv (the wheeled robot's, and the retired
    /// hand-built legged one's, a test fixture) already put their geoms in the
    /// robot's group and collision classes: marking them changes nothing.
    #[test]
    fn marking_the_built_in_robots_geoms_changes_nothing() {
        let empty = Object { name: "none".into(), parts: vec![] };
        let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/robots/legged_handbuilt.toml");
        for name in ["wheeled", fixture] {
            let robot = crate::robot::RobotSpec::load(name).unwrap();
            let spec = SceneSpec {
                object: &empty,
                robot: Some(&robot),
                obstacles: vec![],
                camera: CameraConfig::default(),
                scan_rig: false,
                robot_visuals: true,
            };
            let mut model = compile(&spec).unwrap();
            assert_eq!(mark_robot_geoms(&mut model, &robot), 0, "{name}");
            let n = (0..model.ffi().ngeom as usize).filter(|&g| model.geom_group()[g] as usize == ROBOT_GEOM_GROUP);
            assert!(n.count() > 5, "{name}: the robot's geoms were found");
        }
    }

    #[test]
    fn seeded_layouts_are_fixed_by_their_seed_and_spread_round_the_ring() {
        assert_eq!(load_obstacles("cluttered:1").unwrap(), load_obstacles("cluttered:1").unwrap());
        assert_ne!(load_obstacles("cluttered:1").unwrap(), load_obstacles("cluttered:2").unwrap());
        for seed in 1..20 {
            let obs = cluttered_seeded(seed);
            assert_eq!(obs.len(), 8);
            let mut angles: Vec<f64> =
                obs.iter().map(|o| xy(o)[1].atan2(xy(o)[0]).to_degrees().rem_euclid(360.0)).collect();
            angles.sort_by(f64::total_cmp);
            assert!(angles[0] >= 15.0 && angles[7] <= 345.0, "seed {seed}: {angles:?} (home is at 0 deg)");
            for k in 0..7 {
                assert!(angles[k + 1] - angles[k] >= 20.0, "seed {seed}: obstacles {angles:?}");
            }
            // the inner edge of each (its solid's distance from the axis) as the built-in scene's
            for o in &obs {
                let at = xy(o)[1].atan2(xy(o)[0]);
                let edge = (-100..=100)
                    .map(|i| {
                        let a = at + (i as f64 * 0.1).to_radians();
                        let p = |r: f64| nalgebra::Point3::new(r * a.cos(), r * a.sin(), 0.3);
                        let mut r = 3.6;
                        while crate::geometry::solid_lower_bound(&o.solid(), &p(r)) > 0.0 && r < 4.6 {
                            r += 0.002;
                        }
                        r
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!((3.69..3.81).contains(&edge), "seed {seed}: inner edge at {edge} m");
            }
        }
        for bad in ["cluttered:0", "cluttered:x", "cluttered:"] {
            assert!(load_obstacles(bad).unwrap_err().to_string().contains("cluttered:N"), "{bad}");
            assert!(!is_builtin(bad), "{bad}");
        }
        assert!(is_builtin("cluttered:7") && is_builtin("free") && !is_builtin("scene.toml"));
    }
}
