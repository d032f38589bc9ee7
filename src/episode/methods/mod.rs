//! How the robot moves between NBVs: one [`Strategy`] per method.
//!
//! The episode loop owns sensing, metrics and recording; a strategy decides
//! the legs of a segment (the NBV, or intermediate views before it) and what
//! happens to the task's focus point before each leg and after every control
//! step. A method of one's own: a type implementing [`Strategy`], run with
//! [`Method::custom`]; a built-in one (a name on the command line): a file
//! here with that type (and its `mod` line), and one line in the `methods!`
//! list below (docs/episode.md, "Methods, and adding one").

mod focus;
mod no_path;
mod sampling;

use std::time::Instant;

use nalgebra::Point3;
use serde::Serialize;

pub use focus::{FocusMethod, FocusPolicy, FocusQuery, FocusSource};
pub use no_path::NoPath;
pub use sampling::Sampling;

use super::config::EpisodeConfig;
use crate::control::Task;
use crate::error::{Error, Result};
use crate::geometry::{CameraPose, Solid};
use crate::log::EpisodeLog;
use crate::map::grid::KeyBox;
use crate::map::pipeline::PipelinedMap;
use crate::motion::MotionLimits;
use crate::planning::rays::{Fov, RayCounters};

/// The list of built-in methods: each line is a variant of [`Method`], its
/// name on the command line and in results, and the strategy that carries it out.
macro_rules! methods {
    ($($(#[doc = $doc:literal])* $variant:ident = $name:literal => $strategy:expr;)+) => {
        /// How the robot moves between NBVs: a built-in method (the name a
        /// user gives), or a [`Method::custom`] strategy of the caller's own.
        #[derive(Clone)]
        pub enum Method {
            $($(#[doc = $doc])* $variant,)+
            /// A strategy the caller supplies ([`Method::custom`]): a method
            /// of their own, run by the same loop as the built-in ones.
            Custom(CustomMethod),
        }

        impl Method {
            /// Every built-in method, in the order reports list them.
            pub const ALL: &'static [Method] = &[$(Method::$variant),+];

            /// The built-in methods' names, in [`Method::ALL`]'s order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name on the command line and in results.
            pub fn name(&self) -> &str {
                match self {
                    $(Method::$variant => $name,)+
                    Method::Custom(c) => &c.name,
                }
            }

            /// A new strategy that carries the method out (one per episode).
            pub fn strategy(&self) -> Box<dyn Strategy> {
                match self {
                    $(Method::$variant => Box::new($strategy),)+
                    Method::Custom(c) => (c.make)(),
                }
            }
        }
    };
}

methods! {
    /// Focus point recomputed every metre, kept in view by the soft visibility constraint.
    Focus = "focus" => FocusMethod::new(FocusSource::Computed, true);
    /// The same controller, no visibility constraint.
    NoPath = "no_path" => NoPath;
    /// RRT* path, sampled views around its nodes, best by ENT, visited in turn.
    Sampling = "sampling" => Sampling::default();
    /// Ablation 1: focus points computed, no visibility constraint.
    OnlyFocus = "only_focus" => FocusMethod::new(FocusSource::Computed, false);
    /// Ablation 2: visibility constraint on the search-space centre.
    OnlyVisibility = "only_visibility" => FocusMethod::new(FocusSource::SearchCentre, true);
}

/// A method of the caller's own: its name (in results) and how to make its
/// strategy for an episode.
#[derive(Clone)]
pub struct CustomMethod {
    name: String,
    make: std::sync::Arc<dyn Fn() -> Box<dyn Strategy> + Send + Sync>,
}

impl Method {
    /// The built-in method of a name (an input error naming the valid ones otherwise).
    pub fn parse(s: &str) -> Result<Self> {
        Method::ALL
            .iter()
            .find(|m| m.name() == s)
            .cloned()
            .ok_or_else(|| Error::Input(format!("unknown method '{s}': expected one of {}", Method::NAMES.join(", "))))
    }

    /// A method of the caller's own: `make` gives a fresh strategy for each
    /// episode; `name` is what results and reports call it (an input error
    /// for an empty name or a built-in one).
    pub fn custom(
        name: impl Into<String>,
        make: impl Fn() -> Box<dyn Strategy> + Send + Sync + 'static,
    ) -> Result<Self> {
        let name = name.into();
        if name.trim().is_empty() || Method::ALL.iter().any(|m| m.name() == name) {
            return Err(Error::Input(format!(
                "a custom method's name must be new and not empty, got '{name}' (built-in: {})",
                Method::NAMES.join(", ")
            )));
        }
        Ok(Method::Custom(CustomMethod { name, make: std::sync::Arc::new(make) }))
    }
}

impl PartialEq for Method {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}
impl Eq for Method {}

impl std::fmt::Debug for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// One motion of a segment: where the camera goes, under which limits.
#[derive(Debug, Clone, Copy)]
pub struct Leg {
    /// Where the camera goes (and the focus point, if any).
    pub task: Task,
    /// Convergence and time limits of the motion.
    pub limits: MotionLimits,
}

/// What a segment's planning cost: the paper's T_comp and its counts.
#[derive(Debug, Clone, Default)]
pub struct PlanCost {
    /// Planning wall time (s): focus points, RRT*, view evaluations.
    pub t_comp_s: f64,
    /// Focus points computed.
    pub focus_points: u32,
    /// Sampled views whose entropy (ENT) was evaluated.
    pub views_evaluated: u32,
    /// Rays cast for the NBV choice and the method's planning.
    pub rays: RayCounters,
}

impl PlanCost {
    /// Runs `f` as planning: its wall time counts towards T_comp.
    pub fn time<T>(&mut self, f: impl FnOnce(&mut RayCounters) -> T) -> T {
        let t = Instant::now();
        let out = f(&mut self.rays);
        self.t_comp_s += t.elapsed().as_secs_f64();
        out
    }
}

/// What a strategy sees of the episode: the map, the scene's obstacles and
/// the settings; where its planning cost and log output go.
pub struct Planning<'a> {
    /// The episode's settings.
    pub cfg: &'a EpisodeConfig,
    /// The map (queries wait for every submitted frame).
    pub map: &'a PipelinedMap,
    /// The metrics box, in keys (rays stop at its faces).
    pub bounds: &'a KeyBox,
    /// The real camera's FoV (rad).
    pub fov: Fov,
    /// The scene's obstacles, as solids.
    pub obstacles: &'a [Solid],
    /// The MCAP log, when one is written.
    pub log: Option<&'a EpisodeLog>,
    /// Simulated time now (s).
    pub time_s: f64,
    /// Where the segment's planning cost accumulates.
    pub cost: &'a mut PlanCost,
}

/// A method: the legs of each segment and the focus point of each task.
pub trait Strategy {
    /// Whether the controller keeps the task's focus point in view (the soft
    /// visibility constraint is in the QP).
    fn keeps_focus_in_view(&self) -> bool;

    /// A new segment to NBV `k` (1-based) at `view`, the camera at `from`.
    fn begin(&mut self, _ctx: &mut Planning, _k: usize, _from: &Point3<f64>, _view: &CameraPose) -> Result<()> {
        Ok(())
    }

    /// The next leg before the NBV itself; None when the NBV is next.
    fn next_leg(&mut self, _ctx: &mut Planning) -> Result<Option<Leg>> {
        Ok(None)
    }

    /// Before each leg (`start`) and after every control step: may set the
    /// task's focus point. `camera` is the camera's position.
    fn update_focus(
        &mut self,
        _ctx: &mut Planning,
        _camera: &Point3<f64>,
        _task: &mut Task,
        _start: bool,
    ) -> Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_valid_ones() {
        assert_eq!(Method::ALL.len(), Method::NAMES.len());
        for (m, name) in Method::ALL.iter().zip(Method::NAMES) {
            assert_eq!(m.name(), *name);
            assert_eq!(&Method::parse(m.name()).unwrap(), m);
        }
        let e = Method::parse("teleport").unwrap_err().to_string();
        assert!(e.contains("teleport") && e.contains("only_visibility"), "{e}");
    }

    #[test]
    fn only_the_visibility_methods_keep_a_focus_point_in_view() {
        for m in Method::ALL {
            let keeps = matches!(m, Method::Focus | Method::OnlyVisibility);
            assert_eq!(m.strategy().keeps_focus_in_view(), keeps, "{}", m.name());
        }
    }

    #[test]
    fn a_custom_method_is_named_by_its_caller_and_never_shadows_a_built_in_one() {
        let m = Method::custom("wiggle", || Box::new(NoPath)).unwrap();
        assert_eq!(m.name(), "wiggle");
        assert!(!m.strategy().keeps_focus_in_view());
        assert_eq!(serde_json::to_string(&m).unwrap(), "\"wiggle\"");
        assert_eq!(serde_json::to_string(&Method::NoPath).unwrap(), "\"no_path\"");
        for bad in ["focus", "", "  "] {
            assert!(Method::custom(bad, || Box::new(NoPath)).is_err(), "{bad:?}");
        }
    }
}
