//! `focusnbv bench`: benchmarks of the hot paths (perception, planning,
//! control) and the sweep to the candidate views.

use anyhow::Context;
use focusnbv::robot::RobotSpec;
use focusnbv::sim::scene::load_obstacles;

#[derive(Clone, Copy, clap::ValueEnum)]
enum BenchWhat {
    Perception,
    Planning,
    Control,
    /// Drive to the candidate views: reached / stalled / unreachable.
    Sweep,
    All,
}

#[derive(clap::Args)]
pub struct BenchArgs {
    #[arg(value_enum, default_value_t = BenchWhat::All)]
    what: BenchWhat,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Frames per measurement.
    #[arg(long, default_value_t = 24)]
    frames: usize,
    /// sweep: the robot, a built-in's name (wheeled, b1_z1, spot_arm, tiago; `robot list`) or a description file (.toml; docs/robots.md).
    #[arg(long, default_value = "wheeled")]
    robot: String,
    /// sweep: free, cluttered, cluttered:N (a seeded layout) or a TOML scene file.
    #[arg(long, default_value = "free")]
    scene: String,
    /// sweep: each view from where the last one ended (default: from home).
    #[arg(long)]
    chained: bool,
    /// sweep: every N-th candidate view.
    #[arg(long, default_value_t = 1)]
    every: usize,
    /// sweep: keep the object's centre in view on the way (the soft
    /// visibility constraint, as the only_visibility method does).
    #[arg(long)]
    focus_center: bool,
    /// sweep: visit the views in the order k * STRIDE mod count (long
    /// trips when chained, as in episodes; coprime with the count).
    #[arg(long, default_value_t = 1)]
    stride: usize,
    /// sweep: episode settings, e.g. --set controller.posture_weight=0
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    let BenchArgs { what, json, frames, .. } = args;
    // timings compare only on one processor: say which (stderr keeps --json's stdout one object)
    let machine = focusnbv::provenance::Machine::this();
    eprintln!(
        "machine: {}, {} cores, {}; map kernels: {}",
        machine.host, machine.cores, machine.cpu, machine.map_kernel
    );
    let results = match what {
        BenchWhat::Sweep => return sweep(args),
        BenchWhat::Perception => focusnbv::bench::perception(frames.max(1))?,
        BenchWhat::Control => focusnbv::bench::control()?,
        BenchWhat::Planning => focusnbv::bench::planning()?,
        BenchWhat::All => {
            let mut r = focusnbv::bench::perception(frames.max(1))?;
            r.extend(focusnbv::bench::planning()?);
            r.extend(focusnbv::bench::control()?);
            r
        }
    };
    if json {
        println!("{}", serde_json::to_string(&results).context("serialising results")?);
    } else {
        for (k, v) in &results {
            println!("{k:<24} {v:>10.3}");
        }
    }
    Ok(())
}

/// Drives to the candidate views and prints a line per view and the counts.
fn sweep(args: BenchArgs) -> anyhow::Result<()> {
    let BenchArgs { json, robot, scene, chained, every, focus_center, stride, sets, .. } = args;
    let kind = RobotSpec::load(&robot)?;
    let opts = focusnbv::bench::SweepOptions { chained, every, focus_center, stride };
    let rows = focusnbv::bench::sweep(&kind, load_obstacles(&scene)?, opts, &sets, |r| {
        if !json {
            println!(
                "view {:>3}  {:<11} {:>6.1} s  position {:.4} m  direction {:.4}  contacts {}{}",
                r.view,
                r.termination.name(),
                r.sim_time_s,
                r.position_error_m,
                r.direction_error,
                r.contacts,
                r.unreachable.as_deref().map(|u| format!("  ({u})")).unwrap_or_default()
            );
        }
    })?;
    let mut counts = std::collections::BTreeMap::new();
    for r in &rows {
        *counts.entry(r.termination.name()).or_insert(0usize) += 1;
    }
    if json {
        println!("{}", serde_json::to_string(&rows).context("serialising the sweep")?);
    } else {
        let t: f64 = rows.iter().map(|r| r.sim_time_s).sum();
        let c: usize = rows.iter().map(|r| r.contacts).sum();
        println!(
            "{robot} {scene}{}{}: {counts:?}, {t:.0} s simulated, {c} contacts",
            if chained { " chained" } else { "" },
            if focus_center { " focus centre" } else { "" }
        );
    }
    Ok(())
}
