//! Triangle-mesh files: OBJ (`tobj`), STL binary or ASCII (`stl_io`) and PLY
//! ASCII or binary (`ply-rs-bw`) in; OBJ and binary STL out.
//!
//! What is read is cleaned the same way for every format: non-finite
//! coordinates and out-of-range indices are errors naming the file; triangles
//! with a repeated vertex or zero area, and repeats of a triangle already read
//! (in any vertex order), are dropped and counted, and so are vertices no
//! triangle uses (they would move the bounds and so the scaling). Normals, texture
//! coordinates and materials are ignored (not needed: the renderer and the
//! ground truth use positions only), so meshes without them load as well;
//! non-manifold meshes load as they are.

use std::collections::HashSet;
use std::io::{BufReader, Cursor, Write};
use std::path::Path;

use nalgebra::Point3;

use crate::error::{Error, Result};

/// The mesh formats read, by file extension.
pub const FORMATS: [&str; 3] = ["obj", "stl", "ply"];

/// A triangle mesh (indices into `vertices`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// What cleaning took out of a mesh read from a file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cleaned {
    /// Triangles with a repeated vertex index or zero area.
    pub degenerate: usize,
    /// Triangles that repeat an earlier one.
    pub duplicate: usize,
    /// Vertices no kept triangle uses (dropped: they would move the bounds).
    pub unused_vertices: usize,
}

impl Cleaned {
    /// True when nothing was dropped.
    pub fn is_empty(&self) -> bool {
        *self == Cleaned::default()
    }
}

/// True when `path` ends in one of [`FORMATS`] (any case).
pub fn is_mesh_file(path: &Path) -> bool {
    extension(path).is_some_and(|e| FORMATS.contains(&e.as_str()))
}

fn extension(path: &Path) -> Option<String> {
    path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// Reads an OBJ, STL or PLY file (by its extension) and cleans it (see the module doc).
pub fn read(path: &Path) -> Result<(Mesh, Cleaned)> {
    let bytes = std::fs::read(path).map_err(|e| Error::input_file(path, format!("cannot read mesh: {e}")))?;
    let raw = match extension(path).as_deref() {
        Some("obj") => read_obj(&bytes),
        Some("stl") => read_stl(&bytes),
        Some("ply") => read_ply(&bytes),
        _ => Err(format!("not a mesh file: expected one of .{}", FORMATS.join(", ."))),
    }
    .map_err(|m| Error::input_file(path, m))?;
    clean(raw).map_err(|m| Error::input_file(path, m))
}

fn read_obj(bytes: &[u8]) -> std::result::Result<Mesh, String> {
    let opts = tobj::LoadOptions { triangulate: true, single_index: false, ignore_points: true, ignore_lines: true };
    let mut reader = BufReader::new(Cursor::new(bytes));
    // materials are not needed: never open .mtl files
    let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| format!("invalid OBJ: {e}{}", first_bad_obj_line(bytes)))?;
    let mut mesh = Mesh::default();
    for m in &models {
        let base = mesh.vertices.len();
        let p = &m.mesh.positions;
        mesh.vertices.extend(p.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])));
        let n = p.len() / 3;
        for t in m.mesh.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= n) {
                return Err(format!("object '{}': face index out of range (0..{n})", m.name));
            }
            mesh.triangles.push([t[0] + base as u32, t[1] + base as u32, t[2] + base as u32]);
        }
    }
    if mesh.triangles.is_empty() {
        return Err("no faces ('f' records of three or more vertices) found".into());
    }
    Ok(mesh)
}

/// Where an OBJ file that tobj refused goes wrong, for the message: the first
/// `v` record without three numbers, or `f` record with an index that is not
/// an integer or names no vertex read so far.
fn first_bad_obj_line(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut vertices = 0i64;
    for (ln, line) in text.lines().enumerate() {
        let mut it = line.split_whitespace();
        let bad = match it.next() {
            Some("v") => {
                vertices += 1;
                it.take(3).filter(|t| t.parse::<f64>().is_ok()).count() < 3
            }
            Some("f") => it.any(|t| {
                let i = t.split('/').next().and_then(|i| i.parse::<i64>().ok());
                i.is_none_or(|i| i == 0 || i > vertices || i < -vertices)
            }),
            _ => false,
        };
        if bad {
            return format!(" (line {}: '{}')", ln + 1, line.trim());
        }
    }
    String::new()
}

fn read_stl(bytes: &[u8]) -> std::result::Result<Mesh, String> {
    // stl_io takes any file starting with "solid " for ASCII, but many CAD tools
    // write binary files whose 80-byte header starts so: a file whose size
    // matches its triangle count is binary, whatever its header says
    let binary = bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        84 + 50 * n == bytes.len()
    };
    let mut blanked;
    let bytes = if binary && bytes.starts_with(b"solid") {
        blanked = bytes.to_vec();
        blanked[..80].fill(0);
        &blanked[..]
    } else {
        bytes
    };
    let indexed = stl_io::read_stl(&mut Cursor::new(bytes)).map_err(|e| format!("invalid STL: {e}"))?;
    let vertices = indexed.vertices.iter().map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect();
    let triangles = indexed.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
    Ok(Mesh { vertices, triangles })
}

fn read_ply(bytes: &[u8]) -> std::result::Result<Mesh, String> {
    use ply_rs_bw::parser::Parser;
    use ply_rs_bw::ply::{DefaultElement, Property};
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut BufReader::new(Cursor::new(bytes)))
        .map_err(|e| format!("invalid PLY: {e}"))?;
    let scalar = |p: &Property| -> Option<f64> {
        Some(match *p {
            Property::Float(v) => v as f64,
            Property::Double(v) => v,
            Property::Char(v) => v as f64,
            Property::UChar(v) => v as f64,
            Property::Short(v) => v as f64,
            Property::UShort(v) => v as f64,
            Property::Int(v) => v as f64,
            Property::UInt(v) => v as f64,
            _ => return None,
        })
    };
    let list = |p: &Property| -> Option<Vec<i64>> {
        Some(match p {
            Property::ListChar(v) => v.iter().map(|&i| i as i64).collect(),
            Property::ListUChar(v) => v.iter().map(|&i| i as i64).collect(),
            Property::ListShort(v) => v.iter().map(|&i| i as i64).collect(),
            Property::ListUShort(v) => v.iter().map(|&i| i as i64).collect(),
            Property::ListInt(v) => v.iter().map(|&i| i as i64).collect(),
            Property::ListUInt(v) => v.iter().map(|&i| i as i64).collect(),
            _ => return None,
        })
    };
    let verts = ply.payload.get("vertex").ok_or("no 'vertex' element")?;
    let mut mesh = Mesh::default();
    for (k, v) in verts.iter().enumerate() {
        let c = |name: &str| v.get(name).and_then(scalar).ok_or(format!("vertex {k}: no numeric '{name}'"));
        mesh.vertices.push(Point3::new(c("x")?, c("y")?, c("z")?));
    }
    let n = mesh.vertices.len() as i64;
    for (k, f) in ply.payload.get("face").map(|f| f.as_slice()).unwrap_or(&[]).iter().enumerate() {
        let idx = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .ok_or(format!("face {k}: no integer list 'vertex_indices'"))?;
        if idx.len() < 3 {
            return Err(format!("face {k}: {} vertices, a face needs three", idx.len()));
        }
        if let Some(bad) = idx.iter().find(|&&i| i < 0 || i >= n) {
            return Err(format!("face {k}: vertex index {bad} out of range (0..{n})"));
        }
        for j in 1..idx.len() - 1 {
            mesh.triangles.push([idx[0] as u32, idx[j] as u32, idx[j + 1] as u32]);
        }
    }
    Ok(mesh)
}

/// Drops degenerate and repeated triangles; non-finite coordinates are an error.
fn clean(mut mesh: Mesh) -> std::result::Result<(Mesh, Cleaned), String> {
    if let Some(k) = mesh.vertices.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(format!("vertex {k}: non-finite coordinate"));
    }
    let mut seen = HashSet::with_capacity(mesh.triangles.len());
    let mut out = Cleaned::default();
    let vertices = &mesh.vertices;
    mesh.triangles.retain(|t| {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || (b - a).cross(&(c - a)).norm_squared() == 0.0 {
            out.degenerate += 1;
            return false;
        }
        let mut key = *t;
        key.sort_unstable();
        if !seen.insert(key) {
            out.duplicate += 1;
            return false;
        }
        true
    });
    if mesh.triangles.is_empty() {
        return Err("mesh has no triangles (none left after dropping degenerate and repeated ones)".into());
    }
    // vertices no triangle uses (a scanner's stray points, corners of dropped
    // triangles) would count in the bounds and so in the scaling and placement
    let mut new_index = vec![u32::MAX; mesh.vertices.len()];
    let mut vertices = Vec::with_capacity(mesh.vertices.len());
    for t in mesh.triangles.iter_mut() {
        for i in t.iter_mut() {
            if new_index[*i as usize] == u32::MAX {
                new_index[*i as usize] = vertices.len() as u32;
                vertices.push(mesh.vertices[*i as usize]);
            }
            *i = new_index[*i as usize];
        }
    }
    out.unused_vertices = mesh.vertices.len() - vertices.len();
    mesh.vertices = vertices;
    Ok((mesh, out))
}

/// Writes `mesh` as OBJ or binary STL, by the extension of `path`.
pub fn write(path: &Path, mesh: &Mesh, comment: &str) -> Result<()> {
    let mut buf = Vec::new();
    match extension(path).as_deref() {
        Some("obj") => {
            let _ = writeln!(buf, "# {comment}");
            for v in &mesh.vertices {
                let _ = writeln!(buf, "v {} {} {}", v.x, v.y, v.z);
            }
            for t in &mesh.triangles {
                let _ = writeln!(buf, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
            }
        }
        Some("stl") => {
            let tris: Vec<stl_io::Triangle> = mesh
                .triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
                    let n = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_default();
                    let v = |p: Point3<f64>| stl_io::Vertex::new([p.x as f32, p.y as f32, p.z as f32]);
                    stl_io::Triangle {
                        normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]),
                        vertices: [v(a), v(b), v(c)],
                    }
                })
                .collect();
            stl_io::write_stl(&mut buf, tris.iter())
                .map_err(|e| Error::input_file(path, format!("cannot write STL: {e}")))?;
        }
        _ => return Err(Error::input_file(path, "cannot write this format: expected a .obj or .stl file name")),
    }
    crate::util::write_atomic(path, &buf)
}
