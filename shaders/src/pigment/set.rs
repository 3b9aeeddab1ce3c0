//! Pigment sets: named K(λ), S(λ) tables plus a ground reflectance, loaded from CSV
//! (format: `assets/pigments/README.md`). The shipped set is `assets/pigments/default.csv`,
//! embedded in the binary. Stroke files name the pigments they use in channel order;
//! [`PigmentSet::subset`] turns that list into the set whose index i is channel i.

use std::path::Path;

use super::PigmentError;
use super::mix;
use super::spectrum::{BANDS, Spectrum, wavelength_nm};

/// The shipped table, `assets/pigments/default.csv`.
pub const DEFAULT_CSV: &str = include_str!("../../../assets/pigments/default.csv");
/// Name of the shipped ground spectrum (primed canvas).
pub const DEFAULT_GROUND: &str = "canvas_ground";

/// Named pigments (K and S in 1/m per band) and the ground reflectance they are painted on.
#[derive(Clone, Debug, PartialEq)]
pub struct PigmentSet {
    /// Pigment names, snake_case; index i is concentration channel i.
    pub names: Vec<String>,
    /// Absorption K_i(λ), 1/m.
    pub k: Vec<Spectrum>,
    /// Scattering S_i(λ), 1/m.
    pub s: Vec<Spectrum>,
    /// Ground reflectance R_g(λ) ∈ [0, 1].
    pub ground: Spectrum,
    /// Name of the ground (its CSV column is `<ground_name>.R`).
    pub ground_name: String,
}

/// What a CSV column holds.
#[derive(Clone, Copy, PartialEq)]
enum Col {
    K(usize),
    S(usize),
    Ground,
}

impl PigmentSet {
    /// The shipped set (16 artist pigments and `canvas_ground`), parsed from the embedded CSV.
    pub fn default_set() -> PigmentSet {
        static DEFAULT: std::sync::OnceLock<PigmentSet> = std::sync::OnceLock::new();
        DEFAULT
            .get_or_init(|| {
                // The embedded table is ours and tested (`default_set_parses_with_required_names`);
                // it is not user input.
                Self::parse_csv(DEFAULT_CSV, "assets/pigments/default.csv")
                    .expect("the embedded assets/pigments/default.csv is valid")
            })
            .clone()
    }

    /// Read a pigment table from a CSV file (format: `assets/pigments/README.md`).
    pub fn load_csv(path: impl AsRef<Path>) -> Result<PigmentSet, PigmentError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|cause| PigmentError::Io {
            file: path.to_path_buf(),
            cause,
        })?;
        Self::parse_csv(&text, &path.display().to_string())
    }

    /// Parse a pigment table; `file_name` is only used in error messages. Without a
    /// `<name>.R` column the ground is the shipped `canvas_ground`.
    pub fn parse_csv(text: &str, file_name: &str) -> Result<PigmentSet, PigmentError> {
        let cell_err =
            |line: usize, column: usize, field: &str, what: String| PigmentError::Table {
                file: file_name.to_string(),
                line,
                column,
                field: field.to_string(),
                what,
            };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header) = lines.next().ok_or_else(|| PigmentError::Shape {
            file: file_name.to_string(),
            what: "empty table: expected a header `wavelength_nm,<name>.K,<name>.S,...`".into(),
        })?;
        let header: Vec<&str> = header.split(',').map(str::trim).collect();
        if header[0] != "wavelength_nm" {
            return Err(cell_err(
                header_line,
                1,
                header[0],
                "the first column must be `wavelength_nm`".into(),
            ));
        }
        let mut names: Vec<String> = Vec::new();
        let mut cols: Vec<Col> = Vec::new();
        let mut has = Vec::<(bool, bool)>::new();
        let mut ground_name: Option<String> = None;
        for (j, h) in header.iter().enumerate().skip(1) {
            let column = j + 1;
            let (name, kind) = h.rsplit_once('.').ok_or_else(|| {
                cell_err(
                    header_line,
                    column,
                    h,
                    "expected `<name>.K`, `<name>.S` or `<name>.R`".into(),
                )
            })?;
            if name.is_empty() || name.contains(char::is_whitespace) {
                return Err(cell_err(
                    header_line,
                    column,
                    h,
                    "pigment name must be non-empty, without spaces".into(),
                ));
            }
            let dup = || cell_err(header_line, column, h, format!("duplicate name `{name}`"));
            let idx = names.iter().position(|n| n == name);
            let col = match kind {
                "R" => {
                    if idx.is_some() || ground_name.as_deref() == Some(name) {
                        return Err(dup());
                    }
                    if let Some(g) = &ground_name {
                        return Err(cell_err(
                            header_line,
                            column,
                            h,
                            format!("a second ground column; `{g}.R` is the ground"),
                        ));
                    }
                    ground_name = Some(name.to_string());
                    Col::Ground
                }
                "K" | "S" => {
                    if ground_name.as_deref() == Some(name) {
                        return Err(dup());
                    }
                    let i = idx.unwrap_or_else(|| {
                        names.push(name.to_string());
                        has.push((false, false));
                        names.len() - 1
                    });
                    let flag = if kind == "K" {
                        &mut has[i].0
                    } else {
                        &mut has[i].1
                    };
                    if *flag {
                        return Err(dup());
                    }
                    *flag = true;
                    if kind == "K" { Col::K(i) } else { Col::S(i) }
                }
                _ => {
                    return Err(cell_err(
                        header_line,
                        column,
                        h,
                        format!("unknown quantity `.{kind}`: use .K, .S or .R"),
                    ));
                }
            };
            cols.push(col);
        }
        if names.is_empty() {
            return Err(PigmentError::Shape {
                file: file_name.into(),
                what: "no pigment columns (`<name>.K`, `<name>.S`)".into(),
            });
        }
        if let Some(i) = has.iter().position(|&(k, s)| !(k && s)) {
            let missing = if has[i].0 { "S" } else { "K" };
            return Err(PigmentError::Shape {
                file: file_name.into(),
                what: format!(
                    "pigment `{}` has no `{}.{missing}` column",
                    names[i], names[i]
                ),
            });
        }
        let mut k = vec![[0.0; BANDS]; names.len()];
        let mut s = vec![[0.0; BANDS]; names.len()];
        let mut ground = [0.0; BANDS];
        let mut band = 0;
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != header.len() {
                return Err(cell_err(
                    line,
                    0,
                    row,
                    format!(
                        "expected {} fields (as the header), found {}",
                        header.len(),
                        fields.len()
                    ),
                ));
            }
            if band == BANDS {
                return Err(cell_err(
                    line,
                    1,
                    fields[0],
                    format!("more than {BANDS} bands: the table ends at 730 nm"),
                ));
            }
            let want = wavelength_nm(band);
            let nm = parse_number(fields[0]).map_err(|w| cell_err(line, 1, "wavelength_nm", w))?;
            if nm != want {
                return Err(cell_err(
                    line,
                    1,
                    "wavelength_nm",
                    format!(
                        "missing wavelength {want} nm (found {nm}): rows must be 380, 390, ..., 730 nm in order"
                    ),
                ));
            }
            for (j, col) in cols.iter().enumerate() {
                let column = j + 2;
                let what = |w: String| cell_err(line, column, header[j + 1], w);
                let v = parse_number(fields[j + 1]).map_err(what)?;
                match *col {
                    Col::K(_) | Col::S(_) if v < 0.0 => {
                        return Err(what(format!(
                            "negative {} ({v}); K and S are ≥ 0 (1/m)",
                            if matches!(col, Col::K(_)) { "K" } else { "S" }
                        )));
                    }
                    Col::K(i) => k[i][band] = v,
                    Col::S(i) => s[i][band] = v,
                    Col::Ground if !(0.0..=1.0).contains(&v) => {
                        return Err(what(format!("ground reflectance {v} outside [0, 1]")));
                    }
                    Col::Ground => ground[band] = v,
                }
            }
            band += 1;
        }
        if band < BANDS {
            return Err(PigmentError::Shape {
                file: file_name.into(),
                what: format!(
                    "missing wavelength {} nm: found {band} of the {BANDS} bands 380..730 nm",
                    wavelength_nm(band)
                ),
            });
        }
        let (ground, ground_name) = match ground_name {
            Some(g) => (ground, g),
            None => {
                let d = Self::default_set();
                (d.ground, d.ground_name)
            }
        };
        Ok(PigmentSet {
            names,
            k,
            s,
            ground,
            ground_name,
        })
    }

    /// The table as CSV in the format [`PigmentSet::parse_csv`] reads; numbers are written in
    /// their shortest round-trip form, so parsing the text gives back identical bits.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("wavelength_nm");
        for n in &self.names {
            out += &format!(",{n}.K,{n}.S");
        }
        out += &format!(",{}.R\n", self.ground_name);
        for b in 0..BANDS {
            out += &wavelength_nm(b).to_string();
            for i in 0..self.names.len() {
                out += &format!(",{},{}", self.k[i][b], self.s[i][b]);
            }
            out += &format!(",{}\n", self.ground[b]);
        }
        out
    }

    /// Number of pigments.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True for a set without pigments (only possible when built by hand).
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Index (channel) of a pigment name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Index of a pigment name, or an error naming it and listing the known pigments.
    pub fn require(&self, name: &str) -> Result<usize, PigmentError> {
        self.index(name)
            .ok_or_else(|| PigmentError::UnknownPigment {
                name: name.to_string(),
                known: self.names.join(", "),
            })
    }

    /// The pigments `names`, in that order (a stroke file's channel list), on the same ground.
    /// An unknown or repeated name is an error.
    pub fn subset<S: AsRef<str>>(&self, names: &[S]) -> Result<PigmentSet, PigmentError> {
        let mut out = PigmentSet {
            names: Vec::with_capacity(names.len()),
            k: Vec::with_capacity(names.len()),
            s: Vec::with_capacity(names.len()),
            ground: self.ground,
            ground_name: self.ground_name.clone(),
        };
        for name in names {
            let name = name.as_ref();
            let i = self.require(name)?;
            if out.index(name).is_some() {
                return Err(PigmentError::DuplicatePigment {
                    name: name.to_string(),
                });
            }
            out.names.push(name.to_string());
            out.k.push(self.k[i]);
            out.s.push(self.s[i]);
        }
        Ok(out)
    }

    /// Mixed K, S of concentrations `c` (channel order; see [`mix::mix_ks`]).
    pub fn mix(&self, c: &[f64]) -> (Spectrum, Spectrum) {
        mix::mix_ks(c, &self.k, &self.s)
    }

    /// Masstone R∞ of the mix `c`.
    pub fn masstone(&self, c: &[f64]) -> Spectrum {
        let (k, s) = self.mix(c);
        mix::masstone(&k, &s)
    }

    /// Body reflectance of a layer of the mix `c`, `h` metres thick, over this set's ground.
    pub fn layer(&self, c: &[f64], h: f64) -> Spectrum {
        let (k, s) = self.mix(c);
        mix::layer(&k, &s, h, &self.ground)
    }

    /// Concentration vector with `amount` of each named pigment (others 0).
    pub fn concentrations(&self, amounts: &[(&str, f64)]) -> Result<Vec<f64>, PigmentError> {
        let mut c = vec![0.0; self.len()];
        for (name, a) in amounts {
            c[self.require(name)?] += a;
        }
        Ok(c)
    }
}

/// A finite number, or a message saying what the text is instead.
fn parse_number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .parse()
        .map_err(|_| format!("not a number: `{text}`"))?;
    if v.is_nan() {
        return Err("NaN is not a value".into());
    }
    if v.is_infinite() {
        return Err(format!("infinite value `{text}`"));
    }
    Ok(v)
}
