//! Issue 43's diagnosis: the sampling baseline's legs one by one. Runs a
//! sampling episode with a strategy that wraps the built-in one and records,
//! per leg, its target, its duration and how the camera approached it.
//!
//! ```text
//! cargo run --release --example sampling_legs -- --object chair --nbvs 10 [--set K=V ...] > legs.csv
//! ```
use std::sync::{Arc, Mutex};

use focusnbv::control::Task;
use focusnbv::episode::methods::{Leg, Planning, Sampling, Strategy};
use focusnbv::error::Result;
use focusnbv::geometry::CameraPose;
use nalgebra::Point3;

#[derive(Debug, Clone)]
struct LegTrace {
    nbv: usize,
    intermediate: bool,
    target: Point3<f64>,
    direction: nalgebra::Vector3<f64>,
    samples: Vec<(f64, Point3<f64>)>,
}

struct Traced {
    inner: Sampling,
    nbv: usize,
    legs: Arc<Mutex<Vec<LegTrace>>>,
    pending_final: Option<CameraPose>,
}

impl Strategy for Traced {
    fn keeps_focus_in_view(&self) -> bool {
        false
    }
    fn begin(&mut self, ctx: &mut Planning, k: usize, from: &Point3<f64>, view: &CameraPose) -> Result<()> {
        self.nbv = k;
        self.pending_final = Some(*view);
        self.inner.begin(ctx, k, from, view)
    }
    fn next_leg(&mut self, ctx: &mut Planning) -> Result<Option<Leg>> {
        let leg = self.inner.next_leg(ctx)?;
        let mut legs = self.legs.lock().unwrap();
        match &leg {
            Some(l) => legs.push(LegTrace {
                nbv: self.nbv,
                intermediate: true,
                target: l.task.position,
                direction: l.task.direction,
                samples: vec![],
            }),
            None => {
                if let Some(v) = self.pending_final.take() {
                    legs.push(LegTrace {
                        nbv: self.nbv,
                        intermediate: false,
                        target: v.position,
                        direction: v.optical_axis(),
                        samples: vec![],
                    })
                }
            }
        }
        Ok(leg)
    }
    fn update_focus(&mut self, ctx: &mut Planning, camera: &Point3<f64>, _task: &mut Task, _start: bool) -> Result<()> {
        if let Some(l) = self.legs.lock().unwrap().last_mut() {
            l.samples.push((ctx.time_s, *camera));
        }
        Ok(())
    }
}

fn main() -> anyhow::Result<()> {
    use focusnbv::episode::{self, EpisodeOptions, LoadedConfig, Method, Quiet};
    use focusnbv::robot::RobotSpec;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |name: &str, default: &str| {
        args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned().unwrap_or(default.into())
    };
    let robot = RobotSpec::load(&arg("--robot", "wheeled"))?;
    let mut sets = vec![format!("nbvs={}", arg("--nbvs", "10"))];
    sets.extend(args.windows(2).filter(|w| w[0] == "--set").map(|w| w[1].clone()));
    let config = LoadedConfig::load(None, &sets)?.for_robot(&robot)?.config;
    let legs = Arc::new(Mutex::new(vec![]));
    let l2 = legs.clone();
    let opts = EpisodeOptions {
        robot,
        object: arg("--object", "chair"),
        method: Method::custom("sampling_traced", move || {
            Box::new(Traced { inner: Sampling::default(), nbv: 0, legs: l2.clone(), pending_final: None })
        })?,
        scene: "free".into(),
        config,
        cache_dir: focusnbv::evaluation::ground_truth::default_cache_dir(),
        out: arg("--out", "out/sampling_legs").into(),
        video: None,
        threads: episode::default_threads(),
    };
    let stop = std::sync::atomic::AtomicBool::new(false);
    let r = episode::run(&opts, &mut Quiet, &stop)?;
    eprintln!("coverage {:.4}, T_exec {:.1} s", r.coverage, r.t_exec_s);
    println!("nbv,intermediate,target_z,dir_z,duration_s,slow_s,final_dist_m,final_z,start_z,path_m");
    for l in legs.lock().unwrap().iter() {
        let (Some(first), Some(last)) = (l.samples.first(), l.samples.last()) else { continue };
        let mut slow = 0.0;
        let mut path = 0.0;
        for w in l.samples.windows(2) {
            let dt = w[1].0 - w[0].0;
            let d = (w[1].1 - w[0].1).norm();
            path += d;
            if dt > 0.0 && d / dt < 0.03 {
                slow += dt;
            }
        }
        println!(
            "{},{},{:.3},{:.3},{:.2},{:.2},{:.4},{:.3},{:.3},{:.3}",
            l.nbv,
            l.intermediate,
            l.target.z,
            l.direction.z,
            last.0 - first.0,
            slow,
            (last.1 - l.target).norm(),
            last.1.z,
            first.1.z,
            path
        );
    }
    Ok(())
}
