//! Depth-noise models of real cameras, applied to a rendered depth image
//! before it becomes a cloud (`camera.noise`; `none` keeps the ideal image).
//! Each model follows a published measurement (docs/sensors.md):
//!
//! - `kinect_v1`, structured light: Nguyen, Izadi and Lovell (2012),
//!   "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
//!   Tracking": axial `sigma_z = 0.0012 + 0.0019 (z - 0.4)^2` m, plus
//!   `0.0001 theta^2 / (sqrt(z) (pi/2 - theta)^2)` beyond 60 deg; lateral
//!   `sigma_L = 0.8 + 0.035 theta / (pi/2 - theta)` Kinect pixels, which to
//!   first order moves the depth by the image gradient's dot with the shift:
//!   one normal of variance `sigma_z^2 + sigma_L^2 |grad z|^2`.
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
//! The kernel is f32 and branch-free per pixel (selects), so a row
//! vectorises; a pixel's draws are a hash of its index and the frame's
//! seed, so the image does not depend on how rows are shared among cores,
//! and the AVX2 build computes the same bits as the baseline one.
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
    #[inline(always)]
    pub fn kinect_sigma_z(z: f32, theta: f32) -> f32 {
        let base = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
        let off = std::f32::consts::FRAC_PI_2 - theta;
        let steep = 0.0001 * theta * theta / (z.sqrt() * off * off);
        base + if theta > 60f32.to_radians() { steep } else { 0.0 }
    }

    /// Kinect v1's lateral standard deviation (Kinect pixels) at incidence `theta` (rad).
    #[inline(always)]
    pub fn kinect_sigma_lateral_px(theta: f32) -> f32 {
        0.8 + 0.035 * theta / (std::f32::consts::FRAC_PI_2 - theta)
    }

    /// The D435's depth RMS error (m) at depth `z` (m): Intel's formula.
    pub fn d435_sigma(&self, z: f64) -> f64 {
        z * z * self.d435_subpixel / (self.d435_focal_px * self.d435_baseline_m)
    }

    /// The time-of-flight camera's standard deviation (m) at depth `z` (m).
    #[inline(always)]
    pub fn tof_sigma(z: f32) -> f32 {
        0.0005 + 0.001 * (z - 0.5).max(0.0)
    }
}

/// Bits of a draw that pick the quantile table's interval.
const TABLE_BITS: u32 = 12;
const TABLE: usize = 1 << TABLE_BITS;

/// The standard normal truncated at `tail` sigma, sampled by its inverse
/// CDF: quantiles at `TABLE` + 1 evenly spaced probabilities, a sample one
/// linear interpolation between two of them at 32 random bits. (A
/// polynomial inverse, Giles' erfinv, was six times slower: two Horner
/// chains after a logarithm leave a core waiting on latency.)
#[derive(Debug, Clone)]
struct Truncated {
    q: Box<[f32; TABLE + 1]>,
}

impl Truncated {
    fn new(tail: f64) -> Self {
        let lo = normal_cdf(-tail);
        let mut q = Box::new([0f32; TABLE + 1]);
        for (k, v) in q.iter_mut().enumerate() {
            let p = lo + (1.0 - 2.0 * lo) * k as f64 / TABLE as f64;
            *v = normal_quantile(p.clamp(1e-300, 1.0 - 1e-16)).clamp(-tail, tail) as f32;
        }
        Self { q }
    }

    /// A sample from 32 uniform bits: the top `TABLE_BITS` pick the
    /// interval, the others the point in it.
    #[cfg(test)]
    fn sample(&self, bits: u32) -> f32 {
        Self::interpolate(&self.q, bits)
    }

    #[inline(always)]
    fn interpolate(q: &[f32; TABLE + 1], bits: u32) -> f32 {
        const FRAC: u32 = 32 - TABLE_BITS;
        let i = (bits >> FRAC) as usize;
        let t = (bits & ((1 << FRAC) - 1)) as f32 * (1.0 / (1u32 << FRAC) as f32);
        q[i] + t * (q[i + 1] - q[i])
    }
}

/// Uniform in [0, 1) from 32 bits (24 of them: an f32's mantissa).
#[inline(always)]
fn unit(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A 32-bit integer hash (Wellons' lowbias32, bias 0.17): a pixel's draws
/// are the hash of their counter, so that every pixel draws the same
/// numbers whichever core takes it, and a row of them vectorises.
#[inline(always)]
fn mix32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// Draw `ctr` of the frame keyed by `key`: two keyed rounds, so that two
/// frames' streams are not shifts of one another.
#[inline(always)]
fn draw(key: (u32, u32), ctr: u32) -> u32 {
    mix32(mix32(ctr ^ key.0).wrapping_add(key.1))
}

/// Draws per pixel: the normal sample, the dropout, the flying pixel's
/// place, and one spare.
const DRAWS: u32 = 4;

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
#[inline(always)]
fn fast_acos(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    (1.0 - x).sqrt() * (1.5707288 + x * (-0.2121144 + x * (0.0742610 - 0.0187293 * x)))
}

/// The per-frame seed: the episode's seed and the frame's number mixed, so
/// that every frame draws its own stream and one seed gives one episode.
pub fn frame_seed(seed: u64, frame: u64) -> u64 {
    let mut r = Rng::new(seed ^ frame.wrapping_mul(0xD1B5_4A32_D192_ED03));
    r.next_u64()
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
    normal: Truncated,
    out: Vec<f32>,
    /// Whether rows go to the AVX2 build of the kernel (the same
    /// arithmetic, so the same image, as the baseline build).
    wide: bool,
}

impl DepthNoise {
    /// The model of `cfg`.
    pub fn new(cfg: NoiseConfig) -> Self {
        Self { cfg, normal: Truncated::new(cfg.tail_sigma), out: vec![], wide: wide_kernel() }
    }

    /// Applies the model to `img` in place, drawing from `seed` (see
    /// [`frame_seed`]). `none` leaves the image as it is. Rows are shared
    /// out among the cores; a pixel's draws depend on its place alone, so
    /// the image does not depend on how many.
    pub fn apply(&mut self, img: &mut DepthImage, seed: u64) {
        let cfg = &self.cfg;
        if cfg.model == NoiseModel::None {
            return;
        }
        let (w, h) = (img.width, img.height);
        // every pixel is written below
        self.out.resize(w * h, 0.0);
        let ray = |i: isize, n: usize, tan: f64| ((2.0 * (i as f64 + 0.5) / n as f64 - 1.0) * tan) as f32;
        let mixed = Rng::new(seed).next_u64();
        let frame = Frame {
            cfg,
            ideal: &img.depth,
            far: (img.far_m * 0.999) as f32,
            w,
            h,
            ray_x: (-1..=w as isize).map(|c| ray(c, w, img.tan_half_h)).collect(),
            ray_y: (-1..=h as isize).map(|r| -ray(r, h, img.tan_half_v)).collect(),
            lateral_scale: (w as f64 / (2.0 * img.tan_half_h) / cfg.kinect_focal_px) as f32,
            normal: &self.normal,
            cos2_grazing: cfg.grazing_limit_deg.to_radians().cos().powi(2) as f32,
            key: (mixed as u32, (mixed >> 32) as u32),
            wide: self.wide,
        };
        // a thread for every 100 000 pixels, up to the cores (or 4): starting
        // one costs about a tenth of a millisecond
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4);
        let threads = (w * h / 100_000).clamp(1, cores).min(h.max(1));
        // rows dealt out in turn, so that every core gets as much of the
        // object (and of the empty sky) as the others
        let mut shares: Vec<Vec<(usize, &mut [f32])>> = (0..threads).map(|_| vec![]).collect();
        for (r, row) in self.out.chunks_mut(w.max(1)).enumerate() {
            shares[r % threads].push((r, row));
        }
        let run = |share: Vec<(usize, &mut [f32])>| {
            let mut scratch = Scratch::new(w);
            for (r, row) in share {
                frame.row(r, row, &mut scratch);
            }
        };
        // the first share on this thread: one thread fewer to start
        let mut shares = shares.into_iter();
        let mine = shares.next().unwrap_or_default();
        std::thread::scope(|s| {
            for share in shares {
                s.spawn(|| run(share));
            }
            run(mine);
        });
        // the noisy image out, the ideal one's buffer kept for the next frame
        std::mem::swap(&mut img.depth, &mut self.out);
    }

    /// Whether rows go to the AVX2 build of the kernel (this processor has AVX2).
    pub fn vectorised(&self) -> bool {
        self.wide
    }

    /// The image of `apply` computed by the baseline build of the kernel,
    /// for the test that the AVX2 build gives the same bytes.
    #[doc(hidden)]
    pub fn apply_baseline(&mut self, img: &mut DepthImage, seed: u64) {
        let wide = std::mem::replace(&mut self.wide, false);
        self.apply(img, seed);
        self.wide = wide;
    }
}

/// Whether this processor runs the AVX2 build of the row kernel.
fn wide_kernel() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// What every row of a frame shares.
struct Frame<'a> {
    cfg: &'a NoiseConfig,
    ideal: &'a [f32],
    /// Nearer than this a pixel saw something.
    far: f32,
    w: usize,
    h: usize,
    /// The rays' x per column and y per row (tangent of the angle off the
    /// axis), one more on either side, as the rows of [`Scratch::window`].
    ray_x: Vec<f32>,
    ray_y: Vec<f32>,
    /// Our pixels per Kinect pixel.
    lateral_scale: f32,
    normal: &'a Truncated,
    cos2_grazing: f32,
    key: (u32, u32),
    wide: bool,
}

const KINECT: u8 = 0;
const D435: u8 = 1;
const TOF: u8 = 2;

impl Frame<'_> {
    fn row(&self, r: usize, out: &mut [f32], scratch: &mut Scratch) {
        let m = match self.cfg.model {
            NoiseModel::None => return,
            NoiseModel::KinectV1 => KINECT,
            NoiseModel::D435 => D435,
            NoiseModel::Tof => TOF,
        };
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only where the processor has AVX2
            unsafe { self.row_avx2(m, r, out, scratch) };
            return;
        }
        self.row_any(m, r, out, scratch);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn row_avx2(&self, m: u8, r: usize, out: &mut [f32], scratch: &mut Scratch) {
        self.row_any(m, r, out, scratch)
    }

    #[inline(always)]
    fn row_any(&self, m: u8, r: usize, out: &mut [f32], scratch: &mut Scratch) {
        match m {
            KINECT => self.row_model::<KINECT>(r, out, scratch),
            D435 => self.row_model::<D435>(r, out, scratch),
            _ => self.row_model::<TOF>(r, out, scratch),
        }
    }

    /// Row `r` of the noisy image into `out`, in three passes over the row
    /// (the surface, the normal samples, the model), each one loop of
    /// selects and no branches, so that each vectorises; a pixel that saw
    /// nothing keeps its ideal value.
    #[inline(always)]
    fn row_model<const M: u8>(&self, r: usize, out: &mut [f32], scratch: &mut Scratch) {
        let (cfg, w) = (self.cfg, self.w);
        let pw = w + 2;
        let Scratch { window, cos2, gu, gv, g1 } = scratch;
        // rows r - 1, r, r + 1, NaN where a pixel saw nothing and around the image
        for (k, rr) in (r as isize - 1..=r as isize + 1).enumerate() {
            let dst = &mut window[k * pw + 1..k * pw + 1 + w];
            if rr < 0 || rr >= self.h as isize {
                dst.fill(f32::NAN);
            } else {
                let src = &self.ideal[rr as usize * w..(rr as usize + 1) * w];
                for (d, &v) in dst.iter_mut().zip(src) {
                    *d = if v < self.far { v } else { f32::NAN };
                }
            }
        }
        let (up, mid, down) = (&window[..pw], &window[pw..2 * pw], &window[2 * pw..3 * pw]);
        // the pixel, its neighbours and their rays, as slices of one length
        let (zl, zc, zr) = (&mid[..w], &mid[1..w + 1], &mid[2..w + 2]);
        let (zu, zd) = (&up[1..w + 1], &down[1..w + 1]);
        let xc = &self.ray_x[1..w + 1];
        let y = self.ray_y[r + 1];
        // the rays' slopes step by these per pixel (y falls down the image)
        let (per_x, per_y) = (1.0 / (self.ray_x[1] - self.ray_x[0]), 1.0 / (self.ray_y[0] - self.ray_y[1]));
        let (cos2, gu, gv) = (&mut cos2[..w], &mut gu[..w], &mut gv[..w]);
        for c in 0..w {
            let (z, x) = (zc[c], xc[c]);
            // the depth's change per pixel along the row and the column: both
            // neighbours, or the pixel and the side with the smaller jump
            let (du, hn) = slope(z, zl[c], zr[c]);
            let (dv, vn) = slope(z, zu[c], zd[c]);
            let surface = hn & vn;
            // the depth as a function z(x, y) of the ray's slopes: the surface
            // z (x, y, 1) has normal (-z_x, -z_y, z + x z_x + y z_y), whose dot
            // with the ray (x, y, 1) is z
            let (zx, zy) = (du * per_x, -dv * per_y);
            let t = z + x * zx + y * zy;
            let nn = zx * zx + zy * zy + t * t;
            // a lone pixel: no surface to speak of, taken as seen head-on
            cos2[c] = if surface { (z * z / (nn * (x * x + y * y + 1.0))).min(1.0) } else { 1.0 };
            gu[c] = if surface { du } else { 0.0 };
            gv[c] = if surface { dv } else { 0.0 };
        }

        // draw k of pixel i is the hash of counter DRAWS i + k: 0 the normal
        // sample, 1 the dropout, 2 the flying pixel's place
        let key = self.key;
        let first = (r * w) as u32;
        let ctr = |c: usize| (first + c as u32).wrapping_mul(DRAWS);
        let g1 = &mut g1[..w];
        self.samples(first, 0, g1);

        let (ul, ur, dl, dr) = (&up[..w], &up[2..w + 2], &down[..w], &down[2..w + 2]);
        let ideal = &self.ideal[r * w..(r + 1) * w];
        let out = &mut out[..w];
        let (cos2, gu, gv) = (&cos2[..w], &gu[..w], &gv[..w]);
        let g1 = &g1[..w];
        let (dropout, cos2_grazing) = (cfg.dropout as f32, self.cos2_grazing);
        let (min_range, max_range) = (cfg.min_range_m as f32, cfg.max_range_m as f32);
        let fb = (cfg.d435_focal_px * cfg.d435_baseline_m) as f32;
        let (subpixel, step) = (cfg.d435_subpixel as f32, cfg.d435_disparity_step_px as f32);
        let jump = cfg.tof_flying_jump_m as f32;
        for c in 0..w {
            let z = zc[c];
            let noisy = match M {
                KINECT => {
                    let theta = fast_acos(cos2[c].sqrt());
                    // lateral: the pixel's ray shifted by sigma_L Kinect pixels in
                    // both image axes changes its depth, to first order, by the
                    // gradient's dot with the shift: one normal with the
                    // gradient's length, independent of the axial one
                    let s = NoiseConfig::kinect_sigma_lateral_px(theta) * self.lateral_scale;
                    let axial = NoiseConfig::kinect_sigma_z(z, theta);
                    let var = axial * axial + s * s * (gu[c] * gu[c] + gv[c] * gv[c]);
                    z + var.sqrt() * g1[c]
                }
                D435 => {
                    // rounded to the nearest step (positive here: a cast, not libm's round)
                    let steps = (fb / z + subpixel * g1[c]) / step;
                    let quantised = if steps > 0.0 { (steps + 0.5) as i32 as f32 * step } else { 0.0 };
                    if quantised > 0.0 {
                        fb / quantised
                    } else {
                        f32::NAN
                    }
                }
                _ => {
                    // flying pixel: where the depth's slope breaks along the row or
                    // the column (a tilted plane keeps its slope), the return lands
                    // between its surface and the nearest of its 3 x 3 neighbourhood
                    let breaks = |a: f32, b: f32| {
                        let (d1, d2) = (z - a, b - z);
                        let change = (d2 - d1).abs();
                        (change > jump) & (change > 0.5 * d1.abs().max(d2.abs()))
                    };
                    let lo = [zl[c], zr[c], zu[c], zd[c], ul[c], ur[c], dl[c], dr[c]].iter().fold(z, |m, &v| m.min(v));
                    let flies = (breaks(zl[c], zr[c]) | breaks(zu[c], zd[c])) & (z > lo);
                    let z = if flies { lo + unit(draw(key, ctr(c) + 2)) * (z - lo) } else { z };
                    z + NoiseConfig::tof_sigma(z) * g1[c]
                }
            };
            let dropped = unit(draw(key, ctr(c) + 1)) < dropout;
            let keep = !dropped & (cos2[c] >= cos2_grazing) & (noisy >= min_range) & (noisy <= max_range);
            out[c] = if z.is_nan() {
                ideal[c]
            } else if keep {
                noisy
            } else {
                f32::NAN
            };
        }
    }
}

impl Frame<'_> {
    /// Draw `k` of the pixels from number `first` on, as truncated normal
    /// samples, into `out`.
    #[inline(always)]
    fn samples(&self, first: u32, k: u32, out: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only where the processor has AVX2
            unsafe { samples_avx2(&self.normal.q, self.key, first, k, out) };
            return;
        }
        samples(&self.normal.q, self.key, first, k, out);
    }
}

/// [`Frame::samples`]: one loop of its own, which the compiler vectorises
/// (inlined into the row, it stayed scalar).
#[inline(always)]
fn samples(q: &[f32; TABLE + 1], key: (u32, u32), first: u32, k: u32, out: &mut [f32]) {
    for (c, g) in out.iter_mut().enumerate() {
        *g = Truncated::interpolate(q, draw(key, (first + c as u32).wrapping_mul(DRAWS) + k));
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn samples_avx2(q: &[f32; TABLE + 1], key: (u32, u32), first: u32, k: u32, out: &mut [f32]) {
    samples(q, key, first, k, out)
}

/// A row's intermediate values, one buffer of each per thread.
struct Scratch {
    /// Three rows of the ideal image with a border of one pixel (NaN):
    /// neighbours without bounds checks.
    window: Vec<f32>,
    cos2: Vec<f32>,
    gu: Vec<f32>,
    gv: Vec<f32>,
    g1: Vec<f32>,
}

impl Scratch {
    fn new(w: usize) -> Self {
        let v = || vec![0f32; w];
        Self { window: vec![f32::NAN; 3 * (w + 2)], cos2: v(), gu: v(), gv: v(), g1: v() }
    }
}

/// The depth's change per pixel at a pixel of depth `z` between `before`
/// and `after` (NaN where they saw nothing): half the difference of both
/// neighbours, or at a discontinuity (a jump of a tenth of the depth) the
/// difference to the side with the smaller jump; and whether there is one.
#[inline(always)]
fn slope(z: f32, before: f32, after: f32) -> (f32, bool) {
    let (bv, av) = (!before.is_nan(), !after.is_nan());
    let (jb, ja) = ((before - z).abs(), (after - z).abs());
    let both = bv & av & (jb.max(ja) < 0.1 * z);
    let take_before = bv & (!av | (jb <= ja));
    let (a, b) = (if both | take_before { before } else { z }, if both | (!take_before & av) { after } else { z });
    ((b - a) * if both { 0.5 } else { 1.0 }, bv | av)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_formulas_give_the_papers_numbers() {
        // Nguyen et al.: about 1.2 mm at 0.4 m and 3.1 mm at 1.4 m head-on
        assert!((NoiseConfig::kinect_sigma_z(0.4, 0.0) - 0.0012).abs() < 1e-9);
        assert!((NoiseConfig::kinect_sigma_z(1.4, 0.0) - 0.0031).abs() < 1e-9);
        assert_eq!(NoiseConfig::kinect_sigma_z(1.4, 60f32.to_radians()), NoiseConfig::kinect_sigma_z(1.4, 0.0));
        assert!(NoiseConfig::kinect_sigma_z(1.4, 70f32.to_radians()) > 0.0031);
        assert!((NoiseConfig::kinect_sigma_lateral_px(0.0) - 0.8).abs() < 1e-9);
        // Intel: 1 m with subpixel 0.08, f 447 px, 50 mm: 3.6 mm; quadratic in z
        let c = NoiseConfig::default();
        assert!((c.d435_sigma(1.0) - 0.08 / (447.0 * 0.05)).abs() < 1e-12);
        assert!((c.d435_sigma(2.0) / c.d435_sigma(1.0) - 4.0).abs() < 1e-12);
        // Toelgyessy et al.: 0.5 mm to 0.5 m, then 1 mm a metre
        assert_eq!(NoiseConfig::tof_sigma(0.3), 0.0005);
        assert!((NoiseConfig::tof_sigma(2.5) - 0.0025).abs() < 1e-9);
    }

    #[test]
    fn the_truncated_normal_has_unit_spread_within_its_tail() {
        let normal = Truncated::new(3.0);
        // the draws of consecutive counters, as a row of pixels takes them
        let xs: Vec<f64> = (0..400_000).map(|k| normal.sample(draw((7, 11), k)) as f64).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        // a standard normal truncated at 3 sigma has variance 0.9733
        assert!(mean.abs() < 0.01 && (var - 0.9733).abs() < 0.01, "mean {mean}, var {var}");
        assert!(xs.iter().all(|x| x.abs() <= 3.0));
        // the CDF and quantile agree with tabulated values
        assert!((normal_cdf(1.0) - 0.841344746).abs() < 1e-6 && (normal_cdf(-3.0) - 0.001349898).abs() < 1e-8);
        assert!((normal_quantile(0.975) - 1.959963985).abs() < 1e-8);
        // the table's interpolation against the quantile across the whole
        // range, for the default tail and a wider one
        for tail in [3.0, 4.5] {
            let (normal, lo) = (Truncated::new(tail), normal_cdf(-tail));
            for k in 0..=100_000u32 {
                let bits = (k as u64 * (u32::MAX as u64) / 100_000) as u32;
                let u = bits as f64 / 4_294_967_296.0;
                let want = normal_quantile(lo + (1.0 - 2.0 * lo) * u);
                let got = normal.sample(bits) as f64;
                // linear interpolation's error bound, h^2 / 8 max |quantile''|,
                // with quantile'' = z / phi(z)^2, and f32's rounding
                // over the sample's interval (largest at its outer end)
                let h = (1.0 - 2.0 * lo) / TABLE as f64;
                let i = (bits >> (32 - TABLE_BITS)) as usize;
                let outer = normal.q[i].abs().max(normal.q[i + 1].abs()) as f64;
                let phi = (-outer * outer / 2.0).exp() / (2.0 * std::f64::consts::PI).sqrt();
                let tol = h * h / 8.0 * outer.max(0.5) / (phi * phi) + 1e-5;
                assert!((got - want).abs() < tol, "tail {tail}, u = {u}: {got}, not {want}");
            }
        }
    }

    #[test]
    fn the_draws_are_uniform_and_keyed() {
        // 64 bins of 2^20 consecutive counters: chi-square with 63 degrees
        // of freedom stays under its 0.999 quantile, 103.4
        let n = 1u32 << 20;
        let mut bins = [0u32; 64];
        for k in 0..n {
            bins[(draw((3, 5), k) >> 26) as usize] += 1;
        }
        let e = n as f64 / 64.0;
        let chi2: f64 = bins.iter().map(|&b| (b as f64 - e).powi(2) / e).sum();
        assert!(chi2 < 103.4, "chi2 {chi2}");
        // two keys: not the same stream, nor one shifted by a few counters
        let a: Vec<u32> = (0..1000).map(|k| draw((1, 2), k)).collect();
        for shift in 0..8 {
            let b: Vec<u32> = (shift..1000 + shift).map(|k| draw((1, 3), k)).collect();
            assert!(a.iter().zip(&b).filter(|(x, y)| x == y).count() < 2);
        }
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
