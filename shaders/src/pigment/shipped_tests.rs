//! Behaviour of the shipped pigment set under D65: whites, blacks, the classic mixes, tint
//! ladders, finite layers and glazes. Colour is judged in CIELAB (D65 white) and in
//! encoded sRGB; tolerances are stated per test.

use super::color::{self, chroma, hue_deg, reflectance_to_lab, srgb_encode};
use super::set::PigmentSet;
use super::spectrum::{BANDS, Illuminant, Spectrum};

const D65: Illuminant = Illuminant::D65;

fn set() -> PigmentSet {
    PigmentSet::default_set()
}

fn masstone(set: &PigmentSet, amounts: &[(&str, f64)]) -> Spectrum {
    set.masstone(&set.concentrations(amounts).unwrap())
}

fn srgb(r: &Spectrum) -> [f64; 3] {
    color::reflectance_to_linear_srgb(r, D65).map(srgb_encode)
}

fn hue_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

const WHITES: [&str; 2] = ["titanium_white", "zinc_white"];

#[test]
fn white_stays_white() {
    let s = set();
    for w in WHITES {
        let r = masstone(&s, &[(w, 1.0)]);
        let rgb = srgb(&r);
        assert!(rgb.iter().all(|c| *c >= 0.9), "{w}: {rgb:?}");
        assert!(chroma(reflectance_to_lab(&r, D65)) < 3.0, "{w}");
    }
}

#[test]
fn black_stays_black() {
    let r = masstone(&set(), &[("ivory_black", 1.0)]);
    let y = color::reflectance_to_xyz(&r, D65)[1];
    assert!(y < 0.02, "ivory_black Y = {y}");
    assert!(chroma(reflectance_to_lab(&r, D65)) < 3.0);
}

#[test]
fn blue_and_yellow_make_green() {
    // CIELAB hue angle of a green: between 100° (yellow-green) and 180° (blue-green), and
    // the green sRGB channel is the largest.
    let s = set();
    for blue in ["ultramarine", "phthalo_blue"] {
        let r = masstone(&s, &[(blue, 1.0), ("cadmium_yellow", 1.0)]);
        let h = hue_deg(reflectance_to_lab(&r, D65));
        let rgb = srgb(&r);
        assert!(
            (100.0..180.0).contains(&h),
            "{blue} + cadmium_yellow: h = {h}"
        );
        assert!(
            rgb[1] > rgb[0] && rgb[1] > rgb[2],
            "{blue} + cadmium_yellow: {rgb:?}"
        );
    }
}

#[test]
fn red_and_white_make_pink() {
    let s = set();
    let red = masstone(&s, &[("cadmium_red", 1.0)]);
    let pink = masstone(&s, &[("cadmium_red", 1.0), ("titanium_white", 5.0)]);
    let rgb = srgb(&pink);
    assert!(rgb[0] > rgb[1] && rgb[0] > rgb[2], "{rgb:?}");
    let (lr, lp) = (
        reflectance_to_lab(&red, D65),
        reflectance_to_lab(&pink, D65),
    );
    assert!(lp[0] > lr[0] + 10.0, "pink L* {} vs red {}", lp[0], lr[0]);
    assert!(
        hue_gap(hue_deg(lp), hue_deg(lr)) < 30.0,
        "hues {} vs {}",
        hue_deg(lp),
        hue_deg(lr)
    );
}

#[test]
fn tint_ladders_rise_in_lightness() {
    let s = set();
    let steps = [0.0, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0];
    for name in s.names.iter().filter(|n| !WHITES.contains(&n.as_str())) {
        let ls: Vec<f64> = steps
            .iter()
            .map(|w| {
                reflectance_to_lab(&masstone(&s, &[(name, 1.0), ("titanium_white", *w)]), D65)[0]
            })
            .collect();
        for p in ls.windows(2) {
            assert!(p[1] > p[0], "{name}: L* ladder {ls:?}");
        }
    }
}

#[test]
fn finite_layer_goes_from_ground_to_masstone_monotonically() {
    let s = set();
    for name in &s.names {
        let c = s.concentrations(&[(name, 1.0)]).unwrap();
        let inf = s.masstone(&c);
        assert_eq!(s.layer(&c, 0.0), s.ground, "{name}");
        let thick = s.layer(&c, 0.1);
        for b in 0..BANDS {
            assert!((thick[b] - inf[b]).abs() < 1e-9, "{name} band {b}");
        }
        let hs = [1e-7, 1e-6, 5e-6, 2e-5, 1e-4, 5e-4, 2e-3, 1e-2];
        let mut prev = s.ground;
        for h in hs {
            let r = s.layer(&c, h);
            for b in 0..BANDS {
                let dir = (inf[b] - s.ground[b]).signum();
                assert!(
                    (r[b] - prev[b]) * dir >= -1e-12,
                    "{name} band {b} at h = {h}"
                );
                let (lo, hi) = (inf[b].min(s.ground[b]), inf[b].max(s.ground[b]));
                assert!(r[b] >= lo - 1e-12 && r[b] <= hi + 1e-12, "{name} band {b}");
            }
            prev = r;
        }
    }
}

#[test]
fn a_glaze_is_lighter_and_less_saturated_than_masstone() {
    let s = set();
    let c = s.concentrations(&[("ultramarine", 1.0)]).unwrap();
    let mass = reflectance_to_lab(&s.masstone(&c), D65);
    let glaze = reflectance_to_lab(&s.layer(&c, 5e-6), D65);
    assert!(
        glaze[0] > mass[0] + 5.0,
        "L* glaze {} masstone {}",
        glaze[0],
        mass[0]
    );
    assert!(
        chroma(glaze) < chroma(mass),
        "C* glaze {} masstone {}",
        chroma(glaze),
        chroma(mass)
    );
    // Still blue.
    assert!(hue_gap(hue_deg(glaze), hue_deg(mass)) < 40.0);
}

#[test]
fn masstones_are_in_their_hue_families() {
    // CIELAB hue ranges of the real paints' masstones (broad, ±25° or so).
    let s = set();
    for (name, lo, hi) in [
        ("cadmium_yellow", 70.0, 100.0),
        ("hansa_yellow", 80.0, 110.0),
        ("yellow_ochre", 55.0, 90.0),
        ("cadmium_red", 15.0, 50.0),
        ("burnt_sienna", 20.0, 60.0),
        ("burnt_umber", 30.0, 75.0),
        ("ultramarine", 270.0, 310.0),
        ("phthalo_blue", 230.0, 300.0),
        ("cerulean_blue", 210.0, 270.0),
        ("phthalo_green", 140.0, 190.0),
        ("viridian", 150.0, 200.0),
        ("quinacridone_magenta", 300.0, 360.0),
    ] {
        let h = hue_deg(reflectance_to_lab(&masstone(&s, &[(name, 1.0)]), D65));
        assert!((lo..=hi).contains(&h), "{name}: h = {h}");
    }
}

#[test]
fn illuminant_a_warms_white_without_adaptation() {
    let rgb = color::reflectance_to_linear_srgb(&[1.0; BANDS], Illuminant::A);
    assert!(rgb[0] > rgb[1] && rgb[1] > rgb[2], "{rgb:?}");
}

/// `cargo test -p furrow-core --release shipped_set_report -- --nocapture` prints the
/// masstone and 1:10 white-tint colours of every shipped pigment.
#[test]
fn shipped_set_report() {
    let s = set();
    let hex = |r: &Spectrum| {
        color::reflectance_to_linear_srgb(r, D65)
            .map(color::quantize_8)
            .iter()
            .map(|c| format!("{c:02x}"))
            .collect::<String>()
    };
    for name in &s.names {
        let m = masstone(&s, &[(name, 1.0)]);
        let t = masstone(&s, &[(name, 1.0), ("titanium_white", 10.0)]);
        let (lm, lt) = (reflectance_to_lab(&m, D65), reflectance_to_lab(&t, D65));
        println!(
            "| {name} | #{} | {:.1} | {:.1} | {:.0} | #{} | {:.1} | {:.1} | {:.0} |",
            hex(&m),
            lm[0],
            chroma(lm),
            hue_deg(lm),
            hex(&t),
            lt[0],
            chroma(lt),
            hue_deg(lt)
        );
    }
}
