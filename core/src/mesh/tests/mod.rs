//! Regression tests of the remesher's operations, named after what broke.

mod metric;
mod volume_through_operations;
