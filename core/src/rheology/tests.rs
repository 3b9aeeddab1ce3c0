//! Unit tests of the rheology module.

use super::validate::sweep_rates;
use super::*;
use glam::DVec3;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

fn cy(mu0: f64, mu_inf: f64, lambda: f64, alpha: f64, n: f64) -> ViscosityLaw {
    ViscosityLaw::CarreauYasuda {
        mu0,
        mu_inf,
        lambda,
        alpha,
        n,
    }
}

#[test]
fn simple_shear_gives_sqrt2_g() {
    let g = 3.7;
    // u = (g y, 0, 0): du/dy = (g, 0, 0) is column 1.
    let j = DMat3::from_cols(DVec3::ZERO, DVec3::new(g, 0.0, 0.0), DVec3::ZERO);
    assert_eq!(j.col(1)[0], g);
    assert!(close(shear_rate(j), SQRT_2 * g, 1e-15));
    assert!(close(shear_rate(j), paper_rate_from_engineering(g), 1e-15));
    assert!(close(engineering_rate_from_paper(shear_rate(j)), g, 1e-15));
    // Rigid rotation has zero shear rate.
    let w = DMat3::from_cols(
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::ZERO,
    );
    assert!(shear_rate(w).abs() < 1e-15);
    assert!(SHEAR_RATE_CONVENTION.contains("sqrt(2)"));
}

#[test]
fn carreau_yasuda_basics() {
    let law = cy(20.0, 0.2, 0.05, 0.8, 0.2);
    assert_eq!(law.viscosity(0.0), 20.0);
    // n = 1 is Newtonian with mu0.
    let newt = cy(7.0, 1.0, 3.0, 2.0, 1.0);
    for g in [0.0, 1e-3, 1.0, 1e6] {
        assert_eq!(newt.viscosity(g), 7.0);
    }
    assert_eq!(newt.behaviour(), Behaviour::Newtonian);
    // Thinning tends to mu_inf.
    let mu_big = law.viscosity(1e12);
    assert!(close(mu_big, 0.2, 1e-6), "{mu_big}");
    assert!(law.viscosity(10.0) < law.viscosity(1.0));
    assert_eq!(law.behaviour(), Behaviour::Thinning);
    // A hand-computed value: mu(1) for the brush paint = 2 + 38 * 2^(-0.6).
    let brush = cy(40.0, 2.0, 1.0, 1.0, 0.4);
    assert!(close(
        brush.viscosity(1.0),
        2.0 + 38.0 * 2f64.powf(-0.6),
        1e-14
    ));
    // Thickening with mu0 > mu_inf.
    let thick = cy(2.0, 0.5, 1.0, 1.0, 2.0);
    assert_eq!(thick.behaviour(), Behaviour::Thickening);
    assert!(thick.validate("t").is_ok());
}

#[test]
fn bingham_continuity_default_tau0() {
    for (q, gamma_c) in [(1.0, 20.0), (2.0, 1.0), (2.0, 3.5)] {
        let law = ViscosityLaw::Bingham {
            mu0: 1000.0,
            mu_inf: 1.0,
            gamma_c,
            q,
            tau0: None,
        };
        let below = law.viscosity(gamma_c);
        let above = law.viscosity(gamma_c * (1.0 + 1e-12));
        assert_eq!(below, 1000.0);
        assert!(close(above, below, 1e-9), "q={q}: {above} vs {below}");
        assert!(close(
            law.bingham_tau0().unwrap(),
            gamma_c.powf(q) * 999.0,
            1e-15
        ));
        assert!(close(law.viscosity(1e12), 1.0, 1e-6));
        assert_eq!(law.behaviour(), Behaviour::Plastic);
        assert!(law.validate("b").unwrap().is_empty());
    }
    // Toothpaste: tau0 = 20 * 1999 exactly.
    let tp = preset("toothpaste").unwrap();
    assert_eq!(tp.law.bingham_tau0(), Some(20.0 * 1999.0));
    // An explicit discontinuous tau0 warns.
    let jump = ViscosityLaw::Bingham {
        mu0: 1000.0,
        mu_inf: 1.0,
        gamma_c: 1.0,
        q: 1.0,
        tau0: Some(10.0),
    };
    let w = jump.validate("jumpy").unwrap();
    assert!(
        w.iter().any(|s| s.contains("jump") && s.contains("jumpy")),
        "{w:?}"
    );
}

#[test]
fn temperature_factor_and_clamp() {
    let mut m = Material::new("hot", 1000.0, ViscosityLaw::Newtonian { mu: 2.0 });
    m.temperature_coefficient = 0.05;
    assert!(close(m.viscosity(1.0, 20.0), 2.0 * (-1.0f64).exp(), 1e-15));
    assert_eq!(m.viscosity(1.0, 0.0), 2.0);
    m.viscosity_clamp = (0.5, 1.5);
    assert_eq!(m.viscosity(0.0, 0.0), 1.5);
    assert_eq!(m.viscosity(0.0, 100.0), 0.5);
    let w = m.validate().unwrap();
    assert!(w.iter().any(|s| s.contains("viscosity_clamp")), "{w:?}");
    // c = 0 ignores the temperature entirely.
    let cold = Material::new("cold", 1000.0, ViscosityLaw::Newtonian { mu: 2.0 });
    assert_eq!(cold.viscosity(0.0, f64::INFINITY), 2.0);
    assert!(cold.viscosity(f64::NAN, 0.0).is_nan());
}

#[test]
fn rejects_the_papers_printed_brush_paint() {
    let m = Material::new("brush-paint", 1000.0, cy(2.0, 40.0, 1.0, 1.0, 4.0));
    let err = m.validate().unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, RheologyError::NonPositiveViscosity { .. }));
    assert!(msg.contains("material 'brush-paint'"), "{msg}");
    assert!(msg.contains("mu0=2 < mu_inf=40 and n=4"), "{msg}");
    assert!(msg.contains("above shear rate 0.017 1/s"), "{msg}");
    assert!(msg.contains("misprint of 0.4"), "{msg}");
    // The printed values' arithmetic (docs/method.md §3): mu(1) = 40 - 38 * 8 < 0.
    assert!(close(m.law.viscosity(1.0), 40.0 - 38.0 * 8.0, 1e-14));
    // A generic swapped thickening set gets the generic hint.
    let msg2 = cy(1.0, 3.0, 1.0, 2.0, 1.5)
        .validate("x")
        .unwrap_err()
        .to_string();
    assert!(msg2.contains("swap"), "{msg2}");
}

#[test]
fn rejects_bad_parameters() {
    let check = |law: ViscosityLaw, param: &str| {
        let e = law.validate("m").unwrap_err().to_string();
        assert!(e.contains("material 'm'") && e.contains(param), "{e}");
    };
    check(ViscosityLaw::Newtonian { mu: 0.0 }, "mu");
    check(ViscosityLaw::Newtonian { mu: f64::NAN }, "mu");
    check(cy(-1.0, 1.0, 1.0, 1.0, 0.5), "mu0");
    check(cy(10.0, 1.0, 1.0, 0.0, 0.5), "alpha");
    check(cy(10.0, 1.0, f64::INFINITY, 1.0, 0.5), "lambda");
    check(cy(10.0, 1.0, 1.0, 1.0, -0.5), "n");
    check(cy(10.0, 0.0, 1.0, 1.0, 0.5), "mu_inf=0");
    let bing = |mu0, mu_inf, gamma_c, q, tau0| ViscosityLaw::Bingham {
        mu0,
        mu_inf,
        gamma_c,
        q,
        tau0,
    };
    check(bing(100.0, 1.0, 0.0, 1.0, None), "gamma_c");
    check(bing(100.0, 1.0, 1.0, 1.0, Some(-3.0)), "tau0");
    check(bing(100.0, 0.0, 1.0, 1.0, None), "mu_inf=0");
    check(bing(100.0, 1.0, 1.0, -1.0, None), "q");
    let mut m = preset("honey").unwrap();
    m.density = 0.0;
    assert!(m.validate().unwrap_err().to_string().contains("density"));
    m.density = 1000.0;
    m.viscosity_clamp = (1.0, 0.5);
    assert!(
        m.validate()
            .unwrap_err()
            .to_string()
            .contains("viscosity_clamp.max")
    );
    m.viscosity_clamp = (1e-5, f64::INFINITY);
    assert!(m.validate().is_ok());
    m.friction = -0.1;
    assert!(m.validate().unwrap_err().to_string().contains("friction"));
}

#[test]
fn warns_on_mislabelled_set() {
    // The paper's printed cylinder paint: n < 1 but mu0 < mu_inf, so it thickens.
    let m = Material::new(
        "cylinder-paint-printed",
        1000.0,
        cy(0.2, 20.0, 0.05, 0.8, 0.2),
    )
    .with_behaviour(Behaviour::Thinning);
    let w = m.validate().unwrap();
    assert_eq!(m.behaviour(), Behaviour::Thickening);
    assert!(
        w.iter().any(|s| s.contains("'cylinder-paint-printed'")
            && s.contains("declared behaviour 'thinning'")
            && s.contains("thickening")),
        "{w:?}"
    );
    // The paper's printed mayonnaise passes positivity but is not plastic.
    let mayo = Material::new(
        "mayo-printed",
        1000.0,
        ViscosityLaw::Bingham {
            mu0: 1.0,
            mu_inf: 1e3,
            gamma_c: 1.0,
            q: 2.0,
            tau0: None,
        },
    )
    .with_behaviour(Behaviour::Plastic);
    let w = mayo.validate().unwrap();
    assert_eq!(mayo.behaviour(), Behaviour::Thickening);
    assert!(
        w.iter().any(|s| s.contains("declared behaviour 'plastic'")),
        "{w:?}"
    );
    // A correctly labelled set gives no warning; thinning is accepted for a plastic curve.
    let ok = preset("mayonnaise")
        .unwrap()
        .with_behaviour(Behaviour::Thinning);
    assert!(ok.validate().unwrap().is_empty());
}

#[test]
fn presets_validate_and_behave_as_labelled() {
    assert_eq!(preset_names().len(), 7);
    for name in preset_names() {
        let m = preset(name).unwrap();
        assert_eq!(&m.name, name);
        let w = m.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(w.is_empty(), "{name}: {w:?}");
        assert_eq!(Some(m.behaviour()), m.expect, "{name}");
        assert!(m.density > 0.0);
        // Low-shear viscosity is the plateau and the curve never goes up for these presets.
        let mu0 = m.law.low_shear_viscosity();
        let mut prev = mu0;
        for g in sweep_rates() {
            let mu = m.law.viscosity(g);
            assert!(mu > 0.0 && mu <= prev * (1.0 + 1e-12), "{name} at {g}");
            prev = mu;
        }
    }
    assert!(preset("ketchup").is_none());
    assert!(
        try_preset("ketchup")
            .unwrap_err()
            .to_string()
            .contains("brush-paint")
    );
}

#[test]
fn engineering_conversion_of_laws() {
    let laws = [
        cy(20.0, 0.2, 0.05, 0.8, 0.2),
        ViscosityLaw::Bingham {
            mu0: 1e3,
            mu_inf: 1.0,
            gamma_c: 1.0,
            q: 2.0,
            tau0: None,
        },
        ViscosityLaw::Bingham {
            mu0: 1e3,
            mu_inf: 1.0,
            gamma_c: 1.0,
            q: 1.5,
            tau0: Some(500.0),
        },
    ];
    for law in laws {
        let p = law.from_engineering_convention();
        for g in [0.0, 0.3, 0.9, 1.1, 7.0, 300.0] {
            assert!(
                close(
                    p.viscosity(paper_rate_from_engineering(g)),
                    law.viscosity(g),
                    1e-12
                ),
                "{law:?} at {g}"
            );
        }
    }
}

#[test]
fn toml_round_trip() {
    let text = r#"
            name = "brush-paint"
            density = 1000
            behaviour = "shear-thinning"
            [law]
            model = "carreau-yasuda"
            mu_low_shear = 40
            mu_high_shear = 2.0
            lambda = 1.0
            alpha = 1.0
            n = 0.4
        "#;
    let m: Material = toml::from_str(text).unwrap();
    assert_eq!(m, preset("brush-paint").unwrap());
    let b: ViscosityLaw =
        toml::from_str("model = \"bingham\"\nmu0 = 1000.0\nmu_inf = 1.0\ngamma_c = 1.0\nq = 2.0")
            .unwrap();
    assert_eq!(b.bingham_tau0(), Some(999.0));
    let n: ViscosityLaw = toml::from_str("model = \"newtonian\"\nmu = 0.001").unwrap();
    assert_eq!(n, ViscosityLaw::Newtonian { mu: 1e-3 });
    // Typos are errors, not silently ignored.
    assert!(toml::from_str::<ViscosityLaw>("model = \"newtonian\"\nmu = 1.0\nn = 2.0").is_err());
    assert!(
        toml::from_str::<Material>(
            "name = \"x\"\ndensity = 1.0\ncolour = 3\n[law]\nmodel = \"newtonian\"\nmu = 1.0"
        )
        .is_err()
    );
    assert!(toml::from_str::<ViscosityLaw>("model = \"newtonian\"\nmuu = 1.0").is_err());
    assert!(toml::from_str::<ViscosityLaw>("model = \"power-law\"\nmu = 1.0").is_err());
    let s = toml::to_string(&preset("toothpaste").unwrap()).unwrap();
    let back: Material = toml::from_str(&s).unwrap();
    assert_eq!(back, preset("toothpaste").unwrap());
}
