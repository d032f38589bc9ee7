//! The scan rig: a teleportable camera in a scene with the object and no
//! robot (for `scan`, the ground truth's reference scan and benchmarks).

use crate::config::CameraConfig;
use crate::error::{Error, Result};
use crate::sim::camera::DepthCamera;
use crate::sim::objects::Object;
use crate::sim::scene::{Scene, SceneSpec, SCAN_CAMERA, SCAN_RIG_BODY};

/// A teleported camera in a scene with the object (no robot).
pub struct ScanRig {
    /// The scene: object, floor, lights and the rig's camera.
    pub scene: Scene,
    /// The rig's depth camera.
    pub camera: DepthCamera,
    rig_mocap: usize,
}

impl ScanRig {
    /// A scene of `object` with the scan camera, rendering at `camera`'s settings.
    pub fn new(object: &Object, camera: &CameraConfig) -> Result<Self> {
        let spec =
            SceneSpec { object, robot: None, obstacles: vec![], camera: *camera, scan_rig: true, robot_visuals: false };
        let scene = Scene::build(&spec)?;
        let body = scene.body_id(SCAN_RIG_BODY)?;
        let rig_mocap = scene.model.body_mocapid()[body];
        if rig_mocap < 0 {
            return Err(Error::Mujoco("scan rig is not a mocap body".into()));
        }
        let camera = DepthCamera::new(&scene, SCAN_CAMERA, camera)?;
        Ok(Self { scene, camera, rig_mocap: rig_mocap as usize })
    }

    /// Puts the camera at a pose (the rig body is the camera frame).
    pub fn place(&mut self, pose: &crate::geometry::CameraPose) {
        let p = pose.position;
        self.scene.data.mocap_pos_mut()[self.rig_mocap] = [p.x, p.y, p.z];
        self.scene.data.mocap_quat_mut()[self.rig_mocap] = pose.mujoco_quat();
        self.scene.data.kinematics();
        self.scene.data.camlight();
    }
}
