//! The text font the report's figures and the object previews draw with.

use std::sync::OnceLock;

use plotters::style::FontStyle;

use crate::error::{Error, Result};

/// Where the text font is looked for (DejaVu Sans, Debian's fonts-dejavu-core);
/// `FOCUSNBV_FONT` names another TrueType file.
pub const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Registers the text font with plotters as `sans-serif` (once; later calls
/// return the first result).
pub(crate) fn register() -> Result<()> {
    static LOADED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = std::env::var("FOCUSNBV_FONT").unwrap_or_else(|_| FONT.to_string());
            let bytes = std::fs::read(&path)
                .map_err(|e| format!("{path}: {e} (the figures need a TrueType font: make setup installs fonts-dejavu-core, or set FOCUSNBV_FONT)"))?;
            plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
                .map_err(|_| format!("{path}: not a TrueType font"))
        })
        .clone()
        .map_err(Error::Runtime)
}
