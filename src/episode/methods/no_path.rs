//! The no-informative-path baseline: straight to the NBV by the same
//! controller, no focus point, no visibility constraint.

use super::Strategy;

/// Drives to each NBV and does nothing else.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoPath;

impl Strategy for NoPath {
    fn keeps_focus_in_view(&self) -> bool {
        false
    }
}
