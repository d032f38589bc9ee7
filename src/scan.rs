//! `focusnbv scan`: the camera teleported to candidate views (no robot, no
//! control), one depth frame integrated at each. With all views this gives an
//! object's coverage ceiling for the view space.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::config::{CameraConfig, MapConfig, ViewSpaceConfig};
use crate::control::ControllerConfig;
use crate::error::{Error, Result};
use crate::evaluation::ground_truth::{GroundTruth, GtConfig, GtMode, ReferenceScan};
use crate::evaluation::metrics::{self, Covered, Metrics};
use crate::map::Cloud;
use crate::map::Map;
use crate::planning::view_space::{self, View};
use crate::sim::camera::depth_to_cloud;
use crate::sim::objects::{self, Fit, ObjectConfig};
use crate::sim::scan_rig::ScanRig;
use crate::util::{median, write_json_atomic};

/// What a scan runs: the object, how many views, and the settings.
#[derive(Debug, Clone)]
pub struct ScanOptions {
    /// Built-in object name or a path to an .obj / .stl mesh.
    pub object: String,
    /// Number of views, spread evenly over the view space (all when None).
    pub views: Option<usize>,
    /// The depth camera.
    pub camera: CameraConfig,
    /// The map and its metrics box.
    pub map: MapConfig,
    /// The candidate view space the views come from.
    pub view_space: ViewSpaceConfig,
    /// How the object is sized and placed.
    pub object_cfg: ObjectConfig,
    /// The ground truth's settings (a scan always measures the observable surface).
    pub gt: GtConfig,
    /// The reference scan's lowest and highest camera heights (the wheeled
    /// robot's RRT* band by default: view height -0.2 and +0.25 m).
    pub gt_heights: [f64; 2],
    /// Where the ground truth's reference scans are cached (None: not cached).
    pub cache_dir: Option<PathBuf>,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            object: "chair".into(),
            views: None,
            camera: CameraConfig::default(),
            map: MapConfig::default(),
            view_space: ViewSpaceConfig::default(),
            object_cfg: ObjectConfig::default(),
            gt: GtConfig::default(),
            gt_heights: [0.25, 0.70],
            cache_dir: None,
        }
    }
}

/// One view of a scan (a row of `scan.json`'s `steps`): the view and the map after it.
#[derive(Debug, Clone, Serialize)]
pub struct ScanStep {
    /// Candidate view id.
    pub view: usize,
    /// Camera position (m).
    pub position: [f64; 3],
    /// Optical axis (unit vector).
    pub direction: [f64; 3],
    /// The map's metrics after the frame (flattened into the step).
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Wall time of the render (ms).
    pub render_ms: f64,
    /// Wall time of the cloud conversion and the integration (ms).
    pub integrate_ms: f64,
    /// Free-space voxel updates of the frame.
    pub free_updates: usize,
    /// Occupied voxel updates of the frame.
    pub occupied_updates: usize,
    /// Time OctoMap spent tracing the frame's rays and de-duplicating keys (ms).
    pub trace_ms: f64,
    /// Time OctoMap spent updating the tree (ms).
    pub update_ms: f64,
}

/// A scan's results (`scan.json`): settings, ground truth sizes, every view and the
/// final metrics. Rewritten after every view; `complete` once `map.bt` is written.
#[derive(Debug, Clone, Serialize)]
pub struct ScanReport {
    /// The object's name.
    pub object: String,
    /// Voxel edge length (m).
    pub resolution_m: f64,
    /// The depth camera's settings.
    pub camera: CameraConfig,
    /// The camera's horizontal FoV, as MuJoCo renders it (degrees).
    pub hfov_deg: f64,
    /// Surface voxels the reference scan hits (the ground truth `coverage` counts).
    pub observable_voxels: usize,
    /// Every surface voxel of the object.
    pub surface_voxels: usize,
    /// Size of the view space (the scan visits `steps.len()` of them).
    pub views_total: usize,
    /// The views visited so far, in order.
    pub steps: Vec<ScanStep>,
    /// Cumulative coverage of the observable surface after the views so far
    /// (with all views: the ceiling).
    pub coverage: f64,
    /// The same against every surface voxel.
    pub surface_coverage: f64,
    /// Map entropy over the metrics box after the views so far (nats).
    pub entropy: f64,
    /// Known volume in the metrics box after the views so far (m^3).
    pub covered_volume_m3: f64,
    /// Median `integrate_ms` of the steps.
    pub integrate_ms_median: f64,
    /// Median `render_ms` of the steps.
    pub render_ms_median: f64,
    /// Wall time since the scan started, ground truth included (s).
    pub wall_s: f64,
    /// True once every view is done and `map.bt` is written.
    pub complete: bool,
}

/// Indices of `n` views spread evenly over `total`.
pub fn spread(n: usize, total: usize) -> Vec<usize> {
    (0..n.min(total)).map(|i| i * total / n.min(total)).collect()
}

/// The scan's ground truth: every observable voxel, from the reference scan
/// at the view height and `gt_heights`.
fn ground_truth(opts: &ScanOptions, object: &objects::Object) -> Result<GroundTruth> {
    let refscan = ReferenceScan::new(&opts.view_space, opts.gt_heights[0], opts.gt_heights[1], &opts.camera, &opts.gt);
    let gt_cfg = GtConfig { mode: GtMode::Observable, ..opts.gt };
    GroundTruth::build(
        object,
        opts.map.resolution_m,
        opts.map.gt_z_min_m,
        &gt_cfg,
        &refscan,
        opts.cache_dir.as_deref(),
        &mut |d, t| {
            if d % 50 == 0 || d == t {
                eprintln!("[scan] ground truth: reference view {d}/{t}");
            }
            Ok(())
        },
    )
}

impl ScanReport {
    /// A report of no view yet.
    fn new(opts: &ScanOptions, object: &str, gt: &GroundTruth, views_total: usize) -> Self {
        ScanReport {
            object: object.to_string(),
            resolution_m: opts.map.resolution_m,
            camera: opts.camera,
            hfov_deg: opts.camera.hfov_deg(),
            observable_voxels: gt.len(),
            surface_voxels: gt.surface.len(),
            views_total,
            steps: vec![],
            coverage: 0.0,
            surface_coverage: 0.0,
            entropy: 0.0,
            covered_volume_m3: 0.0,
            integrate_ms_median: f64::NAN,
            render_ms_median: f64::NAN,
            wall_s: 0.0,
            complete: false,
        }
    }

    /// Adds a view's step: the metrics are its, the medians and the wall time
    /// (since `t0`) the scan's so far.
    fn push(&mut self, step: ScanStep, t0: Instant) {
        let m = step.metrics;
        self.coverage = m.coverage;
        self.surface_coverage = m.surface_coverage;
        self.entropy = m.entropy;
        self.covered_volume_m3 = m.covered_volume_m3;
        self.steps.push(step);
        self.integrate_ms_median = median(&self.steps.iter().map(|s| s.integrate_ms).collect::<Vec<_>>());
        self.render_ms_median = median(&self.steps.iter().map(|s| s.render_ms).collect::<Vec<_>>());
        self.wall_s = t0.elapsed().as_secs_f64();
    }
}

/// Runs a scan and writes `out/map.bt` and `out/scan.json` (rewritten after
/// every view, so an interrupted scan keeps its finished views).
pub fn run(opts: &ScanOptions, out: &Path, mut progress: impl FnMut(usize, usize, &ScanStep)) -> Result<ScanReport> {
    opts.camera.validate()?;
    opts.map.validate()?;
    opts.view_space.validate()?;
    let fit = Fit::new(
        ControllerConfig::default().forbidden_radius_m,
        opts.map.box_z_min_m + opts.map.box_height_m,
        opts.map.resolution_m,
        &opts.object_cfg,
    );
    let object = objects::resolve(&opts.object, &opts.object_cfg, &fit)?;
    let all: Vec<View> = view_space::generate(&opts.view_space);
    let n = opts.views.unwrap_or(all.len());
    if n == 0 || n > all.len() {
        return Err(Error::Input(format!("--views {n}: expected 1..={} (the size of the view space)", all.len())));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let t0 = Instant::now();
    let gt = ground_truth(opts, &object)?;
    let mut covered = Covered::new();
    let mut rig = ScanRig::new(&object, &opts.camera)?;
    let mut map = Map::new(&opts.map, &opts.camera)?;
    let mut img = rig.camera.render(&mut rig.scene)?;
    let mut cloud = Cloud::default();
    let mut report = ScanReport::new(opts, &object.name, &gt, all.len());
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
        let m = metrics::compute(&map.tree, &opts.map, &gt, &mut covered)?;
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
        report.push(step, t0);
        write_json_atomic(&json_path, &report)?;
    }
    map.tree.write_binary(&out.join("map.bt"))?;
    report.complete = true;
    report.wall_s = t0.elapsed().as_secs_f64();
    write_json_atomic(&json_path, &report)?;
    Ok(report)
}
