//! CSV loader tests: round trips and one test per kind of bad table, each checking that the
//! message names the file, the line and what is wrong.

use super::PigmentError;
use super::km;
use super::set::{DEFAULT_GROUND, PigmentSet};
use super::spectrum::BANDS;

fn table(header: &str, cell: impl Fn(usize) -> String) -> String {
    let mut t = format!("# comment\n{header}\n");
    for b in 0..BANDS {
        t += &format!("{},{}\n", 380 + 10 * b, cell(b));
    }
    t
}

fn err(text: &str) -> String {
    PigmentSet::parse_csv(text, "user.csv")
        .unwrap_err()
        .to_string()
}

#[test]
fn default_set_parses_with_required_names() {
    let set = PigmentSet::default_set();
    assert!(set.len() >= 12);
    for n in [
        "titanium_white",
        "zinc_white",
        "cadmium_yellow",
        "hansa_yellow",
        "cadmium_red",
        "quinacridone_magenta",
        "alizarin_crimson",
        "ultramarine",
        "phthalo_blue",
        "cerulean_blue",
        "phthalo_green",
        "viridian",
        "yellow_ochre",
        "burnt_sienna",
        "burnt_umber",
        "ivory_black",
    ] {
        assert!(set.index(n).is_some(), "{n} missing");
    }
    assert_eq!(set.ground_name, DEFAULT_GROUND);
    for r in set.ground {
        assert!((0.6..=0.9).contains(&r));
    }
    // Primed canvas is a warm off-white: 0.80–0.88 across the visible bulk.
    for r in &set.ground[8..] {
        assert!((0.80..=0.88).contains(r), "{r}");
    }
}

#[test]
fn csv_round_trip_is_bit_identical() {
    let set = PigmentSet::default_set();
    let back = PigmentSet::parse_csv(&set.to_csv(), "round-trip").unwrap();
    assert_eq!(back, set);
    for i in 0..set.len() {
        for b in 0..BANDS {
            assert_eq!(back.k[i][b].to_bits(), set.k[i][b].to_bits());
            assert_eq!(back.s[i][b].to_bits(), set.s[i][b].to_bits());
        }
    }
    // A masstone survives spectrum → set → CSV → parse unchanged, and K/S inverts R∞.
    let c = set.concentrations(&[("ultramarine", 1.0)]).unwrap();
    assert_eq!(back.masstone(&c), set.masstone(&c));
    let (k, s) = set.mix(&c);
    for (b, r) in set.masstone(&c).iter().enumerate() {
        let ks = k[b] / s[b];
        assert!(
            (km::k_over_s(*r) - ks).abs() <= 1e-9 * ks.max(1.0),
            "band {b}"
        );
    }
}

#[test]
fn user_table_without_ground_uses_canvas() {
    let t = table("wavelength_nm,a.K,a.S", |b| format!("{},1e4", b as f64));
    let set = PigmentSet::parse_csv(&t, "user.csv").unwrap();
    assert_eq!(set.names, ["a"]);
    assert_eq!(set.k[0][3], 3.0);
    assert_eq!(set.ground, PigmentSet::default_set().ground);
}

#[test]
fn subset_orders_channels_and_rejects_unknown_names() {
    let set = PigmentSet::default_set();
    let sub = set.subset(&["ultramarine", "titanium_white"]).unwrap();
    assert_eq!(sub.names, ["ultramarine", "titanium_white"]);
    assert_eq!(sub.k[0], set.k[set.index("ultramarine").unwrap()]);
    let e = set
        .subset(&["titanium_white", "unobtainium"])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unobtainium") && e.contains("titanium_white, "),
        "{e}"
    );
    let e = set.subset(&["ultramarine", "ultramarine"]).unwrap_err();
    assert!(matches!(e, PigmentError::DuplicatePigment { .. }));
}

/// The error for a one-pigment table (`a.K,a.S` all `1,1`) whose band `band` reads `cells`.
fn bad_cell(band: usize, cells: &str) -> String {
    err(&table("wavelength_nm,a.K,a.S", |b| {
        if b == band {
            cells.into()
        } else {
            "1,1".into()
        }
    }))
}

/// Assert that `message` contains every one of `parts`.
fn assert_says(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "`{message}` lacks `{p}`");
    }
}

#[test]
fn bad_number_names_file_line_and_column() {
    // Line 1 is the comment, 2 the header, band 2 is line 5.
    let e = bad_cell(2, "12x,1");
    assert!(e.starts_with("user.csv:5: column 2 (a.K)"), "{e}");
    assert_says(&e, &["not a number: `12x`"]);
}

#[test]
fn nan_and_infinity_are_rejected() {
    assert_says(
        &bad_cell(0, "1,NaN"),
        &["user.csv:3: column 3 (a.S)", "NaN"],
    );
    assert_says(
        &bad_cell(1, "inf,1"),
        &["user.csv:4: column 2 (a.K)", "infinite"],
    );
}

#[test]
fn negative_k_or_s_is_rejected() {
    assert_says(
        &bad_cell(4, "-3,1"),
        &["user.csv:7: column 2 (a.K)", "negative K"],
    );
    assert_says(
        &bad_cell(4, "3,-1"),
        &["user.csv:7: column 3 (a.S)", "negative S"],
    );
}

#[test]
fn wrong_field_count_is_rejected() {
    assert_says(
        &bad_cell(0, "1"),
        &["user.csv:3:", "expected 3 fields", "found 2"],
    );
}

#[test]
fn missing_and_extra_wavelengths_are_rejected() {
    // A row skipped: 400 nm missing.
    let mut t = table("wavelength_nm,a.K,a.S", |_| "1,1".into());
    t = t.replace("400,1,1\n", "");
    let e = err(&t);
    assert!(
        e.contains("user.csv:5:") && e.contains("missing wavelength 400 nm"),
        "{e}"
    );
    // Truncated: too few bands.
    let short: String = table("wavelength_nm,a.K,a.S", |_| "1,1".into())
        .lines()
        .take(20)
        .map(|l| format!("{l}\n"))
        .collect();
    let e = err(&short);
    assert!(
        e.contains("user.csv")
            && e.contains("missing wavelength 560 nm")
            && e.contains("18 of the 36"),
        "{e}"
    );
    // An extra band after 730 nm.
    let e = err(&(table("wavelength_nm,a.K,a.S", |_| "1,1".into()) + "740,1,1\n"));
    assert!(
        e.contains("user.csv:39:") && e.contains("more than 36 bands"),
        "{e}"
    );
}

#[test]
fn bad_headers_are_rejected() {
    let cells = |_| "1,1,1".to_string();
    let e = err(&table("wavelength_nm,a.K,a.S,a.K", |_| "1,1,1".into()));
    assert!(
        e.contains("user.csv:2: column 4 (a.K)") && e.contains("duplicate name `a`"),
        "{e}"
    );
    let e = err(&table("lambda,a.K,a.S", |_| "1,1".into()));
    assert!(
        e.contains("user.csv:2: column 1") && e.contains("wavelength_nm"),
        "{e}"
    );
    let e = err(&table("wavelength_nm,a.K,b.S", |_| "1,1".into()));
    assert!(e.contains("`a` has no `a.S`"), "{e}");
    let e = err(&table("wavelength_nm,a.K,a.S,a.Q", cells));
    assert!(
        e.contains("column 4 (a.Q)") && e.contains("unknown quantity"),
        "{e}"
    );
    let e = err(&table("wavelength_nm,a.K,a.S,g.R", |_| "1,1,1.5".into()));
    assert!(
        e.contains("column 4 (g.R)") && e.contains("outside [0, 1]"),
        "{e}"
    );
    assert!(err("# only comments\n").contains("user.csv: empty table"));
}

#[test]
fn load_csv_names_a_missing_file() {
    let e = PigmentSet::load_csv("/nonexistent/pigments.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/pigments.csv"), "{e}");
    let dir = std::env::temp_dir().join(format!("furrow-pigment-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("mine.csv");
    std::fs::write(&path, PigmentSet::default_set().to_csv()).unwrap();
    assert_eq!(
        PigmentSet::load_csv(&path).unwrap(),
        PigmentSet::default_set()
    );
    std::fs::remove_dir_all(&dir).ok();
}
