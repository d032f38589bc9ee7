//! Next-best-view selection by the rear-side-voxel gain (Isler et al. 2016):
//! a ray scores 1 when the first occupied voxel it reaches within range is
//! directly preceded by an unknown voxel; a view's gain is its number of such
//! rays; the NBV is the remaining view of highest gain (lowest id on ties).

use serde::Serialize;

use crate::error::{Error, Result};
use crate::map::grid::KeyBox;
use crate::map::raycast::VoxelQuery;
use crate::planning::authors_rsv::{past_the_end_gain, KeyRaySlots};
use crate::planning::rays::{cast_all, grid_rays, Fov, RayConfig, RayCounters, RayResult, RsvGain};
use crate::planning::view_space::View;

/// The rear-side-voxel gain of a view with a camera of FoV hfov x vfov
/// (radians), over the rays of `cfg.rsv_h_deg` x `cfg.rsv_v_deg`. With
/// `RsvGain::AnyOccupied` every ray that reaches an occupied voxel in
/// `bounds` scores (pass the box with the floor layer, as the authors' code
/// sees it). `RsvGain::PastTheEnd` needs the OctoMap itself as `map` (no
/// box: the authors' `castRay` has none) and evaluates the view alone, as the
/// first of a call ([`ViewSet::best`] carries the storage across views).
pub fn rsv_gain(
    map: &impl VoxelQuery,
    bounds: &KeyBox,
    resolution: f64,
    view: &View,
    fov: Fov,
    cfg: &RayConfig,
    counters: &mut RayCounters,
) -> Result<u32> {
    rsv_gain_with(map, bounds, resolution, view, fov, cfg, counters, &mut KeyRaySlots::new())
}

#[allow(clippy::too_many_arguments)]
fn rsv_gain_with(
    map: &impl VoxelQuery,
    bounds: &KeyBox,
    resolution: f64,
    view: &View,
    fov: Fov,
    cfg: &RayConfig,
    counters: &mut RayCounters,
    slots: &mut KeyRaySlots,
) -> Result<u32> {
    let scores: fn(&RayResult) -> bool = match cfg.rsv_gain {
        RsvGain::RearSide => |r| r.rear_side,
        RsvGain::AnyOccupied => |r| r.hit.is_some(),
        RsvGain::PastTheEnd => {
            let tree = map.octree().ok_or_else(|| {
                Error::Input("rays.rsv_gain = \"past_the_end\" reads the OctoMap itself, not a mirror of it".into())
            })?;
            return past_the_end_gain(tree, view, fov, cfg, slots, counters);
        }
    };
    let step = cfg.angular_step_deg.to_radians();
    let dirs =
        grid_rays(&view.pose.rotation, &cfg.rsv_h_deg.angles(fov.h, step), &cfg.rsv_v_deg.angles(fov.v, step), 0.0);
    let res = cast_all(map, bounds, resolution, &view.pose.position, &dirs, cfg, counters);
    Ok(res.iter().filter(|r| scores(r)).count() as u32)
}

/// The candidate views still to visit.
#[derive(Debug, Clone)]
pub struct ViewSet {
    /// The views, in view-id order.
    pub views: Vec<View>,
}

/// The outcome of an NBV selection: the chosen view and every remaining view's gain.
#[derive(Debug, Clone, Serialize)]
pub struct NbvChoice {
    /// Id of the NBV.
    pub view: usize,
    /// Its RSV gain: the number of its rays that score (see [`rsv_gain`]).
    pub gain: u32,
    /// Gains of all remaining views, by view id.
    pub gains: Vec<(usize, u32)>,
}

impl ViewSet {
    /// The set of `views` (all candidate views at an episode's start).
    pub fn new(views: Vec<View>) -> Self {
        Self { views }
    }

    /// Number of views left.
    pub fn len(&self) -> usize {
        self.views.len()
    }

    /// True when no view is left.
    pub fn is_empty(&self) -> bool {
        self.views.is_empty()
    }

    /// Evaluates every remaining view in id order (one call of the authors'
    /// view evaluation for `RsvGain::PastTheEnd`); the NBV is the highest
    /// gain, ties to the lowest id.
    pub fn best(
        &self,
        map: &impl VoxelQuery,
        bounds: &KeyBox,
        resolution: f64,
        fov: Fov,
        cfg: &RayConfig,
        counters: &mut RayCounters,
    ) -> Result<Option<NbvChoice>> {
        let mut slots = KeyRaySlots::new();
        let gains = self
            .views
            .iter()
            .map(|v| Ok((v.id, rsv_gain_with(map, bounds, resolution, v, fov, cfg, counters, &mut slots)?)))
            .collect::<Result<Vec<(usize, u32)>>>()?;
        let Some((view, gain)) = gains.iter().cloned().max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0))) else {
            return Ok(None);
        };
        Ok(Some(NbvChoice { view, gain, gains }))
    }

    /// Removes a chosen view.
    pub fn remove(&mut self, id: usize) -> Option<View> {
        let i = self.views.iter().position(|v| v.id == id)?;
        Some(self.views.remove(i))
    }

    /// The remaining view of id `id`, if it is still in the set.
    pub fn get(&self, id: usize) -> Option<&View> {
        self.views.iter().find(|v| v.id == id)
    }
}
