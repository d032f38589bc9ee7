//! Sensing during an episode: render the depth camera, turn the image into a
//! cloud, integrate it into the map (and log it). A frame is due every
//! `camera.integration_period_s`, and one is taken where every leg ends (at
//! each NBV and at the sampling method's intermediate views: an NBV method
//! senses *at* the view, and the step's metrics and the next NBV's choice
//! read the map with it); a camera that has not moved since the last
//! integrated frame would see that frame again, so it is skipped.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::config::EpisodeConfig;
use super::timing::{Stage, StageTimer};
use crate::error::Result;
use crate::geometry::CameraPose;
use crate::log::{EpisodeLog, LinkShape};
use crate::map::pipeline::PipelinedMap;
use crate::map::Cloud;
use crate::robot::Robot;
use crate::sim::camera::{depth_to_cloud, DepthCamera, DepthImage};
use crate::sim::scene::{is_robot_group, Scene};
use mujoco_rs::prelude::MjtGeom;

/// Everything the sensing side keeps between frames.
pub struct Sensing {
    camera: DepthCamera,
    img: DepthImage,
    cloud: Cloud,
    last_t: f64,
    period: f64,
    /// Pose of the last integrated frame, and the motion below which a frame is skipped.
    last_pose: Option<CameraPose>,
    min_motion_m: f64,
    min_rotation_rad: f64,
    /// Frames integrated.
    pub frames: u32,
    /// Due frames skipped because the camera stood still.
    pub skipped: u32,
    log_depth: bool,
    log_cloud: bool,
    log_stride: usize,
    /// The episode's seed: each frame's noise draws from it and the frame's number.
    seed: u64,
    noise: crate::sim::depth_noise::DepthNoise,
}

impl Sensing {
    /// Sensing with the episode's camera, period, skip thresholds and log settings.
    pub fn new(camera: DepthCamera, cfg: &EpisodeConfig) -> Self {
        let mut img = camera.placeholder();
        img.depth.clear();
        Self {
            camera,
            img,
            cloud: Cloud::default(),
            last_t: f64::NEG_INFINITY,
            period: cfg.camera.integration_period_s,
            last_pose: None,
            min_motion_m: cfg.camera.min_motion_m,
            min_rotation_rad: cfg.camera.min_rotation_deg.to_radians(),
            frames: 0,
            skipped: 0,
            log_depth: cfg.log.depth_images,
            log_cloud: cfg.log.clouds,
            log_stride: cfg.log.pixel_stride as usize,
            seed: cfg.seed,
            noise: crate::sim::depth_noise::DepthNoise::new(cfg.camera.noise),
        }
    }

    /// The last frame's depth image (after its noise; empty before the first frame).
    pub fn last_image(&self) -> &DepthImage {
        &self.img
    }

    fn moved(&self, pose: &CameraPose) -> bool {
        match &self.last_pose {
            None => true,
            Some(p) => {
                (pose.position - p.position).norm() > self.min_motion_m
                    || pose.optical_axis().angle(&p.optical_axis()) > self.min_rotation_rad
                    || (pose.rotation.inverse() * p.rotation).angle() > self.min_rotation_rad
            }
        }
    }

    /// Senses if a frame is due at simulated time `t`; true when one was due
    /// (integrated or skipped).
    pub fn sense_if_due(
        &mut self,
        scene: &mut Scene,
        robot: &Robot,
        map: &mut PipelinedMap,
        log: Option<&EpisodeLog>,
        timer: &mut StageTimer,
        t: f64,
    ) -> Result<bool> {
        if t - self.last_t < self.period - 1e-9 {
            return Ok(false);
        }
        if !self.sense_at_rest(scene, robot, map, log, timer, t)? {
            self.last_t = t;
            self.skipped += 1;
        }
        Ok(true)
    }

    /// Where a leg ends: a frame now unless the last one was taken within the
    /// skip-if-still thresholds of the camera's pose. True when one was taken.
    pub fn sense_at_rest(
        &mut self,
        scene: &mut Scene,
        robot: &Robot,
        map: &mut PipelinedMap,
        log: Option<&EpisodeLog>,
        timer: &mut StageTimer,
        t: f64,
    ) -> Result<bool> {
        if !self.moved(&robot.camera_pose(scene)) {
            return Ok(false);
        }
        self.sense(scene, robot, map, log, timer, t)?;
        Ok(true)
    }

    /// How far `pose` is from where the last integrated frame was taken: the
    /// position (m) and the larger of the optical axis's and the frame's
    /// rotation (deg); zeros before the first frame.
    pub fn offset_from_last_frame(&self, pose: &CameraPose) -> (f64, f64) {
        match &self.last_pose {
            None => (0.0, 0.0),
            Some(p) => {
                let axis = pose.optical_axis().angle(&p.optical_axis());
                let frame = (pose.rotation.inverse() * p.rotation).angle();
                ((pose.position - p.position).norm(), axis.max(frame).to_degrees())
            }
        }
    }

    /// Renders, integrates and logs a frame now.
    pub fn sense(
        &mut self,
        scene: &mut Scene,
        robot: &Robot,
        map: &mut PipelinedMap,
        log: Option<&EpisodeLog>,
        timer: &mut StageTimer,
        t: f64,
    ) -> Result<()> {
        timer.time(Stage::Render, || self.camera.render_into(scene, &mut self.img))?;
        let c = *self.camera.config();
        let seed = crate::sim::depth_noise::frame_seed(self.seed, self.frames as u64);
        timer.time(Stage::Render, || self.noise.apply(&mut self.img, seed));
        timer.time(Stage::Integrate, || depth_to_cloud(&self.img, c.max_range_m, c.floor_z_m, &mut self.cloud));
        // the logged points first: the cloud's buffers go to the map thread
        let k = self.log_stride.max(1);
        let logged: Option<Vec<f32>> = (log.is_some() && self.log_cloud)
            .then(|| self.cloud.hits.chunks_exact(3).step_by(k * k).flatten().copied().collect());
        timer.time(Stage::Integrate, || map.integrate_owned(&mut self.cloud))?;
        self.frames += 1;
        self.last_t = t;
        self.last_pose = Some(self.img.pose);
        if let Some(log) = log {
            self.log_frame(scene, robot, log, t, logged.as_deref());
        }
        Ok(())
    }

    fn log_frame(&self, scene: &Scene, robot: &Robot, log: &EpisodeLog, t: f64, cloud: Option<&[f32]>) {
        let q = robot.q(scene);
        log.transforms(t, [q[0], q[1], q[2]], &self.img.pose);
        log.robot(t, &robot_links(scene));
        let k = self.log_stride.max(1);
        if self.log_depth {
            let (w, h) = (self.img.width.div_ceil(k), self.img.height.div_ceil(k));
            let mut d = Vec::with_capacity(w * h);
            for row in (0..self.img.height).step_by(k) {
                d.extend(self.img.depth[row * self.img.width..(row + 1) * self.img.width].iter().step_by(k));
            }
            log.depth(t, w, h, &d);
        }
        if let Some(pts) = cloud {
            log.cloud(t, pts);
        }
        let c = self.camera.config();
        log.frustum(t, &self.img.pose, c.hfov_deg().to_radians(), c.vfov_deg.to_radians(), 0.5);
    }
}

/// The robot's geoms (its groups: [`is_robot_group`]) as primitives in the world frame.
fn robot_links(scene: &Scene) -> Vec<(Point3<f64>, UnitQuaternion<f64>, LinkShape)> {
    let m = &*scene.model;
    let n = m.ffi().ngeom as usize;
    let groups = m.geom_group();
    let types = m.geom_type();
    let sizes = m.geom_size();
    let pos = scene.data.geom_xpos();
    let mat = scene.data.geom_xmat();
    let mut out = vec![];
    for g in 0..n {
        if !is_robot_group(groups[g]) {
            continue;
        }
        let s = sizes[g];
        const BOX: i32 = MjtGeom::mjGEOM_BOX as i32;
        const CYLINDER: i32 = MjtGeom::mjGEOM_CYLINDER as i32;
        const CAPSULE: i32 = MjtGeom::mjGEOM_CAPSULE as i32;
        const SPHERE: i32 = MjtGeom::mjGEOM_SPHERE as i32;
        let shape = match types[g] as i32 {
            BOX => LinkShape::Box { half: Vector3::new(s[0], s[1], s[2]) },
            CYLINDER => LinkShape::Cylinder { radius: s[0], half_length: s[1] },
            // a capsule drawn as the cylinder that holds it
            CAPSULE => LinkShape::Cylinder { radius: s[0], half_length: s[1] + s[0] },
            SPHERE => LinkShape::Sphere { radius: s[0] },
            _ => continue,
        };
        let p = pos[g];
        out.push((Point3::new(p[0], p[1], p[2]), crate::geometry::rotation_from_mujoco(&mat[g]), shape));
    }
    out
}
