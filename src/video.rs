//! Pictures of an episode for people: JPEG frames for the log's overview
//! topic, and `--video` files, a GIF (written here) or an MP4 (through the
//! system's `ffmpeg`).
//!
//! The GIF has one palette, learnt from the first frame (and the markers'
//! colours), and each later frame stores only the rectangle that changed
//! since the one before, with unchanged frames merged into a longer one:
//! with a fixed camera most of the picture (floor, object) never changes, so
//! a 10-NBV episode stays a few MB.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};

use crate::error::{Error, Result};
use crate::sim::overview::MARKER_COLOURS;
use crate::sim::preview::Rgb;

/// JPEG quality of the log's overview images (1-100).
pub const JPEG_QUALITY: u8 = 85;

/// `img` as a JPEG file's bytes.
pub fn jpeg(img: &Rgb, quality: u8) -> Result<Vec<u8>> {
    let (w, h) = (u16::try_from(img.width), u16::try_from(img.height));
    let (Ok(w), Ok(h)) = (w, h) else {
        return Err(Error::Render(format!("{} x {} is too large for JPEG", img.width, img.height)));
    };
    let mut out = Vec::new();
    jpeg_encoder::Encoder::new(&mut out, quality)
        .encode(&img.pixels, w, h, jpeg_encoder::ColorType::Rgb)
        .map_err(|e| Error::Render(format!("JPEG encoding: {e}")))?;
    Ok(out)
}

/// What a finished video holds.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoStats {
    /// The file.
    pub path: PathBuf,
    /// Frames given to it.
    pub frames: usize,
    /// Its length when played (s).
    pub duration_s: f64,
    /// Its size (bytes).
    pub bytes: u64,
}

/// A video being written, frame by frame, to a hidden file beside `path`
/// that [`Video::finish`] renames into place: a failed or stopped-for-good
/// episode leaves no truncated video, and an older one stays whole.
pub struct Video {
    path: PathBuf,
    tmp: PathBuf,
    width: u32,
    height: u32,
    fps: f64,
    frames: usize,
    /// None once finished (or given up).
    kind: Option<Kind>,
}

enum Kind {
    Gif(Box<GifWriter>),
    Ffmpeg { child: Child, stdin: Option<ChildStdin> },
}

/// The Debian package that provides `ffmpeg`.
const FFMPEG_PACKAGE: &str = "ffmpeg";

impl Video {
    /// A video at `path` (`.gif` or `.mp4`) of `width` x `height` frames
    /// played at `fps`. An input error for another extension, or for `.mp4`
    /// without `ffmpeg` on the PATH (naming the package to install).
    pub fn create(path: &Path, width: u32, height: u32, fps: f64) -> Result<Self> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(Error::Input(format!("video frame rate {fps}: expected a finite value > 0")));
        }
        let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        let tmp = crate::util::temp_path(path);
        let kind = match ext.as_deref() {
            Some("gif") => {
                let file = std::fs::File::create(&tmp).map_err(|e| Error::io(path, e))?;
                Kind::Gif(Box::new(GifWriter::new(std::io::BufWriter::new(file), width, height, fps)))
            }
            Some("mp4") => {
                if width % 2 == 1 || height % 2 == 1 {
                    return Err(Error::Input(format!(
                        "--video {}: an MP4 (yuv420p) needs an even width and height, not {width} x {height} \
                         (log.overview_width / overview_height)",
                        path.display()
                    )));
                }
                use std::os::unix::process::CommandExt;
                let spawned = Command::new("ffmpeg")
                    .args(["-y", "-loglevel", "error", "-f", "rawvideo", "-pixel_format", "rgb24", "-video_size"])
                    .arg(format!("{width}x{height}"))
                    .arg("-framerate")
                    .arg(format!("{fps}"))
                    .args(["-i", "-", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-movflags", "+faststart"])
                    // the hidden file's name says nothing of its format
                    .args(["-f", "mp4"])
                    .arg(&tmp)
                    .stdin(Stdio::piped())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    // not in the terminal's process group: a Ctrl-C stops the
                    // episode, which then finishes the file
                    .process_group(0)
                    .spawn();
                let mut child = match spawned {
                    Ok(c) => c,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                        return Err(Error::Input(format!(
                            "--video {}: an MP4 is made by ffmpeg, which is not installed \
                             (Debian: apt-get install {FFMPEG_PACKAGE}); a .gif needs nothing",
                            path.display()
                        )))
                    }
                    Err(e) => return Err(Error::io("ffmpeg", e)),
                };
                let stdin = child.stdin.take();
                Kind::Ffmpeg { child, stdin }
            }
            _ => {
                return Err(Error::Input(format!("--video {}: expected a file ending in .gif or .mp4", path.display())))
            }
        };
        Ok(Self { path: path.to_path_buf(), tmp, width, height, fps, frames: 0, kind: Some(kind) })
    }

    /// Adds a frame (of the video's size).
    pub fn push(&mut self, img: &Rgb) -> Result<()> {
        if img.width != self.width || img.height != self.height {
            return Err(Error::Render(format!(
                "video frame of {} x {}, expected {} x {}",
                img.width, img.height, self.width, self.height
            )));
        }
        match self.kind.as_mut().ok_or_else(|| Error::Runtime("the video is finished".into()))? {
            Kind::Gif(g) => g.push(&img.pixels).map_err(|e| Error::io(&self.path, e))?,
            Kind::Ffmpeg { child, stdin } => {
                let pipe = stdin.as_mut().ok_or_else(|| Error::Runtime("ffmpeg's input is closed".into()))?;
                if let Err(e) = pipe.write_all(&img.pixels) {
                    // ffmpeg exited: what it said is the reason
                    *stdin = None;
                    let mut said = String::new();
                    if let Some(mut err) = child.stderr.take() {
                        let _ = std::io::Read::read_to_string(&mut err, &mut said);
                    }
                    let _ = child.wait();
                    return Err(Error::Runtime(format!(
                        "ffmpeg stopped writing {} ({e}): {}",
                        self.path.display(),
                        said.trim()
                    )));
                }
            }
        }
        self.frames += 1;
        Ok(())
    }

    /// Finishes the file and moves it into place.
    pub fn finish(mut self) -> Result<VideoStats> {
        let (path, tmp, fps, frames) = (self.path.clone(), self.tmp.clone(), self.fps, self.frames);
        let kind = self.kind.take().ok_or_else(|| Error::Runtime("the video is finished".into()))?;
        match kind {
            Kind::Gif(g) => g.finish().map_err(|e| Error::io(&path, e))?,
            Kind::Ffmpeg { mut child, stdin } => {
                drop(stdin);
                let mut err = String::new();
                if let Some(mut e) = child.stderr.take() {
                    let _ = std::io::Read::read_to_string(&mut e, &mut err);
                }
                let status = child.wait().map_err(|e| Error::io("ffmpeg", e))?;
                if !status.success() {
                    return Err(Error::Runtime(format!("ffmpeg failed writing {}: {}", path.display(), err.trim())));
                }
                // on disk before a complete result.json vouches for it
                std::fs::File::open(&tmp).and_then(|f| f.sync_all()).map_err(|e| Error::io(&path, e))?;
            }
        }
        std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))?;
        let bytes = std::fs::metadata(&path).map_err(|e| Error::io(&path, e))?.len();
        Ok(VideoStats { path, frames, duration_s: frames as f64 / fps, bytes })
    }
}

impl Drop for Video {
    /// Not finished (an error on the way, or `finish` failed): no half file is left.
    fn drop(&mut self) {
        if let Some(Kind::Ffmpeg { mut child, stdin }) = self.kind.take() {
            drop(stdin);
            let _ = child.kill();
            let _ = child.wait();
        }
        let _ = std::fs::remove_file(&self.tmp);
    }
}

struct GifWriter {
    out: Option<std::io::BufWriter<std::fs::File>>,
    encoder: Option<gif::Encoder<std::io::BufWriter<std::fs::File>>>,
    width: u16,
    height: u16,
    /// Delay of one frame (centiseconds).
    delay_cs: f64,
    /// RGB555 -> palette index.
    lut: Vec<u8>,
    /// The frame on screen (palette indices), and the one waiting to be written.
    shown: Vec<u8>,
    pending: Option<(gif::Frame<'static>, u32)>,
    /// Delay written so far (cs) and the frame periods it covers: each delay
    /// is what brings the first to the second's time, so rounding never drifts.
    written_cs: u64,
    periods: u64,
}

impl GifWriter {
    fn new(out: std::io::BufWriter<std::fs::File>, width: u32, height: u32, fps: f64) -> Self {
        Self {
            out: Some(out),
            encoder: None,
            width: width.min(u16::MAX as u32) as u16,
            height: height.min(u16::MAX as u32) as u16,
            delay_cs: 100.0 / fps,
            lut: vec![],
            shown: vec![],
            pending: None,
            written_cs: 0,
            periods: 0,
        }
    }

    fn palette(&mut self, rgb: &[u8]) -> Vec<u8> {
        let mut rgba: Vec<u8> = rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect();
        for c in MARKER_COLOURS {
            for _ in 0..64 {
                rgba.extend_from_slice(&[c[0], c[1], c[2], 255]);
            }
        }
        let nq = color_quant::NeuQuant::new(10, 256, &rgba);
        self.lut = (0..32768u32)
            .map(|i| {
                let c = |s: u32| (((i >> s) & 31) << 3 | ((i >> s) & 31) >> 2) as u8;
                nq.index_of(&[c(10), c(5), c(0), 255]) as u8
            })
            .collect();
        nq.color_map_rgb()
    }

    fn index(&self, p: &[u8]) -> u8 {
        self.lut[((p[0] as usize >> 3) << 10) | ((p[1] as usize >> 3) << 5) | (p[2] as usize >> 3)]
    }

    fn push(&mut self, rgb: &[u8]) -> std::io::Result<()> {
        if self.encoder.is_none() {
            let palette = self.palette(rgb);
            let out = self.out.take().ok_or_else(|| std::io::Error::other("GIF already finished"))?;
            let mut e = gif::Encoder::new(out, self.width, self.height, &palette).map_err(std::io::Error::other)?;
            e.set_repeat(gif::Repeat::Infinite).map_err(std::io::Error::other)?;
            self.encoder = Some(e);
        }
        let idx: Vec<u8> = rgb.chunks_exact(3).map(|p| self.index(p)).collect();
        let (w, h) = (self.width as usize, self.height as usize);
        // the rectangle that changed since the frame on screen
        let changed = if self.shown.is_empty() {
            Some((0, 0, w - 1, h - 1))
        } else {
            let mut r: Option<(usize, usize, usize, usize)> = None;
            for y in 0..h {
                let (a, b) = (&idx[y * w..(y + 1) * w], &self.shown[y * w..(y + 1) * w]);
                if a == b {
                    continue;
                }
                let x0 = (0..w).find(|&x| a[x] != b[x]).unwrap_or(0);
                let x1 = (0..w).rev().find(|&x| a[x] != b[x]).unwrap_or(w - 1);
                r = Some(match r {
                    None => (x0, y, x1, y),
                    Some((l, t, rr, _)) => (l.min(x0), t, rr.max(x1), y),
                });
            }
            r
        };
        let Some((l, t, r, b)) = changed else {
            // nothing moved: the frame on screen stays one frame longer
            if let Some(p) = &mut self.pending {
                p.1 += 1;
            }
            return Ok(());
        };
        self.flush_pending()?;
        let mut buf = Vec::with_capacity((r - l + 1) * (b - t + 1));
        for y in t..=b {
            buf.extend_from_slice(&idx[y * w + l..=y * w + r]);
        }
        let frame = gif::Frame {
            left: l as u16,
            top: t as u16,
            width: (r - l + 1) as u16,
            height: (b - t + 1) as u16,
            buffer: std::borrow::Cow::Owned(buf),
            dispose: gif::DisposalMethod::Keep,
            ..Default::default()
        };
        self.pending = Some((frame, 1));
        self.shown = idx;
        Ok(())
    }

    fn flush_pending(&mut self) -> std::io::Result<()> {
        if let Some((mut f, n)) = self.pending.take() {
            // the delay that brings the written time to the frames' time
            self.periods += n as u64;
            let due = (self.periods as f64 * self.delay_cs).round() as u64;
            f.delay = due.saturating_sub(self.written_cs).min(u16::MAX as u64) as u16;
            self.written_cs += f.delay as u64;
            if let Some(e) = &mut self.encoder {
                e.write_frame(&f).map_err(std::io::Error::other)?;
            }
        }
        Ok(())
    }

    fn finish(mut self) -> std::io::Result<()> {
        self.flush_pending()?;
        match self.encoder.take() {
            Some(e) => {
                let mut out = e.into_inner().map_err(std::io::Error::other)?;
                out.flush()?;
                out.get_ref().sync_all()
            }
            None => Ok(()),
        }
    }
}
