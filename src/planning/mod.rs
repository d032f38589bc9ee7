//! Planning: the candidate view space, rear-side-voxel NBV selection, the
//! informative focus point and view entropy (ray casting over the map), and
//! the RRT* sampling baseline; the authors' RSV gain as their code computes it.

pub mod authors_rsv;
pub mod focus;
pub mod nbv;
pub mod rays;
pub mod rrt;
pub mod view_space;
