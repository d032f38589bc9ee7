//! The episode's MCAP log, in Foxglove schemas (protobuf), stamped with
//! simulation time, for Foxglove's 3D panel: transforms world -> base ->
//! camera; robot links; depth images and integrated clouds; occupied voxels at
//! each NBV; the focus point; NBV and remaining views; the camera frustum; the
//! RRT tree and path; metrics (JSON).

use std::path::Path;
use std::sync::Arc;

use foxglove::messages::{
    ArrowPrimitive, Color, CompressedImage, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms,
    LinePrimitive, PackedElementField, Point3 as FPoint, PointCloud, Pose, Quaternion, RawImage, SceneEntity,
    SceneUpdate, SpherePrimitive, Timestamp, Vector3 as FVector,
};
use foxglove::{Channel, Context, McapWriterHandle, PartialMetadata, RawChannel, Schema};
use nalgebra::{Point3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::geometry::CameraPose;

/// Topic names (the tests, docs/foxglove.md and foxglove/layout.json rely on them).
pub mod topics {
    /// Frame transforms world -> base -> camera.
    pub const TF: &str = "/tf";
    /// The robot's links as primitives.
    pub const ROBOT: &str = "/robot";
    /// Depth images (32FC1, metres along the optical axis; thinned by `log.pixel_stride`).
    pub const DEPTH: &str = "/camera/depth";
    /// Integrated returns (thinned by `log.pixel_stride`), world frame.
    pub const CLOUD: &str = "/camera/cloud";
    /// Occupied voxels after each NBV step.
    pub const OCCUPIED: &str = "/map/occupied";
    /// The focus point, each time it is computed.
    pub const FOCUS: &str = "/focus_point";
    /// The NBV and the remaining candidate views, at each NBV choice.
    pub const VIEWS: &str = "/views";
    /// The camera frustum, with each frame.
    pub const FRUSTUM: &str = "/camera/frustum";
    /// The RRT* tree and path of the sampling baseline.
    pub const RRT: &str = "/rrt";
    /// Each step's record (JSON).
    pub const METRICS: &str = "/metrics";
    /// The overview camera (JPEG).
    pub const OVERVIEW: &str = "/camera/overview";
}

/// The episode's MCAP log (`episode.mcap`), one channel per topic of [`topics`].
///
/// Messages use Foxglove's protobuf schemas (the metrics channel is JSON) and are
/// stamped with simulation time (s), so Foxglove's 3D panel plays the episode
/// back: frame transforms, the robot's links, depth images and clouds per
/// integrated frame, occupied voxels after each step, focus points, views,
/// frustum and the RRT*. Every logging method takes the simulated time `t` first. The
/// file is finished by [`EpisodeLog::close`] or on drop.
pub struct EpisodeLog {
    _ctx: Arc<Context>,
    writer: Option<McapWriterHandle<std::io::BufWriter<std::fs::File>>>,
    tf: Channel<FrameTransforms>,
    robot: Channel<SceneUpdate>,
    depth: Channel<RawImage>,
    cloud: Channel<PointCloud>,
    occupied: Channel<SceneUpdate>,
    focus: Channel<SceneUpdate>,
    views: Channel<SceneUpdate>,
    frustum: Channel<SceneUpdate>,
    rrt: Channel<SceneUpdate>,
    metrics: Arc<RawChannel>,
    overview: Arc<Channel<CompressedImage>>,
}

/// The overview channel of a log, for the thread that encodes its images.
#[derive(Clone)]
pub struct OverviewLog(Arc<Channel<CompressedImage>>);

impl OverviewLog {
    /// A JPEG image of the overview camera at simulated time `t`.
    pub fn log(&self, t: f64, jpeg: Vec<u8>) {
        self.0.log_with_time(
            &CompressedImage {
                timestamp: Some(ts(t)),
                frame_id: "overview".into(),
                data: bytes::Bytes::from(jpeg),
                format: "jpeg".into(),
            },
            ns(t),
        );
    }
}

fn ts(t: f64) -> Timestamp {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn ns(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

fn v3(v: &Vector3<f64>) -> FVector {
    FVector { x: v.x, y: v.y, z: v.z }
}

fn quat(q: &UnitQuaternion<f64>) -> Quaternion {
    let q = q.quaternion();
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn pose(p: &Point3<f64>, q: &UnitQuaternion<f64>) -> Option<Pose> {
    Some(Pose { position: Some(v3(&p.coords)), orientation: Some(quat(q)) })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// A link of the robot, for the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkShape {
    /// A box centred on the link's pose.
    Box {
        /// Half extents (m).
        half: Vector3<f64>,
    },
    /// A cylinder along the link's local z (capsules are drawn as the cylinder that holds them).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half its length (m).
        half_length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
}

fn entity(t: f64, id: &str) -> SceneEntity {
    SceneEntity { timestamp: Some(ts(t)), frame_id: "world".into(), id: id.into(), ..Default::default() }
}

impl EpisodeLog {
    /// Creates (or replaces) the log file at `path` and its channels.
    pub fn create(path: &Path) -> Result<Self> {
        Self::create_with(path, true)
    }

    /// A log at `path`, its chunks zstd-compressed or not. Compression runs on
    /// the writing thread: the episode's two threads are busy already.
    pub fn create_with(path: &Path, zstd: bool) -> Result<Self> {
        let ctx = Context::new();
        // a rerun into the same folder replaces the old log
        let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
        let compression = zstd.then_some(mcap::Compression::Zstd);
        let options = foxglove::McapWriteOptions::new().compression(compression).compression_threads(0);
        let writer = ctx
            .mcap_writer_with_options(options)
            .create(std::io::BufWriter::new(file))
            .map_err(|e| Error::Runtime(format!("cannot write {}: {e}", path.display())))?;
        let schema = serde_json::json!({
            "type": "object",
            "properties": {
                "nbv": {"type": "integer"}, "coverage": {"type": "number"}, "entropy": {"type": "number"},
                "covered_volume_m3": {"type": "number"}, "t_comp_s": {"type": "number"}, "t_exec_s": {"type": "number"}
            }
        });
        let metrics = ctx
            .channel_builder(topics::METRICS)
            .message_encoding("json")
            .schema(Schema::new("focusnbv.Metrics", "jsonschema", serde_json::to_vec(&schema).unwrap_or_default()))
            .build_raw()
            .map_err(|e| Error::Runtime(format!("MCAP channel: {e}")))?;
        Ok(Self {
            tf: ctx.channel_builder(topics::TF).build(),
            robot: ctx.channel_builder(topics::ROBOT).build(),
            depth: ctx.channel_builder(topics::DEPTH).build(),
            cloud: ctx.channel_builder(topics::CLOUD).build(),
            occupied: ctx.channel_builder(topics::OCCUPIED).build(),
            focus: ctx.channel_builder(topics::FOCUS).build(),
            views: ctx.channel_builder(topics::VIEWS).build(),
            frustum: ctx.channel_builder(topics::FRUSTUM).build(),
            rrt: ctx.channel_builder(topics::RRT).build(),
            overview: Arc::new(ctx.channel_builder(topics::OVERVIEW).build()),
            metrics,
            writer: Some(writer),
            _ctx: ctx,
        })
    }

    /// world -> base (x, y, yaw) -> camera.
    pub fn transforms(&self, t: f64, base: [f64; 3], camera: &CameraPose) {
        let bq = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), base[2]);
        let bp = Point3::new(base[0], base[1], 0.0);
        let rel_p = bq.inverse() * (camera.position - bp);
        let rel_q = bq.inverse() * camera.rotation;
        self.tf.log_with_time(
            &FrameTransforms {
                transforms: vec![
                    FrameTransform {
                        timestamp: Some(ts(t)),
                        parent_frame_id: "world".into(),
                        child_frame_id: "base".into(),
                        translation: Some(v3(&bp.coords)),
                        rotation: Some(quat(&bq)),
                    },
                    FrameTransform {
                        timestamp: Some(ts(t)),
                        parent_frame_id: "base".into(),
                        child_frame_id: "camera".into(),
                        translation: Some(v3(&rel_p)),
                        rotation: Some(quat(&rel_q)),
                    },
                ],
            },
            ns(t),
        );
    }

    /// The robot's links as primitives in the world frame.
    pub fn robot(&self, t: f64, links: &[(Point3<f64>, UnitQuaternion<f64>, LinkShape)]) {
        let mut e = entity(t, "robot");
        let c = color(0.9, 0.55, 0.1, 1.0);
        for (p, q, s) in links {
            match *s {
                LinkShape::Box { half } => {
                    e.cubes.push(CubePrimitive { pose: pose(p, q), size: Some(v3(&(half * 2.0))), color: c })
                }
                LinkShape::Cylinder { radius, half_length } => e.cylinders.push(CylinderPrimitive {
                    pose: pose(p, q),
                    size: Some(FVector { x: 2.0 * radius, y: 2.0 * radius, z: 2.0 * half_length }),
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: c,
                }),
                LinkShape::Sphere { radius } => e.spheres.push(SpherePrimitive {
                    pose: pose(p, q),
                    size: Some(FVector { x: 2.0 * radius, y: 2.0 * radius, z: 2.0 * radius }),
                    color: c,
                }),
            }
        }
        self.robot.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// A depth image (32FC1, metres along the optical axis, top row first).
    pub fn depth(&self, t: f64, width: usize, height: usize, depth: &[f32]) {
        let mut data = Vec::with_capacity(depth.len() * 4);
        for d in depth {
            data.extend_from_slice(&d.to_le_bytes());
        }
        self.depth.log_with_time(
            &RawImage {
                timestamp: Some(ts(t)),
                frame_id: "camera_optical".into(),
                width: width as u32,
                height: height as u32,
                encoding: "32FC1".into(),
                step: (width * 4) as u32,
                data: bytes::Bytes::from(data),
            },
            ns(t),
        );
    }

    /// Points in the world frame (xyz triples, float32).
    pub fn cloud(&self, t: f64, xyz: &[f32]) {
        let mut data = Vec::with_capacity(xyz.len() * 4);
        for v in xyz {
            data.extend_from_slice(&v.to_le_bytes());
        }
        let f =
            |name: &str, offset: u32| PackedElementField { name: name.into(), offset, r#type: 7 /* FLOAT32 */ };
        self.cloud.log_with_time(
            &PointCloud {
                timestamp: Some(ts(t)),
                frame_id: "world".into(),
                pose: pose(&Point3::origin(), &UnitQuaternion::identity()),
                point_stride: 12,
                fields: vec![f("x", 0), f("y", 4), f("z", 8)],
                data: bytes::Bytes::from(data),
            },
            ns(t),
        );
    }

    /// Occupied voxels (centres) as cubes.
    pub fn occupied(&self, t: f64, centres: &[Point3<f64>], size: f64) {
        let mut e = entity(t, "occupied");
        let q = UnitQuaternion::identity();
        for c in centres {
            e.cubes.push(CubePrimitive {
                pose: pose(c, &q),
                size: Some(FVector { x: size, y: size, z: size }),
                color: color(0.2, 0.6, 1.0, 0.9),
            });
        }
        self.occupied.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// The focus point `p` (world frame, m) as a red sphere.
    pub fn focus(&self, t: f64, p: &Point3<f64>) {
        let mut e = entity(t, "focus");
        e.spheres.push(SpherePrimitive {
            pose: pose(p, &UnitQuaternion::identity()),
            size: Some(FVector { x: 0.15, y: 0.15, z: 0.15 }),
            color: color(1.0, 0.1, 0.1, 1.0),
        });
        self.focus.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// The NBV (green) and the remaining candidate views (grey) as arrows.
    pub fn views(&self, t: f64, nbv: Option<&CameraPose>, remaining: &[CameraPose]) {
        let mut e = entity(t, "views");
        let arrow = |v: &CameraPose, c: Option<Color>, l: f64| {
            // arrows point along their local +x: turn x onto the optical axis
            let q = UnitQuaternion::rotation_between(&Vector3::x(), &v.optical_axis()).unwrap_or_default();
            ArrowPrimitive {
                pose: pose(&v.position, &q),
                shaft_length: l,
                shaft_diameter: 0.02,
                head_length: 0.06,
                head_diameter: 0.05,
                color: c,
            }
        };
        for v in remaining {
            e.arrows.push(arrow(v, color(0.6, 0.6, 0.6, 0.6), 0.2));
        }
        if let Some(v) = nbv {
            e.arrows.push(arrow(v, color(0.1, 0.9, 0.2, 1.0), 0.4));
        }
        self.views.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// The camera frustum (four edges to `range`) in the world frame.
    pub fn frustum(&self, t: f64, cam: &CameraPose, hfov: f64, vfov: f64, range: f64) {
        let (x, y) = ((hfov / 2.0).tan() * range, (vfov / 2.0).tan() * range);
        let corners =
            [(-x, y), (x, y), (x, -y), (-x, -y)].map(|(a, b)| cam.position + cam.rotation * Vector3::new(a, b, -range));
        let o = cam.position;
        let mut pts = vec![];
        for i in 0..4 {
            pts.push(o);
            pts.push(corners[i]);
            pts.push(corners[i]);
            pts.push(corners[(i + 1) % 4]);
        }
        let mut e = entity(t, "frustum");
        e.lines.push(line_list(&pts, color(1.0, 1.0, 0.2, 1.0)));
        self.frustum.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// An RRT* tree (edges) and its path.
    pub fn rrt(&self, t: f64, nodes: &[Point3<f64>], parents: &[usize], path: &[Point3<f64>]) {
        let mut e = entity(t, "rrt");
        let mut pts = vec![];
        for (i, &p) in parents.iter().enumerate() {
            if p != usize::MAX {
                pts.push(nodes[p]);
                pts.push(nodes[i]);
            }
        }
        e.lines.push(line_list(&pts, color(0.7, 0.3, 0.9, 0.5)));
        let mut strip = line_list(path, color(1.0, 0.2, 0.8, 1.0));
        strip.r#type = 0; // LINE_STRIP
        strip.thickness = 0.03;
        e.lines.push(strip);
        self.rrt.log_with_time(&SceneUpdate { deletions: vec![], entities: vec![e] }, ns(t));
    }

    /// The overview channel, to log from another thread.
    pub fn overview(&self) -> OverviewLog {
        OverviewLog(self.overview.clone())
    }

    /// A JSON value on the metrics channel (the step records).
    pub fn metrics(&self, t: f64, value: &serde_json::Value) {
        let bytes = serde_json::to_vec(value).unwrap_or_default();
        self.metrics.log_with_meta(&bytes, PartialMetadata { log_time: Some(ns(t)) });
    }

    /// Flushes, closes and syncs the file to disk (also done on drop).
    pub fn close(&mut self) -> Result<()> {
        if let Some(w) = self.writer.take() {
            let file = w.close().map_err(|e| Error::Runtime(format!("closing the MCAP log: {e}")))?;
            let file = file.into_inner().map_err(|e| Error::Runtime(format!("closing the MCAP log: {}", e.error())))?;
            file.sync_all().map_err(|e| Error::Runtime(format!("syncing the MCAP log: {e}")))?;
        }
        Ok(())
    }
}

impl Drop for EpisodeLog {
    fn drop(&mut self) {
        let _ = self.close();
    }
}

fn line_list(pts: &[Point3<f64>], c: Option<Color>) -> LinePrimitive {
    LinePrimitive {
        r#type: 2, // LINE_LIST
        pose: pose(&Point3::origin(), &UnitQuaternion::identity()),
        thickness: 0.01,
        scale_invariant: false,
        points: pts.iter().map(|p| FPoint { x: p.x, y: p.y, z: p.z }).collect(),
        color: c,
        colors: vec![],
        indices: vec![],
    }
}
