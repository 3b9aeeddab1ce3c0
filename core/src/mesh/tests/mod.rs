//! Regression tests of the remesher's operations, named after what broke.

mod land_paint;
mod metric;
mod snap_fold;
mod volume_through_operations;
