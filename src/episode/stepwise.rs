//! An episode its caller drives step by step: the Python front's `Episode`,
//! or a loop of one's own. The steps are the CLI's own ([`super::run`] is the
//! same set-up, initial view and steps with [`NbvPick::Best`]), so a caller
//! who picks the best view at every step gets the CLI's episode to the bit.
//! Between steps the caller reads the state: the candidate views and their
//! RSV gains, the camera, the last depth image, the map over the metrics
//! box, the ground truth's coverage, rays through the map, the joints.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use nalgebra::{Point3, Vector3};

use super::methods::Strategy;
use super::record::{EpisodeResult, Segment, StepRecord};
use super::setup::{self, Episode};
use super::{EpisodeOptions, NbvPick, Progress};
use crate::error::{Error, Result};
use crate::geometry::{unit, CameraPose};
use crate::map::grid::KeyBox;
use crate::map::raycast::VoxelQuery;
use crate::map::{key_to_coord, Key, Map};
use crate::planning::rays::{cast, RayConfig};
use crate::planning::view_space::{self, View};
use crate::sim::camera::DepthImage;

/// A candidate view not visited yet, with its RSV gain on the map now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Its id in the view space (0..views).
    pub id: usize,
    /// Its camera pose.
    pub pose: CameraPose,
    /// Its RSV gain (rear-side voxels its rays would see).
    pub gain: u32,
}

/// A dense grid over the metrics box, x fastest then y then z (a
/// C-order array of shape (nz, ny, nx)), cell centres at `origin + i * resolution`.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxGrid<T> {
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// Centre of the first cell (m).
    pub origin: [f64; 3],
    /// Edge of a cell (m).
    pub resolution: f64,
    /// The cells (`dims[0] * dims[1] * dims[2]` of them).
    pub cells: Vec<T>,
}

/// What one ray through the map found ([`crate::planning::rays::cast`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Entropy of the voxels in the metrics box before the first occupied one (nats).
    pub entropy: f64,
    /// Centre of that first occupied voxel, when the ray met one within range.
    pub hit: Option<Point3<f64>>,
    /// That voxel is directly behind an unknown one (a rear-side voxel).
    pub rear_side: bool,
}

/// The controlled joints now: base x, y, yaw then the arm, as the description names them.
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// The joints' MJCF names.
    pub names: Vec<String>,
    /// Positions (m, rad).
    pub q: Vec<f64>,
    /// Velocities (m/s, rad/s).
    pub qdot: Vec<f64>,
}

enum State {
    Running(Box<Episode>),
    Closed(Box<EpisodeResult>),
    /// Only while [`StepwiseEpisode::end`] closes it.
    Closing,
}

/// An episode between its steps. Built by [`StepwiseEpisode::start`] (the
/// set-up and the initial view, step 0), moved by [`StepwiseEpisode::step`],
/// ended by [`StepwiseEpisode::close`] (or by an error in a step: what was
/// done stays written, `result.json` incomplete).
pub struct StepwiseEpisode {
    state: State,
    method: Box<dyn Strategy>,
    views: Vec<View>,
    nbvs: usize,
    out: PathBuf,
}

impl StepwiseEpisode {
    /// Sets the episode of `opts` up and senses its initial view, as the CLI
    /// does. `stop` is polled through the ground truth's reference scan.
    pub fn start(opts: &EpisodeOptions, progress: &mut dyn Progress, stop: &AtomicBool) -> Result<Self> {
        let started = Instant::now();
        let method = opts.method.strategy();
        let mut ep = setup::setup(opts, method.as_ref(), progress, started, stop)?;
        if let Err(e) = ep.initial(progress) {
            let (_, outcome) = ep.close(Err(e));
            return Err(outcome.err().unwrap_or_else(|| Error::Runtime("the initial view failed".into())));
        }
        let views = view_space::generate(&ep.cfg.views);
        let nbvs = ep.cfg.nbvs;
        Ok(Self { state: State::Running(Box::new(ep)), method, views, nbvs, out: opts.out.clone() })
    }

    fn running(&self) -> Result<&Episode> {
        match &self.state {
            State::Running(ep) => Ok(ep),
            _ => Err(ended(&self.out)),
        }
    }

    fn running_mut(&mut self) -> Result<&mut Episode> {
        match &mut self.state {
            State::Running(ep) => Ok(ep),
            _ => Err(ended(&self.out)),
        }
    }

    /// True until [`StepwiseEpisode::close`] (or a failed step) ended it.
    pub fn is_running(&self) -> bool {
        matches!(self.state, State::Running(_))
    }

    /// The results so far: the settings, and every step recorded (step 0 first).
    pub fn result(&self) -> &EpisodeResult {
        match &self.state {
            State::Running(ep) => &ep.recorder.result,
            State::Closed(r) => r,
            State::Closing => unreachable!("the episode is closed within one call"),
        }
    }

    /// The steps recorded so far, step 0 (the initial view) first.
    pub fn steps(&self) -> &[StepRecord] {
        &self.result().steps
    }

    /// NBV steps done (0 after the initial view).
    pub fn nbvs_done(&self) -> usize {
        self.steps().len().saturating_sub(1)
    }

    /// The NBV steps the episode has (`nbvs`).
    pub fn nbvs(&self) -> usize {
        self.nbvs
    }

    /// The folder the outputs are written to.
    pub fn out_dir(&self) -> &Path {
        &self.out
    }

    /// Every view of the view space, visited or not (index = id).
    pub fn views(&self) -> &[View] {
        &self.views
    }

    /// Per view id: visited already (an NBV of an earlier step).
    pub fn visited(&self) -> Result<Vec<bool>> {
        let ep = self.running()?;
        let mut v = vec![true; self.views.len()];
        for view in &ep.views.views {
            if let Some(f) = v.get_mut(view.id) {
                *f = false;
            }
        }
        Ok(v)
    }

    /// The views not visited yet with their RSV gains on the map now, by id.
    /// Evaluated once per map: the next step's choice uses these.
    pub fn candidates(&mut self) -> Result<Vec<Candidate>> {
        let ep = self.running_mut()?;
        let gains = ep.gains()?.gains().to_vec();
        let mut out: Vec<Candidate> = gains
            .iter()
            .filter_map(|&(id, gain)| ep.views.get(id).map(|v| Candidate { id, pose: v.pose, gain }))
            .collect();
        out.sort_by_key(|c| c.id);
        Ok(out)
    }

    /// The next NBV step: the view of `pick`, the method's motion there, the
    /// step's metrics; the step's record. None when no view is left (nothing
    /// moved). An error in the motion ends the episode (its outputs written,
    /// `result.json` incomplete); an error in the pick (a visited view, a pose
    /// out of range) leaves it as it was.
    pub fn step(
        &mut self,
        pick: NbvPick,
        progress: &mut dyn Progress,
        stop: &AtomicBool,
    ) -> Result<Option<StepRecord>> {
        let k = self.nbvs_done() + 1;
        if k > self.nbvs {
            return Err(Error::Input(format!(
                "the episode's {} NBV steps are done (nbvs = {}): close it, or start one with more",
                self.nbvs, self.nbvs
            )));
        }
        let State::Running(ep) = &mut self.state else { return Err(ended(&self.out)) };
        if let NbvPick::View(id) = pick {
            let n = self.views.len();
            if id >= n {
                return Err(Error::Input(format!("view {id} does not exist: expected an id in 0..{n}")));
            }
            if ep.views.get(id).is_none() {
                return Err(Error::Input(format!("view {id} was visited already: expected a view not visited yet")));
            }
        }
        super::segment::check_stop(stop)?;
        let mut seg = Segment::default();
        // a pick that fails (a pose out of range) changes nothing
        let Some(nbv) = ep.pick_nbv(pick, &mut seg)? else { return Ok(None) };
        match ep.go_to(k, &nbv, seg, self.method.as_mut(), progress, stop) {
            Ok(()) => Ok(self.steps().last().cloned()),
            Err(e) => {
                self.end(Err(e))?;
                Err(Error::Runtime("the step failed".into()))
            }
        }
    }

    /// Ends the episode: `map.bt`, the log closed, `result.json` (complete
    /// when every NBV step was done). Closing an ended episode does nothing.
    pub fn close(&mut self) -> Result<&EpisodeResult> {
        if self.is_running() {
            self.end(Ok(()))?;
        }
        Ok(self.result())
    }

    /// Closes with `outcome`; its error (or the closing's) comes back.
    fn end(&mut self, outcome: Result<()>) -> Result<()> {
        let State::Running(ep) = std::mem::replace(&mut self.state, State::Closing) else {
            return outcome;
        };
        let (result, outcome) = ep.close(outcome);
        self.state = State::Closed(Box::new(result));
        outcome
    }

    /// The camera's pose now.
    pub fn camera_pose(&self) -> Result<CameraPose> {
        let ep = self.running()?;
        Ok(ep.robot.camera_pose(&ep.scene))
    }

    /// Simulated time now (s).
    pub fn sim_time_s(&self) -> Result<f64> {
        Ok(self.running()?.scene.data.time())
    }

    /// The last integrated frame's depth image (metres along the optical axis; 0: nothing seen).
    pub fn depth_image(&self) -> Result<&DepthImage> {
        Ok(self.running()?.sensing.last_image())
    }

    /// The controlled joints' names, positions and velocities.
    pub fn joints(&self) -> Result<JointState> {
        let ep = self.running()?;
        let spec = &ep.robot.spec;
        let names = spec.base_joints.iter().chain(&spec.arm_joints).cloned().collect();
        let qvel = ep.scene.data.qvel();
        Ok(JointState {
            names,
            q: ep.robot.q(&ep.scene).iter().copied().collect(),
            qdot: ep.robot.dof_adr.iter().map(|&a| qvel[a]).collect(),
        })
    }

    /// The map over the metrics box: each cell's log-odds (NaN: unknown).
    pub fn log_odds(&self) -> Result<BoxGrid<f32>> {
        let ep = self.running()?;
        Ok(log_odds_grid(&*ep.map.map()?, &ep.bounds))
    }

    /// The map over the metrics box: -1 unknown, 0 free, 1 occupied.
    pub fn occupancy(&self) -> Result<BoxGrid<i8>> {
        let ep = self.running()?;
        Ok(occupancy_grid(&*ep.map.map()?, &ep.bounds))
    }

    /// The ground truth over the metrics box: -1 no ground-truth voxel, 0 a
    /// voxel coverage counts, not covered yet, 1 covered (occupied at some
    /// measurement so far). Surface voxels coverage does not count (not seen by
    /// the reference scan) are -1; those outside the box are not in the grid
    /// ([`StepwiseEpisode::coverage_voxels`] has every one).
    pub fn coverage(&self) -> Result<BoxGrid<i8>> {
        let ep = self.running()?;
        let (b, r) = (&ep.bounds, ep.cfg.map.resolution_m);
        let mut g = box_grid(b, r, |_| -1i8);
        let flags = ep.covered.flags();
        for (i, k) in ep.gt.surface.iter().enumerate() {
            if !ep.gt.counts(i) {
                continue;
            }
            if let Some(idx) = grid_index(b, k) {
                g.cells[idx] = i8::from(flags.get(i).copied().unwrap_or(false));
            }
        }
        Ok(g)
    }

    /// Every surface voxel of the ground truth, inside the metrics box or
    /// not: its centre, whether coverage counts it, whether it is covered.
    pub fn coverage_voxels(&self) -> Result<Vec<(Point3<f64>, bool, bool)>> {
        let ep = self.running()?;
        let r = ep.gt.resolution;
        let flags = ep.covered.flags();
        Ok(ep
            .gt
            .surface
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let c =
                    Point3::new(key_to_coord(k.x as i64, r), key_to_coord(k.y as i64, r), key_to_coord(k.z as i64, r));
                (c, ep.gt.counts(i), flags.get(i).copied().unwrap_or(false))
            })
            .collect())
    }

    /// Casts rays through the map as the planners do (entropy up to the first
    /// occupied voxel, within `rays.max_range_m`, inside the metrics box).
    /// Every origin and direction must be finite and every direction non-zero
    /// (it is normalised); a ray whose origin is beyond the map's keys finds nothing.
    pub fn cast_rays(&self, origins: &[Point3<f64>], dirs: &[Vector3<f64>]) -> Result<Vec<RayHit>> {
        if origins.len() != dirs.len() {
            return Err(Error::Input(format!(
                "rays: {} origins but {} directions, expected as many of each",
                origins.len(),
                dirs.len()
            )));
        }
        let ep = self.running()?;
        let cfg: &RayConfig = &ep.cfg.rays;
        let r = ep.cfg.map.resolution_m;
        let m = ep.map.map()?;
        origins
            .iter()
            .zip(dirs)
            .enumerate()
            .map(|(i, (o, d))| {
                if !o.coords.iter().chain(d.iter()).all(|c| c.is_finite()) {
                    return Err(Error::Input(format!("ray {i}: origin {o:?} and direction {d:?} must be finite")));
                }
                let d = unit(d).ok_or_else(|| Error::Input(format!("ray {i}: direction {d:?} must be non-zero")))?;
                let res = cast(&m.mirror, &ep.bounds, r, o, &d, cfg);
                let hit = res.hit.map(|k| {
                    Point3::new(key_to_coord(k.x as i64, r), key_to_coord(k.y as i64, r), key_to_coord(k.z as i64, r))
                });
                Ok(RayHit { entropy: res.entropy, hit, rear_side: res.rear_side })
            })
            .collect()
    }
}

/// The map's log-odds over the box `b` (NaN: unknown).
pub fn log_odds_grid(map: &Map, b: &KeyBox) -> BoxGrid<f32> {
    box_grid(b, map.resolution(), |k| map.mirror.log_odds(k).unwrap_or(f32::NAN))
}

/// The map over the box `b`: -1 unknown, 0 free, 1 occupied (log-odds at
/// or above 0: OctoMap's occupancy threshold of 0.5, as the planners read it).
pub fn occupancy_grid(map: &Map, b: &KeyBox) -> BoxGrid<i8> {
    box_grid(b, map.resolution(), |k| match map.mirror.log_odds(k) {
        None => -1,
        Some(l) if l >= 0.0 => 1,
        Some(_) => 0,
    })
}

/// The error of a call on an ended episode whose outputs are in `out`.
fn ended(out: &Path) -> Error {
    Error::Input(format!("the episode has ended (its outputs are in {}): start a new one", out.display()))
}

fn grid_index(b: &KeyBox, k: &Key) -> Option<usize> {
    if !b.contains(k) {
        return None;
    }
    let d = [0, 1, 2].map(|i| (b.max[i] - b.min[i] + 1) as usize);
    let (x, y, z) =
        ((k.x as i64 - b.min[0]) as usize, (k.y as i64 - b.min[1]) as usize, (k.z as i64 - b.min[2]) as usize);
    Some((z * d[1] + y) * d[0] + x)
}

fn box_grid<T>(b: &KeyBox, resolution: f64, mut f: impl FnMut(Key) -> T) -> BoxGrid<T> {
    let dims = [0, 1, 2].map(|i| (b.max[i] - b.min[i] + 1).max(0) as usize);
    let mut cells = Vec::with_capacity(dims.iter().product());
    for z in b.min[2]..=b.max[2] {
        for y in b.min[1]..=b.max[1] {
            for x in b.min[0]..=b.max[0] {
                cells.push(f(Key { x: x as u16, y: y as u16, z: z as u16 }));
            }
        }
    }
    BoxGrid { dims, origin: b.min.map(|k| key_to_coord(k, resolution)), resolution, cells }
}
