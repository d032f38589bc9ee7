//! Small utilities every command uses: atomic file writes, medians, sets kept in vectors.

use std::io::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

/// Median of the values (NaN when empty).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it (unique to
/// this process and call, so concurrent writers never share one), then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        // named by the file the user knows (the old one, if any, is intact)
        return Err(Error::io(path, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// A hidden file beside `path`, unique per process and per call, to write and
/// then rename into place (a campaign's clean-up knows the pattern).
pub fn temp_path(path: &Path) -> std::path::PathBuf {
    static N: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.{}.tmp", std::process::id(), N.fetch_add(1, Ordering::Relaxed)))
}

/// Encodes an 8-bit RGB image (`w` x `h`, row by row) as PNG at the `png`
/// crate's highest compression and writes it atomically (report figures,
/// previews and contact sheets).
pub fn write_rgb_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<()> {
    if rgb.len() != w as usize * h as usize * 3 {
        return Err(Error::Runtime(format!("{}: {} bytes for a {w} x {h} RGB image", path.display(), rgb.len())));
    }
    let png_err = |e: png::EncodingError| Error::Runtime(format!("{}: {e}", path.display()));
    let mut bytes = vec![];
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::High);
        // flat plot colours deflate best unfiltered (Table II's curves: 88 KB,
        // 112 KB with the adaptive filter, 420 KB from plotters' encoder)
        enc.set_filter(png::Filter::NoFilter);
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(rgb).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
    }
    write_atomic(path, &bytes)
}

/// Serialises `value` as pretty JSON and writes it atomically.
pub fn write_json_atomic(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let json = serde_json::to_vec_pretty(value).map_err(|e| Error::Runtime(format!("{}: {e}", path.display())))?;
    write_atomic(path, &json)
}

/// Every file under `dir` (recursively) that `keep` accepts. Linked folders are
/// followed (a ShapeNet copy may link its categories in), each folder once: a
/// link back to a folder above would otherwise recurse until the stack overflows.
pub fn files_under(dir: &Path, keep: &dyn Fn(&Path) -> bool, out: &mut Vec<std::path::PathBuf>) -> Result<()> {
    files_under_once(dir, keep, out, &mut std::collections::HashSet::new())
}

fn files_under_once(
    dir: &Path,
    keep: &dyn Fn(&Path) -> bool,
    out: &mut Vec<std::path::PathBuf>,
    seen: &mut std::collections::HashSet<std::path::PathBuf>,
) -> Result<()> {
    if !seen.insert(std::fs::canonicalize(dir).map_err(|e| Error::io(dir, e))?) {
        return Ok(());
    }
    for e in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let p = e.map_err(|e| Error::io(dir, e))?.path();
        if p.is_dir() {
            files_under_once(&p, keep, out, seen)?;
        } else if keep(&p) {
            out.push(p);
        }
    }
    Ok(())
}

/// Appends the items of `items` that `v` does not hold yet, in order (for
/// short lists such as contact pairs, where a set would lose the order).
pub fn extend_unique<T: PartialEq + Clone>(v: &mut Vec<T>, items: &[T]) {
    for it in items {
        if !v.contains(it) {
            v.push(it.clone());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_under_follows_a_linked_folder_once_and_survives_a_loop() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a");
        std::fs::create_dir_all(a.join("b")).unwrap();
        std::fs::write(a.join("b").join("m.obj"), "").unwrap();
        // a link back up (a loop) and a link beside it to the same folder
        std::os::unix::fs::symlink(&a, a.join("b").join("up")).unwrap();
        std::os::unix::fs::symlink(a.join("b"), dir.path().join("b_again")).unwrap();
        let mut out = vec![];
        files_under(dir.path(), &|p| p.extension().is_some_and(|e| e == "obj"), &mut out).unwrap();
        assert_eq!(out.len(), 1, "{out:?}");
    }

    #[test]
    fn an_rgb_png_reads_back_as_the_pixels_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let rgb: Vec<u8> = (0..3 * 2 * 3).map(|i| (i * 37 % 256) as u8).collect();
        write_rgb_png(&path, (3, 2), &rgb).unwrap();
        let mut reader =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap())).read_info().unwrap();
        let mut back = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut back).unwrap();
        assert_eq!((info.width, info.height, info.color_type), (3, 2, png::ColorType::Rgb));
        assert_eq!(&back[..info.buffer_size()], &rgb[..]);
        // a buffer of the wrong size is an error, and nothing is written
        let bad = dir.path().join("b.png");
        assert!(write_rgb_png(&bad, (4, 2), &rgb).unwrap_err().to_string().contains("4 x 2"));
        assert!(!bad.exists());
    }

    #[test]
    fn extend_unique_keeps_first_seen_order_without_repeats() {
        let mut v = vec!["a", "b"];
        extend_unique(&mut v, &["b", "c", "a", "c", "d"]);
        assert_eq!(v, ["a", "b", "c", "d"]);
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn atomic_writes_replace_and_leave_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
