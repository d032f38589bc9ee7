//! What an episode writes: a [`StepRecord`] per NBV step, appended to
//! `steps.csv` (the CSV columns are `StepRecord`'s fields, by serde) and the
//! MCAP log, and `result.json` ([`EpisodeResult`]) rewritten atomically after
//! every step, so an interrupted episode leaves everything it finished.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use super::config::EpisodeConfig;
use super::methods::{Method, PlanCost};
use super::timing::WallBreakdown;
use crate::error::{Error, Result};
use crate::evaluation::metrics::Metrics;
use crate::log::EpisodeLog;
use crate::motion::{MotionStats, Termination, DISTANCE_CAP_M};
use crate::util::{extend_unique, write_json_atomic};

/// One row of the results: step 0 is the initial view.
#[derive(Debug, Clone, Serialize)]
pub struct StepRecord {
    /// Step number: 0 for the initial view, then the NBV's ordinal (1-based).
    pub nbv: usize,
    /// Candidate view id (none for step 0, and for a pose of the caller's own).
    pub view: Option<usize>,
    /// The NBV's RSV gain when it was chosen (none for step 0).
    pub gain: Option<u32>,
    /// Cumulative coverage of the ground truth (the paper's).
    pub coverage: f64,
    /// Ground-truth voxels occupied in the map now.
    pub map_coverage: f64,
    /// Cumulative coverage of every surface voxel.
    pub surface_coverage: f64,
    /// Map entropy over the metrics box after the step (nats).
    pub entropy: f64,
    /// Known volume in the metrics box after the step (m^3).
    pub covered_volume_m3: f64,
    /// Occupied cells in the metrics box.
    pub occupied: u64,
    /// Free cells in the metrics box.
    pub free: u64,
    /// Unknown cells in the metrics box.
    pub unknown: u64,
    /// Accuracy: the fraction of the box's occupied cells within one voxel
    /// of the object's true surface (1 when none is occupied).
    pub accuracy: f64,
    /// Occupied cells in the box farther than one voxel from the surface.
    pub stray_occupied: u64,
    /// The paper's T_comp: the method's planning wall time in the step (s).
    pub t_comp_s: f64,
    /// T_exec: simulated time of the step's motions (s).
    pub t_exec_s: f64,
    /// Wall time of the NBV choice (s).
    pub t_nbv_s: f64,
    /// Focus points computed in the step.
    pub focus_points: u32,
    /// Sampled views evaluated by ENT in the step (sampling baseline).
    pub views_evaluated: u32,
    /// How the last motion of the step ended (none for step 0).
    pub termination: Option<Termination>,
    /// Camera position error (m) when the NBV segment ended (none for step 0).
    pub final_position_error_m: Option<f64>,
    /// Optical-axis error ||l - d|| when the segment ended.
    pub final_direction_error: Option<f64>,
    /// Norm of the 6-vector task error (the residual) when the segment ended.
    pub residual: Option<f64>,
    /// Camera path length in the step (m).
    pub camera_travel_m: f64,
    /// Base path length in the step (m).
    pub base_travel_m: f64,
    /// Depth frames integrated in the step.
    pub frames: u32,
    /// Rays cast for the NBV choice and the method's planning.
    pub rays_cast: u64,
    /// Voxels those rays visited.
    pub voxels_visited: u64,
    /// Control steps whose QP was not accepted.
    pub qp_failures: usize,
    /// Control steps whose QP was infeasible with the circulation row and was
    /// solved without it.
    pub circulation_dropped: usize,
    /// Control steps whose QP was infeasible without the circulation too and
    /// was solved with its violated safety rows relaxed (never past "no
    /// further in").
    pub qp_relaxed_steps: usize,
    /// Safety rows relaxed, summed over those control steps.
    pub qp_relaxed_rows: usize,
    /// QP rows left out for a non-finite entry or bound, summed over control steps.
    pub qp_rows_dropped: usize,
    /// How far the camera was, when the step ended, from where the last
    /// integrated frame was taken (m): within the skip-if-still thresholds
    /// (`camera.min_motion_m`), since a frame is taken where every leg ends.
    pub frame_offset_m: f64,
    /// The same for the camera's rotation (deg; `camera.min_rotation_deg`).
    pub frame_offset_deg: f64,
    /// Robot-obstacle contacts in the step, summed over physics steps.
    pub robot_obstacle_contacts: usize,
    /// The robot's controlled joints when the step ended (base x, y, yaw, then
    /// the arm), comma-separated as `goto --start` takes them: a segment that
    /// fell short can be driven again from where the one before it ended.
    pub final_q: String,
    /// The NBV's camera position the step drove to, `x,y,z` (m; empty for
    /// step 0): `goto --target` of a re-drive from the step before's `final_q`.
    pub target: String,
    /// The NBV's optical-axis direction, `dx,dy,dz`: `goto --direction`.
    pub direction: String,
    /// A digest of every leaf's log-odds in the map after the step
    /// ([`octomap_sys::OcTree::log_odds_digest`]): two runs with the same
    /// digests built the same map, free-space log-odds included, where
    /// `map.bt`'s maximum-likelihood states cannot tell.
    pub map_log_odds_digest: String,
}

/// An episode's results: its settings, every step, and the paper's metrics
/// at the last one (`result.json`).
///
/// [`EpisodeResult::push`] appends each [`StepRecord`] and brings the totals up
/// to date: coverage and entropy of the last step, the AUC over all of them,
/// T_comp (planning wall time), T_exec (simulated motion time) and their sum.
/// Contacts and the smallest obstacle distance accumulate per segment; the
/// wall-time breakdown and `complete` are set when the episode ends. The
/// [`Recorder`] rewrites `result.json` atomically after every step, so an
/// interrupted episode keeps what it finished (`complete` stays false).
#[derive(Debug, Clone, Serialize)]
pub struct EpisodeResult {
    /// The robot's name (`wheeled` or `legged`).
    pub robot: String,
    /// The object's name (a built-in name or the mesh file's stem).
    pub object: String,
    /// How the robot moved between NBVs.
    pub method: Method,
    /// Seed of the random streams (`config.seed`).
    pub seed: u64,
    /// The scene as given: `free`, `cluttered` or a scene file.
    pub scene: String,
    /// Every setting the episode ran with.
    pub config: EpisodeConfig,
    /// Every step so far, step 0 first.
    pub steps: Vec<StepRecord>,
    /// Coverage after the last step (cumulative, the paper's).
    pub coverage: f64,
    /// Area under the coverage curve over the steps (see [`auc`]).
    pub auc: f64,
    /// Map entropy after the last step (nats).
    pub entropy: f64,
    /// Total T_comp: planning wall time over the steps (s).
    pub t_comp_s: f64,
    /// Total T_exec: simulated motion time over the steps (s).
    pub t_exec_s: f64,
    /// Total wall time of the NBV choices (s).
    pub t_nbv_s: f64,
    /// T_comp + T_exec (s).
    pub t_total_s: f64,
    /// Wall time since the episode started, set-up included (s).
    pub wall_s: f64,
    /// Wall time of the set-up before the first view (s): the scene, the
    /// map and, on a cold cache, the ground truth's reference scan.
    pub setup_s: f64,
    /// T_exec over the episode's own wall time (`wall_s - setup_s`):
    /// simulated seconds per wall second of the loop.
    pub real_time_factor: f64,
    /// Smallest robot-obstacle geom distance of the episode (m; capped at
    /// [`DISTANCE_CAP_M`]).
    pub min_obstacle_distance_m: f64,
    /// Robot-obstacle contacts, summed over physics steps.
    pub robot_obstacle_contacts: usize,
    /// The geom pairs that touched ("robot/obstacle"), first seen first.
    pub contact_pairs: Vec<String>,
    /// NBV segments by how they ended.
    pub terminations: BTreeMap<&'static str, usize>,
    /// Voxels of the ground truth `coverage` counts (`config.gt.mode`).
    pub ground_truth_voxels: usize,
    /// Every surface voxel of the object.
    pub surface_voxels: usize,
    /// Surface voxels the reference scan hits (None: no reference scan).
    pub observable_voxels: Option<usize>,
    /// Wall time by stage (written when the episode ends).
    pub wall_breakdown: WallBreakdown,
    /// True once every NBV step is done and the episode ended without error.
    pub complete: bool,
    /// The program that computed it (version, git commit, results epoch).
    pub program: crate::provenance::Program,
    /// The machine it ran on (its wall times are that machine's).
    pub machine: crate::provenance::Machine,
    /// The `--video` file written (not in `result.json`: not a result).
    #[serde(skip)]
    pub video: Option<crate::video::VideoStats>,
}

impl EpisodeResult {
    /// An empty result for an episode about to start.
    pub fn new(robot: &str, object: &str, method: Method, scene: &str, config: &EpisodeConfig) -> Self {
        Self {
            robot: robot.to_string(),
            object: object.to_string(),
            method,
            seed: config.seed,
            scene: scene.to_string(),
            config: config.clone(),
            steps: vec![],
            coverage: 0.0,
            auc: 0.0,
            entropy: 0.0,
            t_comp_s: 0.0,
            t_exec_s: 0.0,
            t_nbv_s: 0.0,
            t_total_s: 0.0,
            wall_s: 0.0,
            setup_s: 0.0,
            real_time_factor: 0.0,
            min_obstacle_distance_m: DISTANCE_CAP_M,
            robot_obstacle_contacts: 0,
            contact_pairs: vec![],
            terminations: BTreeMap::new(),
            ground_truth_voxels: 0,
            surface_voxels: 0,
            observable_voxels: None,
            wall_breakdown: WallBreakdown::default(),
            complete: false,
            program: crate::provenance::Program::this(),
            machine: crate::provenance::Machine::this(),
            video: None,
        }
    }

    /// Appends a step and brings the episode's totals up to date.
    pub fn push(&mut self, rec: StepRecord, wall_s: f64) {
        if let Some(t) = rec.termination {
            *self.terminations.entry(t.name()).or_insert(0) += 1;
        }
        self.steps.push(rec);
        let cov: Vec<f64> = self.steps.iter().map(|s| s.coverage).collect();
        self.coverage = *cov.last().unwrap_or(&0.0);
        self.auc = auc(&cov);
        self.entropy = self.steps.last().map_or(0.0, |s| s.entropy);
        self.t_comp_s = self.steps.iter().map(|s| s.t_comp_s).sum();
        self.t_exec_s = self.steps.iter().map(|s| s.t_exec_s).sum();
        self.t_nbv_s = self.steps.iter().map(|s| s.t_nbv_s).sum();
        self.t_total_s = self.t_comp_s + self.t_exec_s;
        self.set_wall(wall_s);
    }

    /// The wall time since the start, and the real-time factor over the
    /// part after the set-up.
    pub fn set_wall(&mut self, wall_s: f64) {
        self.wall_s = wall_s;
        self.real_time_factor = self.t_exec_s / (wall_s - self.setup_s).max(1e-9);
    }

    /// Adds a segment's contacts and obstacle distance.
    pub fn add_contacts(&mut self, seg: &Segment) {
        self.robot_obstacle_contacts += seg.contacts;
        extend_unique(&mut self.contact_pairs, &seg.contact_pairs);
        self.min_obstacle_distance_m = self.min_obstacle_distance_m.min(seg.min_distance);
    }
}

/// AUC: trapezoid of coverage over NBV steps 0..N, divided by N.
pub fn auc(coverage: &[f64]) -> f64 {
    if coverage.len() < 2 {
        return 0.0;
    }
    let n = (coverage.len() - 1) as f64;
    coverage.windows(2).map(|w| (w[0] + w[1]) / 2.0).sum::<f64>() / n
}

/// What one NBV segment measured: its planning cost and its motions.
#[derive(Debug)]
pub struct Segment {
    /// The segment's planning cost (T_comp and counts).
    pub cost: PlanCost,
    /// Simulated time of its motions (s).
    pub t_exec: f64,
    /// How its last motion ended.
    pub termination: Option<Termination>,
    /// Position error (m), direction error and residual of the last motion.
    pub final_errors: Option<(f64, f64, f64)>,
    /// Camera path length (m).
    pub camera_travel: f64,
    /// Base path length (m).
    pub base_travel: f64,
    /// Control steps whose QP was not accepted.
    pub qp_failures: usize,
    /// Control steps solved without the circulation row.
    pub circulation_dropped: usize,
    /// Control steps solved with safety rows relaxed.
    pub qp_relaxed_steps: usize,
    /// Safety rows relaxed, summed over control steps.
    pub qp_relaxed_rows: usize,
    /// Non-finite QP rows left out, summed over control steps.
    pub qp_rows_dropped: usize,
    /// Robot-obstacle contacts, summed over physics steps.
    pub contacts: usize,
    /// Geom pairs that touched ("robot/obstacle").
    pub contact_pairs: Vec<String>,
    /// Smallest robot-obstacle geom distance (m; capped at [`DISTANCE_CAP_M`]).
    pub min_distance: f64,
    /// QP solve time (s).
    pub control_s: f64,
    /// Frames integrated during the segment.
    pub frames: u32,
}

impl Default for Segment {
    fn default() -> Self {
        Self {
            cost: PlanCost::default(),
            t_exec: 0.0,
            termination: None,
            final_errors: None,
            camera_travel: 0.0,
            base_travel: 0.0,
            qp_failures: 0,
            circulation_dropped: 0,
            qp_relaxed_steps: 0,
            qp_relaxed_rows: 0,
            qp_rows_dropped: 0,
            contacts: 0,
            contact_pairs: vec![],
            min_distance: DISTANCE_CAP_M,
            control_s: 0.0,
            frames: 0,
        }
    }
}

impl Segment {
    /// Adds one motion (a leg); the last one's ending is the segment's.
    pub fn add_motion(&mut self, s: &MotionStats) {
        self.t_exec += s.sim_time_s;
        self.termination = Some(s.termination);
        self.final_errors = Some((s.final_position_error_m, s.final_direction_error, s.final_error));
        self.camera_travel += s.camera_travel_m;
        self.base_travel += s.base_travel_m;
        self.qp_failures += s.qp_failures;
        self.circulation_dropped += s.circulation_dropped;
        self.qp_relaxed_steps += s.qp_relaxed_steps;
        self.qp_relaxed_rows += s.qp_relaxed_rows;
        self.qp_rows_dropped += s.qp_rows_dropped;
        self.contacts += s.robot_obstacle_contacts;
        extend_unique(&mut self.contact_pairs, &s.contact_pairs);
        self.min_distance = self.min_distance.min(s.min_obstacle_distance_m);
    }

    /// The step's row: NBV `nbv` at candidate `view` (with its gain), the map's metrics after it.
    pub fn record(&self, nbv: usize, view: Option<(Option<usize>, u32)>, m: &Metrics, t_nbv: f64) -> StepRecord {
        StepRecord {
            nbv,
            view: view.and_then(|v| v.0),
            gain: view.map(|v| v.1),
            coverage: m.coverage,
            map_coverage: m.map_coverage,
            surface_coverage: m.surface_coverage,
            entropy: m.entropy,
            covered_volume_m3: m.covered_volume_m3,
            occupied: m.occupied,
            free: m.free,
            unknown: m.unknown,
            accuracy: m.accuracy,
            stray_occupied: m.stray_occupied,
            t_comp_s: self.cost.t_comp_s,
            t_exec_s: self.t_exec,
            t_nbv_s: t_nbv,
            focus_points: self.cost.focus_points,
            views_evaluated: self.cost.views_evaluated,
            termination: self.termination,
            final_position_error_m: self.final_errors.map(|e| e.0),
            final_direction_error: self.final_errors.map(|e| e.1),
            residual: self.final_errors.map(|e| e.2),
            camera_travel_m: self.camera_travel,
            base_travel_m: self.base_travel,
            frames: self.frames,
            rays_cast: self.cost.rays.rays_cast,
            voxels_visited: self.cost.rays.voxels_visited,
            qp_failures: self.qp_failures,
            circulation_dropped: self.circulation_dropped,
            qp_relaxed_steps: self.qp_relaxed_steps,
            qp_relaxed_rows: self.qp_relaxed_rows,
            qp_rows_dropped: self.qp_rows_dropped,
            frame_offset_m: 0.0,
            frame_offset_deg: 0.0,
            robot_obstacle_contacts: self.contacts,
            final_q: String::new(),
            target: String::new(),
            direction: String::new(),
            map_log_odds_digest: String::new(),
        }
    }
}

/// Writes the steps as they finish: `steps.csv`, the log's metrics, `result.json`.
pub struct Recorder {
    dir: PathBuf,
    csv: csv::Writer<File>,
    started: Instant,
    /// The results so far (`result.json`).
    pub result: EpisodeResult,
}

impl Recorder {
    /// Starts `steps.csv` in `dir` for an episode that began at `started`;
    /// `result.json` is written with the first step.
    /// Its creation ends the set-up (`result.setup_s`).
    pub fn create(dir: &Path, mut result: EpisodeResult, started: Instant) -> Result<Self> {
        let path = dir.join("steps.csv");
        let file = File::create(&path).map_err(|e| Error::io(&path, e))?;
        result.setup_s = started.elapsed().as_secs_f64();
        Ok(Self { dir: dir.to_path_buf(), csv: csv::Writer::from_writer(file), started, result })
    }

    /// `steps.csv` on disk (what a complete `result.json` vouches for).
    pub fn sync(&self) -> Result<()> {
        let path = self.dir.join("steps.csv");
        self.csv.get_ref().sync_all().map_err(|e| Error::io(&path, e))
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Wall time since the episode started (s).
    pub fn wall_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Appends a step everywhere it goes.
    pub fn step(&mut self, rec: StepRecord, log: Option<&EpisodeLog>, t: f64) -> Result<()> {
        let path = self.dir.join("steps.csv");
        self.csv.serialize(&rec).map_err(|e| Error::Runtime(format!("{}: {e}", path.display())))?;
        self.csv.flush().map_err(|e| Error::io(&path, e))?;
        if let Some(log) = log {
            log.metrics(t, &serde_json::to_value(&rec).unwrap_or_default());
        }
        let wall = self.wall_s();
        self.result.push(rec, wall);
        self.write()
    }

    /// Rewrites `result.json` (atomically).
    pub fn write(&self) -> Result<()> {
        write_json_atomic(&self.dir.join("result.json"), &self.result)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auc_is_the_trapezoid_over_steps_divided_by_their_number() {
        assert_eq!(auc(&[]), 0.0);
        assert_eq!(auc(&[0.7]), 0.0);
        assert!((auc(&[0.0, 1.0]) - 0.5).abs() < 1e-12);
        // (0.2+0.4)/2 + (0.4+1.0)/2 = 1.0, over 2 steps
        assert!((auc(&[0.2, 0.4, 1.0]) - 0.5).abs() < 1e-12);
    }

    fn metrics(coverage: f64) -> Metrics {
        Metrics { coverage, map_coverage: coverage, entropy: 10.0, ..Default::default() }
    }

    #[test]
    fn steps_csv_has_one_column_per_field_and_empty_cells_for_none() {
        let dir = tempfile::tempdir().unwrap();
        let result = EpisodeResult::new("wheeled", "table", Method::Focus, "free", &EpisodeConfig::default());
        let mut r = Recorder::create(dir.path(), result, Instant::now()).unwrap();
        r.step(Segment::default().record(0, None, &metrics(0.1), 0.0), None, 0.0).unwrap();
        let seg = Segment {
            termination: Some(Termination::Stalled),
            final_errors: Some((0.2, 0.01, 0.25)),
            ..Default::default()
        };
        let mut rec = seg.record(1, Some((Some(7), 42)), &metrics(0.3), 0.5);
        rec.final_q = "0.5,-1.25,3".into();
        r.step(rec, None, 1.0).unwrap();
        let text = std::fs::read_to_string(dir.path().join("steps.csv")).unwrap();
        let rows: Vec<Vec<String>> = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes())
            .records()
            .map(|r| r.unwrap().iter().map(str::to_string).collect())
            .collect();
        let fields = serde_json::to_value(&r.result.steps[0]).unwrap().as_object().unwrap().len();
        assert_eq!(rows.len(), 3);
        assert!(rows.iter().all(|r| r.len() == fields), "{text}");
        let col = |name: &str| rows[0].iter().position(|h| *h == name).unwrap();
        assert_eq!(rows[1][col("view")], "");
        assert_eq!(rows[2][col("view")], "7");
        assert_eq!(rows[2][col("termination")], "stalled");
        assert_eq!(rows[2][col("residual")], "0.25");
        // the configuration is one quoted cell, as `goto --start` takes it
        assert_eq!(rows[2][col("final_q")], "0.5,-1.25,3");
        // result.json follows every step
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap()).unwrap();
        assert_eq!(v["steps"].as_array().unwrap().len(), 2);
        assert_eq!(v["terminations"]["stalled"], 1);
        assert!((v["auc"].as_f64().unwrap() - 0.2).abs() < 1e-12);
    }
}
