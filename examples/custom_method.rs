//! A method of one's own, from docs/episode.md ("Methods, and adding one"):
//! on the way to each NBV the camera first goes through a waypoint half way
//! there and 0.2 m higher, then to the NBV.
//!
//! ```text
//! cargo run --release --example custom_method -- --object chair --nbvs 3 --out out/high_road
//! ```

use focusnbv::control::Task;
use focusnbv::episode::methods::{Leg, Planning, Strategy};
use focusnbv::error::Result;
use focusnbv::geometry::CameraPose;
use nalgebra::{Point3, Vector3};

/// Half way to each NBV, 0.2 m higher, looking the NBV's way; then the NBV.
#[derive(Debug, Default)]
pub struct HighRoad {
    waypoint: Option<Task>,
}

impl Strategy for HighRoad {
    fn keeps_focus_in_view(&self) -> bool {
        false
    }

    fn begin(&mut self, _ctx: &mut Planning, _k: usize, from: &Point3<f64>, view: &CameraPose) -> Result<()> {
        let position = nalgebra::center(from, &view.position) + Vector3::z() * 0.2;
        self.waypoint = Some(Task { position, direction: view.optical_axis(), focus: None });
        Ok(())
    }

    fn next_leg(&mut self, ctx: &mut Planning) -> Result<Option<Leg>> {
        // one leg before the NBV, under the episode's motion limits
        Ok(self.waypoint.take().map(|task| Leg { task, limits: ctx.cfg.motion }))
    }
}

// --- running it: the same episode as `focusnbv episode`, with this method
#[allow(dead_code)]
fn main() -> anyhow::Result<()> {
    use focusnbv::episode::{self, EpisodeOptions, LoadedConfig, Method, Quiet};
    use focusnbv::robot::RobotSpec;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |name: &str, default: &str| {
        args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned().unwrap_or(default.into())
    };
    let robot = RobotSpec::load(&arg("--robot", "wheeled"))?;
    let sets = vec![format!("nbvs={}", arg("--nbvs", "3"))];
    let config = LoadedConfig::load(None, &sets)?.for_robot(&robot)?.config;
    let opts = EpisodeOptions {
        robot,
        object: arg("--object", "chair"),
        method: Method::custom("high_road", || Box::new(HighRoad::default()))?,
        scene: "free".into(),
        config,
        cache_dir: None,
        out: arg("--out", "out/high_road").into(),
        video: None,
        threads: episode::default_threads(),
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let r = episode::run(&opts, &mut Quiet, &stop)?;
    println!("{}: coverage {:.4}, AUC {:.4}, T_exec {:.1} s", opts.method.name(), r.coverage, r.auc, r.t_exec_s);
    Ok(())
}
