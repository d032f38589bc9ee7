//! The paper's method and its two ablations, as configurations of one
//! strategy: where the focus point comes from, and whether the controller
//! keeps it in view.
//!
//! The focus point is recomputed whenever the camera has moved more than
//! `focus.update_distance_m` from where the last one was computed, checked at
//! the start of each leg and after every control step (paper Section IV-B),
//! and afresh at the start of every segment: the last segment's point was
//! computed on a map without the frames taken since, from where that
//! segment's camera was.

use nalgebra::{Point3, Vector3};

use super::{Planning, Strategy};
use crate::control::Task;
use crate::error::{Error, Result};
use crate::geometry::{unit, CameraPose};
use crate::planning::focus::{focus_point, FocusPoint, FocusTracker};

/// Where the focus point comes from.
pub enum FocusSource {
    /// The highest-entropy ray of the expanded FoV (paper Section IV-B).
    Computed,
    /// The centre of the search space at the view height (ablation 2).
    SearchCentre,
    /// The caller's own (a Python callable, say), asked at the moments the
    /// computed point is: at each segment's start and whenever the camera has
    /// moved `focus.update_distance_m` from where the last one was asked.
    Policy(Box<dyn FocusPolicy>),
}

impl std::fmt::Debug for FocusSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FocusSource::Computed => "Computed",
            FocusSource::SearchCentre => "SearchCentre",
            FocusSource::Policy(_) => "Policy",
        })
    }
}

/// What a focus policy is asked with: where the camera is and where the segment goes.
#[derive(Debug, Clone, Copy)]
pub struct FocusQuery {
    /// The camera's position now (world frame, m).
    pub camera: Point3<f64>,
    /// The segment's NBV number (1-based).
    pub nbv: usize,
    /// The view the segment goes to.
    pub view: CameraPose,
}

/// A focus point of the caller's own: called when one is due (its wall time
/// counts as planning, the paper's T_comp). An error ends the episode.
pub trait FocusPolicy: Send {
    /// The focus point for `query` (world frame, m), seeing the map through `ctx`.
    fn focus_point(&mut self, ctx: &mut Planning, query: &FocusQuery) -> Result<Point3<f64>>;
}

/// Focus (Computed, in view), only_focus (Computed, not in view),
/// only_visibility (SearchCentre, in view); a caller's focus policy (Policy).
#[derive(Debug)]
pub struct FocusMethod {
    source: FocusSource,
    in_view: bool,
    tracker: FocusTracker,
    /// The segment under way (NBV number and view), for a policy's query.
    segment: Option<(usize, CameraPose)>,
}

impl FocusMethod {
    /// A focus-point strategy; `in_view` puts the visibility constraint on it.
    pub fn new(source: FocusSource, in_view: bool) -> Self {
        Self { source, in_view, tracker: FocusTracker::default(), segment: None }
    }

    /// Recomputes the focus point when due; true when it did.
    fn refresh(&mut self, ctx: &mut Planning, camera: &Point3<f64>) -> Result<bool> {
        if !self.tracker.due(camera, &ctx.cfg.focus) {
            return Ok(false);
        }
        let f = match &mut self.source {
            FocusSource::Policy(policy) => {
                let (nbv, view) =
                    self.segment.ok_or_else(|| Error::Runtime("a focus point asked for outside a segment".into()))?;
                let query = FocusQuery { camera: *camera, nbv, view };
                let started = std::time::Instant::now();
                let point = policy.focus_point(ctx, &query);
                ctx.cost.t_comp_s += started.elapsed().as_secs_f64();
                let point = point?;
                // as a view pose's: within the map's reach of the object's axis
                let limit = 2.0 * ctx.cfg.views.radius_m + ctx.cfg.rays.max_range_m;
                if !point.coords.iter().all(|c| c.is_finite()) || point.coords.norm() > limit {
                    return Err(Error::Input(format!(
                        "the focus policy returned {point:?}: expected a finite point within {limit} m of the object's axis"
                    )));
                }
                let direction = unit(&(point - camera)).unwrap_or_else(Vector3::zeros);
                FocusPoint { point, direction, entropy: f64::NAN, from: *camera }
            }
            _ => {
                let m = ctx.map.map()?;
                let cfg = ctx.cfg;
                // the planning map (map.planning_resolution_m) when there is one
                let v = m.planning_view(ctx.bounds);
                let f = ctx
                    .cost
                    .time(|rays| focus_point(v.mirror, v.bounds, v.resolution, camera, &cfg.focus, &cfg.rays, rays));
                drop(m);
                f
            }
        };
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

    fn begin(&mut self, _ctx: &mut Planning, k: usize, _from: &Point3<f64>, view: &CameraPose) -> Result<()> {
        self.tracker.reset();
        self.segment = Some((k, *view));
        Ok(())
    }

    fn update_focus(&mut self, ctx: &mut Planning, camera: &Point3<f64>, task: &mut Task, start: bool) -> Result<()> {
        match self.source {
            FocusSource::SearchCentre => {
                if start {
                    task.focus = Some(Point3::new(0.0, 0.0, ctx.cfg.views.height_m));
                }
            }
            FocusSource::Computed | FocusSource::Policy(_) => {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::config::EpisodeConfig;
    use crate::episode::methods::PlanCost;
    use crate::map::grid::KeyBox;
    use crate::map::pipeline::PipelinedMap;
    use crate::map::Map;
    use crate::planning::rays::Fov;
    use nalgebra::UnitQuaternion;

    #[test]
    fn a_new_segment_computes_its_own_focus_point() {
        let mut cfg = EpisodeConfig::default();
        cfg.map.resolution_m = 0.1;
        let map = PipelinedMap::new(Map::new(&cfg.map, &cfg.camera).unwrap(), false).unwrap();
        let bounds = KeyBox::from_config(&cfg.map);
        let mut cost = PlanCost::default();
        let mut ctx = Planning {
            cfg: &cfg,
            map: &map,
            bounds: &bounds,
            fov: Fov { h: 1.0, v: 0.8 },
            obstacles: &[],
            log: None,
            time_s: 0.0,
            cost: &mut cost,
        };
        let mut m = FocusMethod::new(FocusSource::Computed, true);
        let camera = Point3::new(3.0, 0.0, 0.45);
        let view = CameraPose { position: Point3::new(-3.0, 0.0, 0.45), rotation: UnitQuaternion::identity() };
        let mut task = Task { position: view.position, direction: Vector3::x(), focus: None };
        // the last segment's point, computed where this segment starts
        m.update_focus(&mut ctx, &camera, &mut task, true).unwrap();
        assert_eq!(ctx.cost.focus_points, 1);
        // a new segment from the same place: its first leg gets a point of its own
        m.begin(&mut ctx, 2, &camera, &view).unwrap();
        m.update_focus(&mut ctx, &camera, &mut task, true).unwrap();
        assert_eq!(ctx.cost.focus_points, 2, "the first leg kept the last segment's point");
        // within a segment the point is kept until the camera has moved 1 m
        m.update_focus(&mut ctx, &Point3::new(2.9, 0.3, 0.45), &mut task, false).unwrap();
        assert_eq!(ctx.cost.focus_points, 2);
    }
}
