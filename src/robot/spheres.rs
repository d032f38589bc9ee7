//! Collision spheres proposed from a model's geoms, so that a person
//! describing a robot does not start from nothing (`focusnbv robot spheres
//! MODEL`): one sphere per body that has colliding geoms, round the box that
//! holds their bounding boxes, in the body's frame.

use mujoco_rs::prelude::*;
use nalgebra::{Point3, UnitQuaternion, Vector3};
use serde::Serialize;

use crate::error::{Error, Result};

/// A proposed sphere: `{ body, offset, radius }` as a description writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProposedSphere {
    /// The body it is on.
    pub body: String,
    /// Its centre in the body's frame (m).
    pub offset: [f64; 3],
    /// Its radius (m): half the diagonal of the box round the body's geoms.
    pub radius: f64,
    /// How many geoms it encloses.
    pub geoms: usize,
}

/// One sphere per body of `model` (an MJCF file) with colliding geoms
/// (contype or conaffinity not zero; every geom with `all`), for the bodies
/// named in `bodies` (all when empty), in the model's body order.
pub fn propose(model: &std::path::Path, bodies: &[String], all: bool) -> Result<Vec<ProposedSphere>> {
    let m =
        MjModel::from_xml(model).map_err(|e| Error::input_file(model, format!("does not load in MuJoCo: {e:?}")))?;
    propose_in(&m, model, bodies, all)
}

/// The same for a compiled model (a description's assembled robot:
/// [`crate::sim::robot_model::assembled`]); `source` names it in errors.
pub fn propose_in(m: &MjModel, source: &std::path::Path, bodies: &[String], all: bool) -> Result<Vec<ProposedSphere>> {
    let model = source;
    let nbody = m.ffi().nbody as usize;
    let name = |b: usize| m.id_to_name(MjtObjBase::mjOBJ_BODY, b).unwrap_or("").to_string();
    for b in bodies {
        if m.name_to_id(MjtObjBase::mjOBJ_BODY, b).is_none() {
            let names: Vec<String> = (1..nbody).map(name).collect();
            let near = super::description::nearest(b, names.iter().map(String::as_str), 5);
            return Err(Error::input_file(model, format!("no body named '{b}' (nearest bodies: {})", near.join(", "))));
        }
    }
    let mut out = vec![];
    for b in 1..nbody {
        let body = name(b);
        if !bodies.is_empty() && !bodies.contains(&body) {
            continue;
        }
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        let mut count = 0;
        for g in 0..m.ffi().ngeom as usize {
            let collides = m.geom_contype()[g] != 0 || m.geom_conaffinity()[g] != 0;
            if m.geom_bodyid()[g] as usize != b || !(all || collides) {
                continue;
            }
            count += 1;
            let [cx, cy, cz, sx, sy, sz] = m.geom_aabb()[g];
            let p = m.geom_pos()[g];
            let q = m.geom_quat()[g];
            let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
            for corner in 0..8 {
                let s = |bit: usize, v: f64| if corner & (1 << bit) == 0 { -v } else { v };
                let local = Point3::new(cx + s(0, sx), cy + s(1, sy), cz + s(2, sz));
                let v = rot * local.coords + Vector3::new(p[0], p[1], p[2]);
                lo = lo.inf(&v);
                hi = hi.sup(&v);
            }
        }
        if count == 0 {
            continue;
        }
        let c = (lo + hi) / 2.0;
        let radius = ((hi - lo).norm() / 2.0).max(1e-3);
        let round = |v: f64| (v * 1e4).round() / 1e4;
        out.push(ProposedSphere {
            body,
            offset: [round(c.x), round(c.y), round(c.z)],
            radius: (radius * 1e4).ceil() / 1e4,
            geoms: count,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_and_a_sphere_give_the_box_round_both() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.xml");
        std::fs::write(
            &path,
            r#"<mujoco><worldbody><body name="b" pos="1 2 3">
                 <geom type="box" size="0.2 0.1 0.05" pos="0.1 0 0"/>
                 <geom type="sphere" size="0.05" pos="-0.3 0 0"/>
                 <geom type="sphere" size="1" contype="0" conaffinity="0"/>
               </body></worldbody></mujoco>"#,
        )
        .unwrap();
        let s = propose(&path, &[], false).unwrap();
        assert_eq!(s.len(), 1);
        // x from -0.35 to 0.3, y +-0.1, z +-0.05 (the visual sphere left out)
        assert_eq!(s[0].offset, [-0.025, 0.0, 0.0]);
        let want = (0.65f64.powi(2) + 0.2f64.powi(2) + 0.1f64.powi(2)).sqrt() / 2.0;
        assert!((s[0].radius - want).abs() < 2e-4, "{} vs {want}", s[0].radius);
        assert_eq!(s[0].geoms, 2);
        assert_eq!(propose(&path, &[], true).unwrap()[0].geoms, 3);
        let e = propose(&path, &["c".to_string()], false).unwrap_err().to_string();
        assert!(e.contains("no body named 'c'") && e.contains("nearest bodies: b"), "{e}");
    }
}
