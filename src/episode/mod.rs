//! One episode: one robot reconstructs one object with one method. After the
//! initial view (step 0), each step selects the NBV by RSV from the remaining
//! views and lets the method move there, integrating depth all along; metrics
//! after every step. Writes `result.json` (atomically, after every step),
//! `steps.csv`, `map.bt` and `episode.mcap` into the output folder.
//!
//! The stages, one file each: [`setup`] (scene, robot, map, ground truth,
//! log), [`segment`] (the NBV choice and the drive to it), [`sensing`]
//! (render, integrate), [`record`] (steps, results), [`timing`] (wall time
//! by stage); the methods in [`methods`].

pub mod config;
pub mod methods;
pub mod overview;
pub mod record;
pub mod segment;
pub mod sensing;
pub mod setup;
pub mod stepwise;
pub mod timing;

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use nalgebra::Point3;

use crate::error::Result;
use crate::evaluation::metrics;
use crate::map::grid::KeyBox;
use crate::map::Map;
use crate::robot::RobotRef;
pub use config::{EpisodeConfig, LoadedConfig};
pub use methods::{Method, Strategy};
use record::Segment;
pub use record::{auc, EpisodeResult, StepRecord};
use segment::check_stop;
pub use segment::NbvPick;
use setup::Episode;
pub use setup::{export_scene, EpisodeScene};
pub use stepwise::{Candidate, StepwiseEpisode};
use timing::{Stage, WallBreakdown};

/// What to run: robot, object, method, scene, settings, and where results go.
#[derive(Debug, Clone)]
pub struct EpisodeOptions {
    /// Which robot reconstructs the object.
    pub robot: RobotRef,
    /// Built-in object name or a path to an .obj / .stl mesh.
    pub object: String,
    /// How the robot moves between NBVs.
    pub method: Method,
    /// free, cluttered, cluttered:N (a seeded layout) or a TOML scene file.
    pub scene: String,
    /// Every setting (defaults, profile, file and `--set` values).
    pub config: EpisodeConfig,
    /// Where the ground truth's reference scans are cached (None: not cached).
    pub cache_dir: Option<PathBuf>,
    /// Output folder: `result.json`, `steps.csv`, `map.bt`, `episode.mcap`.
    pub out: PathBuf,
    /// A time-lapse of the overview camera (`.gif` or `.mp4`); None: none.
    pub video: Option<PathBuf>,
    /// Cores the episode may use: frames are traced, and the NBV's views
    /// evaluated, on this many threads. Never changes a result;
    /// [`default_threads`] gives one per core.
    pub threads: usize,
}

/// One per core this process may use (its affinity and quota), at most 8:
/// for an episode that has the machine to itself. A campaign gives each of
/// its episodes its share of the cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 8)
}

/// Progress reporting (a bar on a terminal; nothing in tests).
pub trait Progress {
    /// The ground truth's reference scan: `done` of `total` views rendered.
    fn ground_truth(&mut self, _done: usize, _total: usize) {}
    /// The episode starts: `total` NBV steps to go.
    fn start(&mut self, _total: usize) {}
    /// Step `done` is recorded (0: the initial view): its coverage and the simulated time (s).
    fn step(&mut self, _done: usize, _coverage: f64, _sim_time_s: f64) {}
    /// A frame was due during a motion, at simulated time `sim_time_s` (s).
    fn tick(&mut self, _sim_time_s: f64) {}
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {}

/// Runs an episode. `stop` ends it early (Ctrl-C): what was done stays written.
pub fn run(opts: &EpisodeOptions, progress: &mut dyn Progress, stop: &AtomicBool) -> Result<EpisodeResult> {
    let started = Instant::now();
    let mut method = opts.method.strategy();
    let mut ep = setup::setup(opts, method.as_ref(), progress, started, stop)?;
    let outcome = ep.run_steps(method.as_mut(), progress, stop);
    ep.finish(outcome)
}

impl Episode {
    /// The loop: the initial view, then per step the NBV, the method's
    /// motion there, and the step's metrics.
    fn run_steps(&mut self, method: &mut dyn Strategy, progress: &mut dyn Progress, stop: &AtomicBool) -> Result<()> {
        self.initial(progress)?;
        for k in 1..=self.cfg.nbvs {
            if !self.step(k, NbvPick::Best, method, progress, stop)? {
                break;
            }
        }
        Ok(())
    }

    /// Step 0: senses the initial view and records it.
    fn initial(&mut self, progress: &mut dyn Progress) -> Result<()> {
        progress.start(self.cfg.nbvs);
        self.sensing.sense(&mut self.scene, &self.robot, &mut self.map, self.log.as_ref(), &mut self.timer, 0.0)?;
        let initial = Segment { frames: self.sensing.frames, ..Default::default() };
        self.record_step(0, None, initial, progress)
    }

    /// Step `k`: the view `pick` names, the method's motion there, the
    /// step's metrics. False when no view was left to pick (nothing moved).
    fn step(
        &mut self,
        k: usize,
        pick: NbvPick,
        method: &mut dyn Strategy,
        progress: &mut dyn Progress,
        stop: &AtomicBool,
    ) -> Result<bool> {
        check_stop(stop)?;
        let mut seg = Segment::default();
        let Some(nbv) = self.pick_nbv(pick, &mut seg)? else { return Ok(false) };
        self.go_to(k, &nbv, seg, method, progress, stop)?;
        Ok(true)
    }

    /// The motion of step `k` to its chosen `nbv` and the step's record.
    fn go_to(
        &mut self,
        k: usize,
        nbv: &segment::Nbv,
        mut seg: Segment,
        method: &mut dyn Strategy,
        progress: &mut dyn Progress,
        stop: &AtomicBool,
    ) -> Result<()> {
        let frames = self.sensing.frames;
        self.move_to(method, k, &nbv.view.pose, &mut seg, progress, stop)?;
        seg.frames = self.sensing.frames - frames;
        self.record_step(k, Some(nbv), seg, progress)
    }

    /// Measures the map after step `k` and records the step.
    fn record_step(
        &mut self,
        k: usize,
        nbv: Option<&segment::Nbv>,
        seg: Segment,
        progress: &mut dyn Progress,
    ) -> Result<()> {
        let map = self.map.map()?;
        let (cfg, gt, covered) = (&self.cfg, &self.gt, &mut self.covered);
        let m = self.timer.time(Stage::Metrics, || metrics::compute(&map.tree, &cfg.map, gt, covered))?;
        let digest = map.tree.log_odds_digest();
        let now = self.scene.data.time();
        if let (Some(log), true) = (&self.log, k > 0) {
            log.occupied(now, &occupied_centres(&map, &self.bounds), cfg.map.resolution_m);
        }
        drop(map);
        self.timer.add(Stage::Plan, seg.cost.t_comp_s);
        self.recorder.result.add_contacts(&seg);
        let view = nbv.map(|n| ((n.view.id != segment::POSE_OF_CALLER).then_some(n.view.id), n.gain));
        let mut rec = seg.record(k, view, &m, nbv.map_or(0.0, |n| n.t_nbv_s));
        rec.final_q = self.robot.q(&self.scene).iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(",");
        rec.map_log_odds_digest = digest;
        if let Some(n) = nbv {
            // as goto's --target and --direction take them, to the last bit
            let join = |v: &[f64]| v.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
            rec.target = join(n.view.pose.position.coords.as_slice());
            rec.direction = join(n.view.pose.optical_axis().as_slice());
        }
        (rec.frame_offset_m, rec.frame_offset_deg) =
            self.sensing.offset_from_last_frame(&self.robot.camera_pose(&self.scene));
        self.recorder.step(rec, self.log.as_ref(), now)?;
        progress.step(k, m.coverage, now);
        Ok(())
    }

    /// Whatever happened, keeps what was done readable: the wall-time
    /// breakdown, `map.bt`, the closed log and `result.json`.
    fn finish(self, outcome: Result<()>) -> Result<EpisodeResult> {
        let (result, outcome) = self.close(outcome);
        outcome.map(|()| result)
    }

    /// [`Episode::finish`]'s work, the result kept whatever the outcome:
    /// the steps recorded, `complete` only when every output was written.
    fn close(mut self, outcome: Result<()>) -> (EpisodeResult, Result<()>) {
        let wall_s = self.recorder.wall_s();
        let send_wait = self.map.send_wait_s.get();
        let waits = send_wait + self.map.flush_wait_s.get();
        let result = &mut self.recorder.result;
        result.set_wall(wall_s);
        result.wall_breakdown = WallBreakdown::new(&self.timer, wall_s, send_wait, waits);
        let map_written = self.map.map().and_then(|m| Ok(m.tree.write_binary(&self.recorder.dir().join("map.bt"))?));
        // the overview's last images go into the log before it closes
        let video = self.overview.take().map(|o| o.finish()).transpose().map(Option::flatten);
        let log_closed = self.log.as_mut().map_or(Ok(()), |l| l.close());
        // on disk before a complete result.json vouches for them (map.bt and
        // the GIF sync themselves)
        let synced = self.recorder.sync();
        // result.json comes last: complete means every other output is whole,
        // so a campaign may count it complete even if the process dies after
        let result = &mut self.recorder.result;
        result.complete = outcome.is_ok()
            && result.steps.len() == self.cfg.nbvs + 1
            && map_written.is_ok()
            && video.is_ok()
            && log_closed.is_ok()
            && synced.is_ok();
        let written = self.recorder.write();
        let mut result = self.recorder.result;
        let outcome = (|| {
            written?;
            outcome?;
            map_written?;
            result.video = video?;
            log_closed?;
            synced
        })();
        (result, outcome)
    }
}

/// Centres of the occupied voxels in the box (for the log).
fn occupied_centres(map: &Map, kb: &KeyBox) -> Vec<Point3<f64>> {
    let (lo, hi) = kb.coord_bounds(map.resolution());
    let mut leaves = vec![];
    if map.tree.leaves_in_box(lo, hi, &mut leaves).is_err() {
        return vec![];
    }
    leaves
        .iter()
        .filter(|l| l.log_odds >= 0.0 && l.depth == octomap_sys::TREE_DEPTH)
        .map(|l| {
            let c = map.tree.key_to_coord(l.key);
            Point3::new(c[0], c[1], c[2])
        })
        .collect()
}
