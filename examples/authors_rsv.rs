//! The authors' RSV gain on a map of ours, next to what their own loop
//! computes against Debian's OctoMap (`tools/authors_rsv.cc`).
//!
//! ```text
//! g++ -std=c++17 -O0 tools/authors_rsv.cc -loctomap -loctomath -o target/authors_rsv
//! cargo run --release --example authors_rsv -- MAP.bt target/authors_rsv
//! ```
//!
//! Evaluates the 200 views of the paper's view space in one call, in id order,
//! with `--profile authors`' ray grid and camera, and prints the totals over
//! views and each gain's NBV: ours (`rays.rsv_gain = "past_the_end"`), their
//! loop as compiled, its explicit storage model, any-occupied and rear-side.

use std::path::Path;
use std::process::Command;

use anyhow::{bail, Context, Result};
use focusnbv::episode::config::Profile;
use focusnbv::episode::LoadedConfig;
use focusnbv::map::grid::KeyBox;
use focusnbv::map::OcTree;
use focusnbv::planning::authors_rsv::{harness_input, parse_harness_output, HarnessRow};
use focusnbv::planning::nbv::ViewSet;
use focusnbv::planning::rays::{Fov, RayCounters, RsvGain};
use focusnbv::planning::view_space;

/// One of the harness's gains of a view.
type Gain = fn(&HarnessRow) -> u32;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [map, harness] = args.as_slice() else { bail!("usage: authors_rsv MAP.bt HARNESS") };
    let cfg = LoadedConfig::load_profile(Profile::Authors, None, &["rays.rsv_gain=\"past_the_end\"".into()])?.config;
    let tree = OcTree::read_binary(Path::new(map))?;
    let views = view_space::generate(&cfg.views);
    let fov = Fov { h: cfg.camera.hfov_deg().to_radians(), v: cfg.camera.vfov_deg.to_radians() };
    let rays = harness_input(&views, fov, &cfg.rays);
    let dir = tempfile::tempdir()?;
    let rays_file = dir.path().join("rays.txt");
    std::fs::write(&rays_file, rays)?;
    let out = Command::new(harness).arg(map).arg(&rays_file).output().with_context(|| format!("running {harness}"))?;
    if !out.status.success() {
        bail!("{harness}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let rows = parse_harness_output(&String::from_utf8(out.stdout)?)?;
    let kb = KeyBox::from_config(&cfg.map).with_floor(cfg.map.resolution_m);
    let r = cfg.map.resolution_m;
    let mut c = RayCounters::default();
    let set = ViewSet::new(views.clone());
    let ours = set.best(&tree, &kb, r, fov, &cfg.rays, &mut c)?.context("no view")?;
    let equal = rows.iter().zip(&ours.gains).filter(|(row, (_, g))| row.as_compiled == *g).count();
    let model = rows.iter().filter(|row| row.as_compiled == row.model).count();
    println!("views {}: ours = their loop on {equal}, their loop = storage model on {model}", rows.len());
    // a gain's total over the views and its NBV (ties to the lowest id)
    let total_and_nbv = |gain: Gain| {
        let best = rows.iter().max_by(|a, b| gain(a).cmp(&gain(b)).then(b.view.cmp(&a.view))).map_or(0, |r| r.view);
        (rows.iter().map(gain).sum::<u32>(), best)
    };
    let columns: [(&str, Gain); 3] =
        [("their loop", |r| r.as_compiled), ("any hit", |r| r.any_hit), ("rear side", |r| r.rear_side)];
    for (name, gain) in columns {
        let (total, best) = total_and_nbv(gain);
        println!("{name:>12}: total over views {total:>6}, NBV view {best}");
    }
    println!("{:>12}: NBV view {} (gain {})", "ours", ours.view, ours.gain);
    // the paper's rear-side test through our mirror-free query, for reference
    let rear = focusnbv::planning::rays::RayConfig { rsv_gain: RsvGain::RearSide, ..cfg.rays };
    let paper = set.best(&tree, &kb, r, fov, &rear, &mut c)?.context("no view")?;
    println!("{:>12}: NBV view {} (gain {}, our box)", "ours, paper", paper.view, paper.gain);
    Ok(())
}
