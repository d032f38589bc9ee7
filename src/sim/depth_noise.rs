//! Depth-noise models of real cameras, applied to a rendered depth image
//! before it becomes a cloud (`camera.noise`; `none` keeps the ideal image).
//! Each model follows a published measurement (docs/sensors.md):
//!
//! - `kinect_v1`, structured light: Nguyen, Izadi and Lovell (2012),
//!   "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
//!   Tracking": axial `sigma_z = 0.0012 + 0.0019 (z - 0.4)^2` m, plus
//!   `0.0001 theta^2 / (sqrt(z) (pi/2 - theta)^2)` beyond 60 deg; lateral
//!   `sigma_L = 0.8 + 0.035 theta / (pi/2 - theta)` Kinect pixels.
//! - `d435`, active stereo: Intel's depth RMS error, `z^2 subpixel / (f_px
//!   baseline)`, as Gaussian noise on the disparity `f_px baseline / z`
//!   (sigma `subpixel` pixels), which is then quantised.
//! - `tof`, time of flight of the Azure Kinect class: Toelgyessy et al.
//!   (2021), `sigma = 0.5 mm + 1 mm per m beyond 0.5 m`, and flying pixels
//!   at depth discontinuities.
//!
//! Every model leaves no return where the ray meets the surface beyond the
//! grazing limit, outside the sensor's range and at a stated dropout
//! fraction; a return is drawn from its model's normal truncated at
//! `tail_sigma`, so it never lies behind the pixel's surface by more than
//! that tail. `theta`, the angle between a pixel's ray and the surface
//! normal, comes from a central difference of the ideal depth image (the
//! side with the smaller jump at a discontinuity). The standard deviations
//! above are standard deviations (not variances: a known slip of ports).
//!
//! A pixel without a measurement is NaN in the image: the cloud leaves it
//! out (no hit, no free space), unlike a pixel that saw nothing within the
//! far plane, which clears space as before.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::rng::Rng;
use crate::sim::camera::DepthImage;

/// Which camera's noise (`camera.noise.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseModel {
    /// The ideal depth image (every result before the sensors issue).
    #[default]
    None,
    /// Structured light, Kinect v1 (Nguyen et al. 2012).
    KinectV1,
    /// Active stereo, Intel RealSense D435 (Intel's RMS error model).
    D435,
    /// Time of flight, Azure Kinect class (Toelgyessy et al. 2021).
    Tof,
}

/// A noise model and its parameters (`[camera.noise]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseConfig {
    /// The model.
    pub model: NoiseModel,
    /// Fraction of pixels that return nothing, at random (0..1).
    pub dropout: f64,
    /// No return where the ray meets the surface at more than this angle
    /// from its normal (deg).
    pub grazing_limit_deg: f64,
    /// No return nearer than this (m).
    pub min_range_m: f64,
    /// No return beyond this (m).
    pub max_range_m: f64,
    /// Returns are drawn from the model's normal truncated at this many
    /// standard deviations.
    pub tail_sigma: f64,
    /// kinect_v1: the Kinect's focal length (px), for its lateral noise in
    /// Kinect pixels.
    pub kinect_focal_px: f64,
    /// d435: stereo baseline (m).
    pub d435_baseline_m: f64,
    /// d435: focal length (px) of the depth image (848 x 480 at 87 deg).
    pub d435_focal_px: f64,
    /// d435: the disparity's standard deviation (px), Intel's "subpixel".
    pub d435_subpixel: f64,
    /// d435: the disparity's quantisation step (px).
    pub d435_disparity_step_px: f64,
    /// tof: a pixel where the depth's slope along its row or column changes
    /// by more than this (m) flies: its return lands between its own surface
    /// and the nearest one of its 3 x 3 neighbourhood.
    pub tof_flying_jump_m: f64,
}

impl Default for NoiseConfig {
    fn default() -> Self {
        Self {
            model: NoiseModel::None,
            dropout: 0.005,
            grazing_limit_deg: 80.0,
            min_range_m: 0.3,
            max_range_m: 6.0,
            tail_sigma: 3.0,
            kinect_focal_px: 585.0,
            d435_baseline_m: 0.05,
            d435_focal_px: 447.0,
            d435_subpixel: 0.08,
            d435_disparity_step_px: 1.0 / 32.0,
            tof_flying_jump_m: 0.05,
        }
    }
}

impl NoiseConfig {
    /// Checks the parameters; an input error naming the key otherwise.
    pub fn validate(&self) -> Result<()> {
        let bad = |k: &str, v: f64, want: &str| Err(Error::Input(format!("camera.noise.{k} = {v}: expected {want}")));
        if !(0.0..1.0).contains(&self.dropout) {
            return bad("dropout", self.dropout, "a fraction in [0, 1)");
        }
        if !(self.grazing_limit_deg > 0.0 && self.grazing_limit_deg <= 90.0) {
            return bad("grazing_limit_deg", self.grazing_limit_deg, "0 < angle <= 90");
        }
        if !(self.min_range_m >= 0.0 && self.min_range_m < self.max_range_m && self.max_range_m.is_finite()) {
            return bad("min_range_m", self.min_range_m, "0 <= min_range_m < max_range_m (finite)");
        }
        for (k, v) in [
            ("tail_sigma", self.tail_sigma),
            ("kinect_focal_px", self.kinect_focal_px),
            ("d435_baseline_m", self.d435_baseline_m),
            ("d435_focal_px", self.d435_focal_px),
            ("d435_subpixel", self.d435_subpixel),
            ("d435_disparity_step_px", self.d435_disparity_step_px),
            ("tof_flying_jump_m", self.tof_flying_jump_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(k, v, "a positive number");
            }
        }
        Ok(())
    }

    /// Kinect v1's axial standard deviation (m) at depth `z` (m) and incidence `theta` (rad).
    pub fn kinect_sigma_z(z: f64, theta: f64) -> f64 {
        let base = 0.0012 + 0.0019 * (z - 0.4).powi(2);
        if theta > 60f64.to_radians() {
            base + 0.0001 * theta * theta / (z.sqrt() * (std::f64::consts::FRAC_PI_2 - theta).powi(2))
        } else {
            base
        }
    }

    /// Kinect v1's lateral standard deviation (Kinect pixels) at incidence `theta` (rad).
    pub fn kinect_sigma_lateral_px(theta: f64) -> f64 {
        0.8 + 0.035 * theta / (std::f64::consts::FRAC_PI_2 - theta)
    }

    /// The D435's depth RMS error (m) at depth `z` (m): Intel's formula.
    pub fn d435_sigma(&self, z: f64) -> f64 {
        z * z * self.d435_subpixel / (self.d435_focal_px * self.d435_baseline_m)
    }

    /// The time-of-flight camera's standard deviation (m) at depth `z` (m).
    pub fn tof_sigma(z: f64) -> f64 {
        0.0005 + 0.001 * (z - 0.5).max(0.0)
    }
}

/// Quantiles of the standard normal truncated at `tail` sigma, at
/// `TABLE` + 1 evenly spaced probabilities: a sample is one linear
/// interpolation between them at 32 random bits (inverse-CDF sampling).
const TABLE: usize = 4096;

fn quantile_table(tail: f64) -> Vec<f64> {
    let lo = normal_cdf(-tail);
    (0..=TABLE)
        .map(|k| {
            let p = lo + (1.0 - 2.0 * lo) * k as f64 / TABLE as f64;
            normal_quantile(p.clamp(1e-300, 1.0 - 1e-16)).clamp(-tail, tail)
        })
        .collect()
}

/// The table for `tail` (the default tail's built once).
fn table_for(tail: f64) -> std::borrow::Cow<'static, [f64]> {
    static DEFAULT: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    if tail == 3.0 {
        std::borrow::Cow::Borrowed(DEFAULT.get_or_init(|| quantile_table(3.0)).as_slice())
    } else {
        std::borrow::Cow::Owned(quantile_table(tail))
    }
}

/// A truncated standard normal sample from 32 uniform bits.
#[inline]
fn sample(q: &[f64], bits: u32) -> f64 {
    let x = bits as f64 * (TABLE as f64 / 4_294_967_296.0);
    let i = x as usize;
    q[i] + (x - i as f64) * (q[i + 1] - q[i])
}

/// The standard normal CDF (erfc of Numerical Recipes, relative error < 1.2e-7).
fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.26551223
        + t * (1.00002368
            + t * (0.37409196
                + t * (0.09678418
                    + t * (-0.18628806
                        + t * (0.27886807
                            + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

/// The standard normal quantile (Acklam's rational approximation, relative
/// error < 1.2e-9), for `0 < p < 1`.
fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] =
        [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.02425 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// acos on [0, 1] to 7e-5 rad (Abramowitz and Stegun 4.4.45): the
/// incidence angle per pixel without libm's cost.
#[inline]
fn fast_acos(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    (1.0 - x).sqrt() * (1.5707288 + x * (-0.2121144 + x * (0.0742610 - 0.0187293 * x)))
}

/// The per-frame seed: the episode's seed and the frame's number mixed, so
/// that every frame draws its own stream and one seed gives one episode.
pub fn frame_seed(seed: u64, frame: u64) -> u64 {
    let mut r = Rng::new(seed ^ frame.wrapping_mul(0xD1B5_4A32_D192_ED03));
    r.next_u64()
}

/// What every pixel of a frame shares.
struct Frame<'a> {
    cfg: &'a NoiseConfig,
    ideal: &'a [f32],
    /// The ideal depths in f64 with a border of one pixel, NaN where a pixel
    /// saw nothing (and on the border): neighbours without bounds checks.
    padded: &'a [f64],
    w: usize,
    far: f32,
    ray_x: Vec<f64>,
    ray_y: Vec<f64>,
    /// Our image's focal length (px).
    fx: f64,
    q: &'a [f64],
    cos2_grazing: f64,
    seed: u64,
}

/// Applies `cfg`'s model to `img` in place, drawing from `seed` (see
/// [`frame_seed`]); [`DepthNoise`] does the same reusing its buffers.
pub fn apply(cfg: &NoiseConfig, img: &mut DepthImage, seed: u64) {
    DepthNoise::new(*cfg).apply(img, seed);
}

/// A noise model with the buffers it reuses from frame to frame.
#[derive(Debug, Clone)]
pub struct DepthNoise {
    cfg: NoiseConfig,
    padded: Vec<f64>,
    out: Vec<f32>,
}

impl DepthNoise {
    /// The model of `cfg`.
    pub fn new(cfg: NoiseConfig) -> Self {
        Self { cfg, padded: vec![], out: vec![] }
    }

    /// Applies the model to `img` in place, drawing from `seed` (see
    /// [`frame_seed`]). `none` leaves the image as it is. Rows are shared
    /// out among the cores; each row draws its own stream, so the image does
    /// not depend on how many.
    pub fn apply(&mut self, img: &mut DepthImage, seed: u64) {
        let cfg = &self.cfg;
        if cfg.model == NoiseModel::None {
            return;
        }
        let (w, h) = (img.width, img.height);
        let far = (img.far_m * 0.999) as f32;
        self.padded.clear();
        self.padded.resize((w + 2) * (h + 2), f64::NAN);
        for r in 0..h {
            let dst = &mut self.padded[(r + 1) * (w + 2) + 1..(r + 1) * (w + 2) + 1 + w];
            for (d, &v) in dst.iter_mut().zip(&img.depth[r * w..(r + 1) * w]) {
                if v.is_finite() && v < far {
                    *d = v as f64;
                }
            }
        }
        let table = table_for(cfg.tail_sigma);
        self.out.clear();
        self.out.resize(w * h, 0.0);
        let frame = Frame {
            cfg,
            ideal: &img.depth,
            padded: &self.padded,
            w,
            far,
            ray_x: (0..w).map(|c| (2.0 * (c as f64 + 0.5) / w as f64 - 1.0) * img.tan_half_h).collect(),
            ray_y: (0..h).map(|r| (1.0 - 2.0 * (r as f64 + 0.5) / h as f64) * img.tan_half_v).collect(),
            fx: w as f64 / (2.0 * img.tan_half_h),
            q: &table,
            cos2_grazing: cfg.grazing_limit_deg.to_radians().cos().powi(2),
            seed,
        };
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4).min(h.max(1));
        // rows dealt out in turn, so that every core gets as much of the
        // object (and of the empty sky) as the others
        let mut shares: Vec<Vec<(usize, &mut [f32])>> = (0..threads).map(|_| vec![]).collect();
        for (r, row) in self.out.chunks_mut(w).enumerate() {
            shares[r % threads].push((r, row));
        }
        std::thread::scope(|s| {
            for share in shares {
                let frame = &frame;
                s.spawn(move || {
                    for (r, row) in share {
                        frame.row(r, row);
                    }
                });
            }
        });
        // the noisy image out, the ideal one's buffer kept for the next frame
        std::mem::swap(&mut img.depth, &mut self.out);
    }
}

impl Frame<'_> {
    #[inline]
    fn seen(&self, d: f32) -> bool {
        d.is_finite() && d < self.far
    }

    /// A pixel's depth (row `r`, column `c`, either -1 or one past the
    /// image's end), NaN where it saw nothing or is off the image.
    #[inline(always)]
    fn depth(&self, r: isize, c: isize) -> f64 {
        self.padded[((r + 1) as usize) * (self.w + 2) + (c + 1) as usize]
    }

    /// The pair of samples along one image axis for the tangent: the
    /// neighbours on both sides, or the pixel and the side with the smaller
    /// jump at a discontinuity; (offset a, depth a, offset b, depth b).
    #[inline]
    fn pair(z: f64, before: f64, after: f64) -> Option<(isize, f64, isize, f64)> {
        let (jb, ja) = ((before - z).abs(), (after - z).abs());
        match (before.is_nan(), after.is_nan()) {
            (false, false) if jb.max(ja) < 0.1 * z => Some((-1, before, 1, after)),
            (false, false) if jb <= ja => Some((-1, before, 0, z)),
            (false, false) => Some((0, z, 1, after)),
            (false, true) => Some((-1, before, 0, z)),
            (true, false) => Some((0, z, 1, after)),
            (true, true) => None,
        }
    }

    fn row(&self, r: usize, out: &mut [f32]) {
        let cfg = self.cfg;
        let mut rng = Rng::new(self.seed ^ (r as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let y = self.ray_y[r];
        let (ri, w) = (r as isize, self.w);
        for (c, o) in out.iter_mut().enumerate() {
            let raw = self.ideal[r * w + c];
            if !self.seen(raw) {
                *o = raw;
                continue;
            }
            let z = raw as f64;
            let ci = c as isize;
            let x = self.ray_x[c];
            // the surface's tangents along the row and the column, their normal
            let hor = Self::pair(z, self.depth(ri, ci - 1), self.depth(ri, ci + 1));
            let ver = Self::pair(z, self.depth(ri - 1, ci), self.depth(ri + 1, ci));
            let (mut gu, mut gv) = (0.0, 0.0);
            let cos2 = match (hor, ver) {
                (Some((a, za, b, zb)), Some((e, ze, f, zf))) => {
                    let (xa, xb) = (self.ray_x[(ci + a) as usize], self.ray_x[(ci + b) as usize]);
                    let (ye, yf) = (self.ray_y[(ri + e) as usize], self.ray_y[(ri + f) as usize]);
                    let tu = [xb * zb - xa * za, y * (zb - za), za - zb];
                    let tv = [x * (zf - ze), yf * zf - ye * ze, ze - zf];
                    // per pixel: the pairs are one or two pixels apart
                    let per_px = |span: isize| if span == 2 { 0.5 } else { 1.0 };
                    gu = (zb - za) * per_px(b - a);
                    gv = (zf - ze) * per_px(f - e);
                    let n =
                        [tu[1] * tv[2] - tu[2] * tv[1], tu[2] * tv[0] - tu[0] * tv[2], tu[0] * tv[1] - tu[1] * tv[0]];
                    let dot = n[0] * x + n[1] * y - n[2];
                    let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
                    if nn > 0.0 {
                        (dot * dot / (nn * (x * x + y * y + 1.0))).min(1.0)
                    } else {
                        1.0
                    }
                }
                // a lone pixel: no surface to speak of, taken as seen head-on
                _ => 1.0,
            };
            let bits = rng.next_u64();
            let (g1, dropout_draw) = (sample(self.q, bits as u32), (bits >> 32) as f64 / 4_294_967_296.0);
            let noisy = match cfg.model {
                NoiseModel::None => z,
                NoiseModel::KinectV1 => {
                    let theta = fast_acos(cos2.sqrt());
                    // lateral: the depth where the shifted ray meets the pixel's own
                    // surface (first order), in Kinect pixels
                    let s = NoiseConfig::kinect_sigma_lateral_px(theta) * self.fx / cfg.kinect_focal_px;
                    let more = rng.next_u64();
                    let (du, dv) = (s * sample(self.q, more as u32), s * sample(self.q, (more >> 32) as u32));
                    let shifted = z + gu * du + gv * dv;
                    shifted + NoiseConfig::kinect_sigma_z(shifted, theta) * g1
                }
                NoiseModel::D435 => {
                    let fb = cfg.d435_focal_px * cfg.d435_baseline_m;
                    let step = cfg.d435_disparity_step_px;
                    // rounded to the nearest step (positive here: a cast, not libm's round)
                    let steps = (fb / z + cfg.d435_subpixel * g1) / step;
                    let q = if steps > 0.0 { (steps + 0.5) as i64 as f64 * step } else { 0.0 };
                    if q > 0.0 {
                        fb / q
                    } else {
                        f64::NAN
                    }
                }
                NoiseModel::Tof => {
                    // flying pixel: where the depth's slope breaks along the row or
                    // the column (a tilted plane keeps its slope), the return lands
                    // between its surface and the nearest of its 3 x 3 neighbourhood
                    let breaks = |a: f64, b: f64| {
                        let (d1, d2) = (z - a, b - z);
                        let change = (d2 - d1).abs();
                        change > cfg.tof_flying_jump_m && change > 0.5 * d1.abs().max(d2.abs())
                    };
                    let mut z = z;
                    let (l, rt) = (self.depth(ri, ci - 1), self.depth(ri, ci + 1));
                    let (u, d) = (self.depth(ri - 1, ci), self.depth(ri + 1, ci));
                    if breaks(l, rt) || breaks(u, d) {
                        let mut lo = z;
                        for dr in -1..=1 {
                            for dc in -1..=1 {
                                let v = self.depth(ri + dr, ci + dc);
                                if v < lo {
                                    lo = v;
                                }
                            }
                        }
                        if z > lo {
                            z = lo + (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * (z - lo);
                        }
                    }
                    z + NoiseConfig::tof_sigma(z) * g1
                }
            };
            let keep = dropout_draw >= cfg.dropout
                && cos2 >= self.cos2_grazing
                && noisy >= cfg.min_range_m
                && noisy <= cfg.max_range_m;
            *o = if keep { noisy as f32 } else { f32::NAN };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_formulas_give_the_papers_numbers() {
        // Nguyen et al.: about 1.2 mm at 0.4 m and 3.1 mm at 1.4 m head-on
        assert!((NoiseConfig::kinect_sigma_z(0.4, 0.0) - 0.0012).abs() < 1e-12);
        assert!((NoiseConfig::kinect_sigma_z(1.4, 0.0) - 0.0031).abs() < 1e-12);
        assert!(NoiseConfig::kinect_sigma_z(1.4, 70f64.to_radians()) > 0.0031);
        assert!((NoiseConfig::kinect_sigma_lateral_px(0.0) - 0.8).abs() < 1e-12);
        // Intel: 1 m with subpixel 0.08, f 447 px, 50 mm: 3.6 mm; quadratic in z
        let c = NoiseConfig::default();
        assert!((c.d435_sigma(1.0) - 0.08 / (447.0 * 0.05)).abs() < 1e-12);
        assert!((c.d435_sigma(2.0) / c.d435_sigma(1.0) - 4.0).abs() < 1e-12);
        // Toelgyessy et al.: 0.5 mm to 0.5 m, then 1 mm a metre
        assert_eq!(NoiseConfig::tof_sigma(0.3), 0.0005);
        assert!((NoiseConfig::tof_sigma(2.5) - 0.0025).abs() < 1e-12);
    }

    #[test]
    fn the_truncated_normal_has_unit_spread_within_its_tail() {
        let q = table_for(3.0);
        let mut rng = Rng::new(1);
        let xs: Vec<f64> = (0..400_000).map(|_| sample(&q, rng.next_u64() as u32)).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        // a standard normal truncated at 3 sigma has variance 0.9733
        assert!(mean.abs() < 0.01 && (var - 0.9733).abs() < 0.01, "mean {mean}, var {var}");
        assert!(xs.iter().all(|x| x.abs() <= 3.0));
        // the CDF and quantile agree with tabulated values
        assert!((normal_cdf(1.0) - 0.841344746).abs() < 1e-6 && (normal_cdf(-3.0) - 0.001349898).abs() < 1e-8);
        assert!((normal_quantile(0.975) - 1.959963985).abs() < 1e-8);
    }

    #[test]
    fn bad_parameters_name_the_key() {
        for (c, key) in [
            (NoiseConfig { dropout: 1.0, ..Default::default() }, "dropout"),
            (NoiseConfig { grazing_limit_deg: 0.0, ..Default::default() }, "grazing_limit_deg"),
            (NoiseConfig { min_range_m: 7.0, ..Default::default() }, "min_range_m"),
            (NoiseConfig { d435_subpixel: -0.1, ..Default::default() }, "d435_subpixel"),
        ] {
            let e = c.validate().unwrap_err().to_string();
            assert!(e.contains(&format!("camera.noise.{key}")), "{e}");
        }
    }
}
