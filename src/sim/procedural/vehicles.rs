//! vehicles

use super::{Builder, Generator};

/// The categories of this file.
pub(super) const CATEGORIES: &[(&str, Generator)] = &[];
