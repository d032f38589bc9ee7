//! Geometry shared by the pipeline stages, as pure functions over nalgebra types.
//!
//! Camera frame convention (the one place it is defined): a camera rotation
//! maps MuJoCo's camera frame to the world, x right, y up in the image, and the
//! camera looks along its local -z. The optical axis `l` is therefore
//! `R * -z`.

use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};

/// Optical axis (unit viewing direction) of a camera with rotation `r`.
pub fn optical_axis(r: &UnitQuaternion<f64>) -> Vector3<f64> {
    r * -Vector3::z()
}

/// Camera rotation looking along `forward` with the image's up as close to
/// `up` as possible. `forward` must not be parallel to `up`.
pub fn look_rotation(forward: &Vector3<f64>, up: &Vector3<f64>) -> UnitQuaternion<f64> {
    let f = forward.normalize();
    let right = f.cross(up).normalize();
    let cam_up = right.cross(&f);
    let m = Matrix3::from_columns(&[right, cam_up, -f]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// Rotation from a row-major 3x3 matrix as MuJoCo stores it (`xmat`).
pub fn rotation_from_mujoco(m: &[f64; 9]) -> UnitQuaternion<f64> {
    let mat = Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&mat))
}

/// A camera pose in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    pub position: Point3<f64>,
    pub rotation: UnitQuaternion<f64>,
}

impl CameraPose {
    pub fn optical_axis(&self) -> Vector3<f64> {
        optical_axis(&self.rotation)
    }

    /// MuJoCo quaternion (w, x, y, z).
    pub fn mujoco_quat(&self) -> [f64; 4] {
        let q = self.rotation.quaternion();
        [q.w, q.i, q.j, q.k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_rotation_points_the_optical_axis() {
        let f = Vector3::new(-1.0, 0.2, -0.3).normalize();
        let r = look_rotation(&f, &Vector3::z());
        assert!((optical_axis(&r) - f).norm() < 1e-12);
        // Image up has a positive world-z component, image right is horizontal.
        assert!((r * Vector3::y()).z > 0.0);
        assert!((r * Vector3::x()).z.abs() < 1e-12);
    }
}
