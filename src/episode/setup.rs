//! Everything an episode needs before its first view, built in one place:
//! scene, robot, controller, camera, map, ground truth, views, log and the
//! output files.

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use super::methods::Strategy;
use super::overview::Overview;
use super::record::{EpisodeResult, Recorder};
use super::segment::check_stop;
use super::sensing::Sensing;
use super::timing::StageTimer;
use super::{EpisodeOptions, Progress};
use crate::control::Controller;
use crate::error::{Error, Result};
use crate::evaluation::ground_truth::GroundTruth;
use crate::evaluation::metrics::Covered;
use crate::geometry::Solid;
use crate::log::EpisodeLog;
use crate::map::grid::KeyBox;
use crate::map::pipeline::PipelinedMap;
use crate::map::Map;
use crate::motion::{self, Watch};
use crate::planning::nbv::ViewSet;
use crate::planning::rays::{Fov, RsvGain};
use crate::planning::view_space;
use crate::robot::Robot;
use crate::sim::camera::DepthCamera;
use crate::sim::objects::{self, Object};
use crate::sim::scene::{load_obstacles, Obstacle, Scene, SceneSpec};

use super::config::{Compression, EpisodeConfig};

/// A running episode's state.
pub struct Episode {
    /// The episode's settings (validated).
    pub cfg: EpisodeConfig,
    /// The MuJoCo scene: robot, object, obstacles.
    pub scene: Scene,
    /// The robot, resolved in the scene.
    pub robot: Robot,
    /// The whole-body controller (visibility only for methods that keep the focus in view).
    pub controller: Controller,
    /// The geoms whose contacts and distances are measured.
    pub watch: Watch,
    /// The depth camera and its frame schedule.
    pub sensing: Sensing,
    /// The map, fed by the integration pipeline.
    pub map: PipelinedMap,
    /// The coverage ground truth.
    pub gt: GroundTruth,
    /// Ground-truth voxels covered so far.
    pub covered: Covered,
    /// The candidate views not visited yet.
    pub views: ViewSet,
    /// The metrics box in keys (focus-point and ENT rays stop at its faces).
    pub bounds: KeyBox,
    /// The box the RSV gain counts in (with the floor layer for the authors' gain).
    pub rsv_bounds: KeyBox,
    /// The real camera's FoV (rad).
    pub fov: Fov,
    /// The obstacles as solids (for RRT*).
    pub obstacles: Vec<Solid>,
    /// The MCAP log (None with `log.mcap = false`).
    pub log: Option<EpisodeLog>,
    /// The overview camera (None when neither the log nor a video wants it).
    pub overview: Option<Overview>,
    /// Wall time by stage.
    pub timer: StageTimer,
    /// Writes `steps.csv` and `result.json`.
    pub recorder: Recorder,
    /// Cores it may use (`EpisodeOptions::threads`): the trace's threads, and the NBV's.
    pub threads: usize,
    /// The remaining views' RSV gains on the map of the last frame, when asked for.
    pub gains: Option<super::segment::GainsCache>,
}

/// Builds the episode of `opts` for `method`; `started` is when the episode
/// began (its wall time counts from there). Bad input (settings, object,
/// scene) is found before the output folder is created; `stop` is polled
/// through the ground truth's reference scan, the long part of the set-up,
/// which also comes before the folder.
pub fn setup(
    opts: &EpisodeOptions,
    method: &dyn Strategy,
    progress: &mut dyn Progress,
    started: Instant,
    stop: &AtomicBool,
) -> Result<Episode> {
    let cfg = opts.config.clone();
    cfg.validate()?;
    let EpisodeScene { object, obstacles, scene, robot } = EpisodeScene::build(opts)?;
    let solids: Vec<Solid> = obstacles.iter().map(|o| o.solid()).collect();
    let camera = DepthCamera::new(&scene, robot.spec.camera_name(), &cfg.camera)?;
    let mut map = PipelinedMap::new(Map::new(&cfg.map, &cfg.camera)?, cfg.threaded_integration)?;
    map.set_trace_threads(opts.threads)?;
    let gt = GroundTruth::build(
        &object,
        cfg.map.resolution_m,
        cfg.map.gt_z_min_m,
        &cfg.gt,
        &cfg.reference_scan(),
        opts.cache_dir.as_deref(),
        &mut |d, t| {
            progress.ground_truth(d, t);
            check_stop(stop)
        },
    )?;
    // after the reference scan: an episode stopped in it has written nothing
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let bounds = KeyBox::from_config(&cfg.map);
    // the authors' RSV test sees the floor layer too
    let rsv_bounds = match cfg.rays.rsv_gain {
        RsvGain::RearSide => bounds,
        RsvGain::AnyOccupied | RsvGain::PastTheEnd => bounds.with_floor(cfg.map.resolution_m),
    };
    let fov = Fov { h: cfg.camera.hfov_deg().to_radians(), v: cfg.camera.vfov_deg.to_radians() };
    let mut ccfg = cfg.controller;
    ccfg.constraints.visibility = ccfg.constraints.visibility && method.keeps_focus_in_view();
    let controller = motion::controller_for(&robot, ccfg, solids.clone(), &cfg.camera)?;
    let watch = Watch::new(&scene, obstacles.len());
    let log = if cfg.log.mcap {
        Some(EpisodeLog::create_with(&out.join("episode.mcap"), cfg.log.compression == Compression::Zstd)?)
    } else {
        None
    };
    let overview = Overview::new(
        &scene,
        &cfg.log,
        arena(&object, cfg.views.radius_m),
        log.as_ref().map(|l| l.overview()),
        opts.video.as_deref(),
    )?;
    let mut result = EpisodeResult::new(&opts.robot.name, &object.name, opts.method.clone(), &opts.scene, &cfg);
    result.ground_truth_voxels = gt.len();
    result.surface_voxels = gt.surface.len();
    result.observable_voxels = gt.observable_len;
    let recorder = Recorder::create(out, result, started)?;
    Ok(Episode {
        sensing: Sensing::new(camera, &cfg),
        views: ViewSet::new(view_space::generate(&cfg.views)),
        cfg,
        scene,
        robot,
        controller,
        watch,
        map,
        gt,
        covered: Covered::new(),
        bounds,
        rsv_bounds,
        fov,
        obstacles: solids,
        log,
        overview,
        timer: StageTimer::default(),
        recorder,
        threads: opts.threads,
        gains: None,
    })
}

/// The world an episode of `opts` starts in: its object, its obstacles and
/// the MuJoCo scene of both with the robot at home.
pub struct EpisodeScene {
    /// The object, placed.
    pub object: Object,
    /// The scene's obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The MuJoCo scene, the robot at home.
    pub scene: Scene,
    /// The robot, resolved in the scene.
    pub robot: Robot,
}

impl EpisodeScene {
    /// Builds the scene of `opts` (settings not validated here).
    pub fn build(opts: &EpisodeOptions) -> Result<Self> {
        let cfg = &opts.config;
        let object = objects::resolve(&opts.object, &cfg.object, &cfg.fit())?;
        let obstacles = load_obstacles(&opts.scene)?;
        let mut scene = Scene::build(&Self::spec(opts, &object, &obstacles))?;
        let robot = Robot::resolve(&scene, &opts.robot)?;
        robot.set_home(&mut scene);
        Ok(Self { object, obstacles, scene, robot })
    }

    fn spec<'a>(opts: &'a EpisodeOptions, object: &'a Object, obstacles: &[Obstacle]) -> SceneSpec<'a> {
        SceneSpec {
            object,
            robot: Some(&opts.robot),
            obstacles: obstacles.to_vec(),
            camera: opts.config.camera,
            scan_rig: false,
            robot_visuals: opts.video.is_some()
                || (opts.config.log.mcap && opts.config.log.overview != crate::sim::overview::OverviewMode::Off),
        }
    }
}

/// Writes the scene of `opts` (the robot at home, the object, the
/// obstacles, the camera) for MuJoCo's own tools, without running the
/// episode: `dir/scene.xml` and its meshes ([`crate::sim::scene::export`]).
pub fn export_scene(opts: &EpisodeOptions, dir: &std::path::Path) -> Result<std::path::PathBuf> {
    opts.config.validate()?;
    let e = EpisodeScene::build(opts)?;
    crate::sim::scene::export(&EpisodeScene::spec(opts, &e.object, &e.obstacles), &e.scene, dir)
}

/// What the fixed overview camera frames: the object's centre, and the view
/// ring with the robot's body beyond it.
pub fn arena(object: &crate::sim::objects::Object, view_radius_m: f64) -> (nalgebra::Point3<f64>, f64) {
    let (lo, hi) = object.extent();
    (nalgebra::center(&lo, &hi), view_radius_m + 0.4)
}
