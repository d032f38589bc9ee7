//! `focusnbv robot`: the robots (built-in descriptions and any description
//! file): list them, check one against its model, propose collision spheres
//! from a model's geoms.

use std::path::PathBuf;

use clap::Subcommand;
use focusnbv::episode::LoadedConfig;
use focusnbv::motion;
use focusnbv::robot::description::builtin_names;
use focusnbv::robot::{spheres, RobotSpec};

#[derive(clap::Args)]
pub struct RobotArgs {
    #[command(subcommand)]
    what: RobotCommand,
}

#[derive(Subcommand)]
enum RobotCommand {
    /// The built-in robots: name, base, controlled joints, model.
    List,
    /// Reads a description (a built-in's name or a .toml file), resolves it
    /// in its model and prints what focusnbv controls: joints with their
    /// limits, the camera at home, the collision spheres.
    Check {
        /// A built-in's name or a description file (docs/robots.md).
        robot: String,
    },
    /// Proposes collision spheres from an MJCF model's geoms: one per body
    /// with colliding geoms, round their bounding boxes, as description
    /// entries to start from.
    Spheres {
        /// The MJCF model (.xml), or a robot description (a built-in's name or
        /// a .toml file: its assembled model, attachments included).
        model: PathBuf,
        /// Only these bodies (comma-separated; default: every body with geoms).
        #[arg(long, value_delimiter = ',')]
        bodies: Vec<String>,
        /// Count every geom, visual ones too.
        #[arg(long)]
        all_geoms: bool,
    },
}

pub fn run(args: RobotArgs) -> anyhow::Result<()> {
    match args.what {
        RobotCommand::List => {
            println!("{:<12} {:<13} {:>6}  model", "robot", "base", "joints");
            for name in builtin_names() {
                let s = RobotSpec::load(&name)?;
                let model = s.model.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
                println!(
                    "{:<12} {:<13} {:>6}  {model}",
                    s.name,
                    format!("{:?}", s.base_kind).to_lowercase(),
                    3 + s.arm_joints.len()
                );
            }
            Ok(())
        }
        RobotCommand::Check { robot } => check(&robot),
        RobotCommand::Spheres { model, bodies, all_geoms } => {
            let is_mjcf = model.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml"));
            let found = if is_mjcf {
                spheres::propose(&model, &bodies, all_geoms)?
            } else {
                let spec = RobotSpec::load(&model.to_string_lossy())?;
                let m = focusnbv::sim::robot_model::assembled(&spec)?;
                spheres::propose_in(&m, &spec.description, &bodies, all_geoms)?
            };
            if found.is_empty() {
                anyhow::bail!("{}: no body with colliding geoms (--all-geoms counts visual ones)", model.display());
            }
            println!("# proposed from {}: one sphere per body, round its geoms' boxes", model.display());
            for s in found {
                let plural = if s.geoms == 1 { "" } else { "s" };
                println!(
                    "{{ body = \"{}\", offset = [{:?}, {:?}, {:?}], radius = {:?} }},  # {} geom{plural}",
                    s.body, s.offset[0], s.offset[1], s.offset[2], s.radius, s.geoms
                );
            }
            Ok(())
        }
    }
}

fn check(robot: &str) -> anyhow::Result<()> {
    let spec = RobotSpec::load(robot)?;
    let cfg = LoadedConfig::load(None, &[])?.for_robot(&spec)?.config;
    let (scene, r) = motion::robot_scene(&spec, &[], cfg.camera, None)?;
    println!("robot        {} ({})", spec.name, spec.description.display());
    println!("model        {}", spec.model.display());
    println!("base         {:?}, joints {}", spec.base_kind, spec.base_joints.join(", "));
    let q = r.q(&scene);
    for (k, j) in spec.arm_joints.iter().enumerate() {
        let (lo, hi) = r.arm_limits[k];
        println!("joint        {j:<16} home {:>8.4}  limits [{lo:.4}, {hi:.4}]", q[3 + k]);
    }
    let cam = r.camera_pose(&scene);
    let l = focusnbv::geometry::optical_axis(&cam.rotation);
    println!(
        "camera       {} at ({:.3}, {:.3}, {:.3}) m, looking ({:.3}, {:.3}, {:.3}); views at {} m",
        spec.camera_name(),
        cam.position.x,
        cam.position.y,
        cam.position.z,
        l.x,
        l.y,
        l.z,
        cfg.views.height_m
    );
    let st = r.state(&scene);
    let show = |what: &str, s: &focusnbv::robot::Sphere| {
        println!(
            "sphere       {what:<5} r {:.3} m at ({:.3}, {:.3}, {:.3})",
            s.radius, s.center.x, s.center.y, s.center.z
        )
    };
    show("ee", &st.ee_sphere);
    st.arm_spheres.iter().for_each(|s| show("arm", s));
    st.base_spheres.iter().for_each(|s| show("base", s));
    if let Some(g) = &spec.gait {
        println!("gait         {} trunk joints, {} legs, {} Hz", g.trunk_joints.len(), g.legs.len(), g.frequency_hz);
    }
    Ok(())
}
