//! The overview camera: a third-person colour view of the arena (fixed, or
//! following the robot's base) with the focus point and the target view
//! drawn into the picture, for the log's `/camera/overview` and `--video`.
//!
//! The markers are visual-only geoms of the renderer's own scene: the model,
//! the physics and the depth camera never see them.

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use nalgebra::{Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sim::preview::Rgb;
use crate::sim::scene::Scene;

/// Where the overview camera looks from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OverviewMode {
    /// No overview camera.
    Off,
    /// Fixed, overlooking the arena (the object and the view ring) from above one corner.
    #[default]
    Fixed,
    /// Following the robot's base from the same direction, closer.
    Follow,
}

impl OverviewMode {
    /// The mode's name in settings (`off`, `fixed`, `follow`).
    pub fn name(&self) -> &'static str {
        match self {
            OverviewMode::Off => "off",
            OverviewMode::Fixed => "fixed",
            OverviewMode::Follow => "follow",
        }
    }
}

/// What the picture marks: the focus point (red sphere) and the target
/// view (green sphere and an arrow along its optical axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Marks {
    /// The focus point, world frame (m).
    pub focus: Option<Point3<f64>>,
    /// The target view: camera position and optical axis (unit).
    pub target: Option<(Point3<f64>, Vector3<f64>)>,
    /// The robot's base (x, y on the floor): the follow camera looks at it.
    pub base: Option<Point3<f64>>,
}

/// Colours of the markers (focus point, target view, spare): the GIF keeps
/// them in its palette even when its first frame has none of them.
pub const MARKER_COLOURS: [[u8; 3]; 3] = [[255, 25, 25], [25, 230, 50], [255, 255, 50]];

/// A visual-only geom: type, size, position, rotation (row-major) and colour.
type Marker = (MjtGeom, [f64; 3], [f64; 3], [f64; 9], [f32; 4]);

/// Azimuth and elevation of the overview (degrees, MuJoCo's convention).
const AZIMUTH_DEG: f64 = 225.0;
const ELEVATION_DEG: f64 = -40.0;
/// Distance of the follow camera from the base (m).
const FOLLOW_DISTANCE_M: f64 = 3.2;

/// An offscreen colour renderer for the overview.
pub struct OverviewCamera {
    renderer: MjRenderer,
    mode: OverviewMode,
    width: u32,
    height: u32,
}

impl OverviewCamera {
    /// A `width` x `height` overview of `scene` in `mode` (not `Off`);
    /// `arena` is the centre and radius (m) the fixed camera frames.
    pub fn new(scene: &Scene, mode: OverviewMode, width: u32, height: u32, arena: (Point3<f64>, f64)) -> Result<Self> {
        if mode == OverviewMode::Off {
            return Err(Error::Input("the overview camera is off".into()));
        }
        let mut cam = MjvCamera::new_free(&scene.model);
        let (c, r) = arena;
        cam.lookat = [c.x, c.y, c.z];
        // MuJoCo's free camera has a 45 deg vertical field of view
        cam.distance = match mode {
            OverviewMode::Follow => FOLLOW_DISTANCE_M,
            _ => r / (22.5f64.to_radians()).sin(),
        };
        cam.azimuth = AZIMUTH_DEG;
        cam.elevation = ELEVATION_DEG;
        let mut opts = MjvOption { sitegroup: [0; 6], ..Default::default() };
        // a robot drawn with visual meshes: its collision geoms stay out of the picture
        opts.geomgroup[crate::sim::scene::ROBOT_COLLISION_GROUP] = 0;
        let renderer = MjRenderer::builder()
            .width(width)
            .height(height)
            .rgb(true)
            .depth(false)
            .num_visual_user_geom(8)
            .camera(cam)
            .opts(opts)
            .build(&scene.model)
            .map_err(|e| Error::Render(format!("cannot create the overview renderer (EGL): {e:?}")))?;
        Ok(Self { renderer, mode, width, height })
    }

    /// The picture's size (pixels).
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Renders the current state with `marks`.
    pub fn render(&mut self, scene: &mut Scene, marks: &Marks) -> Result<Rgb> {
        if let (OverviewMode::Follow, Some(b)) = (self.mode, marks.base) {
            self.renderer.camera_mut().lookat = [b.x, b.y, 0.6];
        }
        let s = self.renderer.user_scene_mut();
        s.clear_geom();
        let rgba = |c: [u8; 3]| [c[0] as f32 / 255.0, c[1] as f32 / 255.0, c[2] as f32 / 255.0, 1.0];
        let [red, green, _] = MARKER_COLOURS.map(rgba);
        let mut geoms: Vec<Marker> = vec![];
        let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        if let Some(f) = marks.focus {
            geoms.push((MjtGeom::mjGEOM_SPHERE, [0.1; 3], [f.x, f.y, f.z], eye, red));
        }
        if let Some((p, d)) = marks.target {
            geoms.push((MjtGeom::mjGEOM_SPHERE, [0.08; 3], [p.x, p.y, p.z], eye, green));
            geoms.push((MjtGeom::mjGEOM_ARROW, [0.04, 0.04, 0.6], [p.x, p.y, p.z], z_along(&d), green));
        }
        for (kind, size, pos, mat, colour) in geoms {
            // SAFETY: a primitive geom (not a flex or a skin) with the material
            // and texture ids mjv_initGeom gives it (-1, none): what
            // try_create_geom's index contract asks for.
            unsafe { s.try_create_geom(kind, Some(size), Some(pos), Some(mat), Some(colour)) }
                .map_err(|e| Error::Render(format!("overview markers: {e:?}")))?;
        }
        self.renderer.sync_data(&mut scene.data).map_err(|e| Error::Render(format!("{e:?}")))?;
        self.renderer.render().map_err(|e| Error::Render(format!("{e:?}")))?;
        let pixels = self.renderer.rgb_flat().ok_or_else(|| Error::Render("colour rendering is off".into()))?.to_vec();
        Ok(Rgb { width: self.width, height: self.height, pixels })
    }
}

/// A rotation (MuJoCo's row-major 3 x 3) whose z axis is `d` (an arrow geom
/// points along its z).
fn z_along(d: &Vector3<f64>) -> [f64; 9] {
    let z = d.try_normalize(1e-12).unwrap_or_else(Vector3::z);
    let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = helper.cross(&z).normalize();
    let y = z.cross(&x);
    let m = Matrix3::from_columns(&[x, y, z]);
    [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(1, 1)], m[(1, 2)], m[(2, 0)], m[(2, 1)], m[(2, 2)]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arrow_rotation_is_orthonormal_with_z_along_the_direction() {
        for d in [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.3, -0.4, 0.87), Vector3::new(0.0, 0.0, -2.0)] {
            let m = z_along(&d);
            let r = Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            assert!((r.column(2) - d.normalize()).norm() < 1e-12);
        }
    }
}
