//! `focusnbv goto`: drives a robot's camera to one target position and
//! direction under the whole-body QP.

use std::path::PathBuf;

use focusnbv::goto::{self, GotoOptions};
use focusnbv::robot::RobotSpec;
use focusnbv::sim::scene::load_obstacles;
use nalgebra::Point3;

use super::common::{parse_vec3, print_video, stop_requests};

#[derive(clap::Args)]
pub struct GotoArgs {
    /// The robot: a built-in's name (wheeled, b1_z1, spot_arm, tiago; `robot list`) or a robot description file (.toml; docs/robots.md).
    #[arg(long)]
    robot: String,
    /// Target camera position X,Y,Z (m).
    #[arg(long, allow_hyphen_values = true)]
    target: String,
    /// Target optical axis DX,DY,DZ (normalised).
    #[arg(long, allow_hyphen_values = true)]
    direction: String,
    /// Focus point X,Y,Z to keep in the camera's view.
    #[arg(long, allow_hyphen_values = true)]
    focus: Option<String>,
    /// free, cluttered, cluttered:N (a seeded layout) or a TOML scene file.
    #[arg(long, default_value = "free")]
    scene: String,
    /// Switch off constraint groups: ee_obstacles, base_obstacles,
    /// forbidden_region, circulation, velocity_limits, joint_limits, visibility.
    #[arg(long, value_delimiter = ',')]
    without: Vec<String>,
    /// Simulated-time limit, seconds.
    #[arg(long, default_value_t = focusnbv::motion::MotionLimits::default().time_limit_s)]
    time_limit: f64,
    /// Start configuration: base x, y, yaw, then the arm's joints (default: home).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
    start: Option<Vec<f64>>,
    /// Episode settings, e.g. --set controller.lambda_v=2
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// A time-lapse of the overview camera: FILE.gif, or FILE.mp4 (needs ffmpeg).
    #[arg(long, value_name = "FILE")]
    video: Option<PathBuf>,
    /// The folder for goto.json and trace.csv.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: GotoArgs) -> anyhow::Result<()> {
    let GotoArgs { robot, target, direction, focus, scene, without, time_limit, start, sets, video, out } = args;
    let kind = RobotSpec::load(&robot)?;
    let (p, d) = (parse_vec3("--target", &target)?.into(), parse_vec3("--direction", &direction)?);
    let mut opts = GotoOptions::with_settings(kind, p, d, &sets)?;
    opts.start = start;
    opts.focus = focus.map(|f| parse_vec3("--focus", &f).map(Point3::from)).transpose()?;
    opts.obstacles = load_obstacles(&scene)?;
    opts.limits.time_limit_s = time_limit;
    opts.video = video;
    for w in &without {
        *opts.controller.constraints.flag(focusnbv::control::Constraint::parse(w)?) = false;
    }
    let stop = stop_requests(2);
    let r = goto::run_to_dir(&opts, &out, stop.flag()).map_err(|e| {
        let e = anyhow::Error::from(e);
        if stop.count() > 0 {
            e.context(format!("goto stopped; its trace so far is in {}", out.join("trace.csv").display()))
        } else {
            e
        }
    })?;
    println!("robot              {}", r.robot);
    println!(
        "termination        {:?} after {:.2} s simulated ({:.1}x real time)",
        r.stats.termination, r.stats.sim_time_s, r.real_time_factor
    );
    println!("position error     {:.4} m", r.stats.final_position_error_m);
    println!("direction error    {:.4}", r.stats.final_direction_error);
    println!(
        "min obstacle dist  {:.3} m, contacts {}",
        r.stats.min_obstacle_distance_m, r.stats.robot_obstacle_contacts
    );
    println!("QP                 median {:.3} ms, failures {}", r.stats.qp_solve_ms_median, r.stats.qp_failures);
    println!("wrote {}/{{goto.json, trace.csv}}", out.display());
    if let Some(v) = &r.video {
        print_video(v);
    }
    Ok(())
}
