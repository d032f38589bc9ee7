//! Objects to reconstruct: built-in ones made of MuJoCo primitives at the
//! paper's scale, the procedural library (`category/N`), and triangle meshes
//! imported from OBJ, STL or PLY files.
//!
//! An object is a list of solid parts in the world frame (z up, resting on the
//! floor, its bounding cylinder centred at the origin). The same parts give the
//! MJCF geoms and the dense surface samples of the coverage ground truth.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A solid primitive in its own frame (centred at the origin).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box.
    Box {
        /// Half extents along the part's axes (m).
        half: Vector3<f64>,
    },
    /// A cylinder, its axis along local z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half its length along the axis (m).
        half_height: f64,
    },
    /// Triangle mesh in world coordinates (its pose is the identity).
    Mesh {
        /// Vertices, world frame.
        vertices: Vec<Point3<f64>>,
        /// Triangles, as indices into `vertices`.
        triangles: Vec<[u32; 3]>,
    },
}

/// One solid part of an object: a shape placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The shape, in its own frame.
    pub shape: Shape,
    /// Pose of the shape's frame in the world (translation in m).
    pub pose: Isometry3<f64>,
}

impl Part {
    /// Axis-aligned box from its centre and full size.
    pub fn cuboid(center: [f64; 3], size: [f64; 3]) -> Self {
        Part {
            shape: Shape::Box { half: Vector3::new(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0) },
            pose: Isometry3::translation(center[0], center[1], center[2]),
        }
    }

    /// Vertical cylinder from z0 to z1.
    pub fn post(x: f64, y: f64, radius: f64, z0: f64, z1: f64) -> Self {
        Part {
            shape: Shape::Cylinder { radius, half_height: (z1 - z0) / 2.0 },
            pose: Isometry3::translation(x, y, (z0 + z1) / 2.0),
        }
    }

    /// True when `p` (world) lies inside the solid by more than `margin`.
    fn contains(&self, p: &Point3<f64>, margin: f64) -> bool {
        let q = self.pose.inverse_transform_point(p);
        match &self.shape {
            Shape::Box { half } => (0..3).all(|i| q[i].abs() < half[i] - margin),
            Shape::Cylinder { radius, half_height } => {
                q.z.abs() < half_height - margin && q.x.hypot(q.y) < radius - margin
            }
            Shape::Mesh { .. } => false,
        }
    }
}

/// An object: a name and its parts.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    /// The object's name (a built-in name or the mesh file's stem).
    pub name: String,
    /// Its solid parts, world frame.
    pub parts: Vec<Part>,
}

/// Names of the built-in objects.
pub const BUILTIN: [&str; 4] = ["chair", "table", "barrier", "shelf"];

/// How an object is sized before it is placed in the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectScale {
    /// Bounding-box diagonal in metres (the authors: ShapeNet's unit diagonal x 5.8).
    Diagonal(f64),
    /// Longest bounding-box side in metres.
    Longest(f64),
    /// A plain factor on the object's own units (no fitting).
    Factor(f64),
}

impl ObjectScale {
    /// Parses `diagonal:METRES`, `longest:METRES` or `factor:F` (a positive number).
    pub fn parse(s: &str) -> Result<Self> {
        let bad = || {
            Error::Input(format!(
                "object scale '{s}': expected diagonal:METRES, longest:METRES or factor:F (a positive number)"
            ))
        };
        let (kind, v) = s.split_once(':').ok_or_else(bad)?;
        let v: f64 = v.trim().parse().map_err(|_| bad())?;
        if !(v > 0.0 && v.is_finite()) {
            return Err(bad());
        }
        match kind.trim() {
            "diagonal" => Ok(Self::Diagonal(v)),
            "longest" => Ok(Self::Longest(v)),
            "factor" => Ok(Self::Factor(v)),
            _ => Err(bad()),
        }
    }
}

impl std::fmt::Display for ObjectScale {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Diagonal(v) => write!(f, "diagonal:{v}"),
            Self::Longest(v) => write!(f, "longest:{v}"),
            Self::Factor(v) => write!(f, "factor:{v}"),
        }
    }
}

impl Serialize for ObjectScale {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for ObjectScale {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        ObjectScale::parse(&s).map_err(serde::de::Error::custom)
    }
}

/// The up axis of an imported mesh (ShapeNet is Y-up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Up {
    /// Y for meshes in a ShapeNet layout (see [`crate::sim::shapenet`]), Z for others.
    Auto,
    /// Y up (ShapeNet): turned +90 deg about x on import.
    Y,
    /// Z up: kept as it is.
    Z,
}

/// Sizing and placement of the object (the `object` section of the configuration).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectConfig {
    /// How the object is sized.
    pub scale: ObjectScale,
    /// Up axis of imported meshes.
    pub up: Up,
    /// Gap kept between the object and the controller's forbidden cylinder (m):
    /// a scaled object wider than the cylinder less this is shrunk to fit.
    pub margin_m: f64,
    /// Shift the object by less than a voxel so that no axis-aligned face lies
    /// on a voxel boundary (where its voxel would land on the free side).
    pub grid_offset: bool,
}

impl Default for ObjectConfig {
    fn default() -> Self {
        Self { scale: ObjectScale::Diagonal(5.8), up: Up::Auto, margin_m: 0.25, grid_offset: true }
    }
}

impl ObjectConfig {
    /// Checks that the margin is a finite length >= 0.
    pub fn validate(&self) -> Result<()> {
        if !(self.margin_m >= 0.0 && self.margin_m.is_finite()) {
            return Err(Error::Input(format!("object.margin_m = {}: expected a length >= 0", self.margin_m)));
        }
        Ok(())
    }
}

/// Where a scaled object must fit: inside a vertical cylinder about the z axis
/// and under a height (the forbidden cylinder less the margin, the metrics box's top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// Largest horizontal distance of the object from the z axis (m): the forbidden radius
    /// less the margin.
    pub max_radius_m: f64,
    /// Largest object height (m): the metrics box's top.
    pub max_height_m: f64,
    /// The map's voxel size (for the grid offset).
    pub resolution_m: f64,
}

impl Fit {
    /// The defaults: forbidden radius 2.75 m, box top 4.05 m, 0.03 m voxels.
    pub fn new(forbidden_radius_m: f64, box_top_m: f64, resolution_m: f64, cfg: &ObjectConfig) -> Self {
        Self { max_radius_m: forbidden_radius_m - cfg.margin_m, max_height_m: box_top_m, resolution_m }
    }
}

/// The object named by `spec`, scaled and placed by `cfg` (see [`place`]): a
/// built-in name, a mesh file (an existing path, or a name ending in .obj,
/// .stl or .ply), or a library name `category/N` (see [`crate::sim::procedural`]).
pub fn resolve(spec: &str, cfg: &ObjectConfig, fit: &Fit) -> Result<Object> {
    cfg.validate()?;
    let path = Path::new(spec);
    let raw = if let Some(o) = builtin(spec) {
        o
    } else if path.exists() || crate::sim::mesh_io::is_mesh_file(path) {
        import_mesh(path, cfg.up)?
    } else if let Some(o) = crate::sim::procedural::generate(spec)? {
        o
    } else {
        return Err(Error::Input(format!(
            "unknown object '{spec}': expected one of {}, a library name CATEGORY/N (`focusnbv objects list`) \
             or a path to an .obj, .stl or .ply mesh",
            BUILTIN.join(", ")
        )));
    };
    place(raw, cfg, fit)
}

/// The built-ins and the library's names, in that order; with `category`,
/// only that library category's (or `builtin`: the built-ins).
pub fn names(category: Option<&str>) -> Result<Vec<String>> {
    let builtin = BUILTIN.iter().map(|s| s.to_string());
    let library = crate::sim::procedural::library_names();
    Ok(match category {
        None => builtin.chain(library).collect(),
        Some("builtin") => builtin.collect(),
        Some(c) => {
            let names: Vec<String> =
                library.into_iter().filter(|n| crate::sim::procedural::category_of(n) == Some(c)).collect();
            if names.is_empty() {
                return Err(Error::Input(format!(
                    "unknown category '{c}': expected builtin or one of {}",
                    crate::sim::procedural::category_names().join(", ")
                )));
            }
            names
        }
    })
}

/// Scales the object by `cfg.scale` (diagonal and longest shrunk where needed
/// to fit `fit`), centres its bounding box on the z axis, stands it on the
/// floor and, with `cfg.grid_offset`, shifts it by the sub-voxel offset that
/// keeps its axis-aligned faces farthest from voxel boundaries.
pub fn place(mut object: Object, cfg: &ObjectConfig, fit: &Fit) -> Result<Object> {
    let (lo, hi) = object.extent();
    let ext = hi - lo;
    if !(ext.max() > 0.0 && ext.iter().all(|v| v.is_finite())) {
        return Err(Error::Input(format!("object '{}' is degenerate (zero or non-finite extent)", object.name)));
    }
    let centre = Vector3::new((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0, lo.z);
    object.transform(-centre, 1.0);
    let mut s = match cfg.scale {
        ObjectScale::Diagonal(d) => d / ext.norm(),
        ObjectScale::Longest(l) => l / ext.max(),
        ObjectScale::Factor(f) => f,
    };
    let r = object.extreme_radius();
    // the grid offset below moves it by up to half a voxel in x and y
    let max_r =
        fit.max_radius_m - if cfg.grid_offset { fit.resolution_m * std::f64::consts::FRAC_1_SQRT_2 } else { 0.0 };
    if let ObjectScale::Factor(f) = cfg.scale {
        // not fitted, but refused where it would reach into the robot's ring or out of the
        // metrics box (and a huge one would ask the ground truth for billions of samples)
        if r * f > max_r || ext.z * f > fit.max_height_m {
            return Err(Error::Input(format!(
                "object.scale = factor:{f} makes '{}' {:.2} m in radius and {:.2} m tall: expected at most \
                 {max_r:.2} m (inside the forbidden cylinder) and {:.2} m (the metrics box); use a smaller \
                 factor, or diagonal:/longest:, which shrink to fit",
                object.name,
                r * f,
                ext.z * f,
                fit.max_height_m
            )));
        }
    } else {
        if r * s > max_r {
            s = max_r / r;
        }
        if ext.z * s > fit.max_height_m {
            s = fit.max_height_m / ext.z;
        }
    }
    if !(s > 0.0 && s.is_finite()) {
        return Err(Error::Input(format!("object '{}': scale {s} is not a positive factor", object.name)));
    }
    object.transform(Vector3::zeros(), s);
    if cfg.grid_offset && fit.resolution_m > 0.0 {
        let off = grid_offset(&object, fit.resolution_m);
        object.transform(off, 1.0);
    }
    Ok(object)
}

/// The offset (x, y in [-res/2, res/2), z in (-res, 0]: the object sinks a
/// little, never floats) that puts voxel boundaries in the middle of the
/// widest gap between the fractional positions of the object's axis-aligned faces.
pub fn grid_offset(object: &Object, res: f64) -> Vector3<f64> {
    let faces = object.axis_aligned_faces();
    let mut off = Vector3::zeros();
    for axis in 0..3 {
        let mut fr: Vec<f64> = faces[axis].iter().map(|c| (c / res).rem_euclid(1.0)).collect();
        if fr.is_empty() {
            continue;
        }
        fr.sort_by(|a, b| a.total_cmp(b));
        // the widest circular gap between consecutive fractions
        let (mut best_gap, mut best_mid) = (1.0 - fr[fr.len() - 1] + fr[0], (fr[fr.len() - 1] + 1.0 + fr[0]) / 2.0);
        for w in fr.windows(2) {
            if w[1] - w[0] > best_gap {
                best_gap = w[1] - w[0];
                best_mid = (w[0] + w[1]) / 2.0;
            }
        }
        // shift so that best_mid lands on a boundary (fraction 0)
        let mut d = (-best_mid).rem_euclid(1.0);
        if axis == 2 {
            d -= 1.0;
            if d <= -1.0 {
                d += 1.0;
            }
        } else if d >= 0.5 {
            d -= 1.0;
        }
        off[axis] = d * res;
    }
    off
}

/// A built-in object: sizes are the paper's (ShapeNet models scaled about 5.8x):
/// 1.5-4 m long, inside a 2 m circle around the axis, at most 3 m tall.
pub fn builtin(name: &str) -> Option<Object> {
    let parts = match name {
        "chair" => {
            let mut p = vec![
                Part::cuboid([0.0, 0.0, 1.0], [1.7, 1.7, 0.12]),   // seat, top at 1.06 m
                Part::cuboid([-0.8, 0.0, 1.95], [0.1, 1.7, 1.0]),  // backrest panel
                Part::cuboid([-0.8, 0.0, 2.55], [0.14, 1.9, 0.2]), // top rail
            ];
            for (x, y) in [(0.75, 0.75), (0.75, -0.75), (-0.8, 0.75), (-0.8, -0.75)] {
                p.push(Part::post(x, y, 0.07, 0.0, 0.94));
            }
            p.push(Part::cuboid([0.0, 0.75, 0.35], [1.5, 0.06, 0.08])); // side stretchers
            p.push(Part::cuboid([0.0, -0.75, 0.35], [1.5, 0.06, 0.08]));
            p
        }
        "table" => {
            let mut p = vec![
                Part::cuboid([0.0, 0.0, 1.45], [3.0, 1.6, 0.1]),  // top
                Part::cuboid([0.0, 0.0, 0.45], [2.5, 1.2, 0.06]), // lower shelf
                Part::cuboid([0.0, 0.72, 1.3], [2.7, 0.05, 0.2]), // aprons
                Part::cuboid([0.0, -0.72, 1.3], [2.7, 0.05, 0.2]),
            ];
            for (x, y) in [(1.35, 0.65), (1.35, -0.65), (-1.35, 0.65), (-1.35, -0.65)] {
                p.push(Part::cuboid([x, y, 0.7], [0.12, 0.12, 1.4]));
            }
            p
        }
        "barrier" => {
            let mut p = vec![
                Part::cuboid([0.0, 0.0, 1.55], [3.4, 0.08, 0.32]), // top plank
                Part::cuboid([0.0, 0.0, 0.95], [3.4, 0.08, 0.32]), // lower plank
            ];
            for x in [-1.45, 1.45] {
                p.push(Part::post(x, 0.0, 0.08, 0.1, 1.9));
                p.push(Part::cuboid([x, 0.0, 0.05], [0.25, 1.1, 0.1])); // foot
            }
            p
        }
        "shelf" => {
            let mut p = vec![
                Part::cuboid([0.0, 0.28, 1.2], [2.4, 0.05, 2.4]),   // back panel
                Part::cuboid([-1.175, 0.0, 1.2], [0.05, 0.6, 2.4]), // sides
                Part::cuboid([1.175, 0.0, 1.2], [0.05, 0.6, 2.4]),
            ];
            for z in [0.05, 0.8, 1.55, 2.375] {
                p.push(Part::cuboid([0.0, 0.0, z], [2.3, 0.6, 0.05]));
            }
            p.push(Part::post(-0.4, -0.05, 0.12, 0.825, 1.2)); // a vase on a shelf
            p
        }
        _ => return None,
    };
    Some(Object { name: name.to_string(), parts })
}

/// Imports an OBJ, STL or PLY mesh in its own units, turned z up (see
/// [`place`] for its size and position); degenerate and repeated triangles are
/// dropped (see [`crate::sim::mesh_io`]).
pub fn import_mesh(path: &Path, up: Up) -> Result<Object> {
    let (mesh, cleaned) = crate::sim::mesh_io::read(path)?;
    if !cleaned.is_empty() {
        eprintln!(
            "note: {}: dropped {} degenerate and {} repeated triangles, {} unused vertices",
            path.display(),
            cleaned.degenerate,
            cleaned.duplicate,
            cleaned.unused_vertices
        );
    }
    let mut vertices = mesh.vertices;
    let (lo, hi) = bounds(&vertices);
    let ext = hi - lo;
    if !(ext.max() > 0.0 && ext.iter().all(|v| v.is_finite())) {
        return Err(Error::input_file(path, "mesh is degenerate (zero or non-finite extent)"));
    }
    let shapenet = crate::sim::shapenet::model_name(path);
    let up = match up {
        Up::Auto if shapenet.is_some() => Up::Y,
        Up::Auto => Up::Z,
        u => u,
    };
    if up == Up::Y {
        // +90 deg about x: y becomes z
        for v in &mut vertices {
            *v = Point3::new(v.x, -v.z, v.y);
        }
    }
    // a ShapeNet model is its category and id; any other mesh its file name
    let name = shapenet
        .unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "mesh".into()));
    Ok(Object {
        name,
        parts: vec![Part { shape: Shape::Mesh { vertices, triangles: mesh.triangles }, pose: Isometry3::identity() }],
    })
}

fn bounds(v: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in v {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo, hi)
}

impl Object {
    /// Exact axis-aligned bounds of the parts (box corners, cylinder rims, mesh vertices).
    pub fn extent(&self) -> (Point3<f64>, Point3<f64>) {
        bounds(&self.extreme_points())
    }

    /// Points whose hull holds every part: box corners, points on cylinder
    /// rims (every 5 deg: within 0.1 % of the true radius), mesh vertices.
    fn extreme_points(&self) -> Vec<Point3<f64>> {
        let mut pts = Vec::new();
        for part in &self.parts {
            match &part.shape {
                Shape::Box { half } => {
                    for i in 0..8 {
                        let c = |b: usize, h: f64| if i >> b & 1 == 1 { h } else { -h };
                        pts.push(part.pose * Point3::new(c(0, half.x), c(1, half.y), c(2, half.z)));
                    }
                }
                Shape::Cylinder { radius, half_height } => {
                    for k in 0..72 {
                        let a = std::f64::consts::TAU * k as f64 / 72.0;
                        for z in [-*half_height, *half_height] {
                            pts.push(part.pose * Point3::new(radius * a.cos(), radius * a.sin(), z));
                        }
                    }
                }
                Shape::Mesh { vertices, .. } => pts.extend(vertices.iter().map(|v| part.pose * v)),
            }
        }
        pts
    }

    /// The object as one triangle mesh, world frame: boxes as 12 triangles,
    /// cylinders as 32-sided prisms, meshes as they are (parts are not merged:
    /// where they overlap, both surfaces stay).
    pub fn to_mesh(&self) -> crate::sim::mesh_io::Mesh {
        const SIDES: u32 = 32;
        let mut out = crate::sim::mesh_io::Mesh::default();
        for part in &self.parts {
            let base = out.vertices.len() as u32;
            let tf = |p: Point3<f64>| part.pose * p;
            match &part.shape {
                Shape::Box { half } => {
                    for i in 0..8 {
                        let c = |b: usize, h: f64| if i >> b & 1 == 1 { h } else { -h };
                        out.vertices.push(tf(Point3::new(c(0, half.x), c(1, half.y), c(2, half.z))));
                    }
                    // corner i has x = bit 0, y = bit 1, z = bit 2; faces wound outward
                    const FACES: [[u32; 4]; 6] =
                        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
                    for f in FACES {
                        out.triangles.push([base + f[0], base + f[1], base + f[2]]);
                        out.triangles.push([base + f[0], base + f[2], base + f[3]]);
                    }
                }
                Shape::Cylinder { radius, half_height } => {
                    for z in [-*half_height, *half_height] {
                        out.vertices.push(tf(Point3::new(0.0, 0.0, z)));
                        for k in 0..SIDES {
                            let a = std::f64::consts::TAU * k as f64 / SIDES as f64;
                            out.vertices.push(tf(Point3::new(radius * a.cos(), radius * a.sin(), z)));
                        }
                    }
                    let (bot, top) = (base, base + SIDES + 1);
                    for k in 0..SIDES {
                        let (i, j) = (1 + k, 1 + (k + 1) % SIDES);
                        out.triangles.push([bot, bot + j, bot + i]);
                        out.triangles.push([top, top + i, top + j]);
                        out.triangles.push([bot + i, bot + j, top + j]);
                        out.triangles.push([bot + i, top + j, top + i]);
                    }
                }
                Shape::Mesh { vertices, triangles } => {
                    out.vertices.extend(vertices.iter().map(|v| tf(*v)));
                    out.triangles.extend(triangles.iter().map(|t| t.map(|i| base + i)));
                }
            }
        }
        out
    }

    /// Largest horizontal distance of the object from the z axis.
    pub fn extreme_radius(&self) -> f64 {
        self.extreme_points().iter().map(|p| p.x.hypot(p.y)).fold(0.0, f64::max)
    }

    /// Translates by `t` after scaling about the origin by `s`.
    pub fn transform(&mut self, t: Vector3<f64>, s: f64) {
        for part in &mut self.parts {
            match &mut part.shape {
                Shape::Box { half } => *half *= s,
                Shape::Cylinder { radius, half_height } => {
                    *radius *= s;
                    *half_height *= s;
                }
                Shape::Mesh { vertices, .. } => {
                    for v in vertices.iter_mut() {
                        *v = Point3::from(v.coords * s + t);
                    }
                    continue;
                }
            }
            let p = part.pose.translation.vector * s + t;
            part.pose.translation = Translation3::from(p);
        }
    }

    /// World coordinates of the object's axis-aligned faces, per axis: box
    /// faces and cylinder caps of parts without rotation, and mesh triangles
    /// whose normal is along an axis.
    pub fn axis_aligned_faces(&self) -> [Vec<f64>; 3] {
        let mut out: [Vec<f64>; 3] = Default::default();
        for part in &self.parts {
            let t = part.pose.translation.vector;
            let aligned = part.pose.rotation.angle() < 1e-9;
            match &part.shape {
                Shape::Box { half } if aligned => {
                    for i in 0..3 {
                        out[i].extend([t[i] - half[i], t[i] + half[i]]);
                    }
                }
                Shape::Cylinder { half_height, .. } if aligned => out[2].extend([t.z - half_height, t.z + half_height]),
                Shape::Mesh { vertices, triangles } => {
                    for tri in triangles {
                        let [a, b, c] = tri.map(|i| part.pose * vertices[i as usize]);
                        let n = (b - a).cross(&(c - a));
                        let len = n.norm();
                        if len <= 0.0 {
                            continue;
                        }
                        for i in 0..3 {
                            if n[i].abs() / len > 0.9999 {
                                out[i].push((a[i] + b[i] + c[i]) / 3.0);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
        out
    }

    /// A hash of the geometry (shapes and poses, bit for bit): the ground
    /// truth's cache key.
    pub fn geometry_hash(&self) -> u64 {
        let mut h = Fnv::new();
        for part in &self.parts {
            let t = part.pose.translation.vector;
            let q = part.pose.rotation.quaternion();
            h.f64s(&[t.x, t.y, t.z, q.w, q.i, q.j, q.k]);
            match &part.shape {
                Shape::Box { half } => {
                    h.u64(1);
                    h.f64s(half.as_slice());
                }
                Shape::Cylinder { radius, half_height } => {
                    h.u64(2);
                    h.f64s(&[*radius, *half_height]);
                }
                Shape::Mesh { vertices, triangles } => {
                    h.u64(3);
                    for v in vertices {
                        h.f64s(&[v.x, v.y, v.z]);
                    }
                    for t in triangles {
                        h.u64(((t[0] as u64) << 42) ^ ((t[1] as u64) << 21) ^ t[2] as u64);
                    }
                }
            }
        }
        h.finish()
    }

    /// Dense samples of the object's outer surface, at most `spacing` apart.
    /// Samples strictly inside another part (joints between parts) are left out:
    /// no sensor can see them.
    pub fn surface_samples(&self, spacing: f64) -> Vec<Point3<f64>> {
        let mut out = Vec::new();
        for (i, part) in self.parts.iter().enumerate() {
            let start = out.len();
            sample_part(part, spacing, &mut out);
            let others: Vec<&Part> = self.parts.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, p)| p).collect();
            if !others.is_empty() {
                let mut kept = start;
                for k in start..out.len() {
                    let p = out[k];
                    if !others.iter().any(|o| o.contains(&p, 1e-3)) {
                        out[kept] = p;
                        kept += 1;
                    }
                }
                out.truncate(kept);
            }
        }
        out
    }

    /// MJCF `<asset>` children (meshes) for this object.
    pub fn mjcf_assets(&self) -> String {
        let mut s = String::new();
        for (i, part) in self.parts.iter().enumerate() {
            if let Shape::Mesh { vertices, triangles } = &part.shape {
                let _ = write!(s, "<mesh name=\"object_mesh_{i}\" vertex=\"");
                for v in vertices {
                    let _ = write!(s, "{} {} {} ", v.x, v.y, v.z);
                }
                s.push_str("\" face=\"");
                for t in triangles {
                    let _ = write!(s, "{} {} {} ", t[0], t[1], t[2]);
                }
                s.push_str("\"/>\n");
            }
        }
        s
    }

    /// [`Object::mjcf_assets`] with each mesh in a file of its own in `dir`
    /// (`object_mesh_N.obj`), named relative to a model file in `dir`.
    pub fn mjcf_assets_in_files(&self, dir: &std::path::Path) -> crate::Result<String> {
        let mut s = String::new();
        for (i, part) in self.parts.iter().enumerate() {
            if let Shape::Mesh { vertices, triangles } = &part.shape {
                let name = format!("object_mesh_{i}.obj");
                let mesh = crate::sim::mesh_io::Mesh { vertices: vertices.clone(), triangles: triangles.clone() };
                crate::sim::mesh_io::write(&dir.join(&name), &mesh, &format!("{}, part {i}", self.name))?;
                let _ = writeln!(s, "<mesh name=\"object_mesh_{i}\" file=\"{name}\"/>");
            }
        }
        Ok(s)
    }

    /// MJCF geoms of the object (static, in the world body).
    pub fn mjcf_geoms(&self) -> String {
        let mut s = String::new();
        for (i, part) in self.parts.iter().enumerate() {
            let t = part.pose.translation.vector;
            let q = part.pose.rotation.quaternion();
            let pose = format!("pos=\"{} {} {}\" quat=\"{} {} {} {}\"", t.x, t.y, t.z, q.w, q.i, q.j, q.k);
            let common = format!("name=\"object_{i}\" group=\"0\" rgba=\"0.75 0.6 0.45 1\"");
            let _ = match &part.shape {
                Shape::Box { half } => {
                    writeln!(s, "<geom {common} type=\"box\" size=\"{} {} {}\" {pose}/>", half.x, half.y, half.z)
                }
                Shape::Cylinder { radius, half_height } => {
                    writeln!(s, "<geom {common} type=\"cylinder\" size=\"{radius} {half_height}\" {pose}/>")
                }
                Shape::Mesh { .. } => writeln!(s, "<geom {common} type=\"mesh\" mesh=\"object_mesh_{i}\" {pose}/>"),
            };
        }
        s
    }
}

fn sample_part(part: &Part, h: f64, out: &mut Vec<Point3<f64>>) {
    let tf = |p: Point3<f64>| part.pose * p;
    match &part.shape {
        Shape::Box { half } => {
            for axis in 0..3 {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let nu = (2.0 * half[u] / h).ceil().max(1.0) as usize;
                let nv = (2.0 * half[v] / h).ceil().max(1.0) as usize;
                for sign in [-1.0, 1.0] {
                    for iu in 0..=nu {
                        for iv in 0..=nv {
                            let mut p = Point3::origin();
                            p[axis] = sign * half[axis];
                            p[u] = -half[u] + 2.0 * half[u] * iu as f64 / nu as f64;
                            p[v] = -half[v] + 2.0 * half[v] * iv as f64 / nv as f64;
                            out.push(tf(p));
                        }
                    }
                }
            }
        }
        Shape::Cylinder { radius, half_height } => {
            let na = (std::f64::consts::TAU * radius / h).ceil().max(8.0) as usize;
            let nz = (2.0 * half_height / h).ceil().max(1.0) as usize;
            for ia in 0..na {
                let a = std::f64::consts::TAU * ia as f64 / na as f64;
                for iz in 0..=nz {
                    let z = -half_height + 2.0 * half_height * iz as f64 / nz as f64;
                    out.push(tf(Point3::new(radius * a.cos(), radius * a.sin(), z)));
                }
            }
            let nr = (radius / h).ceil().max(1.0) as usize;
            for z in [-*half_height, *half_height] {
                out.push(tf(Point3::new(0.0, 0.0, z)));
                for ir in 1..=nr {
                    let r = radius * ir as f64 / nr as f64;
                    let n = (std::f64::consts::TAU * r / h).ceil().max(6.0) as usize;
                    for ia in 0..n {
                        let a = std::f64::consts::TAU * ia as f64 / n as f64;
                        out.push(tf(Point3::new(r * a.cos(), r * a.sin(), z)));
                    }
                }
            }
        }
        Shape::Mesh { vertices, triangles } => {
            for t in triangles {
                let (a, b, c) = (vertices[t[0] as usize], vertices[t[1] as usize], vertices[t[2] as usize]);
                let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
                let n = (longest / h).ceil().max(1.0) as usize;
                for i in 0..=n {
                    for j in 0..=(n - i) {
                        let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                        out.push(tf(a + (b - a) * u + (c - a) * v));
                    }
                }
            }
        }
    }
}

/// FNV-1a, 64 bit: a stable hash (the same on every machine and build).
pub struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv {
    /// A fresh hash (FNV-1a's 64-bit offset basis).
    pub fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    /// Feeds bytes into the hash.
    pub fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// Hashes a `u64` (its little-endian bytes).
    pub fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    /// Hashes floats bit for bit.
    pub fn f64s(&mut self, v: &[f64]) {
        for x in v {
            self.u64(x.to_bits());
        }
    }
    /// The hash so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}
