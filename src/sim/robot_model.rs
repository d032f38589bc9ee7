//! The robot's MuJoCo model as focusnbv simulates it, built with MuJoCo's
//! model-editing API (mjSpec) from a description: the MJCF file, the models
//! attached to it (an arm onto a base), a floating body's free joint replaced
//! by the base's planar joints (and a legged trunk's height, roll and pitch),
//! focusnbv's actuators in place of the model's on the joints it drives, its
//! depth camera where the description mounts one, and the configured field
//! of view in every camera. The scene attaches the result to its world.

use std::ffi::{c_char, CStr};
use std::io::Write as _;
use std::path::Path;
use std::sync::Once;

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_editing::{MjSpec, MjsActuator, MjsBody, MjtInertiaFromGeom, PositionConfig};

use crate::error::{Error, Result};
use crate::robot::description::{CameraMount, RobotSpec, ADDED_CAMERA};

/// An MJCF file as a spec, its asset files made absolute (MuJoCo resolves
/// them against the file's folder, which a spec attached elsewhere or saved
/// to another folder no longer has).
fn spec_of_file(r: &RobotSpec, field: &str, path: &Path) -> Result<MjSpec> {
    let mut spec = MjSpec::from_xml(path)
        .map_err(|e| r.error(field, format!("the model {} does not load in MuJoCo: {e}", path.display())))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let under = |sub: &str, file: &str| -> Option<String> {
        if file.is_empty() || Path::new(file).is_absolute() {
            return None;
        }
        Some(dir.join(sub).join(file).to_string_lossy().into_owned())
    };
    let meshdir = spec.compiler().meshdir().to_string();
    let texturedir = spec.compiler().texturedir().to_string();
    for m in spec.mesh_iter_mut() {
        if let Some(f) = under(&meshdir, m.file()) {
            m.set_file(&f);
        }
    }
    for h in spec.hfield_iter_mut() {
        if let Some(f) = under(&meshdir, h.file()) {
            h.set_file(&f);
        }
    }
    for s in spec.skin_iter_mut() {
        if let Some(f) = under(&meshdir, s.file()) {
            s.set_file(&f);
        }
    }
    for t in spec.texture_iter_mut() {
        if let Some(f) = under(&texturedir, t.file()) {
            t.set_file(&f);
        }
    }
    spec.compiler_mut().set_meshdir("");
    spec.compiler_mut().set_texturedir("");
    // focusnbv poses the robot itself; a model's keyframes would not fit the
    // joints it adds and removes
    while let Some(k) = spec.key_iter_mut().next() {
        // SAFETY: the key is a live element of `spec`, and the iterator that
        // handed it out is dropped before the next lookup.
        unsafe { k.delete() }.map_err(|e| r.error(field, format!("cannot remove a keyframe: {e}")))?;
    }
    Ok(spec)
}

/// Removes every actuator of `spec` with a joint transmission to `joint`.
fn remove_actuators_on(spec: &mut MjSpec, joint: &str) -> Result<()> {
    loop {
        let found = spec.actuator_iter_mut().find(|a| a.trntype() == MjtTrn::mjTRN_JOINT && a.target() == joint);
        let Some(a) = found else { return Ok(()) };
        // SAFETY: a live element of `spec`, not used after its deletion.
        unsafe { a.delete() }.map_err(|e| Error::Mujoco(format!("cannot remove the actuator on '{joint}': {e}")))?;
    }
}

fn add_actuator<'a>(spec: &'a mut MjSpec, name: &str, joint: &str) -> &'a mut MjsActuator {
    let a = spec.add_actuator();
    // a name already taken keeps MuJoCo's unnamed actuator: the joint is what counts
    let _ = a.set_name(name);
    a.set_trntype(MjtTrn::mjTRN_JOINT);
    a.set_target(joint);
    a
}

/// The named bodies of `spec` (for "nearest names" in errors).
fn body_names(spec: &MjSpec) -> Vec<String> {
    spec.body_iter().map(|b| b.name().to_string()).filter(|n| !n.is_empty()).collect()
}

fn joint_names(spec: &MjSpec) -> Vec<String> {
    spec.joint_iter().map(|j| j.name().to_string()).filter(|n| !n.is_empty()).collect()
}

/// Whether `spec` has a joint named `name`.
fn has_joint(spec: &MjSpec, name: &str) -> bool {
    spec.joint(name).is_some()
}

/// Removes the visual-only mesh geoms (no contacts) of bodies whose inertia
/// the model gives explicitly, and the meshes nothing uses any more: what
/// only a picture of the robot shows. The physics do not change: those
/// geoms collide with nothing and weigh nothing.
fn drop_visual_meshes(spec: &mut MjSpec) -> Result<()> {
    if spec.compiler().inertiafromgeom() == MjtInertiaFromGeom::mjINERTIAFROMGEOM_TRUE {
        return Ok(());
    }
    fn visit(b: &mut MjsBody) -> Result<()> {
        if b.explicitinertial() {
            loop {
                let found = b
                    .geom_iter_mut(false)
                    .find(|g| g.type_() == MjtGeomBase::mjGEOM_MESH && g.contype() == 0 && g.conaffinity() == 0);
                let Some(g) = found else { break };
                // SAFETY: a live element of the spec, not used after its deletion.
                unsafe { g.delete() }.map_err(|e| Error::Mujoco(format!("cannot remove a visual geom: {e}")))?;
            }
        }
        for c in b.body_iter_mut() {
            visit(c)?;
        }
        Ok(())
    }
    for b in spec.world_body_mut().body_iter_mut() {
        visit(b)?;
    }
    let used: std::collections::BTreeSet<String> = spec.geom_iter().map(|g| g.meshname().to_string()).collect();
    loop {
        let Some(m) = spec.mesh_iter_mut().find(|m| !used.contains(m.name())) else { return Ok(()) };
        // SAFETY: as above; no geom refers to it.
        unsafe { m.delete() }.map_err(|e| Error::Mujoco(format!("cannot remove an unused mesh: {e}")))?;
    }
}

/// The robot of `r` as a spec, ready to attach to a scene: `vfov_deg` goes
/// into every camera; without `visuals`, the visual-only meshes are left
/// out (what only a picture of the robot shows).
pub fn robot_spec(r: &RobotSpec, vfov_deg: f64, visuals: bool) -> Result<MjSpec> {
    install_warning_handler();
    let mut spec = spec_of_file(r, "model", &r.model)?;
    for (i, a) in r.attachments.iter().enumerate() {
        let field = format!("attach[{i}]");
        let mut child = spec_of_file(r, &format!("{field}.model"), &a.model)?;
        // the parent's options hold (MuJoCo would warn about each difference)
        *child.option_mut() = spec.option().clone();
        let Some(body) = child.body_mut(&a.body) else {
            let had = body_names(&child);
            return Err(r.error(
                &format!("{field}.body"),
                format!("the model {} has no body named '{}' ({})", a.model.display(), a.body, near(&a.body, &had)),
            ));
        };
        let had_parent = body_names(&spec);
        let Some(parent) = spec.body_mut(&a.to) else {
            return Err(r.error(
                &format!("{field}.to"),
                format!("the model has no body named '{}' to attach to ({})", a.to, near(&a.to, &had_parent)),
            ));
        };
        let frame = parent.add_frame();
        *frame.pos_mut() = a.pos;
        *frame.quat_mut() = a.quat;
        frame.attach_by_deep_copy(body, &a.prefix, "").map_err(|e| {
            r.error(&field, format!("MuJoCo refuses to attach '{}' of {}: {e}", a.body, a.model.display()))
        })?;
    }
    if !visuals {
        drop_visual_meshes(&mut spec)?;
    }
    if r.gravity_compensation {
        fn hold(b: &mut MjsBody) {
            b.set_gravcomp(1.0);
            for c in b.body_iter_mut() {
                hold(c);
            }
        }
        for b in spec.world_body_mut().body_iter_mut() {
            hold(b);
        }
    }
    if let Some(fb) = &r.floating_base {
        let had = body_names(&spec);
        let mut added: Vec<(&str, MjtJoint, [f64; 3])> = vec![
            (r.base_joints[0].as_str(), MjtJoint::mjJNT_SLIDE, [1.0, 0.0, 0.0]),
            (r.base_joints[1].as_str(), MjtJoint::mjJNT_SLIDE, [0.0, 1.0, 0.0]),
            (r.base_joints[2].as_str(), MjtJoint::mjJNT_HINGE, [0.0, 0.0, 1.0]),
        ];
        let trunk_axes = [
            (MjtJoint::mjJNT_SLIDE, [0.0, 0.0, 1.0]),
            (MjtJoint::mjJNT_HINGE, [1.0, 0.0, 0.0]),
            (MjtJoint::mjJNT_HINGE, [0.0, 1.0, 0.0]),
        ];
        if let Some(g) = &r.gait {
            for (j, (t, axis)) in g.trunk_joints.iter().zip(trunk_axes) {
                added.push((j.as_str(), t, axis));
            }
        }
        for (j, _, _) in &added {
            if has_joint(&spec, j) {
                return Err(r.error(
                    "base.body",
                    format!("the model already has a joint named '{j}': with base.body, focusnbv adds the base's (and the trunk's) joints itself"),
                ));
            }
        }
        let Some(body) = spec.body_mut(&fb.body) else {
            return Err(
                r.error("base.body", format!("the model has no body named '{}' ({})", fb.body, near(&fb.body, &had)))
            );
        };
        let free: Vec<String> = body
            .joint_iter(false)
            .map(|j| (j.name().to_string(), j.type_()))
            .map(|(n, t)| if t == MjtJoint::mjJNT_FREE { Ok(n) } else { Err(n) })
            .collect::<std::result::Result<_, String>>()
            .map_err(|n| {
                r.error("base.body", format!("the body '{}' has a joint '{n}' that is not a free joint: expected a floating body (one <freejoint/>) or a fixed one (none)", fb.body))
            })?;
        if free.len() > 1 {
            return Err(r.error(
                "base.body",
                format!(
                    "the body '{}' has {} free joints: expected a floating body (one <freejoint/>) or a fixed one (none)",
                    fb.body,
                    free.len()
                ),
            ));
        }
        while let Some(j) = body.joint_iter_mut(false).next() {
            // SAFETY: a live element of the spec, not used after its deletion.
            unsafe { j.delete() }.map_err(|e| r.error("base.body", format!("cannot remove the free joint: {e}")))?;
        }
        *body.pos_mut() = [0.0, 0.0, fb.height_m];
        *body.quat_mut() = [1.0, 0.0, 0.0, 0.0];
        for (name, t, axis) in &added {
            let j = body.add_joint();
            j.set_name(name).map_err(|e| r.error("base.joints", format!("cannot name a joint '{name}': {e}")))?;
            j.set_type(*t);
            *j.axis_mut() = *axis;
        }
    }
    // focusnbv's servos replace the model's actuators on the joints it drives
    let groups = [
        (r.base_joints.as_slice(), r.base_kv.as_ref().map(|k| k.as_slice())),
        (r.arm_joints.as_slice(), r.arm_kv.as_deref()),
    ];
    for (joints, kv) in groups {
        for (j, &k) in joints.iter().zip(kv.unwrap_or_default()) {
            // a joint the model does not have gets none: the robot's
            // resolution then names it, with the model's nearest names
            if !has_joint(&spec, j) {
                continue;
            }
            remove_actuators_on(&mut spec, j)?;
            add_actuator(&mut spec, &format!("{j}_vel_added"), j).set_to_velocity(k);
        }
    }
    if let (Some(g), Some(gains)) = (&r.gait, &r.gait_gains) {
        // the description gives one pair per trunk joint (checked when read)
        let servos = g
            .trunk_joints
            .iter()
            .zip(gains.trunk.iter().copied())
            .chain(g.legs.iter().flatten().map(|j| (j, gains.legs)));
        for (j, [kp, kv]) in servos {
            if !has_joint(&spec, j) {
                continue;
            }
            remove_actuators_on(&mut spec, j)?;
            add_actuator(&mut spec, &format!("{j}_pos_added"), j)
                .set_to_position(PositionConfig { kp, kv: Some(kv), ..Default::default() })
                .map_err(|e| r.error("gait", format!("a position servo on '{j}' (kp {kp}, kv {kv}): {e}")))?;
        }
    }
    if let Some(h) = &r.hold {
        let had = joint_names(&spec);
        for (j, &at) in h.joints.iter().zip(&h.positions) {
            let Some(joint) = spec.joint_mut(j) else {
                return Err(r.error("hold.joints", format!("the model has no joint named '{j}' ({})", near(j, &had))));
            };
            if !matches!(joint.type_(), MjtJoint::mjJNT_HINGE | MjtJoint::mjJNT_SLIDE) {
                return Err(r.error("hold.joints", format!("'{j}' is not a hinge or a slide joint")));
            }
            // a spring at the pose, as a joint's own stiffness: no actuator, no control
            joint.stiffness_mut()[0] = h.stiffness;
            joint.damping_mut()[0] = h.damping;
            joint.set_springref(at);
        }
    }
    if let CameraMount::Body { body, pos, xyaxes } = &r.camera {
        let had = body_names(&spec);
        let Some(b) = spec.body_mut(body) else {
            return Err(r.error(
                "camera.body",
                format!("the model {} has no body named '{body}' ({})", r.model.display(), near(body, &had)),
            ));
        };
        let c = b.add_camera();
        c.set_name(ADDED_CAMERA).map_err(|e| r.error("camera.body", format!("cannot add the camera: {e}")))?;
        *c.pos_mut() = *pos;
        c.alt_mut().set_xy_axis(xyaxes);
    }
    for c in spec.camera_iter_mut() {
        c.set_fovy(vfov_deg);
    }
    Ok(spec)
}

/// The robot of `r` alone, compiled with its visual meshes (for
/// `robot spheres` on a description).
pub fn assembled(r: &RobotSpec) -> Result<MjModel> {
    robot_spec(r, crate::config::CameraConfig::default().vfov_deg, true)?.compile().map_err(|e| {
        r.error("model", format!("the robot's model ({}) does not compile in MuJoCo: {e}", r.model.display()))
    })
}

fn near(wanted: &str, had: &[String]) -> String {
    let n = crate::robot::description::nearest(wanted, had.iter().map(String::as_str), 5);
    if n.is_empty() {
        "it has none".into()
    } else {
        format!("nearest: {}", n.join(", "))
    }
}

/// MuJoCo warns at every attachment without a name prefix that the composed
/// model "may not be saved correctly": the scene attaches the robot without
/// one (its names stay the description's) and never saves the composition
/// (an export writes the robot's own model and an `<attach>`). That warning
/// is dropped; every other one is printed, as MuJoCo's own handler does,
/// without its log file in the working folder.
extern "C" fn on_warning(msg: *const c_char) {
    // SAFETY: MuJoCo passes a NUL-terminated message (or null).
    let text = if msg.is_null() { "" } else { unsafe { CStr::from_ptr(msg) }.to_str().unwrap_or("(not UTF-8)") };
    if text.contains("empty prefix") {
        return;
    }
    let _ = writeln!(std::io::stderr(), "MuJoCo warning: {text}");
}

/// Installs [`on_warning`] once, before the first attachment.
pub(crate) fn install_warning_handler() {
    static ONCE: Once = Once::new();
    // SAFETY: written once, before any attachment reads it; a function
    // pointer of the type MuJoCo calls.
    ONCE.call_once(|| unsafe { mujoco_rs::mujoco_c::mju_user_warning = Some(on_warning) });
}
