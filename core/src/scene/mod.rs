//! Scene files (TOML): materials, initial shapes, kinematic solids, gravity, CFL, duration and
//! output rate. Parsing rejects unknown keys and wrong types with the TOML path and line;
//! validation names the key (`materials[1].mu0`, `shapes[0].material`, ...) and what is wrong.
//!
//! ```toml
//! [simulation]
//! duration = 2.0          # s
//! frame_interval = 0.05   # s between output frames
//! cfl = 2.0
//! max_dt = 0.01           # s
//! gravity = [0.0, 0.0, -9.81]
//!
//! [[materials]]
//! name = "paint"
//! preset = "brush-paint"  # or give model = "newtonian" | "carreau-yasuda" | "bingham" + parameters
//!
//! [[shapes]]
//! kind = "dome"           # "block" | "ball" | "dome" | "sheet" | "filament"
//! material = "paint"
//! center = [0.0, 0.0, 0.0]
//! radius = 0.01
//! cells = 10
//!
//! [[solids]]
//! name = "canvas"
//! shape = "plane"         # "plane" | "sphere" | "box" | "cylinder" | "mesh"
//! normal = [0.0, 0.0, 1.0]
//! ```
//! The full reference is `docs/scene-format.md`.

pub mod build;
pub mod canvas_paint;
pub mod mask;
pub mod polygon_fill;
pub mod remesh_spec;
pub mod spec;

pub use spec::{Scene, SceneError};
