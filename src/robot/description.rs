//! Robots as data: a TOML description beside an MJCF model names, by MJCF
//! names only, the base and its kind, the controlled joints, the camera
//! mount, the collision spheres, the home pose, the gait of a legged base and
//! the robot's defaults of the episode configuration. `docs/robots.md` is the
//! user's guide; [`RobotSpec::load`] reads and checks a file, and
//! [`crate::robot::Robot::resolve`] checks it against the compiled model.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use super::gait::GaitSpec;
use crate::error::{Error, Result};

/// How the base moves. Every kind is driven through three planar joints of
/// the model (slide x, slide y, hinge yaw, in the world frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BaseKind {
    /// Any planar velocity: x, y and yaw independently.
    Holonomic,
    /// No sideways velocity: a row of the whole-body QP holds the base's
    /// velocity along its own forward axis.
    Differential,
    /// A trunk moved as a holonomic planar base, trotting with its [`GaitSpec`].
    Legged,
}

/// Where a collision sphere's centre is.
#[derive(Debug, Clone, PartialEq)]
pub enum Anchor {
    /// On an MJCF site.
    Site(String),
    /// At an offset (m, in the body's frame) from an MJCF body's origin.
    Body {
        /// The body.
        body: String,
        /// The offset in the body's frame (m).
        offset: [f64; 3],
    },
}

/// A collision sphere on the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereSpec {
    /// Where its centre is.
    pub at: Anchor,
    /// Radius (m).
    pub radius: f64,
}

/// The depth camera.
#[derive(Debug, Clone, PartialEq)]
pub enum CameraMount {
    /// A camera of the model.
    Camera(String),
    /// A camera focusnbv adds to a body of the model: at `pos` (m) in the
    /// body's frame, oriented by MJCF's `xyaxes` (the image's x and y axes;
    /// the camera looks along -z of that frame).
    Body {
        /// The body that carries it.
        body: String,
        /// Position in the body's frame (m).
        pos: [f64; 3],
        /// MJCF `xyaxes`: the camera frame's x and y axes in the body's frame.
        xyaxes: [f64; 6],
    },
}

/// Joints outside the controlled chain (a second arm, a gripper) held at a
/// pose by joint springs, so that they neither hang nor stick out.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldJoints {
    /// MJCF names (hinges or slides).
    pub joints: Vec<String>,
    /// The pose they are held at, one per joint (rad or m); also their home.
    pub positions: Vec<f64>,
    /// The springs' stiffness (N m/rad or N/m).
    pub stiffness: f64,
    /// The joints' damping (N m s/rad or N s/m).
    pub damping: f64,
}

/// A model attached to the robot's (an arm onto a base), MJCF's `<attach>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    /// The MJCF file of the attached model.
    pub model: PathBuf,
    /// Its body that is attached, with everything below it.
    pub body: String,
    /// The body of the model so far that it goes onto.
    pub to: String,
    /// Prefix of every attached element's name (two models' names must not clash).
    pub prefix: String,
    /// Position of the attached body in `to`'s frame (m).
    pub pos: [f64; 3],
    /// Its orientation in `to`'s frame (unit quaternion w, x, y, z).
    pub quat: [f64; 4],
}

/// A model's base body, floating (a free joint) or fixed to the world (no
/// joint), that focusnbv drives as the base: it gets the base's three planar
/// joints in place of any free joint (and a legged trunk's height, roll and
/// pitch joints).
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingBase {
    /// The body.
    pub body: String,
    /// Its height above the floor (m) with all the added joints at zero.
    pub height_m: f64,
}

/// Gains of the position servos focusnbv puts on a legged robot's gait
/// joints in place of the model's actuators.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitGains {
    /// `[kp, kv]` of each trunk joint.
    pub trunk: Vec<[f64; 2]>,
    /// `[kp, kv]` of every leg joint.
    pub legs: [f64; 2],
}

/// The name of the camera focusnbv adds for a [`CameraMount::Body`].
pub const ADDED_CAMERA: &str = "focusnbv_depth_camera";

/// Everything focusnbv needs to know about a robot, read from its description.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// The robot's name in results and on the command line.
    pub name: String,
    /// The description file it was read from.
    pub description: PathBuf,
    /// The robot's MJCF model.
    pub model: PathBuf,
    /// Models attached to it, in order.
    pub attachments: Vec<Attachment>,
    /// The floating body driven as the base; `None`: the model has the base's joints.
    pub floating_base: Option<FloatingBase>,
    /// MuJoCo's gravity compensation on every body of the robot, as a real
    /// robot's own joint controllers hold its weight (for models without it).
    pub gravity_compensation: bool,
    /// How the base moves.
    pub base_kind: BaseKind,
    /// The base's planar joints: slide x, slide y, hinge yaw (world frame).
    pub base_joints: [String; 3],
    /// The other controlled joints, base to camera (hinges or slides: arm,
    /// torso lift, head...).
    pub arm_joints: Vec<String>,
    /// Position limits of the arm joints (lower, upper) that replace the
    /// model's; `None`: the model's range.
    pub arm_limits: Vec<Option<(f64, f64)>>,
    /// Velocity-actuator gains (`kv`) of the base joints, for joints the
    /// model has no actuator on; `None`: the model must have them.
    pub base_kv: Option<[f64; 3]>,
    /// The same for the arm joints.
    pub arm_kv: Option<Vec<f64>>,
    /// The depth camera.
    pub camera: CameraMount,
    /// Collision sphere of the end effector around the camera (VFIs, forbidden cylinder).
    pub ee_sphere: SphereSpec,
    /// More spheres on the arm, constrained like the end effector's.
    pub arm_spheres: Vec<SphereSpec>,
    /// Collision spheres of the base: their VFIs and circulation move only the base joints.
    pub base_spheres: Vec<SphereSpec>,
    /// Default height of the candidate views for this robot's camera (m).
    pub view_height_m: f64,
    /// Home pose of the base: x, y (m) and yaw (rad).
    pub home_base: [f64; 3],
    /// Home pose of the arm joints (rad or m); also the posture term's target.
    pub home_arm: Vec<f64>,
    /// The trot of a legged base.
    pub gait: Option<GaitSpec>,
    /// Servos focusnbv adds on the gait's joints; `None`: the model's own.
    pub gait_gains: Option<GaitGains>,
    /// Joints outside the chain held at a pose; `None`: none.
    pub hold: Option<HeldJoints>,
    /// The robot's defaults of the episode configuration (a table as in a
    /// configuration file); the user's own settings win.
    pub defaults: toml::Table,
}

/// A robot argument: a built-in's name or a description file.
pub type RobotRef = Arc<RobotSpec>;

// ---- the file's layout ----

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    model: PathBuf,
    view_height_m: f64,
    #[serde(default)]
    gravity_compensation: bool,
    base: BaseFile,
    arm: ArmFile,
    camera: CameraFile,
    gait: Option<GaitFile>,
    hold: Option<HoldFile>,
    #[serde(default)]
    attach: Vec<AttachFile>,
    #[serde(default)]
    defaults: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseFile {
    kind: BaseKind,
    joints: [String; 3],
    home: [f64; 3],
    #[serde(default)]
    spheres: Vec<SphereFile>,
    kv: Option<[f64; 3]>,
    body: Option<String>,
    height_m: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AttachFile {
    model: PathBuf,
    body: String,
    to: String,
    #[serde(default)]
    prefix: String,
    pos: Option<[f64; 3]>,
    quat: Option<[f64; 4]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmFile {
    joints: Vec<String>,
    home: Vec<f64>,
    #[serde(default)]
    spheres: Vec<SphereFile>,
    limits: Option<Vec<[f64; 2]>>,
    kv: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HoldFile {
    joints: Vec<String>,
    positions: Vec<f64>,
    stiffness: f64,
    #[serde(default)]
    damping: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    name: Option<String>,
    body: Option<String>,
    pos: Option<[f64; 3]>,
    xyaxes: Option<[f64; 6]>,
    sphere: SphereFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    site: Option<String>,
    body: Option<String>,
    offset: Option<[f64; 3]>,
    radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitFile {
    #[serde(default)]
    trunk_joints: Vec<String>,
    legs: Vec<[String; 3]>,
    stand: [f64; 3],
    frequency_hz: f64,
    height_amplitude_m: f64,
    roll_amplitude_rad: f64,
    pitch_amplitude_rad: f64,
    thigh_swing_rad: f64,
    knee_lift_rad: f64,
    full_trot_speed_m_s: f64,
    full_trot_turn_rad_s: f64,
    ease_per_step: f64,
    trunk_gains: Option<Vec<[f64; 2]>>,
    leg_gains: Option<[f64; 2]>,
}

/// The folder of the built-in descriptions (`models/robots`).
pub fn builtin_dir() -> PathBuf {
    crate::sim::scene::models_dir().join("robots")
}

/// Names of the built-in robots (their description files' stems), sorted.
pub fn builtin_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(builtin_dir())
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter_map(|e| {
                    let p = e.path();
                    (p.extension().is_some_and(|x| x == "toml"))
                        .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                        .flatten()
                })
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

impl RobotSpec {
    /// The robot of a `--robot` argument: a built-in's name (`wheeled`,
    /// `b1_z1`, ... in `models/robots/`) or a path to a description file.
    pub fn load(arg: &str) -> Result<RobotRef> {
        let as_path = Path::new(arg);
        let looks_like_path = arg.ends_with(".toml") || arg.contains(std::path::MAIN_SEPARATOR) || arg.contains('/');
        if looks_like_path {
            if !as_path.is_file() {
                return Err(Error::Input(format!("robot '{arg}': no such description file")));
            }
            return Self::from_file(as_path).map(Arc::new);
        }
        let path = builtin_dir().join(format!("{arg}.toml"));
        if !path.is_file() {
            let names = builtin_names();
            return Err(Error::Input(format!(
                "unknown robot '{arg}': expected one of {} or a path to a description file (.toml)",
                if names.is_empty() { "(no built-in robots found)".to_string() } else { names.join(", ") }
            )));
        }
        Self::from_file(&path).map(Arc::new)
    }

    /// Reads and checks a description file (the model is checked when the
    /// robot is resolved in a scene).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::input_file(path, format!("cannot read: {e}")))?;
        Self::from_str(&text, path)
    }

    /// Reads and checks a description given as text; `path` is where it is
    /// said to be (the model's path is relative to its folder).
    pub fn from_str(text: &str, path: &Path) -> Result<Self> {
        let bad = |msg: String| Error::input_file(path, msg);
        let value: toml::Table = toml::from_str(text).map_err(|e| bad(format!("invalid robot description: {e}")))?;
        // MuJoCo's names are C strings
        if let Some(key) = key_with_nul(&value, "") {
            return Err(bad(format!("{key}: a name with a NUL character")));
        }
        let f: File = toml::from_str(text).map_err(|e| bad(format!("invalid robot description: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mjcf = |field: &str, p: &Path| -> Result<PathBuf> {
            let full = if p.is_absolute() { p.to_path_buf() } else { dir.join(p) };
            if full.is_file() {
                // absolute: MuJoCo resolves a model's meshes against the model's
                // folder only when that folder does not depend on the working one
                return Ok(std::fs::canonicalize(&full).unwrap_or(full));
            }
            let fetched = full.components().any(|c| c.as_os_str() == "thirdparty");
            Err(bad(format!(
                "{field} = {p:?}: no such MJCF file ({}){}",
                full.display(),
                if fetched { "; third-party models are fetched into models/thirdparty by `make setup`" } else { "" }
            )))
        };
        let model = mjcf("model", &f.model)?;
        let mut attachments = vec![];
        for (i, a) in f.attach.iter().enumerate() {
            let field = format!("attach[{i}]");
            let pos = a.pos.unwrap_or([0.0; 3]);
            let quat = a.quat.unwrap_or([1.0, 0.0, 0.0, 0.0]);
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            if pos.iter().chain(&quat).any(|x| !x.is_finite()) || norm < 1e-9 {
                return Err(bad(format!(
                    "{field}: pos {pos:?} and quat {quat:?}: expected finite numbers and a non-zero quaternion (w, x, y, z)"
                )));
            }
            if a.body.is_empty() || a.to.is_empty() {
                return Err(bad(format!("{field}: body and to name the attached body and the body it goes onto")));
            }
            if !a.prefix.chars().all(|c| c.is_ascii_alphanumeric() || "_-./".contains(c)) {
                return Err(bad(format!(
                    "{field}.prefix = '{}': expected letters, digits, '_', '-', '.' or '/'",
                    a.prefix
                )));
            }
            attachments.push(Attachment {
                model: mjcf(&format!("{field}.model"), &a.model)?,
                body: a.body.clone(),
                to: a.to.clone(),
                prefix: a.prefix.clone(),
                pos,
                quat: quat.map(|x| x / norm),
            });
        }
        let floating_base = match (&f.base.body, f.base.height_m) {
            (None, None) => None,
            (Some(body), Some(h)) => {
                if !(h.is_finite() && h >= 0.0) {
                    return Err(bad(format!("base.height_m = {h}: expected the base body's height above the floor (>= 0 m)")));
                }
                if f.base.kv.is_none() {
                    return Err(bad("base.kv: the base's joints that focusnbv adds (base.body) need their velocity gains".into()));
                }
                Some(FloatingBase { body: body.clone(), height_m: h })
            }
            _ => {
                return Err(bad(
                    "base: body (a floating or fixed body that focusnbv gives the base's joints) and height_m (its height, m) go together".into(),
                ))
            }
        };
        let name = match f.name {
            Some(n) => n,
            None => path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "robot".into()),
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c)) {
            return Err(bad(format!("name = '{name}': expected letters, digits, '_', '-' or '.' (it names folders)")));
        }
        let finite = |field: &str, v: &[f64]| -> Result<()> {
            match v.iter().find(|x| !x.is_finite()) {
                Some(x) => Err(bad(format!("{field}: {x} is not a finite number"))),
                None => Ok(()),
            }
        };
        finite("view_height_m", &[f.view_height_m])?;
        if f.view_height_m <= 0.0 {
            return Err(bad(format!("view_height_m = {}: expected a height above the floor (> 0 m)", f.view_height_m)));
        }
        finite("base.home", &f.base.home)?;
        // the view space is within 50 m of the axis; the steering's grid spans the start
        if f.base.home[..2].iter().any(|v| v.abs() > crate::sim::scene::SCENE_EXTENT_M) {
            return Err(bad(format!(
                "base.home = {:?}: expected x and y within {} m of the object's axis",
                f.base.home,
                crate::sim::scene::SCENE_EXTENT_M
            )));
        }
        finite("arm.home", &f.arm.home)?;
        if f.arm.joints.is_empty() {
            return Err(bad("arm.joints: expected at least one controlled joint besides the base's".into()));
        }
        if f.arm.home.len() != f.arm.joints.len() {
            return Err(bad(format!(
                "arm.home has {} values: expected one per arm joint ({})",
                f.arm.home.len(),
                f.arm.joints.len()
            )));
        }
        let mut seen = std::collections::BTreeSet::new();
        for j in f.base.joints.iter().chain(&f.arm.joints) {
            if !seen.insert(j.as_str()) {
                return Err(bad(format!(
                    "joint '{j}' is named twice (base.joints and arm.joints name each joint once)"
                )));
            }
        }
        let arm_limits = match &f.arm.limits {
            None => vec![None; f.arm.joints.len()],
            Some(l) if l.len() != f.arm.joints.len() => {
                return Err(bad(format!(
                    "arm.limits has {} entries: expected one [lower, upper] per arm joint ({})",
                    l.len(),
                    f.arm.joints.len()
                )))
            }
            Some(l) => l
                .iter()
                .zip(&f.arm.joints)
                .map(|(r, j)| match r {
                    [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => Ok(Some((*lo, *hi))),
                    [lo, hi] => Err(bad(format!(
                        "arm.limits of '{j}' = [{lo}, {hi}]: expected finite [lower, upper] with lower < upper"
                    ))),
                })
                .collect::<Result<Vec<_>>>()?,
        };
        if let Some(kv) = &f.base.kv {
            check_gains(&bad, "base.kv", kv)?;
        }
        if let Some(kv) = &f.arm.kv {
            if kv.len() != f.arm.joints.len() {
                return Err(bad(format!(
                    "arm.kv has {} values: expected one per arm joint ({})",
                    kv.len(),
                    f.arm.joints.len()
                )));
            }
            check_gains(&bad, "arm.kv", kv)?;
        }
        let camera = match (&f.camera.name, &f.camera.body) {
            (Some(n), None) => {
                if f.camera.pos.is_some() || f.camera.xyaxes.is_some() {
                    return Err(bad("camera: pos and xyaxes place an added camera (camera.body), not a model's camera (camera.name)".into()));
                }
                CameraMount::Camera(n.clone())
            }
            (None, Some(b)) => {
                let pos = f.camera.pos.unwrap_or([0.0; 3]);
                let xyaxes = f.camera.xyaxes.ok_or_else(|| {
                    bad("camera.xyaxes: expected the added camera's orientation (MJCF xyaxes: its x and y axes in the body's frame; it looks along -z)".into())
                })?;
                finite("camera.pos", &pos)?;
                finite("camera.xyaxes", &xyaxes)?;
                let (x, y) =
                    (nalgebra::Vector3::from_row_slice(&xyaxes[..3]), nalgebra::Vector3::from_row_slice(&xyaxes[3..]));
                if x.norm() < 1e-9 || y.norm() < 1e-9 || x.cross(&y).norm() < 1e-6 * x.norm() * y.norm() {
                    return Err(bad(format!("camera.xyaxes = {xyaxes:?}: expected two non-zero, non-parallel axes")));
                }
                CameraMount::Body { body: b.clone(), pos, xyaxes }
            }
            _ => return Err(bad(
                "camera: expected either name (a camera of the model) or body (+ pos, xyaxes: a camera focusnbv adds)"
                    .into(),
            )),
        };
        let sphere = |field: &str, s: &SphereFile| -> Result<SphereSpec> {
            if !(s.radius.is_finite() && s.radius > 0.0) {
                return Err(bad(format!("{field}.radius = {}: expected a radius > 0 m", s.radius)));
            }
            let at = match (&s.site, &s.body) {
                (Some(site), None) if s.offset.is_none() => Anchor::Site(site.clone()),
                (None, Some(body)) => {
                    let offset = s.offset.unwrap_or([0.0; 3]);
                    finite(&format!("{field}.offset"), &offset)?;
                    Anchor::Body { body: body.clone(), offset }
                }
                _ => return Err(bad(format!("{field}: expected either site or body (with an optional offset)"))),
            };
            Ok(SphereSpec { at, radius: s.radius })
        };
        let ee_sphere = sphere("camera.sphere", &f.camera.sphere)?;
        let arm_spheres = f
            .arm
            .spheres
            .iter()
            .enumerate()
            .map(|(i, s)| sphere(&format!("arm.spheres[{i}]"), s))
            .collect::<Result<_>>()?;
        let base_spheres = f
            .base
            .spheres
            .iter()
            .enumerate()
            .map(|(i, s)| sphere(&format!("base.spheres[{i}]"), s))
            .collect::<Result<_>>()?;
        let mut gait_gains = None;
        let gait = match (f.base.kind, f.gait) {
            (BaseKind::Legged, Some(g)) => {
                gait_gains = gait_gains_of(&bad, &g, floating_base.is_some())?;
                Some(gait_spec(&bad, g)?)
            }
            (BaseKind::Legged, None) => return Err(bad("gait: a legged base needs its [gait]".into())),
            (_, Some(_)) => {
                return Err(bad(format!("gait: only a legged base trots (base.kind is {:?})", f.base.kind)))
            }
            (_, None) => None,
        };
        let hold = match f.hold {
            None => None,
            Some(h) => {
                if h.positions.len() != h.joints.len() {
                    return Err(bad(format!(
                        "hold.positions has {} values: expected one per joint of hold.joints ({})",
                        h.positions.len(),
                        h.joints.len()
                    )));
                }
                finite("hold.positions", &h.positions)?;
                if !(h.stiffness.is_finite() && h.stiffness > 0.0) {
                    return Err(bad(format!("hold.stiffness = {}: expected a stiffness > 0", h.stiffness)));
                }
                if !(h.damping.is_finite() && h.damping >= 0.0) {
                    return Err(bad(format!("hold.damping = {}: expected a damping >= 0", h.damping)));
                }
                let driven = f.base.joints.iter().chain(&f.arm.joints);
                let driven: Vec<&String> = match &gait {
                    Some(g) => driven.chain(&g.trunk_joints).chain(g.legs.iter().flatten()).collect(),
                    None => driven.collect(),
                };
                if let Some(j) = h.joints.iter().find(|j| driven.contains(j)) {
                    return Err(bad(format!(
                        "hold.joints: '{j}' is driven already (base, arm or gait): hold only the others"
                    )));
                }
                Some(HeldJoints {
                    joints: h.joints,
                    positions: h.positions,
                    stiffness: h.stiffness,
                    damping: h.damping,
                })
            }
        };
        // the defaults must be keys of the episode configuration, of the right type
        crate::episode::LoadedConfig::check_defaults(&f.defaults).map_err(|e| bad(format!("defaults: {e}")))?;
        Ok(Self {
            name,
            description: path.to_path_buf(),
            model,
            attachments,
            floating_base,
            gravity_compensation: f.gravity_compensation,
            base_kind: f.base.kind,
            base_joints: f.base.joints,
            arm_joints: f.arm.joints,
            arm_limits,
            base_kv: f.base.kv,
            arm_kv: f.arm.kv,
            camera,
            ee_sphere,
            arm_spheres,
            base_spheres,
            view_height_m: f.view_height_m,
            home_base: f.base.home,
            home_arm: f.arm.home,
            gait,
            gait_gains,
            hold,
            defaults: f.defaults,
        })
    }

    /// An input error about this description's `field`.
    pub fn error(&self, field: &str, msg: impl std::fmt::Display) -> Error {
        Error::input_file(&self.description, format!("{field}: {msg}"))
    }

    /// The MJCF name of the depth camera.
    pub fn camera_name(&self) -> &str {
        match &self.camera {
            CameraMount::Camera(n) => n,
            CameraMount::Body { .. } => ADDED_CAMERA,
        }
    }
}

fn check_gains(bad: &dyn Fn(String) -> Error, field: &str, kv: &[f64]) -> Result<()> {
    match kv.iter().find(|k| !(k.is_finite() && **k > 0.0)) {
        Some(k) => Err(bad(format!("{field}: {k} is not a positive gain"))),
        None => Ok(()),
    }
}

/// The first key (dotted path) of `t` whose string value holds a NUL.
fn key_with_nul(t: &toml::Table, at: &str) -> Option<String> {
    fn walk(v: &toml::Value, at: String) -> Option<String> {
        match v {
            toml::Value::String(s) => s.contains('\0').then_some(at),
            toml::Value::Array(a) => a.iter().enumerate().find_map(|(i, v)| walk(v, format!("{at}[{i}]"))),
            toml::Value::Table(t) => key_with_nul(t, &at),
            _ => None,
        }
    }
    t.iter().find_map(|(k, v)| {
        let key = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
        if k.contains('\0') {
            return Some(key);
        }
        walk(v, key)
    })
}

fn gait_gains_of(bad: &dyn Fn(String) -> Error, g: &GaitFile, floating: bool) -> Result<Option<GaitGains>> {
    let pair = |field: &str, p: &[f64; 2]| check_gains(bad, field, p);
    if let Some(t) = &g.trunk_gains {
        if t.len() != g.trunk_joints.len() {
            return Err(bad(format!(
                "gait.trunk_gains has {} pairs: expected one [kp, kv] per trunk joint ({})",
                t.len(),
                g.trunk_joints.len()
            )));
        }
        for p in t {
            pair("gait.trunk_gains", p)?;
        }
    } else if floating && !g.trunk_joints.is_empty() {
        return Err(bad(
            "gait.trunk_gains: the trunk joints that focusnbv adds (base.body) need their [kp, kv] servo gains".into(),
        ));
    }
    if let Some(p) = &g.leg_gains {
        pair("gait.leg_gains", p)?;
    }
    Ok(match (&g.trunk_gains, g.leg_gains) {
        (None, None) => None,
        (Some(t), Some(l)) => Some(GaitGains { trunk: t.clone(), legs: l }),
        (Some(_), None) => {
            return Err(bad("gait.leg_gains: with trunk_gains, focusnbv's servos drive the legs too; give their [kp, kv]".into()))
        }
        (None, Some(l)) if g.trunk_joints.is_empty() => Some(GaitGains { trunk: vec![], legs: l }),
        (None, Some(_)) => {
            return Err(bad("gait.trunk_gains: with leg_gains, focusnbv's servos drive the trunk too; give one [kp, kv] per trunk joint".into()))
        }
    })
}

fn gait_spec(bad: &dyn Fn(String) -> Error, g: GaitFile) -> Result<GaitSpec> {
    if g.legs.len() != 4 {
        return Err(bad(format!(
            "gait.legs has {} legs: expected four (front left, front right, rear left, rear right)",
            g.legs.len()
        )));
    }
    if g.trunk_joints.len() > 3 {
        return Err(bad(format!(
            "gait.trunk_joints has {} joints: expected at most three (height, roll, pitch)",
            g.trunk_joints.len()
        )));
    }
    let values = [
        ("gait.frequency_hz", g.frequency_hz, true),
        ("gait.full_trot_speed_m_s", g.full_trot_speed_m_s, true),
        ("gait.full_trot_turn_rad_s", g.full_trot_turn_rad_s, true),
        ("gait.ease_per_step", g.ease_per_step, true),
        ("gait.height_amplitude_m", g.height_amplitude_m, false),
        ("gait.roll_amplitude_rad", g.roll_amplitude_rad, false),
        ("gait.pitch_amplitude_rad", g.pitch_amplitude_rad, false),
        ("gait.thigh_swing_rad", g.thigh_swing_rad, false),
        ("gait.knee_lift_rad", g.knee_lift_rad, false),
    ];
    for (k, v, positive) in values {
        if !v.is_finite() || v < 0.0 || (positive && v == 0.0) {
            return Err(bad(format!("{k} = {v}: expected a finite number {}", if positive { "> 0" } else { ">= 0" })));
        }
    }
    if g.ease_per_step > 1.0 {
        return Err(bad(format!("gait.ease_per_step = {}: expected a fraction in (0, 1]", g.ease_per_step)));
    }
    if let Some(x) = g.stand.iter().find(|x| !x.is_finite()) {
        return Err(bad(format!("gait.stand: {x} is not a finite number")));
    }
    Ok(GaitSpec {
        trunk_joints: g.trunk_joints,
        legs: g.legs,
        stand: g.stand,
        frequency_hz: g.frequency_hz,
        height_amplitude_m: g.height_amplitude_m,
        roll_amplitude_rad: g.roll_amplitude_rad,
        pitch_amplitude_rad: g.pitch_amplitude_rad,
        thigh_swing_rad: g.thigh_swing_rad,
        knee_lift_rad: g.knee_lift_rad,
        full_trot_speed_m_s: g.full_trot_speed_m_s,
        full_trot_turn_rad_s: g.full_trot_turn_rad_s,
        ease_per_step: g.ease_per_step,
    })
}

/// Up to `n` of `names` nearest to `wanted` (edit distance), for "did you mean".
pub fn nearest<'a>(wanted: &str, names: impl IntoIterator<Item = &'a str>, n: usize) -> Vec<&'a str> {
    let mut all: Vec<(usize, &str)> = names.into_iter().map(|s| (strsim::levenshtein(wanted, s), s)).collect();
    all.sort();
    all.into_iter().take(n).map(|(_, s)| s).collect()
}
