//! Planning: the candidate view space (more in later stages: RSV gain, focus
//! point, RRT*).

pub mod view_space;
