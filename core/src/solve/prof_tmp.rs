use super::amg::*;
use super::*;
#[test]
fn prof_vcycle() {
    let a = grid_laplacian_3d(47, 47, 47, 0.0);
    let n = a.n();
    let amg = Amg::new(&a).unwrap();
    let r: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
        .collect();
    let mut z = vec![0.0; n];
    let mut w = vec![0.0; amg.work_len()];
    let t = std::time::Instant::now();
    for _ in 0..20 {
        amg.apply(&a, &r, &mut z, &mut w);
    }
    println!("vcycle {:?}", t.elapsed() / 20);
    let t = std::time::Instant::now();
    for _ in 0..20 {
        a.matvec(&r, &mut z);
    }
    println!("matvec {:?}", t.elapsed() / 20);
    amg.profile(&a, &r);
}
