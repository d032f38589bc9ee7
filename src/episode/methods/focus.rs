//! The paper's method and its two ablations, as configurations of one
//! strategy: where the focus point comes from, and whether the controller
//! keeps it in view.
//!
//! The focus point is recomputed whenever the camera has moved more than
//! `focus.update_distance_m` from where the last one was computed: at the
//! start of each leg and after every control step (paper Section IV-B).

use nalgebra::Point3;

use super::{Planning, Strategy};
use crate::control::Task;
use crate::error::Result;
use crate::planning::focus::{focus_point, FocusTracker};

/// Where the focus point comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FocusSource {
    /// The highest-entropy ray of the expanded FoV (paper Section IV-B).
    Computed,
    /// The centre of the search space at the view height (ablation 2).
    SearchCentre,
}

/// Focus (Computed, in view), only_focus (Computed, not in view),
/// only_visibility (SearchCentre, in view).
#[derive(Debug, Clone)]
pub struct FocusMethod {
    source: FocusSource,
    in_view: bool,
    tracker: FocusTracker,
}

impl FocusMethod {
    /// A focus-point strategy; `in_view` puts the visibility constraint on it.
    pub fn new(source: FocusSource, in_view: bool) -> Self {
        Self { source, in_view, tracker: FocusTracker::default() }
    }

    /// Recomputes the focus point when due; true when it did.
    fn refresh(&mut self, ctx: &mut Planning, camera: &Point3<f64>) -> Result<bool> {
        if !self.tracker.due(camera, &ctx.cfg.focus) {
            return Ok(false);
        }
        let m = ctx.map.map()?;
        let (cfg, bounds) = (ctx.cfg, ctx.bounds);
        let f = ctx
            .cost
            .time(|rays| focus_point(&m.mirror, bounds, cfg.map.resolution_m, camera, &cfg.focus, &cfg.rays, rays));
        drop(m);
        self.tracker.set(f);
        ctx.cost.focus_points += 1;
        if let Some(log) = ctx.log {
            log.focus(ctx.time_s, &f.point);
        }
        Ok(true)
    }
}

impl Strategy for FocusMethod {
    fn keeps_focus_in_view(&self) -> bool {
        self.in_view
    }

    fn update_focus(&mut self, ctx: &mut Planning, camera: &Point3<f64>, task: &mut Task, start: bool) -> Result<()> {
        match self.source {
            FocusSource::SearchCentre => {
                if start {
                    task.focus = Some(Point3::new(0.0, 0.0, ctx.cfg.views.height_m));
                }
            }
            FocusSource::Computed => {
                let fresh = self.refresh(ctx, camera)?;
                // a leg starts with the current point even when it is not due
                if self.in_view && (fresh || start) {
                    task.focus = self.tracker.current.map(|f| f.point);
                }
            }
        }
        Ok(())
    }
}
