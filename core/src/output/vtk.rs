//! Legacy-VTK unstructured grids (ParaView, VisIt): tets, free triangles, free segments and
//! droplets as cells, with per-particle codimension, thickness, viscosity, shear rate,
//! velocity and temperature, and per-cell codimension (0 tet, 1 triangle, 2 segment,
//! 3 point) with the paper's colours (green tets, blue triangles, red segments, white
//! droplets) for colouring by codimension. Channel arrays are named by their labels
//! (`pigment_ultramarine`). ParaView and meshio both read the files.

use std::fmt::Write as _;
use std::path::Path;

use super::write_atomic;
use crate::step::Simulation;

/// Renders the simulation's current state as a legacy ASCII VTK file.
pub fn vtk_string(sim: &Simulation) -> String {
    let c = &sim.complex;
    let inc = &sim.topology().incidence;
    let p = &c.particles;
    let n = p.len();
    let points: Vec<usize> = (0..n).filter(|&i| inc.is_point(i)).collect();
    let mut s = String::with_capacity(64 * n + 64 * c.tets.len());
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(s, "furrow t={:.9} step={}", sim.time, sim.step_index);
    let _ = writeln!(s, "ASCII\nDATASET UNSTRUCTURED_GRID");
    let _ = writeln!(s, "POINTS {n} double");
    for x in &p.x {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    let ncells = c.tets.len() + c.tris.len() + c.segs.len() + points.len();
    let size = 5 * c.tets.len() + 4 * c.tris.len() + 3 * c.segs.len() + 2 * points.len();
    let _ = writeln!(s, "CELLS {ncells} {size}");
    for t in &c.tets {
        let _ = writeln!(s, "4 {} {} {} {}", t[0], t[1], t[2], t[3]);
    }
    for f in &c.tris {
        let _ = writeln!(s, "3 {} {} {}", f[0], f[1], f[2]);
    }
    for e in &c.segs {
        let _ = writeln!(s, "2 {} {}", e[0], e[1]);
    }
    for &i in &points {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "CELL_TYPES {ncells}");
    let mut push_types = |k: usize, ty: u8| {
        for _ in 0..k {
            let _ = writeln!(s, "{ty}");
        }
    };
    push_types(c.tets.len(), 10);
    push_types(c.tris.len(), 5);
    push_types(c.segs.len(), 3);
    push_types(points.len(), 1);
    let _ = writeln!(
        s,
        "CELL_DATA {ncells}\nSCALARS cell_codimension int 1\nLOOKUP_TABLE default"
    );
    for (k, cd) in [
        (c.tets.len(), 0),
        (c.tris.len(), 1),
        (c.segs.len(), 2),
        (points.len(), 3),
    ] {
        for _ in 0..k {
            let _ = writeln!(s, "{cd}");
        }
    }
    // The paper's colours for codimensions (Figure 3): green tets, blue triangles, red
    // segments; droplets white. An RGB array in [0, 1] (ParaView: colour by it with "Map
    // Scalars" off), written as SCALARS with three components rather than COLOR_SCALARS,
    // which meshio misreads in ASCII files.
    let _ = writeln!(s, "SCALARS codimension_color float 3\nLOOKUP_TABLE default");
    for (k, rgb) in [
        (c.tets.len(), "0 1 0"),
        (c.tris.len(), "0 0 1"),
        (c.segs.len(), "1 0 0"),
        (points.len(), "1 1 1"),
    ] {
        for _ in 0..k {
            let _ = writeln!(s, "{rgb}");
        }
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    let _ = writeln!(s, "SCALARS codimension int 1\nLOOKUP_TABLE default");
    for i in 0..n {
        let _ = writeln!(s, "{}", inc.codimension(i));
    }
    let scalar = |s: &mut String, name: &str, v: &[f64]| {
        let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for x in v {
            let _ = writeln!(s, "{x:e}");
        }
    };
    scalar(&mut s, "thickness", &p.thickness);
    scalar(&mut s, "viscosity", &sim.viscosity);
    scalar(&mut s, "shear_rate", &sim.shear_rate);
    scalar(&mut s, "temperature", &p.temperature);
    scalar(&mut s, "mass", &p.mass);
    // Per-particle channels (pigment concentrations...), one scalar array per component:
    // `<channel>_<label>` (`pigment_ultramarine`), numbered where the channel has no labels.
    for ch in &p.channels {
        for k in 0..ch.width {
            let col: Vec<f64> = (0..p.len()).map(|i| ch.data[i * ch.width + k]).collect();
            scalar(
                &mut s,
                &array_name(&format!("{}_{}", ch.name, ch.label(k))),
                &col,
            );
        }
    }
    let _ = writeln!(s, "SCALARS material int 1\nLOOKUP_TABLE default");
    for m in &p.material {
        let _ = writeln!(s, "{m}");
    }
    let _ = writeln!(s, "VECTORS velocity double");
    for v in &p.v {
        let _ = writeln!(s, "{:e} {:e} {:e}", v.x, v.y, v.z);
    }
    s
}

/// A legacy-VTK array name: the format splits on whitespace, so spaces become `_`.
fn array_name(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect()
}

/// Writes the state to `path` atomically.
pub fn write_vtk(sim: &Simulation, path: &Path) -> std::io::Result<()> {
    write_atomic(path, vtk_string(sim).as_bytes())
}
