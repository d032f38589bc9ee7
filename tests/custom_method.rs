//! A sixth method, added by following docs/episode.md alone: the guide's
//! example (`examples/custom_method.rs`, quoted whole in the guide) runs a
//! short episode through the same loop as the built-in methods.

mod common;

#[path = "../examples/custom_method.rs"]
mod example;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use focusnbv::episode::methods::{Leg, Planning, Strategy};
use focusnbv::episode::{self, Method, Quiet};

/// Counts the legs the wrapped strategy hands the loop.
struct Counted(example::HighRoad, Arc<AtomicUsize>);

impl Strategy for Counted {
    fn keeps_focus_in_view(&self) -> bool {
        self.0.keeps_focus_in_view()
    }
    fn begin(
        &mut self,
        ctx: &mut Planning,
        k: usize,
        from: &nalgebra::Point3<f64>,
        view: &focusnbv::geometry::CameraPose,
    ) -> focusnbv::error::Result<()> {
        self.0.begin(ctx, k, from, view)
    }
    fn next_leg(&mut self, ctx: &mut Planning) -> focusnbv::error::Result<Option<Leg>> {
        let leg = self.0.next_leg(ctx)?;
        if leg.is_some() {
            self.1.fetch_add(1, Ordering::Relaxed);
        }
        Ok(leg)
    }
}

#[test]
fn the_guides_method_runs_an_episode_through_the_loop() {
    let dir = tempfile::tempdir().unwrap();
    let legs = Arc::new(AtomicUsize::new(0));
    let counter = legs.clone();
    let method =
        Method::custom("high_road", move || Box::new(Counted(example::HighRoad::default(), counter.clone()))).unwrap();
    let opts = common::small_options(common::wheeled(), method, dir.path(), &["nbvs=2".to_string()]);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let r = episode::run(&opts, &mut Quiet, &stop).unwrap();
    assert!(r.complete);
    assert_eq!(r.steps.len(), 3);
    assert_eq!(legs.load(Ordering::Relaxed), 2, "one waypoint per NBV");
    // every leg ends with a frame: the waypoint's and the NBV's
    assert!(r.steps[1..].iter().all(|s| s.frames >= 2), "{:?}", r.steps.iter().map(|s| s.frames).collect::<Vec<_>>());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap()).unwrap();
    assert_eq!(v["method"], "high_road");
}

/// The guide quotes the example whole: what it tells a reader is what compiles here.
#[test]
fn the_guide_quotes_the_example_that_compiles() {
    let root = env!("CARGO_MANIFEST_DIR");
    let guide = std::fs::read_to_string(format!("{root}/docs/episode.md")).unwrap();
    let example = std::fs::read_to_string(format!("{root}/examples/custom_method.rs")).unwrap();
    assert!(
        guide.contains(&format!("```rust\n{example}```")),
        "docs/episode.md does not quote examples/custom_method.rs whole"
    );
}
