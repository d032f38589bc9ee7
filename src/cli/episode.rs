//! `focusnbv episode`: reconstructs one object with one robot and one method
//! (NBVs by RSV, motion by the method) and prints its steps.

use std::path::{Path, PathBuf};

use focusnbv::episode::config::Profile;
use focusnbv::episode::{self, EpisodeOptions, EpisodeResult, LoadedConfig, Method};
use focusnbv::robot::RobotSpec;

use super::common::{print_video, stop_requests, Bar, ObjectArgs};

#[derive(clap::Args)]
pub struct EpisodeArgs {
    /// The robot: a built-in's name (wheeled, b1_z1, spot_arm, tiago; `robot list`) or a robot description file (.toml; docs/robots.md).
    #[arg(long)]
    robot: String,
    /// A built-in name, a library name CATEGORY/N or a path to an .obj, .stl or .ply mesh.
    #[arg(long)]
    object: String,
    /// How the robot moves between NBVs.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(Method::NAMES))]
    method: String,
    /// Number of NBVs (overrides the configuration's `nbvs`).
    #[arg(long)]
    nbvs: Option<usize>,
    /// The seed of the random streams (the configuration's `seed`, default
    /// 0): the sampling method's RRT* and sampled views.
    #[arg(long)]
    seed: Option<u64>,
    /// free, cluttered, cluttered:N (a seeded layout) or a TOML scene file.
    #[arg(long, default_value = "free")]
    scene: String,
    /// A TOML file with any of the defaults (`focusnbv config` prints them).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Single values, e.g. --set map.resolution_m=0.05 --set controller.lambda=4
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// paper (the defaults) or authors (what their code does where the
    /// paper's text says otherwise); the file and --set values win.
    #[arg(long, default_value = "paper")]
    profile: String,
    #[command(flatten)]
    object_args: ObjectArgs,
    /// A time-lapse of the overview camera: FILE.gif, or FILE.mp4 (needs ffmpeg).
    #[arg(long, value_name = "FILE")]
    video: Option<PathBuf>,
    /// Also write the scene (robot at home, object, obstacles, camera) as
    /// MJCF with its meshes into DIR, for MuJoCo's `simulate` and Python viewer.
    #[arg(long, value_name = "DIR")]
    export_scene: Option<PathBuf>,
    /// Cores the episode may use (default: all of them): each frame's rays
    /// are set up and traced on N threads, and the NBV's views evaluated in
    /// N shares. The same map and results for any N.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    threads: Option<u32>,
    /// The folder for result.json, steps.csv, map.bt and episode.mcap.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: EpisodeArgs) -> anyhow::Result<()> {
    let EpisodeArgs {
        robot,
        object,
        method,
        nbvs,
        seed,
        scene,
        config,
        sets,
        profile,
        object_args,
        video,
        export_scene,
        threads,
        out,
    } = args;
    let kind = RobotSpec::load(&robot)?;
    let method = Method::parse(&method)?;
    let mut sets = [object_args.sets(), sets].concat();
    if let Some(n) = nbvs {
        sets.push(format!("nbvs={n}"));
    }
    if let Some(s) = seed {
        sets.push(format!("seed={s}"));
    }
    let loaded = LoadedConfig::load_profile(Profile::parse(&profile)?, config.as_deref(), &sets)?.for_robot(&kind)?;
    let opts = EpisodeOptions {
        robot: kind,
        object,
        method,
        scene,
        config: loaded.config,
        cache_dir: object_args.cache_dir(),
        out: out.clone(),
        video,
        threads: threads.map_or_else(episode::default_threads, |n| n as usize),
    };
    if let Some(dir) = &export_scene {
        let path = episode::export_scene(&opts, dir)?;
        println!("wrote {} and its meshes (MuJoCo's simulate opens it)", path.display());
    }
    // the first request stops the episode cleanly, a second one exits at once
    let stop = stop_requests(2);
    let mut bar = Bar::new();
    let r = episode::run(&opts, &mut bar, stop.flag());
    bar.finish();
    let r = r.map_err(|e| {
        // bad input, and a stop in the set-up, come before the output folder
        // is made: nothing was done
        let input = e.is_input();
        let e = anyhow::Error::new(e);
        if input {
            e
        } else if !out.exists() {
            e.context("episode stopped in its set-up; nothing was written")
        } else {
            e.context(format!("episode stopped; what was done is in {}", out.display()))
        }
    })?;
    print_result(&r, &out);
    Ok(())
}

/// The steps' table, the totals and what was written.
fn print_result(r: &EpisodeResult, out: &Path) {
    println!();
    println!(
        "{:>4} {:>6} {:>9} {:>9} {:>12} {:>9} {:>9} {:>9}  termination",
        "NBV", "view", "coverage", "map now", "entropy", "T_comp s", "T_exec s", "T_nbv s"
    );
    for s in &r.steps {
        println!(
            "{:>4} {:>6} {:>9.4} {:>9.4} {:>12.1} {:>9.3} {:>9.2} {:>9.3}  {}",
            s.nbv,
            s.view.map(|v| v.to_string()).unwrap_or_else(|| "-".into()),
            s.coverage,
            s.map_coverage,
            s.entropy,
            s.t_comp_s,
            s.t_exec_s,
            s.t_nbv_s,
            s.termination.map(|t| t.name()).unwrap_or_default()
        );
    }
    let kinds: Vec<String> = r.terminations.iter().map(|(k, n)| format!("{k} {n}")).collect();
    println!("segments: {}", kinds.join(", "));
    println!(
        "coverage {:.4}  AUC {:.4}  T_comp {:.2} s  T_exec {:.1} s  wall {:.1} s  real-time factor {:.1}x  contacts {}",
        r.coverage, r.auc, r.t_comp_s, r.t_exec_s, r.wall_s, r.real_time_factor, r.robot_obstacle_contacts
    );
    if r.config.log.mcap {
        println!("wrote {}/{{result.json, steps.csv, map.bt, episode.mcap}}", out.display());
        println!("open the log in Foxglove: {}", out.join("episode.mcap").display());
    } else {
        println!("wrote {}/{{result.json, steps.csv, map.bt}}", out.display());
    }
    if let Some(v) = &r.video {
        print_video(v);
    }
}
