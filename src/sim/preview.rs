//! Pictures of objects before a scan: one object rendered in colour by
//! MuJoCo from an oblique view (`objects preview`), and a contact sheet of
//! many, each under its name (`objects preview --all`).

use std::path::Path;

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use plotters::prelude::*;

use crate::config::CameraConfig;
use crate::error::{Error, Result};
use crate::sim::objects::Object;
use crate::sim::scene::{Scene, SceneSpec};

/// Where the preview camera looks from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Degrees about the vertical, from +x towards +y (MuJoCo's azimuth).
    pub azimuth_deg: f64,
    /// Degrees above the horizontal (positive: looking down).
    pub elevation_deg: f64,
}

impl Default for View {
    fn default() -> Self {
        Self { azimuth_deg: 135.0, elevation_deg: 25.0 }
    }
}

/// An RGB image, row 0 at the top.
#[derive(Debug, Clone)]
pub struct Rgb {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width * height * 3` bytes, row-major.
    pub pixels: Vec<u8>,
}

/// Renders `object` (as placed) alone on the floor, `size` x `size` pixels,
/// framed so that its bounding sphere fills the picture.
pub fn render(object: &Object, size: u32, view: View) -> Result<Rgb> {
    let cam_cfg = CameraConfig { width: size.max(640), height: size.max(480), ..CameraConfig::default() };
    let spec =
        SceneSpec { object, robot: None, obstacles: vec![], camera: cam_cfg, scan_rig: false, robot_visuals: false };
    let mut scene = Scene::build(&spec)?;
    let (lo, hi) = object.extent();
    let centre = nalgebra::center(&lo, &hi);
    let radius = (hi - lo).norm() / 2.0;
    let mut cam = MjvCamera::new_free(&scene.model);
    cam.lookat = [centre.x, centre.y, centre.z];
    // a 45 deg vertical field of view holds the bounding sphere at this distance
    cam.distance = radius / (22.5f64.to_radians()).sin() * 1.05;
    cam.azimuth = view.azimuth_deg;
    cam.elevation = -view.elevation_deg;
    let mut renderer = MjRenderer::builder()
        .width(size)
        .height(size)
        .rgb(true)
        .depth(false)
        .camera(cam)
        .build(&scene.model)
        .map_err(|e| Error::Render(format!("cannot create the offscreen colour renderer (EGL): {e:?}")))?;
    scene.data.forward();
    renderer.sync_data(&mut scene.data).map_err(|e| Error::Render(format!("{e:?}")))?;
    renderer.render().map_err(|e| Error::Render(format!("{e:?}")))?;
    let pixels = renderer.rgb_flat().ok_or_else(|| Error::Render("colour rendering is off".into()))?.to_vec();
    Ok(Rgb { width: size, height: size, pixels })
}

/// Writes one picture as PNG.
pub fn write_png(path: &Path, img: &Rgb) -> Result<()> {
    crate::util::write_rgb_png(path, (img.width, img.height), &img.pixels)
}

fn blit<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, img: &Rgb, at: (i32, i32)) -> Result<()> {
    for row in 0..img.height {
        for col in 0..img.width {
            let i = ((row * img.width + col) * 3) as usize;
            let c = RGBColor(img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]);
            area.draw_pixel((at.0 + col as i32, at.1 + row as i32), &c)
                .map_err(|e| Error::Render(format!("drawing: {e}")))?;
        }
    }
    Ok(())
}

/// A contact sheet: `tiles` (name, picture; all of one size) in rows of
/// `columns`, each name under its picture.
pub fn write_contact_sheet(path: &Path, tiles: &[(String, Rgb)], columns: usize) -> Result<()> {
    let Some(first) = tiles.first() else { return Err(Error::Input("contact sheet: no pictures".into())) };
    let (w, h) = (first.1.width, first.1.height);
    let label_h = (h / 8).max(14);
    let columns = columns.max(1);
    let rows = tiles.len().div_ceil(columns);
    let size = (w * columns as u32, (h + label_h) * rows as u32);
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| Error::Render(format!("drawing: {e}")))?;
    crate::font::register()?;
    let font = ("sans-serif", label_h as f64 * 0.8).into_font();
    for (k, (name, img)) in tiles.iter().enumerate() {
        let (c, r) = ((k % columns) as i32, (k / columns) as i32);
        let (x, y) = (c * w as i32, r * (h + label_h) as i32);
        blit(&root, img, (x, y))?;
        let style = font.clone().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
        root.draw_text(name, &style, (x + w as i32 / 2, y + h as i32 + 1))
            .map_err(|e| Error::Render(format!("drawing: {e}")))?;
    }
    root.present().map_err(|e| Error::Render(format!("drawing: {e}")))?;
    drop(root);
    crate::util::write_rgb_png(path, size, &rgb)
}
