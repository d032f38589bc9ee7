//! Parameters with the paper's defaults (Table I) and the conventions of docs/architecture.md.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The depth camera. The vertical FoV is exact; MuJoCo renders square pixels,
/// so the horizontal FoV follows from the image aspect:
/// hfov = 2 atan(width / height * tan(vfov / 2)). The default 640 x 480 at
/// 60 deg gives 75.2 deg (the authors' sensor: 640 x 480, 74 deg horizontal,
/// which is vfov 58.95 deg; `--profile authors`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraConfig {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Vertical field of view, degrees (MuJoCo's `fovy`; the horizontal one follows).
    pub vfov_deg: f64,
    /// Sensor range: returns beyond it (and no returns) only clear space up to it.
    pub max_range_m: f64,
    /// Returns below this height are floor: integrated as free space only.
    pub floor_z_m: f64,
    /// Simulated seconds between integrated frames while the robot moves.
    pub integration_period_s: f64,
    /// A due frame is integrated only when the camera moved more than this (m)
    /// or turned more than `min_rotation_deg` since the last one: "while the robot moves".
    pub min_motion_m: f64,
    /// Rotation (degrees) above which a due frame is integrated even without `min_motion_m`.
    pub min_rotation_deg: f64,
    /// The depth-noise model applied to every frame of an episode before it
    /// becomes a cloud (`none`: the ideal image; docs/sensors.md).
    pub noise: crate::sim::depth_noise::NoiseConfig,
}

impl Default for CameraConfig {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            vfov_deg: 60.0,
            max_range_m: 4.5,
            floor_z_m: 0.02,
            integration_period_s: 0.5,
            min_motion_m: 0.01,
            min_rotation_deg: 0.5,
            noise: Default::default(),
        }
    }
}

impl CameraConfig {
    /// Horizontal field of view in degrees, as MuJoCo renders it.
    pub fn hfov_deg(&self) -> f64 {
        let aspect = self.width as f64 / self.height as f64;
        2.0 * (aspect * (self.vfov_deg.to_radians() / 2.0).tan()).atan().to_degrees()
    }

    /// Checks image size (8..4096 px), FoV (1..170 deg), range (0..50 m), floor
    /// height, integration period and the motion thresholds; an input error
    /// naming the key otherwise.
    pub fn validate(&self) -> Result<()> {
        if !(8..=4096).contains(&self.width) || !(8..=4096).contains(&self.height) {
            return Err(Error::Input(format!(
                "camera.width/height = {} x {}: expected 8..4096 pixels each",
                self.width, self.height
            )));
        }
        if !(self.vfov_deg > 1.0 && self.vfov_deg < 170.0) {
            return Err(Error::Input(format!("camera.vfov_deg = {}: expected 1..170 degrees", self.vfov_deg)));
        }
        if !(self.max_range_m > 0.0 && self.max_range_m <= 50.0) {
            return Err(Error::Input(format!("camera.max_range_m = {}: expected 0 < range <= 50 m", self.max_range_m)));
        }
        if !self.floor_z_m.is_finite() {
            return Err(Error::Input("camera.floor_z_m must be finite".into()));
        }
        if !(self.integration_period_s > 0.0 && self.integration_period_s.is_finite()) {
            return Err(Error::Input(format!(
                "camera.integration_period_s = {}: expected a positive number of seconds",
                self.integration_period_s
            )));
        }
        // NaN would fail every comparison and silently stop frames while the robot moves
        if !(self.min_motion_m >= 0.0 && self.min_motion_m <= 100.0) {
            return Err(Error::Input(format!("camera.min_motion_m = {}: expected 0..100 m", self.min_motion_m)));
        }
        if !(self.min_rotation_deg >= 0.0 && self.min_rotation_deg <= 360.0) {
            return Err(Error::Input(format!(
                "camera.min_rotation_deg = {}: expected 0..360 degrees",
                self.min_rotation_deg
            )));
        }
        self.noise.validate()
    }
}

/// The OctoMap and the metrics box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapConfig {
    /// Voxel edge length (m): the OctoMap's finest resolution, and the grid of every metric.
    pub resolution_m: f64,
    /// Occupancy probability of a hit (OctoMap's sensor model; > 0.5).
    pub prob_hit: f64,
    /// Occupancy probability of a miss, for the voxels a ray passes through (< 0.5).
    pub prob_miss: f64,
    /// Lower clamping bound of a voxel's occupancy probability.
    pub clamping_min: f64,
    /// Upper clamping bound of a voxel's occupancy probability.
    pub clamping_max: f64,
    /// Metrics box (entropy, counts): its side in x and y (m), centred on the
    /// object axis (x and y in +-size/2).
    pub box_size_xy_m: f64,
    /// Height of the metrics box (m), from `box_z_min_m` up.
    pub box_height_m: f64,
    /// Bottom of the metrics box (m): just above the floor, so the floor is not in it.
    pub box_z_min_m: f64,
    /// Ground-truth surface samples below this height are the object's hidden bottom.
    pub gt_z_min_m: f64,
    /// Frames with more pixels are integrated with OctoMap's `discretize`
    /// (one ray per end voxel): 640 x 480 at 4.5 m has several rays per voxel.
    pub discretize_above_pixels: u64,
    /// Frames update an exact store of the finest voxels' log-odds, and the
    /// OctoMap receives them when it is next read (metrics, log, `map.bt`):
    /// the same tree as updating it frame by frame (tested), in a fraction of
    /// the time. `false` updates the tree at every frame.
    pub deferred_tree_updates: bool,
    /// A coarser map for planning (m; 0: the map itself): a second OctoMap
    /// fed the same frames, which the focus point and the sampling method's
    /// view evaluation read, as the paper's Table III does at 0.12 m. The map
    /// of record, the NBV choice and every metric stay at `resolution_m`.
    pub planning_resolution_m: f64,
}

impl Default for MapConfig {
    fn default() -> Self {
        Self {
            resolution_m: 0.03,
            prob_hit: 0.7,
            prob_miss: 0.4,
            clamping_min: 0.12,
            clamping_max: 0.97,
            box_size_xy_m: 5.5,
            box_height_m: 4.0,
            box_z_min_m: 0.05,
            gt_z_min_m: 0.01,
            discretize_above_pixels: 100_000,
            deferred_tree_updates: true,
            planning_resolution_m: 0.0,
        }
    }
}

impl MapConfig {
    /// Checks the resolution (0.005..1 m), the box and the sensor model; an input error
    /// naming the key otherwise.
    pub fn validate(&self) -> Result<()> {
        if !(self.resolution_m >= 0.005 && self.resolution_m <= 1.0) {
            return Err(Error::Input(format!("map.resolution_m = {}: expected 0.005..1.0 m", self.resolution_m)));
        }
        if !(self.box_size_xy_m > 0.0 && self.box_height_m > 0.0) {
            return Err(Error::Input("map.box_size_xy_m and map.box_height_m must be > 0".into()));
        }
        // within OctoMap's keys (+-32768 cells), and a dense mirror of at most 1 GB
        for (k, v, lo, hi) in [
            ("map.box_size_xy_m", self.box_size_xy_m, 0.0, 100.0),
            ("map.box_height_m", self.box_height_m, 0.0, 100.0),
            ("map.box_z_min_m", self.box_z_min_m, -50.0, 50.0),
        ] {
            if !(v >= lo && v <= hi) {
                return Err(Error::Input(format!("{k} = {v}: expected {lo}..{hi} m")));
            }
        }
        let cells = (self.box_size_xy_m / self.resolution_m).powi(2) * (self.box_height_m / self.resolution_m);
        if cells > 2.5e8 {
            return Err(Error::Input(format!(
                "map: the box of {} x {} x {} m at map.resolution_m = {} has {cells:.2e} cells: expected at most 2.5e8 (a coarser resolution or a smaller box)",
                self.box_size_xy_m, self.box_size_xy_m, self.box_height_m, self.resolution_m
            )));
        }
        let r = self.planning_resolution_m;
        if r != 0.0 && !(r >= self.resolution_m && r <= 1.0) {
            return Err(Error::Input(format!(
                "map.planning_resolution_m = {r}: expected 0 (the map itself) or map.resolution_m ({}) .. 1.0 m",
                self.resolution_m
            )));
        }
        validate_sensor_model(&self.sensor_model())
    }

    /// The OctoMap sensor model of these settings (occupancy threshold 0.5).
    pub fn sensor_model(&self) -> octomap_sys::SensorModel {
        octomap_sys::SensorModel {
            prob_hit: self.prob_hit,
            prob_miss: self.prob_miss,
            clamping_min: self.clamping_min,
            clamping_max: self.clamping_max,
            occupancy_threshold: 0.5,
        }
    }
}

fn validate_sensor_model(m: &octomap_sys::SensorModel) -> Result<()> {
    let ok = |v: f64| v.is_finite() && v > 0.0 && v < 1.0;
    if !(ok(m.prob_hit) && m.prob_hit > 0.5) {
        return Err(Error::Input(format!("map.prob_hit = {}: expected 0.5 < p < 1", m.prob_hit)));
    }
    if !(ok(m.prob_miss) && m.prob_miss < 0.5) {
        return Err(Error::Input(format!("map.prob_miss = {}: expected 0 < p < 0.5", m.prob_miss)));
    }
    if !(ok(m.clamping_min) && ok(m.clamping_max) && m.clamping_min < m.clamping_max) {
        return Err(Error::Input(format!(
            "map.clamping_min/max = {}/{}: expected 0 < min < max < 1",
            m.clamping_min, m.clamping_max
        )));
    }
    Ok(())
}

/// The candidate view space: positions on a vertical cylinder around the
/// object axis, several orientations each.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ViewSpaceConfig {
    /// Positions on the view cylinder, evenly spaced by angle (40: the paper's 200 views).
    pub positions: u32,
    /// Radius of the view cylinder about the object axis (m).
    pub radius_m: f64,
    /// Camera height of the views (m); in an episode the robot's `view_height_m` unless set.
    pub height_m: f64,
    /// Yaw (left, right) and pitch (up, down) offsets of the four extra orientations.
    pub offset_deg: f64,
}

impl Default for ViewSpaceConfig {
    fn default() -> Self {
        Self { positions: 40, radius_m: 3.0, height_m: 0.45, offset_deg: 30.0 }
    }
}

impl ViewSpaceConfig {
    /// Checks the number of positions (1..10000), the radius, the height and the offset.
    pub fn validate(&self) -> Result<()> {
        if self.positions == 0 || self.positions > 10_000 {
            return Err(Error::Input(format!("views.positions = {}: expected 1..10000", self.positions)));
        }
        if !(self.radius_m > 0.0 && self.radius_m <= 50.0 && self.height_m.abs() <= 50.0) {
            return Err(Error::Input(format!(
                "views.radius_m = {}, views.height_m = {}: expected a radius in 0..50 m and a height in -50..50 m",
                self.radius_m, self.height_m
            )));
        }
        if !(self.offset_deg >= 0.0 && self.offset_deg < 90.0) {
            return Err(Error::Input(format!(
                "views.offset_deg = {}: expected 0..90 degrees (90 excluded)",
                self.offset_deg
            )));
        }
        Ok(())
    }
}
