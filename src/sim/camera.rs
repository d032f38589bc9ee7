//! The depth camera: MuJoCo-rendered depth images and their world-frame point
//! clouds.
//!
//! MuJoCo renders square pixels: the vertical FoV is the camera's `fovy` and
//! the horizontal one follows from the image aspect ratio. Depth values are
//! distances along the optical axis (not along the pixel ray). Row 0 of an
//! image is its top row, column 0 its left column, as a person sees it.

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use nalgebra::{Point3, Vector3};

use crate::config::CameraConfig;
use crate::error::{Error, Result};
use crate::geometry::{rotation_from_mujoco, CameraPose};
use crate::map::Cloud;
use crate::sim::scene::{Scene, ROBOT_COLLISION_GROUP, ROBOT_GEOM_GROUP};

/// A depth image with the pose and intrinsics it was taken with.
#[derive(Debug, Clone)]
pub struct DepthImage {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// Row-major, top row first; metres along the optical axis.
    pub depth: Vec<f32>,
    /// Camera pose when the image was rendered.
    pub pose: CameraPose,
    /// tan of half the horizontal FoV.
    pub tan_half_h: f64,
    /// tan of half the vertical FoV.
    pub tan_half_v: f64,
    /// Far clip plane: pixels at it saw nothing.
    pub far_m: f64,
}

impl DepthImage {
    /// Depth at a pixel (m along the optical axis; row 0 is the top).
    pub fn at(&self, row: usize, col: usize) -> f32 {
        self.depth[row * self.width + col]
    }

    /// Ray of a pixel centre in the camera frame (x right, y up, -z forward),
    /// scaled to unit depth (z = -1, not unit length): times the pixel's depth it
    /// gives the point.
    pub fn pixel_ray_camera(&self, row: usize, col: usize) -> Vector3<f64> {
        let x = (2.0 * (col as f64 + 0.5) / self.width as f64 - 1.0) * self.tan_half_h;
        let y = (1.0 - 2.0 * (row as f64 + 0.5) / self.height as f64) * self.tan_half_v;
        Vector3::new(x, y, -1.0)
    }

    /// World point of a pixel at its depth.
    pub fn pixel_point(&self, row: usize, col: usize) -> Point3<f64> {
        let d = self.at(row, col) as f64;
        self.pose.position + self.pose.rotation * (self.pixel_ray_camera(row, col) * d)
    }
}

/// Converts a depth image into a world-frame cloud. Returns below `floor_z`
/// only clear space; pixels that saw nothing within range clear space to
/// `max_range` along their ray.
pub fn depth_to_cloud(img: &DepthImage, max_range: f64, floor_z: f64, out: &mut Cloud) {
    out.hits.clear();
    out.free_ends.clear();
    let o = img.pose.position;
    out.origin = [o.x as f32, o.y as f32, o.z as f32];
    let r = img.pose.rotation.to_rotation_matrix();
    let r = r.matrix();
    let no_return = img.far_m * 0.999;
    // The world ray `r * (x, y, -1)` is, per component, (r0 x + r1 y) + r2 (-1)
    // with each product rounded, as nalgebra's product sums them: the column's
    // products are computed once per column, the row's once per row, the
    // same values bit for bit.
    let col_terms: Vec<Vector3<f64>> = (0..img.width).map(|col| r.column(0) * img.pixel_ray_camera(0, col).x).collect();
    let z_term = r.column(2) * -1.0;
    for row in 0..img.height {
        let row_term = r.column(1) * img.pixel_ray_camera(row, 0).y;
        let depths = &img.depth[row * img.width..(row + 1) * img.width];
        for (&col_term, &d) in col_terms.iter().zip(depths) {
            let d = d as f64;
            let ray = (col_term + row_term) + z_term;
            // NaN: no measurement (a noise model's dropout): neither hit nor free space
            if d.is_nan() {
                continue;
            }
            if !d.is_finite() || d >= no_return {
                let p = o + ray.normalize() * (max_range + 1.0);
                out.free_ends.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
                continue;
            }
            let p = o + ray * d;
            let v = [p.x as f32, p.y as f32, p.z as f32];
            if p.z < floor_z {
                out.free_ends.extend_from_slice(&v);
            } else {
                out.hits.extend_from_slice(&v);
            }
        }
    }
}

/// Offscreen depth renderer for one MuJoCo camera. The robot's geoms (groups
/// [`ROBOT_GEOM_GROUP`] and [`ROBOT_COLLISION_GROUP`]) and all sites are
/// hidden, so the robot never maps itself.
pub struct DepthCamera {
    renderer: MjRenderer,
    camera_id: usize,
    cfg: CameraConfig,
}

impl DepthCamera {
    /// A renderer for the scene's camera `camera_name` at `cfg`'s image size (`cfg` is
    /// validated; a render error when no EGL context can be made).
    pub fn new(scene: &Scene, camera_name: &str, cfg: &CameraConfig) -> Result<Self> {
        cfg.validate()?;
        let camera_id = scene.camera_id(camera_name)?;
        let mut opts = MjvOption::default();
        opts.geomgroup[ROBOT_GEOM_GROUP] = 0;
        opts.geomgroup[ROBOT_COLLISION_GROUP] = 0;
        opts.sitegroup = [0; 6];
        let renderer = MjRenderer::builder()
            .width(cfg.width)
            .height(cfg.height)
            .rgb(false)
            .depth(true)
            .num_visual_internal_geom(0)
            .camera(MjvCamera::new_fixed(camera_id))
            .opts(opts)
            .build(&scene.model)
            .map_err(|e| Error::Render(format!("cannot create the offscreen depth renderer (EGL): {e:?}")))?;
        Ok(Self { renderer, camera_id, cfg: *cfg })
    }

    /// The camera's settings.
    pub fn config(&self) -> &CameraConfig {
        &self.cfg
    }

    /// Current pose of the camera (after `forward` or a step).
    pub fn pose(&self, scene: &Scene) -> CameraPose {
        let p = scene.data.cam_xpos()[self.camera_id];
        let m = scene.data.cam_xmat()[self.camera_id];
        CameraPose { position: Point3::new(p[0], p[1], p[2]), rotation: rotation_from_mujoco(&m) }
    }

    /// Renders the depth image of the current state into `img` (reusing its buffer).
    pub fn render_into(&mut self, scene: &mut Scene, img: &mut DepthImage) -> Result<()> {
        self.renderer.sync_data(&mut scene.data).map_err(|e| Error::Render(format!("{e:?}")))?;
        self.renderer.render().map_err(|e| Error::Render(format!("{e:?}")))?;
        let depth = self.renderer.depth_flat().ok_or_else(|| Error::Render("depth rendering is off".into()))?;
        img.width = self.cfg.width as usize;
        img.height = self.cfg.height as usize;
        img.depth.clear();
        img.depth.extend_from_slice(depth);
        img.pose = self.pose(scene);
        let fovy = scene.model.cam_fovy()[self.camera_id];
        img.tan_half_v = (fovy.to_radians() / 2.0).tan();
        img.tan_half_h = img.tan_half_v * img.width as f64 / img.height as f64;
        img.far_m = (scene.model.vis().map.zfar * scene.model.stat().extent as f32) as f64;
        Ok(())
    }

    /// An empty image to render into.
    pub fn placeholder(&self) -> DepthImage {
        DepthImage {
            width: 0,
            height: 0,
            depth: Vec::new(),
            pose: CameraPose { position: Point3::origin(), rotation: Default::default() },
            tan_half_h: 0.0,
            tan_half_v: 0.0,
            far_m: 0.0,
        }
    }

    /// Renders the depth image of the current state into a new image.
    pub fn render(&mut self, scene: &mut Scene) -> Result<DepthImage> {
        let mut img = self.placeholder();
        self.render_into(scene, &mut img)?;
        Ok(img)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    /// The cloud is the per-pixel formula's, bit for bit: returns, floor
    /// returns and no-return pixels, in image order.
    #[test]
    fn the_cloud_is_each_pixels_ray_times_its_depth_bit_for_bit() {
        for (k, euler) in [(0.4, -0.7, 1.9), (-2.1, 0.3, -0.8), (1.3, 1.1, 2.7)].into_iter().enumerate() {
            cloud_matches_the_per_pixel_formula(63 + k, 47 - k, euler);
        }
    }

    /// What depth_to_cloud's hoisting relies on: nalgebra's rotation times
    /// (x, y, -1) is (r0 x + r1 y) + r2 (-1), each product rounded, bit for bit
    /// in f64 (the cloud's f32 points would hide most differences).
    #[test]
    fn a_rotated_pixel_ray_sums_the_columns_products_in_order() {
        let mut differ_reassociated = 0;
        for i in 0..20_000u32 {
            let f = |k: u32| ((i.wrapping_mul(2_654_435_761).wrapping_add(k * 40_503)) % 100_003) as f64 / 100_003.0;
            let r = UnitQuaternion::from_euler_angles(6.0 * f(1) - 3.0, 3.0 * f(2) - 1.5, 6.0 * f(3) - 3.0)
                .to_rotation_matrix();
            let (x, y) = (1.4 * f(4) - 0.7, 1.2 * f(5) - 0.6);
            let m = r.matrix();
            let (a, b, c) = (m.column(0) * x, m.column(1) * y, m.column(2) * -1.0);
            let want = r * Vector3::new(x, y, -1.0);
            assert_eq!((a + b) + c, want, "rotation {m} at ({x}, {y})");
            differ_reassociated += usize::from(a + (b + c) != want);
        }
        // the order matters: the check can tell
        assert!(differ_reassociated > 100, "{differ_reassociated}");
    }

    fn cloud_matches_the_per_pixel_formula(w: usize, h: usize, (roll, pitch, yaw): (f64, f64, f64)) {
        let depth: Vec<f32> = (0..w * h)
            .map(|i| if i % 11 == 3 { 50.0 } else { 0.4 + 0.0037 * i as f32 + 0.013 * (i % 3) as f32 })
            .collect();
        let pose = CameraPose {
            position: Point3::new(0.3, -1.2, 0.45),
            rotation: UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        };
        let img = DepthImage { width: w, height: h, depth, pose, tan_half_h: 0.61, tan_half_v: 0.47, far_m: 50.0 };
        let (max_range, floor_z) = (4.5, 0.02);
        let mut cloud = Cloud::default();
        depth_to_cloud(&img, max_range, floor_z, &mut cloud);
        let (mut hits, mut free) = (vec![], vec![]);
        let r = pose.rotation.to_rotation_matrix();
        for row in 0..h {
            for col in 0..w {
                let d = img.at(row, col) as f64;
                let ray = r * img.pixel_ray_camera(row, col);
                let (p, into) = if d >= img.far_m * 0.999 {
                    (pose.position + ray.normalize() * (max_range + 1.0), &mut free)
                } else {
                    let p = pose.position + ray * d;
                    (p, if p.z < floor_z { &mut free } else { &mut hits })
                };
                into.extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
            }
        }
        assert!(!hits.is_empty() && free.len() > 3 * 3, "returns {} and free ends {}", hits.len(), free.len());
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&cloud.hits), bits(&hits));
        assert_eq!(bits(&cloud.free_ends), bits(&free));
    }
}
