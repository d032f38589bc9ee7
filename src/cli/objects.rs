//! `focusnbv objects`: the object library (list it, export a mesh, render
//! previews).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Subcommand;
use focusnbv::episode::{EpisodeConfig, LoadedConfig};
use focusnbv::evaluation::ground_truth::{surface_keys, GroundTruth};
use focusnbv::robot::RobotSpec;
use focusnbv::sim::{mesh_io, objects, preview, procedural};
use serde::Serialize;

use super::common::{ObjectArgs, ShapeArgs};

#[derive(clap::Args)]
pub struct ObjectsArgs {
    #[command(subcommand)]
    what: ObjectsCommand,
}

#[derive(Subcommand)]
enum ObjectsCommand {
    /// The built-in objects and the library (category/0 and category/1 of
    /// each of the 57 categories): category, size after placement, parts,
    /// triangles; with --voxels, ground-truth voxels too.
    List {
        /// Only this category (a library category, or `builtin`).
        #[arg(long)]
        category: Option<String>,
        /// One JSON array instead of the table.
        #[arg(long)]
        json: bool,
        /// Also the surface voxels on the map's grid (each object voxelized:
        /// about 0.2 s an object) and the observable ones (from the
        /// ground-truth cache when a scan or episode made it).
        #[arg(long)]
        voxels: bool,
        #[command(flatten)]
        object_args: ObjectArgs,
    },
    /// Writes an object's mesh, scaled and placed as an episode places it.
    Export {
        /// A built-in name, a library name CATEGORY/N or a mesh file.
        name: String,
        /// Output file: .obj or .stl.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        shape_args: ShapeArgs,
    },
    /// Renders an object in colour (MuJoCo) from an oblique view; with --all,
    /// a contact sheet of the whole library.
    Preview {
        /// A built-in name, a library name CATEGORY/N or a mesh file.
        #[arg(required_unless_present = "all")]
        name: Option<String>,
        /// Every object of the library (114), with its name, on one sheet.
        #[arg(long, conflicts_with = "name")]
        all: bool,
        /// Output PNG file.
        #[arg(long)]
        out: PathBuf,
        /// Picture size (pixels, square; per object on a contact sheet) [default: 640, 160 with --all].
        #[arg(long, value_parser = clap::value_parser!(u32).range(16..=4096))]
        size: Option<u32>,
        /// Contact sheet (--all only): pictures per row [default: 12].
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100))]
        columns: Option<u64>,
        /// Camera azimuth, degrees about the vertical from +x.
        #[arg(long, default_value_t = 135.0)]
        azimuth: f64,
        /// Camera elevation, degrees above the horizontal.
        #[arg(long, default_value_t = 25.0)]
        elevation: f64,
        #[command(flatten)]
        shape_args: ShapeArgs,
    },
}

/// The episode configuration the objects are sized with (the wheeled robot's).
fn object_cfg(sets: Vec<String>) -> anyhow::Result<EpisodeConfig> {
    Ok(LoadedConfig::load(None, &sets)?.for_robot(&*RobotSpec::load("wheeled")?)?.config)
}

pub fn run(args: ObjectsArgs) -> anyhow::Result<()> {
    match args.what {
        ObjectsCommand::List { category, json, voxels, object_args } => {
            let cfg = object_cfg(object_args.sets())?;
            let names = objects::names(category.as_deref())?;
            let cache_dir = object_args.cache_dir();
            let mut rows = Vec::with_capacity(names.len());
            for name in &names {
                rows.push(ObjectRow::new(name, &cfg, voxels, cache_dir.as_deref())?);
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&rows).context("serialising the list")?);
                return Ok(());
            }
            print_rows(&rows, voxels);
        }
        ObjectsCommand::Export { name, out, shape_args } => {
            let cfg = object_cfg(shape_args.sets())?;
            let o = objects::resolve(&name, &cfg.object, &cfg.fit())?;
            let mesh = o.to_mesh();
            mesh_io::write(&out, &mesh, &format!("focusnbv object {} ({})", o.name, cfg.object.scale))?;
            println!("wrote {} ({} vertices, {} triangles)", out.display(), mesh.vertices.len(), mesh.triangles.len());
        }
        ObjectsCommand::Preview { name, all, out, size, columns, azimuth, elevation, shape_args } => {
            if columns.is_some() && !all {
                return Err(focusnbv::Error::Input("--columns: only for a contact sheet (--all)".into()).into());
            }
            let cfg = object_cfg(shape_args.sets())?;
            if !azimuth.is_finite() || !(-90.0..=90.0).contains(&elevation) {
                return Err(focusnbv::Error::Input(format!(
                    "--azimuth {azimuth}, --elevation {elevation}: expected a finite azimuth and an elevation in -90..90 degrees"
                ))
                .into());
            }
            let view = preview::View { azimuth_deg: azimuth, elevation_deg: elevation };
            let names = if all { procedural::library_names() } else { name.into_iter().collect() };
            let size = size.unwrap_or(if all { 160 } else { 640 });
            let mut tiles = Vec::with_capacity(names.len());
            // a terminal gets one line redrawn; a log, a line every tenth
            let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
            for (k, n) in names.iter().enumerate() {
                let o = objects::resolve(n, &cfg.object, &cfg.fit())?;
                tiles.push((o.name.clone(), preview::render(&o, size, view)?));
                if all && terminal {
                    eprint!("\rrendered {} of {}", k + 1, names.len());
                } else if all && ((k + 1) % 10 == 0 || k + 1 == names.len()) {
                    eprintln!("rendered {} of {}", k + 1, names.len());
                }
            }
            if all {
                if terminal {
                    eprintln!();
                }
                preview::write_contact_sheet(&out, &tiles, columns.unwrap_or(12) as usize)?;
            } else if let Some((_, img)) = tiles.first() {
                preview::write_png(&out, img)?;
            }
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

/// One row of `objects list`.
#[derive(Debug, Clone, Serialize)]
struct ObjectRow {
    /// The object's name.
    name: String,
    /// Its library category, or `builtin`.
    category: String,
    /// Bounding-box size in x, y, z as placed (m).
    size_m: [f64; 3],
    /// Number of solid parts.
    parts: usize,
    /// Triangles of its mesh (`objects export`).
    triangles: usize,
    /// Surface voxels on the map's grid (with --voxels).
    #[serde(skip_serializing_if = "Option::is_none")]
    surface_voxels: Option<usize>,
    /// Observable surface voxels, from the ground-truth cache (with --voxels;
    /// null: not cached for these settings).
    #[serde(skip_serializing_if = "Option::is_none")]
    observable_voxels: Option<Option<usize>>,
}

impl ObjectRow {
    /// Object `name` as an episode of `cfg` places it; voxelized when `voxels`.
    fn new(name: &str, cfg: &EpisodeConfig, voxels: bool, cache_dir: Option<&Path>) -> anyhow::Result<Self> {
        let o = objects::resolve(name, &cfg.object, &cfg.fit())?;
        let (lo, hi) = o.extent();
        let (r, z_min) = (cfg.map.resolution_m, cfg.map.gt_z_min_m);
        let (surface_voxels, observable_voxels) = if voxels {
            let observable =
                cache_dir.and_then(|d| GroundTruth::cached_observable(&o, r, z_min, &cfg.reference_scan(), d));
            (Some(surface_keys(&o, r, z_min).len()), Some(observable))
        } else {
            (None, None)
        };
        Ok(ObjectRow {
            name: name.to_string(),
            category: procedural::category_of(name).unwrap_or("builtin").to_string(),
            size_m: [hi.x - lo.x, hi.y - lo.y, hi.z - lo.z],
            parts: o.parts.len(),
            triangles: o.to_mesh().triangles.len(),
            surface_voxels,
            observable_voxels,
        })
    }
}

/// The rows as a table; the voxel columns with --voxels.
fn print_rows(rows: &[ObjectRow], voxels: bool) {
    let head = format!("{:<20} {:<15} {:>20} {:>6} {:>9}", "name", "category", "size x y z (m)", "parts", "triangles");
    if voxels {
        println!("{head} {:>9} {:>11}", "surface", "observable");
    } else {
        println!("{head}");
    }
    for r in rows {
        let line = format!(
            "{:<20} {:<15} {:>6.2} {:>6.2} {:>6.2} {:>6} {:>9}",
            r.name, r.category, r.size_m[0], r.size_m[1], r.size_m[2], r.parts, r.triangles
        );
        match (r.surface_voxels, r.observable_voxels) {
            (Some(s), Some(o)) => {
                println!("{line} {s:>9} {:>11}", o.map(|v| v.to_string()).unwrap_or_else(|| "not cached".into()))
            }
            _ => println!("{line}"),
        }
    }
    println!("{} objects", rows.len());
}
