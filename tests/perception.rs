//! Depth camera and scene on real MuJoCo: distances, field of view, image
//! orientation, and the robot's absence from its own depth images.

use focusnbv::config::CameraConfig;
use focusnbv::geometry::{look_rotation, CameraPose};
use focusnbv::map::Cloud;
use focusnbv::sim::camera::{depth_to_cloud, DepthCamera};
use focusnbv::sim::objects::{Object, Part};
use focusnbv::sim::scan_rig::ScanRig;
use focusnbv::sim::scene::{Scene, SceneSpec};
use nalgebra::{Point3, Vector3};

fn wall_object(half_width: f64, half_height: f64, center_z: f64) -> Object {
    // a wall whose face is the plane x = 0.5
    Object {
        name: "wall".into(),
        parts: vec![Part::cuboid([0.0, 0.0, center_z], [1.0, 2.0 * half_width, 2.0 * half_height])],
    }
}

fn pose_looking(from: [f64; 3], dir: [f64; 3]) -> CameraPose {
    CameraPose {
        position: Point3::new(from[0], from[1], from[2]),
        rotation: look_rotation(&Vector3::new(dir[0], dir[1], dir[2]), &Vector3::z()),
    }
}

#[test]
fn a_face_at_a_known_distance_reads_within_a_millimetre() {
    let cam = CameraConfig::default();
    let mut rig = ScanRig::new(&wall_object(6.0, 3.0, 2.5), &cam).unwrap();
    for d in [0.7, 2.0, 4.0] {
        rig.place(&pose_looking([0.5 + d, 0.0, 2.5], [-1.0, 0.0, 0.0]));
        let img = rig.camera.render(&mut rig.scene).unwrap();
        // depth is along the optical axis: the same for every pixel on a face
        // perpendicular to it
        for (r, c) in [(0, 0), (61, 80), (122, 159), (30, 120)] {
            let z = img.at(r, c) as f64;
            assert!((z - d).abs() < 1e-3, "pixel ({r},{c}) at {d} m reads {z}");
        }
        // and the world points lie on the face
        let p = img.pixel_point(10, 10);
        assert!((p.x - 0.5).abs() < 1e-3, "point {p:?} on the plane x = 0.5");
    }
}

#[test]
fn the_field_of_view_matches_the_configuration() {
    for cam in [CameraConfig { width: 160, height: 123, ..CameraConfig::default() }, CameraConfig::default()] {
        // a wall 2.8 m wide and 2.2 m tall, 2 m ahead, nearly filling the image:
        // count the columns and rows it fills
        let (hw, hh, d) = (1.4, 1.1, 2.0);
        let mut rig = ScanRig::new(&wall_object(hw, hh, 1.5), &cam).unwrap();
        rig.place(&pose_looking([0.5 + d, 0.0, 1.5], [-1.0, 0.0, 0.0]));
        let img = rig.camera.render(&mut rig.scene).unwrap();
        let (w, h) = (img.width, img.height);
        let cols = (0..w).filter(|&c| (img.at(h / 2, c) as f64 - d).abs() < 0.01).count() as f64;
        let rows = (0..h).filter(|&r| (img.at(r, w / 2) as f64 - d).abs() < 0.01).count() as f64;
        let hfov_measured = 2.0 * ((hw / d) * w as f64 / cols).atan().to_degrees();
        let vfov_measured = 2.0 * ((hh / d) * h as f64 / rows).atan().to_degrees();
        let pix_h = cam.hfov_deg() / w as f64;
        assert!(
            (hfov_measured - cam.hfov_deg()).abs() < 0.5_f64.max(1.5 * pix_h),
            "{}x{}: hfov {hfov_measured} vs {}",
            w,
            h,
            cam.hfov_deg()
        );
        assert!((vfov_measured - cam.vfov_deg).abs() < 0.5, "{}x{}: vfov {vfov_measured} vs {}", w, h, cam.vfov_deg);
    }
    // the default image: 640 x 480 at the paper's 60 deg vertical (75.2 deg
    // horizontal); the authors' profile makes it their 74 deg horizontal
    let c = CameraConfig::default();
    assert_eq!((c.width, c.height), (640, 480));
    assert!((c.hfov_deg() - 75.18).abs() < 0.01 && (c.vfov_deg - 60.0).abs() < 1e-12, "{}", c.hfov_deg());
    let authors = focusnbv::episode::config::Profile::Authors;
    let a = focusnbv::episode::LoadedConfig::load_profile(authors, None, &[]).unwrap().config.camera;
    assert!((a.hfov_deg() - 74.0).abs() < 0.01, "{}", a.hfov_deg());
}

#[test]
fn image_rows_go_down_and_columns_go_right() {
    // a block in front of the wall, up and to the left of the optical axis
    let mut object = wall_object(3.0, 3.0, 3.5);
    // camera at x = 2.5 looking -x: its left is -y, its up is +z
    object.parts.push(Part::cuboid([1.0, -0.5, 2.0], [0.2, 0.3, 0.3]));
    let cam = CameraConfig::default();
    let mut rig = ScanRig::new(&object, &cam).unwrap();
    rig.place(&pose_looking([2.5, 0.0, 1.5], [-1.0, 0.0, 0.0]));
    let img = rig.camera.render(&mut rig.scene).unwrap();
    let near = |r: usize, c: usize| (img.at(r, c) as f64) < 1.5;
    let (w, h) = (img.width, img.height);
    let top_left = (0..h / 2).any(|r| (0..w / 2).any(|c| near(r, c)));
    let elsewhere = (0..h).any(|r| (0..w).any(|c| (r >= h / 2 || c >= w / 2) && near(r, c)));
    assert!(top_left, "the block shows in the top-left quarter");
    assert!(!elsewhere, "and nowhere else");
    // the world point of a block pixel is on its front face (x = 1.1)
    let (r, c) = (0..h).flat_map(|r| (0..w).map(move |c| (r, c))).find(|&(r, c)| near(r, c)).unwrap();
    let p = img.pixel_point(r, c);
    assert!((p.x - 1.1).abs() < 2e-3 && p.y < 0.0 && p.z > 1.5, "{p:?}");
}

#[test]
fn the_robot_does_not_see_itself() {
    // a small object at the origin, the robot at its home pose 3.5 m away,
    // nothing between them and the teleported camera
    let object = wall_object(0.2, 0.2, 0.2);
    let cam = CameraConfig::default();
    let robot = wheeled();
    let spec = SceneSpec {
        object: &object,
        robot: Some(&robot),
        obstacles: vec![],
        camera: cam,
        scan_rig: true,
        robot_visuals: false,
    };
    let mut scene = Scene::build(&spec).unwrap();
    let robot = focusnbv::robot::Robot::resolve(&scene, &robot).unwrap();
    robot.set_home(&mut scene);
    let base = robot.spec.home_base;
    let mut cam_rig = DepthCamera::new(&scene, focusnbv::sim::scene::SCAN_CAMERA, &cam).unwrap();
    let body = scene.body_id(focusnbv::sim::scene::SCAN_RIG_BODY).unwrap();
    let mocap = scene.model.body_mocapid()[body] as usize;
    let mut look = |scene: &mut Scene, from: [f64; 3], at: [f64; 3]| {
        let pose = pose_looking(from, [at[0] - from[0], at[1] - from[1], at[2] - from[2]]);
        scene.data.mocap_pos_mut()[mocap] = from;
        scene.data.mocap_quat_mut()[mocap] = pose.mujoco_quat();
        scene.data.forward();
        let img = cam_rig.render(scene).unwrap();
        let mut cloud = Cloud::default();
        depth_to_cloud(&img, cam.max_range_m, cam.floor_z_m, &mut cloud);
        cloud.hits.chunks(3).map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect::<Vec<_>>()
    };
    // the control: the same look at the object, from as far, sees it
    let seen = look(&mut scene, [0.0, -1.5, 0.8], [0.0, 0.0, 0.2]);
    assert!(seen.len() > 1000, "the object is seen: {} returns", seen.len());
    // the robot's base and arm fill the middle of the image 1.5 m away, yet
    // no return lies near them: the depth camera skips the robot's geom group
    let near_robot = look(&mut scene, [base[0], base[1] - 1.5, 0.8], [base[0], base[1], 0.3])
        .into_iter()
        .filter(|p| (p.x - base[0]).hypot(p.y - base[1]) < 0.8)
        .count();
    assert_eq!(near_robot, 0, "returns on the robot: it is visible to the depth camera");
    // the robot's own camera renders too, and does not see the robot either
    let mut own = DepthCamera::new(&scene, "depth_camera", &cam).unwrap();
    let img = own.render(&mut scene).unwrap();
    let nearest = img.depth.iter().cloned().fold(f32::INFINITY, f32::min);
    assert!(nearest > 0.2, "nearest return {nearest} m: the camera sees its own robot");
}

#[test]
fn floor_returns_and_no_returns_only_clear_space() {
    let cam = CameraConfig::default();
    let mut rig = ScanRig::new(&wall_object(0.5, 0.5, 0.5), &cam).unwrap();
    // look away from the object, slightly down: floor and sky only
    rig.place(&pose_looking([3.0, 0.0, 0.45], [1.0, 0.0, -0.2]));
    let img = rig.camera.render(&mut rig.scene).unwrap();
    let mut cloud = Cloud::default();
    depth_to_cloud(&img, cam.max_range_m, cam.floor_z_m, &mut cloud);
    assert_eq!(cloud.num_hits(), 0);
    assert_eq!(cloud.num_free(), img.width * img.height);
}

fn wheeled() -> focusnbv::robot::RobotRef {
    focusnbv::robot::RobotSpec::load("wheeled").unwrap()
}
