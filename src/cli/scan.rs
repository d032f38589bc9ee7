//! `focusnbv scan`: teleports the camera to candidate views and integrates one
//! depth frame at each (no robot, no motion).

use std::path::PathBuf;

use focusnbv::config::{CameraConfig, MapConfig};
use focusnbv::episode::LoadedConfig;
use focusnbv::evaluation::ground_truth::GtConfig;
use focusnbv::scan::{self, ScanOptions};

use super::common::ObjectArgs;

#[derive(clap::Args)]
pub struct ScanArgs {
    /// A built-in name, a library name CATEGORY/N (see `objects list`) or a path to an .obj, .stl or .ply mesh.
    #[arg(long)]
    object: String,
    /// Number of views, spread evenly over the 200-view space (default: all).
    #[arg(long)]
    views: Option<usize>,
    /// Map resolution in metres.
    #[arg(long, default_value_t = 0.03)]
    resolution: f64,
    #[command(flatten)]
    object_args: ObjectArgs,
    /// Depth image width and height in pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    #[arg(long, default_value_t = 480)]
    height: u32,
    /// Integrate every point of every frame (as the authors' octomap_server),
    /// not one ray per end voxel (OctoMap's discretize) above 100k pixels.
    #[arg(long)]
    every_point: bool,
    /// Image size of the ground truth's reference scan.
    #[arg(long, default_value_t = 640)]
    gt_width: u32,
    #[arg(long, default_value_t = 480)]
    gt_height: u32,
    /// The folder for map.bt and scan.json.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: ScanArgs) -> anyhow::Result<()> {
    let ScanArgs { object, views, resolution, object_args, width, height, every_point, gt_width, gt_height, out } =
        args;
    let cfg = LoadedConfig::load(None, &object_args.sets())?.config;
    let opts = ScanOptions {
        object,
        views,
        camera: CameraConfig { width, height, ..CameraConfig::default() },
        map: MapConfig {
            resolution_m: resolution,
            discretize_above_pixels: if every_point { u64::MAX } else { MapConfig::default().discretize_above_pixels },
            ..MapConfig::default()
        },
        object_cfg: cfg.object,
        gt: GtConfig { scan_width: gt_width, scan_height: gt_height, ..GtConfig::default() },
        cache_dir: object_args.cache_dir(),
        ..ScanOptions::default()
    };
    let report = scan::run(&opts, &out, |i, n, s| {
        eprintln!(
            "[scan] view {i:>3}/{n} (#{:>3})  coverage {:.3}  entropy {:.0}  known {:.2} m3  integrate {:.1} ms",
            s.view, s.metrics.coverage, s.metrics.entropy, s.metrics.covered_volume_m3, s.integrate_ms
        );
    })?;
    println!("object            {}", report.object);
    println!("views             {} of {}", report.steps.len(), report.views_total);
    println!("coverage          {:.4}  (observable surface, {} voxels)", report.coverage, report.observable_voxels);
    println!("surface coverage  {:.4}  (all surface voxels, {})", report.surface_coverage, report.surface_voxels);
    println!("entropy (nats)    {:.1}", report.entropy);
    println!("known volume (m3) {:.3}", report.covered_volume_m3);
    println!("render (median)   {:.2} ms", report.render_ms_median);
    println!("integrate (med.)  {:.2} ms", report.integrate_ms_median);
    println!("wall              {:.1} s", report.wall_s);
    println!("wrote {} and {}", out.join("map.bt").display(), out.join("scan.json").display());
    Ok(())
}
