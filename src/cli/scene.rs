//! `focusnbv scene`: writes an episode's scene as MJCF with its meshes,
//! without running the episode.

use std::path::PathBuf;

use focusnbv::episode::{self, EpisodeOptions, LoadedConfig, Method};
use focusnbv::robot::RobotSpec;

use super::common::ObjectArgs;

#[derive(clap::Args)]
pub struct SceneArgs {
    /// The robot: a built-in's name (wheeled, b1_z1, spot_arm, tiago; `robot list`) or a robot description file (.toml; docs/robots.md).
    #[arg(long)]
    robot: String,
    /// A built-in name, a library name CATEGORY/N or a path to an .obj, .stl or .ply mesh.
    #[arg(long)]
    object: String,
    /// free, cluttered, cluttered:N (a seeded layout) or a TOML scene file.
    #[arg(long, default_value = "free")]
    scene: String,
    /// Single values, e.g. --set camera.vfov_deg=48
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    #[command(flatten)]
    object_args: ObjectArgs,
    /// The folder for scene.xml and its meshes.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: SceneArgs) -> anyhow::Result<()> {
    let SceneArgs { robot, object, scene, sets, object_args, out } = args;
    let kind = RobotSpec::load(&robot)?;
    let sets = [object_args.sets(), sets].concat();
    let loaded = LoadedConfig::load(None, &sets)?.for_robot(&kind)?;
    let opts = EpisodeOptions {
        robot: kind,
        object,
        method: Method::Focus,
        scene,
        config: loaded.config,
        cache_dir: object_args.cache_dir(),
        out: out.clone(),
        video: None,
        threads: 1,
    };
    let path = episode::export_scene(&opts, &out)?;
    println!(
        "wrote {} and its meshes; open it with MuJoCo's simulate or `python -m mujoco.viewer --mjcf {}`",
        path.display(),
        path.display()
    );
    Ok(())
}
