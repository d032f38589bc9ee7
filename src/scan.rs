//! `focusnbv scan`: the camera teleported to candidate views (no robot, no
//! control), one depth frame integrated at each. With all views this gives an
//! object's coverage ceiling for the view space.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::config::{CameraConfig, MapConfig, ViewSpaceConfig};
use crate::error::{Error, Result};
use crate::map::ground_truth::GroundTruth;
use crate::map::metrics::{self, Metrics};
use crate::map::Map;
use crate::planning::view_space::{self, View};
use crate::sim::camera::{depth_to_cloud, Cloud, DepthCamera};
use crate::sim::objects::{self, Object};
use crate::sim::scene::{Scene, SceneSpec, SCAN_CAMERA, SCAN_RIG_BODY};

#[derive(Debug, Clone)]
pub struct ScanOptions {
    pub object: String,
    /// Number of views, spread evenly over the view space (all when None).
    pub views: Option<usize>,
    pub camera: CameraConfig,
    pub map: MapConfig,
    pub view_space: ViewSpaceConfig,
    pub mesh_size_m: f64,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            object: "chair".into(),
            views: None,
            camera: CameraConfig::default(),
            map: MapConfig::default(),
            view_space: ViewSpaceConfig::default(),
            mesh_size_m: objects::DEFAULT_MESH_SIZE_M,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct ScanStep {
    pub view: usize,
    pub position: [f64; 3],
    pub direction: [f64; 3],
    #[serde(flatten)]
    pub metrics: Metrics,
    pub render_ms: f64,
    pub integrate_ms: f64,
    pub free_updates: usize,
    pub occupied_updates: usize,
    pub trace_ms: f64,
    pub update_ms: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ScanReport {
    pub object: String,
    pub resolution_m: f64,
    pub camera: CameraConfig,
    pub hfov_deg: f64,
    pub ground_truth_voxels: usize,
    pub views_total: usize,
    pub steps: Vec<ScanStep>,
    pub coverage: f64,
    pub entropy: f64,
    pub covered_volume_m3: f64,
    pub integrate_ms_median: f64,
    pub render_ms_median: f64,
    pub wall_s: f64,
    pub complete: bool,
}

/// Indices of `n` views spread evenly over `total`.
pub fn spread(n: usize, total: usize) -> Vec<usize> {
    (0..n.min(total)).map(|i| i * total / n.min(total)).collect()
}

pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    }
}

/// Writes `bytes` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    let mut f = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(|e| Error::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// A teleported camera in a scene with the object (no robot).
pub struct ScanRig {
    pub scene: Scene,
    pub camera: DepthCamera,
    rig_mocap: usize,
}

impl ScanRig {
    pub fn new(object: &Object, camera: &CameraConfig) -> Result<Self> {
        let spec = SceneSpec { object, robot: None, obstacles: vec![], camera: *camera, scan_rig: true };
        let scene = Scene::build(&spec)?;
        let body = scene.body_id(SCAN_RIG_BODY)?;
        let rig_mocap = scene.model.body_mocapid()[body];
        if rig_mocap < 0 {
            return Err(Error::Mujoco("scan rig is not a mocap body".into()));
        }
        let camera = DepthCamera::new(&scene, SCAN_CAMERA, camera)?;
        Ok(Self { scene, camera, rig_mocap: rig_mocap as usize })
    }

    /// Puts the camera at a pose (the rig body is the camera frame).
    pub fn place(&mut self, pose: &crate::geometry::CameraPose) {
        let p = pose.position;
        self.scene.data.mocap_pos_mut()[self.rig_mocap] = [p.x, p.y, p.z];
        self.scene.data.mocap_quat_mut()[self.rig_mocap] = pose.mujoco_quat();
        self.scene.data.kinematics();
        self.scene.data.camlight();
    }
}

/// Runs a scan and writes `out/map.bt` and `out/scan.json` (rewritten after
/// every view, so an interrupted scan keeps its finished views).
pub fn run(opts: &ScanOptions, out: &Path, mut progress: impl FnMut(usize, usize, &ScanStep)) -> Result<ScanReport> {
    opts.camera.validate()?;
    opts.map.validate()?;
    opts.view_space.validate()?;
    let object = objects::resolve(&opts.object, opts.mesh_size_m)?;
    let all: Vec<View> = view_space::generate(&opts.view_space);
    let n = opts.views.unwrap_or(all.len());
    if n == 0 || n > all.len() {
        return Err(Error::Input(format!("--views {n}: expected 1..={} (the size of the view space)", all.len())));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let t0 = Instant::now();
    let gt = GroundTruth::compute(&object, opts.map.resolution_m, opts.map.gt_z_min_m);
    let mut rig = ScanRig::new(&object, &opts.camera)?;
    let mut map = Map::new(&opts.map, &opts.camera)?;
    let mut img = rig.camera.render(&mut rig.scene)?;
    let mut cloud = Cloud::default();
    let mut report = ScanReport {
        object: object.name.clone(),
        resolution_m: opts.map.resolution_m,
        camera: opts.camera,
        hfov_deg: opts.camera.hfov_deg(),
        ground_truth_voxels: gt.len(),
        views_total: all.len(),
        steps: vec![],
        coverage: 0.0,
        entropy: 0.0,
        covered_volume_m3: 0.0,
        integrate_ms_median: f64::NAN,
        render_ms_median: f64::NAN,
        wall_s: 0.0,
        complete: false,
    };
    let json_path: PathBuf = out.join("scan.json");
    let indices = spread(n, all.len());
    for (i, &vi) in indices.iter().enumerate() {
        let view = &all[vi];
        rig.place(&view.pose);
        let t = Instant::now();
        rig.camera.render_into(&mut rig.scene, &mut img)?;
        let render_ms = t.elapsed().as_secs_f64() * 1e3;
        let t = Instant::now();
        depth_to_cloud(&img, opts.camera.max_range_m, opts.camera.floor_z_m, &mut cloud);
        let stats = map.integrate(&cloud)?;
        let integrate_ms = t.elapsed().as_secs_f64() * 1e3;
        let m = metrics::compute(&map.tree, &opts.map, &gt)?;
        let d = view.pose.optical_axis();
        let p = view.pose.position;
        let step = ScanStep {
            view: view.id,
            position: [p.x, p.y, p.z],
            direction: [d.x, d.y, d.z],
            metrics: m,
            render_ms,
            integrate_ms,
            free_updates: stats.free_updates,
            occupied_updates: stats.occupied_updates,
            trace_ms: stats.trace_us / 1e3,
            update_ms: stats.update_us / 1e3,
        };
        progress(i + 1, indices.len(), &step);
        report.steps.push(step);
        report.coverage = m.coverage;
        report.entropy = m.entropy;
        report.covered_volume_m3 = m.covered_volume_m3;
        report.integrate_ms_median = median(&report.steps.iter().map(|s| s.integrate_ms).collect::<Vec<_>>());
        report.render_ms_median = median(&report.steps.iter().map(|s| s.render_ms).collect::<Vec<_>>());
        report.wall_s = t0.elapsed().as_secs_f64();
        let json = serde_json::to_vec_pretty(&report).map_err(|e| Error::Runtime(e.to_string()))?;
        write_atomic(&json_path, &json)?;
    }
    map.tree.write_binary(&out.join("map.bt"))?;
    report.complete = true;
    report.wall_s = t0.elapsed().as_secs_f64();
    let json = serde_json::to_vec_pretty(&report).map_err(|e| Error::Runtime(e.to_string()))?;
    write_atomic(&json_path, &json)?;
    Ok(report)
}
