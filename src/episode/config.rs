//! Episode configuration: every default (docs/architecture.md) in one TOML document,
//! overridable from a file (`--config`) and single values (`--set KEY=VALUE`).
//! Unknown keys and out-of-range values are errors naming the key.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::config::{CameraConfig, MapConfig, ViewSpaceConfig};
use crate::control::ControllerConfig;
use crate::error::{Error, Result};
use crate::evaluation::ground_truth::{GtConfig, ReferenceScan};
use crate::motion::MotionLimits;
use crate::planning::focus::FocusConfig;
use crate::planning::rays::RayConfig;
use crate::planning::rrt::RrtConfig;
use crate::planning::rrt::{BAND_ABOVE_VIEW_M, BAND_BELOW_VIEW_M};
use crate::robot::RobotSpec;
use crate::sim::objects::{Fit, ObjectConfig};
use crate::sim::overview::OverviewMode;

/// The sampling baseline's own settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SamplingConfig {
    /// Simulated-time limit of each intermediate view (s).
    pub intermediate_time_limit_s: f64,
}

impl Default for SamplingConfig {
    fn default() -> Self {
        Self { intermediate_time_limit_s: 20.0 }
    }
}

/// What goes into `episode.mcap`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogConfig {
    /// Write `episode.mcap` at all.
    pub mcap: bool,
    /// Log every integrated depth image.
    pub depth_images: bool,
    /// Log every integrated frame's returns as a cloud.
    pub clouds: bool,
    /// Depth images and clouds are logged at every n-th pixel of each row
    /// and column: at 640 x 480 full frames make 4.8 MB a frame, gigabytes
    /// for a short episode; 4 logs 160 x 120 (the map gets every pixel).
    pub pixel_stride: u32,
    /// MCAP chunk compression: `zstd` (default) or `none`.
    pub compression: Compression,
    /// The overview camera (`/camera/overview`, JPEG): `fixed` (overlooking
    /// the arena), `follow` (the robot's base) or `off`. Campaigns' light and
    /// no logs turn it off. `--video` uses it whatever this says (`fixed` when off).
    pub overview: OverviewMode,
    /// Simulated seconds between overview images (s); a `--video` frame each.
    pub overview_period_s: f64,
    /// Overview image width (pixels, 16..640).
    pub overview_width: u32,
    /// Overview image height (pixels, 16..480).
    pub overview_height: u32,
    /// `--video` plays this many times faster than simulated time.
    pub video_speed: f64,
}

/// How MCAP chunks are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compression {
    /// zstd at its default level (Foxglove reads it).
    Zstd,
    /// Uncompressed.
    None,
}

impl Default for LogConfig {
    fn default() -> Self {
        Self {
            mcap: true,
            depth_images: true,
            clouds: true,
            pixel_stride: 4,
            compression: Compression::Zstd,
            overview: OverviewMode::Fixed,
            overview_period_s: 1.0,
            overview_width: 480,
            overview_height: 360,
            video_speed: 10.0,
        }
    }
}

/// Every setting of an episode, one TOML document (`focusnbv config` prints it).
///
/// Each section is one stage's settings: the object, camera, map, ground truth,
/// view space, controller, motion limits, ray queries, focus point, RRT*, the
/// sampling baseline and the log. The defaults are the paper's (Table I) and
/// docs/architecture.md's; [`LoadedConfig::load`] applies a configuration file and
/// `--set KEY=VALUE` values over them, with unknown keys and out-of-range values
/// as input errors naming the key, and [`LoadedConfig::for_robot`] fills in the
/// robot's own defaults for what the user did not set. Serialised whole into
/// `result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EpisodeConfig {
    /// Next-best views per episode.
    pub nbvs: usize,
    /// Seed of the random streams: the sampling baseline's RRT* and view samples (one stream per NBV).
    pub seed: u64,
    /// How the object is sized and placed.
    pub object: ObjectConfig,
    /// The depth camera and when its frames are integrated.
    pub camera: CameraConfig,
    /// The OctoMap and the metrics box.
    pub map: MapConfig,
    /// The coverage ground truth.
    pub gt: GtConfig,
    /// The candidate view space.
    pub views: ViewSpaceConfig,
    /// The whole-body controller.
    pub controller: ControllerConfig,
    /// Convergence and time limits of each motion (intermediate views: see `sampling`).
    pub motion: MotionLimits,
    /// Ray queries: RSV gain, ray entropy and view entropy.
    pub rays: RayConfig,
    /// The informative focus point.
    pub focus: FocusConfig,
    /// The RRT* planner and its view sampling; its height band is also the reference scan's.
    pub rrt: RrtConfig,
    /// The sampling baseline's own settings.
    pub sampling: SamplingConfig,
    /// What goes into `episode.mcap`.
    pub log: LogConfig,
    /// Trace frames on this thread while a second one updates the map (the
    /// results are the same either way).
    pub threaded_integration: bool,
}

impl Default for EpisodeConfig {
    fn default() -> Self {
        Self {
            nbvs: 10,
            seed: 0,
            object: ObjectConfig::default(),
            camera: CameraConfig::default(),
            map: MapConfig::default(),
            gt: GtConfig::default(),
            views: ViewSpaceConfig::default(),
            controller: ControllerConfig::default(),
            motion: MotionLimits::default(),
            rays: RayConfig::default(),
            focus: FocusConfig::default(),
            rrt: RrtConfig::default(),
            sampling: SamplingConfig::default(),
            log: LogConfig::default(),
            threaded_integration: true,
        }
    }
}

fn bad(msg: impl Into<String>) -> Error {
    Error::Input(msg.into())
}

/// Merges `over` into `base`; every key of `over` must exist in `base`.
fn merge(
    base: &mut toml::Table,
    over: toml::Table,
    prefix: &str,
    set: &mut BTreeSet<String>,
    origin: &str,
) -> Result<()> {
    for (k, v) in over {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match (base.get_mut(&k), v) {
            (None, _) => return Err(bad(format!("{origin}: unknown key '{path}'"))),
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o, &path, set, origin)?,
            (Some(toml::Value::Table(_)), _) => {
                return Err(bad(format!("{origin}: '{path}' is a section, expected a table of keys")))
            }
            (Some(slot), v) => {
                *slot = v;
                set.insert(path);
            }
        }
    }
    Ok(())
}

/// `table` without the leaves whose dotted key is in `keys` (and without
/// sections left empty).
fn without_keys(table: toml::Table, prefix: &str, keys: &BTreeSet<String>) -> toml::Table {
    let mut out = toml::Table::new();
    for (k, v) in table {
        let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Table(t) => {
                let t = without_keys(t, &path, keys);
                if !t.is_empty() {
                    out.insert(k, toml::Value::Table(t));
                }
            }
            v if !keys.contains(&path) => {
                out.insert(k, v);
            }
            _ => {}
        }
    }
    out
}

/// Parses `KEY=VALUE` (VALUE as TOML; a bare word is a string).
fn parse_set(s: &str) -> Result<(Vec<String>, toml::Value)> {
    let (k, v) = s.split_once('=').ok_or_else(|| bad(format!("--set '{s}': expected KEY=VALUE")))?;
    let k = k.trim();
    if k.is_empty() {
        return Err(bad(format!("--set '{s}': empty key")));
    }
    let v = v.trim();
    let value = match toml::from_str::<toml::Table>(&format!("v = {v}")) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(v.into())),
        Err(_) => toml::Value::String(v.into()),
    };
    Ok((k.split('.').map(String::from).collect(), value))
}

/// A preset of settings applied before the file and `--set` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// The paper's text (the defaults).
    Paper,
    /// What the authors' published code does where the text says otherwise.
    Authors,
}

impl Profile {
    /// The profile of a name (`paper` or `authors`); an input error otherwise.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "paper" => Ok(Profile::Paper),
            "authors" => Ok(Profile::Authors),
            _ => Err(bad(format!("unknown profile '{s}': expected paper or authors"))),
        }
    }

    /// The profile's settings as `--set` values (see `docs/authors-protocol.md`).
    pub fn sets(&self) -> Vec<String> {
        match self {
            Profile::Paper => vec![],
            Profile::Authors => [
                // 640 x 480 at 74 deg horizontal
                "camera.vfov_deg=58.9534",
                // their ground filter filters nothing: the floor is mapped occupied
                "camera.floor_z_m=-1000.0",
                "rays.rsv_gain=\"past_the_end\"",
                "rays.rsv_h_deg=[-37.0, 33.0]",
                "rays.rsv_v_deg=[-30.0, 25.0]",
                "rays.include_end_voxel=true",
                "focus.h_deg=[-45.0, 40.0]",
                "focus.skip_lowest_deg=15.0",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        }
    }
}

/// Applies one `KEY=VALUE` to the table of the configuration.
fn apply_set(table: &mut toml::Table, s: &str, user: &mut BTreeSet<String>) -> Result<()> {
    let (path, value) = parse_set(s)?;
    let mut over = toml::Table::new();
    let mut cur = &mut over;
    for (i, p) in path.iter().enumerate() {
        if i + 1 == path.len() {
            cur.insert(p.clone(), value.clone());
        } else {
            cur = cur
                .entry(p.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                .as_table_mut()
                .ok_or_else(|| bad(format!("--set {s}: bad key")))?;
        }
    }
    merge(table, over, "", user, "--set")?;
    if let Err(e) = EpisodeConfig::deserialize(toml::Value::Table(table.clone())) {
        return Err(bad(format!("--set {s}: {}", e.message())));
    }
    Ok(())
}

/// An episode configuration and the keys the user set (file or `--set`).
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    /// The configuration: defaults, profile, file and `--set` values (the robot's
    /// defaults come in with [`LoadedConfig::for_robot`]).
    pub config: EpisodeConfig,
    /// Dotted keys the profile, the file or `--set` gave (`views.height_m`, ...):
    /// these keep their value in [`LoadedConfig::for_robot`].
    pub user_keys: BTreeSet<String>,
    /// The configuration file and the keys whose value is its (no later
    /// `--set` replaced them): a value of these out of range names the file.
    file: Option<(PathBuf, BTreeSet<String>)>,
}

impl LoadedConfig {
    /// Defaults, then the file, then each `--set`, validated.
    pub fn load(file: Option<&Path>, sets: &[String]) -> Result<Self> {
        Self::load_profile(Profile::Paper, file, sets)
    }

    /// Defaults, then the profile, the file and each `--set`, validated.
    pub fn load_profile(profile: Profile, file: Option<&Path>, sets: &[String]) -> Result<Self> {
        let mut table = toml::Table::try_from(EpisodeConfig::default()).map_err(|e| Error::Runtime(e.to_string()))?;
        let mut user = BTreeSet::new();
        for s in profile.sets() {
            apply_set(&mut table, &s, &mut user)?;
        }
        let mut from_file = None;
        if let Some(path) = file {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Error::input_file(path, format!("cannot read the configuration: {e}")))?;
            let over: toml::Table =
                toml::from_str(&text).map_err(|e| Error::input_file(path, format!("invalid TOML: {e}")))?;
            let mut keys = BTreeSet::new();
            merge(&mut table, over, "", &mut keys, &path.display().to_string())?;
            user.extend(keys.iter().cloned());
            from_file = Some((path.to_path_buf(), keys));
            // types and ranges of the file's values, with line and column
            if let Err(e) = toml::from_str::<EpisodeConfig>(&text) {
                return Err(Error::input_file(path, e.to_string()));
            }
        }
        for s in sets {
            let mut keys = BTreeSet::new();
            apply_set(&mut table, s, &mut keys)?;
            if let Some((_, file_keys)) = from_file.as_mut() {
                file_keys.retain(|k| !keys.contains(k));
            }
            user.extend(keys);
        }
        let config: EpisodeConfig = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| bad(format!("configuration: {}", e.message())))?;
        // validated with the robot's defaults in: see `for_robot` (and `episode::run`)
        Ok(Self { config, user_keys: user, file: from_file })
    }

    /// Robot-specific defaults for what the user did not set: the
    /// description's `[defaults]` (circulation, task speed limit, ...), its
    /// view height, and what follows from them where neither set it: the
    /// RRT* height band round the view height, the RRT*'s forbidden radius
    /// and clearance (the controller's and the end effector's sphere); then
    /// validated.
    pub fn for_robot(mut self, spec: &RobotSpec) -> Result<Self> {
        // keys the robot's defaults set keep their value as the user's do
        let mut robot_keys = BTreeSet::new();
        if !spec.defaults.is_empty() {
            let origin = spec.description.display().to_string();
            let mut table =
                toml::Table::try_from(&self.config).map_err(|e| Error::Runtime(format!("configuration: {e}")))?;
            let unset = without_keys(spec.defaults.clone(), "", &self.user_keys);
            merge(&mut table, unset, "", &mut robot_keys, &origin)?;
            self.config = toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| {
                Error::input_file(&spec.description, format!("defaults: {}", e.message()))
            })?;
        }
        let set = |k: &str| self.user_keys.contains(k) || robot_keys.contains(k);
        let c = &mut self.config;
        if !set("views.height_m") {
            c.views.height_m = spec.view_height_m;
        }
        // the authors' band, 0.3-0.5 m around their 0.45 m views (rrt_star.py,
        // plan_inspection_path.py), as offsets from the view height
        if !set("rrt.z_min_m") {
            c.rrt.z_min_m = c.views.height_m - BAND_BELOW_VIEW_M;
        }
        if !set("rrt.z_max_m") {
            c.rrt.z_max_m = c.views.height_m + BAND_ABOVE_VIEW_M;
        }
        // the camera keeps out of the controller's forbidden region by its sphere
        if !set("rrt.forbidden_radius_m") {
            c.rrt.forbidden_radius_m = c.controller.forbidden_radius_m;
        }
        if !set("rrt.clearance_m") {
            c.rrt.clearance_m = spec.ee_sphere.radius;
        }
        if let Err(e) = c.validate() {
            return Err(self.name_the_file(e));
        }
        Ok(self)
    }

    /// Checks a robot's `[defaults]`: keys of the configuration, with values of their type.
    pub fn check_defaults(defaults: &toml::Table) -> Result<()> {
        let mut table = toml::Table::try_from(EpisodeConfig::default()).map_err(|e| Error::Runtime(e.to_string()))?;
        merge(&mut table, defaults.clone(), "", &mut BTreeSet::new(), "the robot's defaults")?;
        EpisodeConfig::deserialize(toml::Value::Table(table)).map_err(|e| bad(e.message().to_string()))?;
        Ok(())
    }

    /// A validation error about a key (`camera.width = ...`, or
    /// `camera.width/height = ...` for two) the file gave, as an error of
    /// that file.
    fn name_the_file(&self, e: Error) -> Error {
        let (Some((path, keys)), Error::Input(msg)) = (&self.file, &e) else { return e };
        // the message names its keys in full (`map.box_size_xy_m and
        // map.box_height_m`), or its section first and then their last parts
        // (`camera.width/height`, `rrt: step_m, ...`)
        let section = msg.split(['.', ' ', ':', '=']).next().unwrap_or("");
        let words: BTreeSet<&str> = msg.split(|c: char| !(c.is_alphanumeric() || c == '_')).collect();
        let named = |k: &String| {
            msg.contains(k.as_str())
                || k.split_once('.').is_some_and(|(sect, rest)| sect == section && words.contains(rest))
        };
        if keys.iter().any(named) {
            Error::input_file(path, msg.clone())
        } else {
            e
        }
    }
}

impl EpisodeConfig {
    /// Where the object must fit (see [`crate::sim::objects::place`]).
    pub fn fit(&self) -> Fit {
        Fit::new(
            self.controller.forbidden_radius_m,
            self.map.box_z_min_m + self.map.box_height_m,
            self.map.resolution_m,
            &self.object,
        )
    }

    /// The ground truth's reference scan: the view space at the view height
    /// and `gt.ring_below_m` below and `gt.ring_above_m` above it (the camera
    /// heights the robot holds). Not the sampling baseline's band: the ground
    /// truth of every method stays the same when that band changes.
    pub fn reference_scan(&self) -> ReferenceScan {
        let h = self.views.height_m;
        ReferenceScan::new(&self.views, h - self.gt.ring_below_m, h + self.gt.ring_above_m, &self.camera, &self.gt)
    }

    /// Checks every section's values; an input error naming the first key out of range.
    pub fn validate(&self) -> Result<()> {
        self.object.validate()?;
        let g = &self.gt;
        if !(8..=4096).contains(&g.scan_width) || !(8..=4096).contains(&g.scan_height) {
            return Err(bad(format!(
                "gt.scan_width/scan_height = {} x {}: expected 8..4096 pixels each",
                g.scan_width, g.scan_height
            )));
        }
        if ![1, 3].contains(&g.rings) {
            return Err(bad(format!("gt.rings = {}: expected 1 or 3", g.rings)));
        }
        for (k, v) in [("gt.ring_below_m", g.ring_below_m), ("gt.ring_above_m", g.ring_above_m)] {
            if !(0.0..=5.0).contains(&v) {
                return Err(bad(format!("{k} = {v}: expected 0..5 m")));
            }
        }
        if self.nbvs == 0 || self.nbvs > 1000 {
            return Err(bad(format!("nbvs = {}: expected 1..1000", self.nbvs)));
        }
        self.camera.validate()?;
        self.map.validate()?;
        self.views.validate()?;
        self.controller.validate()?;
        self.motion.validate()?;
        let l = &self.log;
        if !(1..=64).contains(&l.pixel_stride) {
            return Err(bad(format!("log.pixel_stride = {}: expected 1..64", l.pixel_stride)));
        }
        // the scene's offscreen buffer is at least 640 x 480
        if !(16..=640).contains(&l.overview_width) || !(16..=480).contains(&l.overview_height) {
            return Err(bad(format!(
                "log.overview_width/overview_height = {} x {}: expected 16..640 x 16..480 pixels",
                l.overview_width, l.overview_height
            )));
        }
        // at least a control period apart; a GIF plays at most 50 frames a second
        for (k, v, lo, hi) in
            [("log.overview_period_s", l.overview_period_s, 0.1, 3600.0), ("log.video_speed", l.video_speed, 0.01, 1e4)]
        {
            if !(v >= lo && v <= hi) {
                return Err(bad(format!("{k} = {v}: expected {lo}..{hi}")));
            }
        }
        if l.video_speed / l.overview_period_s > 50.0 {
            return Err(bad(format!(
                "log.video_speed / log.overview_period_s = {} frames a second: expected at most 50",
                l.video_speed / l.overview_period_s
            )));
        }
        let r = &self.rays;
        if !(r.angular_step_deg > 0.1 && r.angular_step_deg <= 45.0) {
            return Err(bad(format!("rays.angular_step_deg = {}: expected 0.1..45", r.angular_step_deg)));
        }
        if !(r.max_range_m > 0.0 && r.max_range_m <= 50.0) {
            return Err(bad(format!("rays.max_range_m = {}: expected 0..50 m", r.max_range_m)));
        }
        let f = &self.focus;
        for (k, v, lo, hi) in [
            ("focus.expanded_hfov_deg", f.expanded_hfov_deg, 1.0, 179.0),
            ("focus.expanded_vfov_deg", f.expanded_vfov_deg, 1.0, 179.0),
            ("focus.focus_distance_m", f.focus_distance_m, 0.01, 50.0),
            ("focus.update_distance_m", f.update_distance_m, 0.0, 100.0),
            ("focus.skip_lowest_deg", f.skip_lowest_deg, 0.0, 90.0),
            ("sampling.intermediate_time_limit_s", self.sampling.intermediate_time_limit_s, 0.1, 1e6),
        ] {
            if !(v >= lo && v <= hi) {
                return Err(bad(format!("{k} = {v}: expected {lo}..{hi}")));
            }
        }
        let g = &self.rrt;
        // a zero edge spacing would check ~1e19 points an edge; NaN poses would reach the controller
        for (k, v, lo, hi) in [
            ("rrt.step_m", g.step_m, 1e-3, 100.0),
            ("rrt.goal_bias", g.goal_bias, 0.0, 1.0),
            ("rrt.rewire_radius_m", g.rewire_radius_m, 0.0, 100.0),
            ("rrt.edge_check_m", g.edge_check_m, 1e-3, 10.0),
            ("rrt.drop_near_m", g.drop_near_m, 0.0, 100.0),
            ("rrt.sample_radius_max_m", g.sample_radius_max_m, 0.0, 100.0),
            ("rrt.sample_angle_deg", g.sample_angle_deg, 0.0, 90.0),
            ("rrt.z_min_m", g.z_min_m, -100.0, 100.0),
            ("rrt.z_max_m", g.z_max_m, -100.0, 100.0),
            ("rrt.region_radius_m", g.region_radius_m, 0.01, 1000.0),
            ("rrt.clearance_m", g.clearance_m, 0.0, 10.0),
            ("rrt.forbidden_radius_m", g.forbidden_radius_m, 0.0, 100.0),
        ] {
            if !(v >= lo && v <= hi) {
                return Err(bad(format!("{k} = {v}: expected {lo}..{hi}")));
            }
        }
        if !(g.max_iterations > 0 && g.views_per_node > 0 && g.z_min_m < g.z_max_m) {
            return Err(bad(format!(
                "rrt: max_iterations = {}, views_per_node = {}, z_min_m = {}, z_max_m = {}: expected \
                 max_iterations and views_per_node > 0 and z_min_m < z_max_m",
                g.max_iterations, g.views_per_node, g.z_min_m, g.z_max_m
            )));
        }
        if g.max_iterations > 10_000_000 || g.views_per_node > 10_000 {
            return Err(bad(format!(
                "rrt.max_iterations = {}, rrt.views_per_node = {}: expected at most 1e7 and 1e4",
                g.max_iterations, g.views_per_node
            )));
        }
        if !(g.sample_radius_min_m >= 0.0 && g.sample_radius_min_m < g.sample_radius_max_m) {
            return Err(bad("rrt: expected 0 <= sample_radius_min_m < sample_radius_max_m"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets(s: &[&str]) -> Vec<String> {
        s.iter().map(|v| v.to_string()).collect()
    }

    #[test]
    fn set_values_reach_nested_keys_with_their_toml_types() {
        let l = LoadedConfig::load(
            None,
            &sets(&[
                "map.resolution_m=0.05",
                "controller.constraints.circulation=false",
                "nbvs=3",
                "gt.mode=\"surface\"",
                "controller.gamma_near=2.0",
            ]),
        )
        .unwrap();
        assert_eq!(l.config.controller.gamma_near, 2.0);
        assert_eq!(l.config.map.resolution_m, 0.05);
        assert!(!l.config.controller.constraints.circulation);
        assert_eq!(l.config.nbvs, 3);
        assert_eq!(l.config.gt.mode, crate::evaluation::ground_truth::GtMode::Surface);
        for k in ["map.resolution_m", "controller.constraints.circulation", "nbvs", "gt.mode"] {
            assert!(l.user_keys.contains(k), "{k} in {:?}", l.user_keys);
        }
        // a bare word is read as a string
        let l = LoadedConfig::load(None, &sets(&["gt.mode=surface"])).unwrap();
        assert_eq!(l.config.gt.mode, crate::evaluation::ground_truth::GtMode::Surface);
    }

    #[test]
    fn bad_sets_name_the_key_and_what_was_expected() {
        for (s, want) in [
            ("nbvs", "KEY=VALUE"),
            ("controller.lamda=3", "controller.lamda"),
            ("map.resolution_m=fine", "resolution_m"),
            ("nbvs.deep=3", "nbvs"),
        ] {
            let e = LoadedConfig::load(None, &sets(&[s])).unwrap_err();
            assert!(e.is_input() && e.to_string().contains(want), "{s}: {e}");
        }
    }

    #[test]
    fn validation_rejects_out_of_range_values_by_name() {
        assert!(EpisodeConfig::default().validate().is_ok());
        for (s, key) in [
            ("nbvs=0", "nbvs"),
            ("log.pixel_stride=0", "log.pixel_stride"),
            ("rays.angular_step_deg=0.01", "rays.angular_step_deg"),
            ("focus.focus_distance_m=-1", "focus.focus_distance_m"),
            ("gt.scan_width=4", "gt.scan_width"),
            ("gt.rings=2", "gt.rings"),
            ("map.resolution_m=-1", "map.resolution_m"),
            ("rrt.edge_check_m=0", "rrt.edge_check_m"),
            ("rrt.step_m=inf", "rrt.step_m"),
            ("rrt.goal_bias=1.5", "rrt.goal_bias"),
            ("rrt.sample_angle_deg=nan", "rrt.sample_angle_deg"),
            ("rrt.region_radius_m=0", "rrt.region_radius_m"),
            ("views.offset_deg=nan", "views.offset_deg"),
            ("camera.min_motion_m=nan", "camera.min_motion_m"),
            ("camera.min_rotation_deg=-1", "camera.min_rotation_deg"),
        ] {
            let c = LoadedConfig::load(None, &sets(&[s])).unwrap().config;
            let e = c.validate().unwrap_err();
            assert!(e.is_input() && e.to_string().contains(key), "{s}: {e}");
        }
    }

    /// A value out of range that the file gave names the file; the same key
    /// replaced by `--set` names only the key.
    #[test]
    fn out_of_range_values_from_a_file_name_the_file() {
        let spec = &crate::robot::RobotSpec::load("wheeled").unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lab.toml");
        std::fs::write(&path, "[camera]\nheight = 4\n\n[map]\nresolution_m = 0.05\n").unwrap();
        let e = LoadedConfig::load(Some(&path), &[]).unwrap().for_robot(spec).unwrap_err();
        assert!(e.to_string().contains("lab.toml") && e.to_string().contains("camera.width/height"), "{e}");
        let fine = LoadedConfig::load(Some(&path), &sets(&["camera.height=240"])).unwrap().for_robot(spec);
        assert!(fine.is_ok());
        let e = LoadedConfig::load(Some(&path), &sets(&["camera.height=240", "nbvs=0"]))
            .unwrap()
            .for_robot(spec)
            .unwrap_err();
        assert!(!e.to_string().contains("lab.toml") && e.to_string().contains("nbvs"), "{e}");
        let e = LoadedConfig::load(Some(&path), &sets(&["map.resolution_m=-1", "camera.height=240"]))
            .unwrap()
            .for_robot(spec)
            .unwrap_err();
        assert!(!e.to_string().contains("lab.toml") && e.to_string().contains("map.resolution_m"), "{e}");
    }

    #[test]
    fn robot_defaults_fill_only_what_the_user_left_unset() {
        let spec = &crate::robot::RobotSpec::load("b1_z1").unwrap();
        let l = LoadedConfig::load(None, &[]).unwrap().for_robot(spec).unwrap();
        assert_eq!(l.config.views.height_m, spec.view_height_m);
        assert!((l.config.rrt.z_min_m - (spec.view_height_m - 0.15)).abs() < 1e-12);
        let l = LoadedConfig::load(None, &sets(&["views.height_m=0.6"])).unwrap().for_robot(spec).unwrap();
        assert_eq!(l.config.views.height_m, 0.6);
        assert!((l.config.rrt.z_max_m - 0.65).abs() < 1e-12);
    }
}
