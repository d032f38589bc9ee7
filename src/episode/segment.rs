//! One NBV segment: choose the view, then drive the method's legs to it.
//! Every control tick senses when a frame is due and hands the method the
//! camera position (for focus-point updates).

use std::sync::atomic::{AtomicBool, Ordering};

use super::methods::{Leg, Planning, Strategy};
use super::record::Segment;
use super::setup::Episode;
use super::timing::Stage;
use super::Progress;
use crate::control::Task;
use crate::error::{Error, Result};
use crate::geometry::CameraPose;
use crate::motion;
use crate::planning::nbv::{rsv_gain, NbvChoice};
use crate::planning::rays::{RayCounters, RsvGain};
use crate::planning::view_space::View;

/// The NBV of a step: the view, its RSV gain and the time it took to choose (s).
pub struct Nbv {
    /// The chosen view (taken out of the candidates); a pose of the caller's
    /// own has the id [`POSE_OF_CALLER`].
    pub view: View,
    /// Its RSV gain.
    pub gain: u32,
    /// Wall time of the choice (s).
    pub t_nbv_s: f64,
}

/// The id of a step's view that is no candidate ([`NbvPick::Pose`]); its
/// step records no view id.
pub const POSE_OF_CALLER: usize = usize::MAX;

/// Which view a step goes to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NbvPick {
    /// The remaining view of highest RSV gain (the paper's NBV).
    Best,
    /// A remaining candidate view, by its id (0..views).
    View(usize),
    /// A pose of the caller's own, not one of the candidates (which stay).
    Pose(CameraPose),
}

/// The RSV gains of the remaining views on the map of a given frame count,
/// kept so that a caller who asked for them (to choose) and then steps does
/// not pay for them twice: the step records the counters and time of the one
/// evaluation.
#[derive(Debug, Clone)]
pub struct GainsCache {
    frames: u32,
    remaining: usize,
    choice: Option<NbvChoice>,
    rays: RayCounters,
    t_nbv_s: f64,
}

impl GainsCache {
    /// Each remaining view's (id, RSV gain).
    pub fn gains(&self) -> &[(usize, u32)] {
        self.choice.as_ref().map_or(&[], |c| &c.gains)
    }
}

fn interrupted() -> Error {
    Error::Runtime("interrupted".into())
}

impl Episode {
    /// What a method sees now; its costs go to `cost`.
    fn planning<'a>(&'a self, cost: &'a mut super::methods::PlanCost) -> Planning<'a> {
        Planning {
            cfg: &self.cfg,
            map: &self.map,
            bounds: &self.bounds,
            fov: self.fov,
            obstacles: &self.obstacles,
            log: self.log.as_ref(),
            time_s: self.scene.data.time(),
            cost,
        }
    }

    /// The RSV gains of the remaining views on the map now (and the best
    /// of them), evaluated once per map: a second call before the next frame
    /// is answered from the first.
    pub fn gains(&mut self) -> Result<&GainsCache> {
        let fresh = |c: &GainsCache| c.frames == self.sensing.frames && c.remaining == self.views.len();
        if !self.gains.as_ref().is_some_and(fresh) {
            let m = self.map.map()?;
            let mut rays = RayCounters::default();
            let (choice, t_nbv_s) = self.timer.timed(Stage::Nbv, || {
                let (r, fov, cfg, counters) = (self.cfg.map.resolution_m, self.fov, &self.cfg.rays, &mut rays);
                match cfg.rsv_gain {
                    // the authors' code reads the OctoMap itself, with no box
                    RsvGain::PastTheEnd => self.views.best(&m.tree, &self.rsv_bounds, r, fov, cfg, counters),
                    _ => self.views.best_on_threads(&m.mirror, &self.rsv_bounds, r, fov, cfg, counters, self.threads),
                }
            });
            drop(m);
            let choice = choice?;
            self.gains =
                Some(GainsCache { frames: self.sensing.frames, remaining: self.views.len(), choice, rays, t_nbv_s });
        }
        self.gains.as_ref().ok_or_else(|| Error::Runtime("the NBV gains vanished".into()))
    }

    /// The view of `pick` (a candidate is taken out of the candidates), its
    /// RSV gain, the choice's time and rays (None when no view is left).
    pub fn pick_nbv(&mut self, pick: NbvPick, seg: &mut Segment) -> Result<Option<Nbv>> {
        if let NbvPick::Pose(pose) = pick {
            return self.pose_nbv(pose, seg).map(Some);
        }
        let g = self.gains()?.clone();
        self.gains = None;
        seg.cost.rays.add(&g.rays);
        let t_nbv_s = g.t_nbv_s;
        let Some(best) = g.choice else { return Ok(None) };
        let (id, gain) = match pick {
            NbvPick::View(id) => {
                let gain = best.gains.iter().find(|(v, _)| *v == id).map(|(_, g)| *g).ok_or_else(|| {
                    Error::Input(format!(
                        "view {id} is not a remaining candidate: expected one of the {} views not visited yet (ids 0..{})",
                        self.views.len(),
                        self.cfg.views.positions as usize * crate::planning::view_space::ORIENTATIONS_PER_POSITION
                    ))
                })?;
                (id, gain)
            }
            _ => (best.view, best.gain),
        };
        let view = self.views.remove(id).ok_or_else(|| Error::Runtime("chosen view vanished".into()))?;
        if let Some(log) = &self.log {
            let remaining: Vec<CameraPose> = self.views.views.iter().map(|v| v.pose).collect();
            log.views(self.scene.data.time(), Some(&view.pose), &remaining);
        }
        Ok(Some(Nbv { view, gain, t_nbv_s }))
    }

    /// A pose of the caller's own as the step's view: its RSV gain on the map
    /// now; the candidates stay as they are.
    fn pose_nbv(&mut self, pose: CameraPose, seg: &mut Segment) -> Result<Nbv> {
        let finite = pose.position.coords.iter().chain(pose.rotation.coords.iter()).all(|c| c.is_finite());
        if !finite {
            return Err(Error::Input(format!("a view pose must be finite, got {pose:?}")));
        }
        // a pose past the map's range could not be reached, and its rays
        // would start outside the keys' range
        let limit = 2.0 * self.cfg.views.radius_m + self.cfg.rays.max_range_m;
        if pose.position.coords.norm() > limit {
            return Err(Error::Input(format!(
                "a view pose must lie within {limit} m of the object's axis (views.radius_m twice plus rays.max_range_m), got {:?}",
                pose.position
            )));
        }
        let view = View { id: POSE_OF_CALLER, pose };
        let m = self.map.map()?;
        let (gain, t_nbv_s) = self.timer.timed(Stage::Nbv, || {
            let (r, fov, cfg, counters) = (self.cfg.map.resolution_m, self.fov, &self.cfg.rays, &mut seg.cost.rays);
            match cfg.rsv_gain {
                RsvGain::PastTheEnd => rsv_gain(&m.tree, &self.rsv_bounds, r, &view, fov, cfg, counters),
                _ => rsv_gain(&m.mirror, &self.rsv_bounds, r, &view, fov, cfg, counters),
            }
        });
        drop(m);
        if let Some(log) = &self.log {
            let remaining: Vec<CameraPose> = self.views.views.iter().map(|v| v.pose).collect();
            log.views(self.scene.data.time(), Some(&view.pose), &remaining);
        }
        Ok(Nbv { view, gain: gain?, t_nbv_s })
    }

    /// The remaining view of highest RSV gain, taken out of the candidates
    /// (None when no view is left).
    pub fn select_nbv(&mut self, seg: &mut Segment) -> Result<Option<Nbv>> {
        self.pick_nbv(NbvPick::Best, seg)
    }

    /// Moves to NBV `k` by the method: its legs, then the view itself.
    pub fn move_to(
        &mut self,
        method: &mut dyn Strategy,
        k: usize,
        view: &CameraPose,
        seg: &mut Segment,
        progress: &mut dyn Progress,
        stop: &AtomicBool,
    ) -> Result<()> {
        let from = self.robot.camera_pose(&self.scene).position;
        method.begin(&mut self.planning(&mut seg.cost), k, &from, view)?;
        loop {
            let leg = method.next_leg(&mut self.planning(&mut seg.cost))?;
            let Some(leg) = leg else { break };
            self.drive_leg(method, leg, seg, progress, stop)?;
        }
        let task = Task { position: view.position, direction: view.optical_axis(), focus: None };
        self.drive_leg(method, Leg { task, limits: self.cfg.motion }, seg, progress, stop)
    }

    /// Drives one leg to its end (converged, stalled, unreachable, time limit).
    fn drive_leg(
        &mut self,
        method: &mut dyn Strategy,
        mut leg: Leg,
        seg: &mut Segment,
        progress: &mut dyn Progress,
        stop: &AtomicBool,
    ) -> Result<()> {
        let camera = self.robot.camera_pose(&self.scene).position;
        method.update_focus(&mut self.planning(&mut seg.cost), &camera, &mut leg.task, true)?;
        let Episode {
            cfg,
            scene,
            robot,
            controller,
            watch,
            sensing,
            map,
            bounds,
            fov,
            obstacles,
            log,
            overview,
            timer,
            ..
        } = self;
        let log = log.as_ref();
        let cost = &mut seg.cost;
        let mut solve_s = 0.0;
        let stats = motion::drive(scene, robot, controller, &mut leg.task, &leg.limits, watch, |scene, task, rec| {
            solve_s += rec.output.solve_s;
            if stop.load(Ordering::Relaxed) {
                return Err(interrupted());
            }
            let now = scene.data.time();
            if sensing.sense_if_due(scene, robot, map, log, timer, now)? {
                progress.tick(now);
            }
            if let Some(o) = overview.as_mut() {
                o.capture_if_due(scene, robot, task, now)?;
            }
            let mut ctx = Planning {
                cfg: &*cfg,
                map: &*map,
                bounds: &*bounds,
                fov: *fov,
                obstacles,
                log,
                time_s: now,
                cost: &mut *cost,
            };
            method.update_focus(&mut ctx, &rec.camera, task, false)
        })?;
        // the frame at the leg's end: the view itself (or the sampling
        // method's intermediate view) is sensed before anything reads the map
        let now = scene.data.time();
        if sensing.sense_at_rest(scene, robot, map, log, timer, now)? {
            progress.tick(now);
        }
        timer.add(Stage::Control, solve_s);
        seg.control_s += solve_s;
        seg.add_motion(&stats);
        Ok(())
    }
}

pub(super) fn check_stop(stop: &AtomicBool) -> Result<()> {
    if stop.load(Ordering::Relaxed) {
        Err(interrupted())
    } else {
        Ok(())
    }
}
