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
use crate::planning::rays::RsvGain;
use crate::planning::view_space::View;

/// The NBV of a step: the view, its RSV gain and the time it took to choose (s).
pub struct Nbv {
    /// The chosen view (taken out of the candidates).
    pub view: View,
    /// Its RSV gain.
    pub gain: u32,
    /// Wall time of the choice (s).
    pub t_nbv_s: f64,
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

    /// The remaining view of highest RSV gain, taken out of the candidates
    /// (None when no view is left).
    pub fn select_nbv(&mut self, seg: &mut Segment) -> Result<Option<Nbv>> {
        let m = self.map.map()?;
        let (choice, t_nbv_s) = self.timer.timed(Stage::Nbv, || {
            let (r, fov, rays, counters) = (self.cfg.map.resolution_m, self.fov, &self.cfg.rays, &mut seg.cost.rays);
            match rays.rsv_gain {
                // the authors' code reads the OctoMap itself, with no box
                RsvGain::PastTheEnd => self.views.best(&m.tree, &self.rsv_bounds, r, fov, rays, counters),
                _ => self.views.best_on_threads(&m.mirror, &self.rsv_bounds, r, fov, rays, counters, self.threads),
            }
        });
        drop(m);
        let choice = choice?;
        let Some(choice) = choice else { return Ok(None) };
        let view = self.views.remove(choice.view).ok_or_else(|| Error::Runtime("chosen view vanished".into()))?;
        if let Some(log) = &self.log {
            let remaining: Vec<CameraPose> = self.views.views.iter().map(|v| v.pose).collect();
            log.views(self.scene.data.time(), Some(&view.pose), &remaining);
        }
        Ok(Some(Nbv { view, gain: choice.gain, t_nbv_s }))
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
