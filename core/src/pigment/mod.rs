//! Pigments and colour: Kubelka–Munk mixing and reflectance to sRGB (paper §9), the CPU
//! reference of `docs/rendering.md`.

pub mod km;
