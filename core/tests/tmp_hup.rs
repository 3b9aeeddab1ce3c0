#[test]
fn hup() {
    let args: Vec<usize> = std::env::var("HUP")
        .unwrap_or("24,1,16".into())
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    let rs = furrow_core::mesh::RemeshSettings::default();
    let t = std::time::Instant::now();
    match furrow_core::verify::huppert::run_huppert_with(
        args[0],
        args[1],
        args[2] as f64,
        None,
        Some(rs),
    ) {
        Ok(r) => println!(
            "RESULT {} exp {} pref {} ({:.0} s)",
            r.detail,
            r.exponent,
            r.prefactor,
            t.elapsed().as_secs_f64()
        ),
        Err(e) => println!("ERR {e}"),
    }
}
