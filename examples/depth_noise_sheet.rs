//! The chair seen by the ideal camera and by each depth-noise model, from the
//! first candidate view: the depth images (top row; no return in red) and
//! each model's error against the ideal image (bottom row, black 0 to white
//! 2 cm). Writes docs/sensors.png (or the path given).
//!
//! ```text
//! cargo run --release --example depth_noise_sheet -- docs/sensors.png
//! ```

use focusnbv::episode::EpisodeConfig;
use focusnbv::planning::view_space;
use focusnbv::sim::camera::DepthImage;
use focusnbv::sim::depth_noise::{apply, frame_seed, NoiseConfig, NoiseModel};
use focusnbv::sim::objects;
use focusnbv::sim::preview::{write_contact_sheet, Rgb};
use focusnbv::sim::scan_rig::ScanRig;

fn picture(img: &DepthImage, value: impl Fn(usize) -> Option<f64>) -> Rgb {
    let mut pixels = Vec::with_capacity(img.depth.len() * 3);
    for i in 0..img.depth.len() {
        match value(i) {
            None => pixels.extend_from_slice(&[200, 30, 30]),
            Some(v) => {
                let g = (v.clamp(0.0, 1.0) * 255.0) as u8;
                pixels.extend_from_slice(&[g, g, g]);
            }
        }
    }
    Rgb { width: img.width as u32, height: img.height as u32, pixels }
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "docs/sensors.png".into());
    let cfg = EpisodeConfig::default();
    let chair = objects::resolve("chair", &cfg.object, &cfg.fit())?;
    let camera = focusnbv::config::CameraConfig { width: 320, height: 240, ..cfg.camera };
    let mut rig = ScanRig::new(&chair, &camera)?;
    let view = &view_space::generate(&cfg.views)[0];
    rig.place(&view.pose);
    let ideal = rig.camera.render(&mut rig.scene)?;
    let far = ideal.far_m * 0.999;
    // depth from 2 m (white) to 4.5 m (black); nothing seen in black too
    let depth = |img: &DepthImage| {
        picture(img, |i| {
            let d = img.depth[i] as f64;
            if d.is_nan() {
                None
            } else if d >= far {
                Some(0.0)
            } else {
                Some(1.0 - (d - 2.0) / 2.5)
            }
        })
    };
    let mut top = vec![("ideal".to_string(), depth(&ideal))];
    let mut bottom = vec![("error: 0 to 2 cm".to_string(), picture(&ideal, |_| Some(0.0)))];
    for (name, model) in [("kinect_v1", NoiseModel::KinectV1), ("d435", NoiseModel::D435), ("tof", NoiseModel::Tof)] {
        let mut img = ideal.clone();
        apply(&NoiseConfig { model, ..Default::default() }, &mut img, frame_seed(0, 0));
        top.push((name.to_string(), depth(&img)));
        let err = picture(&img, |i| {
            let (d, z) = (img.depth[i] as f64, ideal.depth[i] as f64);
            if d.is_nan() {
                None
            } else if z >= far {
                Some(0.0)
            } else {
                Some((d - z).abs() / 0.02)
            }
        });
        bottom.push((format!("{name} error"), err));
    }
    top.extend(bottom);
    write_contact_sheet(std::path::Path::new(&out), &top, 4)?;
    println!("wrote {out}");
    Ok(())
}
