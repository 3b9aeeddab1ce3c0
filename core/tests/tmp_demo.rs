use furrow_core::scene::Scene;
#[test]
fn demo_remesh() {
    let text = std::fs::read_to_string("/tmp/t/demo_remesh.toml").unwrap();
    let mut scene = Scene::parse(&text, "x").unwrap();
    let mut sim = scene.build().unwrap();
    for k in 0..200 {
        let r = sim.step(1.0);
        let rep = sim.take_remesh_report();
        let p = &sim.complex.particles;
        let mmin = p.mass.iter().cloned().fold(f64::INFINITY, f64::min);
        let lmin = p.thickness.iter().cloned().fold(f64::INFINITY, f64::min);
        let q = furrow_core::mesh::invariants::tet_quality_stats(&sim.complex);
        if k > 20 { println!("{k} {:?} n {} tets {} tris {} segs {} minmass {:.2e} minedge {:.2e} mindih {:.2} ops s{} c{} f{} fl{} sn{}", r.as_ref().map(|d| format!("{d:.2e}")), p.len(), sim.complex.tets.len(), sim.complex.tris.len(), sim.complex.segs.len(), mmin, sim.complex.min_edge_length().unwrap(), q.min_dihedral_deg, rep.splits, rep.collapses, rep.flips, rep.tets_flattened, rep.snaps); }
        if let Err(e) = r { println!("{e}"); break; }
        let _ = lmin;
    }
}
