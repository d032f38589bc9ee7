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

/// The gains of `views`, in their order (one storage for the authors' rays
/// across them all, as one call of their view evaluation).
fn gains_of(
    views: &[View],
    map: &impl VoxelQuery,
    bounds: &KeyBox,
    resolution: f64,
    fov: Fov,
    cfg: &RayConfig,
    counters: &mut RayCounters,
) -> Result<Vec<(usize, u32)>> {
    let mut slots = KeyRaySlots::new();
    views
        .iter()
        .map(|v| Ok((v.id, rsv_gain_with(map, bounds, resolution, v, fov, cfg, counters, &mut slots)?)))
        .collect()
}

/// The NBV among `gains`: the highest, ties to the lowest id.
fn choose(gains: Vec<(usize, u32)>) -> Option<NbvChoice> {
    let (view, gain) = gains.iter().cloned().max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))?;
    Some(NbvChoice { view, gain, gains })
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
        let gains = gains_of(&self.views, map, bounds, resolution, fov, cfg, counters)?;
        Ok(choose(gains))
    }

    /// [`best`](Self::best) on `threads` threads, each evaluating a run of
    /// consecutive views: the same gains, ray counts and NBV for any number.
    /// `RsvGain::PastTheEnd` runs on one (its storage carries from view to view).
    #[allow(clippy::too_many_arguments)]
    pub fn best_on_threads(
        &self,
        map: &(impl VoxelQuery + Sync),
        bounds: &KeyBox,
        resolution: f64,
        fov: Fov,
        cfg: &RayConfig,
        counters: &mut RayCounters,
        threads: usize,
    ) -> Result<Option<NbvChoice>> {
        if threads <= 1 || cfg.rsv_gain == RsvGain::PastTheEnd || self.views.len() < 2 {
            return self.best(map, bounds, resolution, fov, cfg, counters);
        }
        let per = self.views.len().div_ceil(threads);
        let mut shares = self.views.chunks(per);
        let first = shares.next().unwrap_or_default();
        let (mine, theirs) = std::thread::scope(|s| {
            let handles: Vec<_> = shares
                .map(|share| {
                    s.spawn(move || {
                        let mut c = RayCounters::default();
                        gains_of(share, map, bounds, resolution, fov, cfg, &mut c).map(|g| (g, c))
                    })
                })
                .collect();
            let mut c = RayCounters::default();
            let mine = gains_of(first, map, bounds, resolution, fov, cfg, &mut c).map(|g| (g, c));
            let theirs: Vec<_> = handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|_| Err(Error::Runtime("an NBV thread panicked".into()))))
                .collect();
            (mine, theirs)
        });
        let mut gains = Vec::with_capacity(self.views.len());
        for part in std::iter::once(mine).chain(theirs) {
            let (g, c) = part?;
            gains.extend(g);
            counters.add(&c);
        }
        Ok(choose(gains))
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
