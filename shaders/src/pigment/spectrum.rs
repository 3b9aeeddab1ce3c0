//! The spectral grid, the CIE 1931 2° observer and the illuminants (`docs/rendering.md` §2).
//!
//! Provenance of the tables (public factual data, reproduced at the 10 nm grid):
//! - Colour-matching functions x̄, ȳ, z̄: CIE 1931 standard colorimetric observer as
//!   tabulated in CIE 015:2018 *Colorimetry* and ISO/CIE 11664-1 (CIE S 014-1), the 5 nm
//!   table taken every 10 nm (the same values as CIE's 1 nm table at those wavelengths).
//! - D65: CIE standard illuminant D65, ISO/CIE 11664-2 (CIE S 014-2) / CIE 015:2018 tables.
//! - D50: CIE illuminant D50 as tabulated in CIE 015:2004 (three decimals).
//! - A: computed from Planck's law exactly as CIE 015:2018 eq. (3.1) defines it, see
//!   [`planck_a`].
//! - E: equal energy, 100 everywhere.

use super::PigmentError;

/// Number of spectral bands: 380, 390, …, 730 nm.
pub const BANDS: usize = 36;
/// First band centre (nm).
pub const LAMBDA_MIN_NM: f64 = 380.0;
/// Band spacing Δλ (nm).
pub const LAMBDA_STEP_NM: f64 = 10.0;

/// One value per band (reflectance, K or S in 1/m, or spectral power).
pub type Spectrum = [f64; BANDS];

/// Centre wavelength (nm) of band `i`: 380 + 10 i.
pub fn wavelength_nm(i: usize) -> f64 {
    LAMBDA_MIN_NM + LAMBDA_STEP_NM * i as f64
}

/// All band centres (nm).
pub fn wavelengths_nm() -> Spectrum {
    std::array::from_fn(wavelength_nm)
}

/// CIE 1931 2° x̄(λ) at the band centres.
#[rustfmt::skip]
pub const CIE_X: Spectrum = [
    0.001368, 0.004243, 0.014310, 0.043510, 0.134380, 0.283900, 0.348280, 0.336200, 0.290800,
    0.195360, 0.095640, 0.032010, 0.004900, 0.009300, 0.063270, 0.165500, 0.290400, 0.433450,
    0.594500, 0.762100, 0.916300, 1.026300, 1.062200, 1.002600, 0.854450, 0.642400, 0.447900,
    0.283500, 0.164900, 0.087400, 0.046770, 0.022700, 0.011359, 0.005790, 0.002899, 0.001440,
];
/// CIE 1931 2° ȳ(λ) at the band centres (the photopic luminosity function V(λ)).
#[rustfmt::skip]
pub const CIE_Y: Spectrum = [
    0.000039, 0.000120, 0.000396, 0.001210, 0.004000, 0.011600, 0.023000, 0.038000, 0.060000,
    0.090980, 0.139020, 0.208020, 0.323000, 0.503000, 0.710000, 0.862000, 0.954000, 0.994950,
    0.995000, 0.952000, 0.870000, 0.757000, 0.631000, 0.503000, 0.381000, 0.265000, 0.175000,
    0.107000, 0.061000, 0.032000, 0.017000, 0.008210, 0.004102, 0.002091, 0.001047, 0.000520,
];
/// CIE 1931 2° z̄(λ) at the band centres.
#[rustfmt::skip]
pub const CIE_Z: Spectrum = [
    0.006450, 0.020050, 0.067850, 0.207400, 0.645600, 1.385600, 1.747060, 1.772110, 1.669200,
    1.287640, 0.812950, 0.465180, 0.272000, 0.158200, 0.078250, 0.042160, 0.020300, 0.008750,
    0.003900, 0.002100, 0.001650, 0.001100, 0.000800, 0.000340, 0.000190, 0.000050, 0.000020,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
];

/// CIE standard illuminant D65, relative spectral power (100 at 560 nm).
#[rustfmt::skip]
pub const D65: Spectrum = [
    49.9755, 54.6482, 82.7549, 91.4860, 93.4318, 86.6823, 104.865, 117.008, 117.812,
    114.861, 115.923, 108.811, 109.354, 107.802, 104.790, 107.689, 104.405, 104.046,
    100.000, 96.3342, 95.7880, 88.6856, 90.0062, 89.5991, 87.6987, 83.2886, 83.6992,
    80.0268, 80.2146, 82.2778, 78.2842, 69.7213, 71.6091, 74.3490, 61.6040, 69.8856,
];
/// CIE illuminant D50, relative spectral power (100 at 560 nm).
#[rustfmt::skip]
pub const D50: Spectrum = [
    24.488, 29.871, 49.308, 56.513, 60.034, 57.818, 74.825, 87.247, 90.612,
    91.368, 95.109, 91.963, 95.724, 96.613, 97.129, 102.099, 100.755, 102.317,
    100.000, 97.735, 98.918, 93.499, 97.688, 99.269, 99.042, 95.722, 98.857,
    95.667, 98.190, 103.003, 99.133, 87.381, 91.604, 92.889, 76.854, 86.511,
];

/// Second radiation constant as written in CIE's definition of illuminant A (m·K).
///
/// CIE A is "a Planckian radiator of 2856 K" on today's temperature scale (c₂ = 1.4388·10⁻²
/// m·K); its *defining formula* keeps the 1931 pair c₂ = 1.435·10⁻² m·K, T = 2848 K, whose
/// ratio c₂/T differs by 0.016 %. Using the modern pair shifts S_A by 0.07 % at 380 nm; we
/// follow the definition so the values match CIE's table to its 6 digits.
pub const C2_A_M_K: f64 = 1.435e-2;
/// Temperature in CIE's defining formula of illuminant A (K); 2856 K on ITS-90.
pub const T_A_K: f64 = 2848.0;

/// Relative spectral power of CIE illuminant A at wavelength `nm` (Planck's law,
/// CIE 015:2018 eq. (3.1)): `100 (560/λ)⁵ (e^(c₂/(560 nm·T)) − 1) / (e^(c₂/(λT)) − 1)`.
pub fn planck_a(nm: f64) -> f64 {
    let x = |l_nm: f64| (C2_A_M_K / (l_nm * 1e-9 * T_A_K)).exp_m1();
    100.0 * (560.0 / nm).powi(5) * x(560.0) / x(nm)
}

/// CIE illuminant A sampled at the band centres.
pub fn illuminant_a() -> Spectrum {
    std::array::from_fn(|i| planck_a(wavelength_nm(i)))
}

/// The illuminants of `docs/rendering.md` §2. Default: D65.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Illuminant {
    /// CIE D65, average daylight (~6504 K); the sRGB white.
    #[default]
    D65,
    /// CIE D50, horizon daylight (~5003 K), the graphic-arts viewing standard.
    D50,
    /// CIE A, incandescent tungsten (Planck, 2856 K).
    A,
    /// Equal energy (CIE E).
    E,
}

impl Illuminant {
    /// Every illuminant, in the order of [`Illuminant::NAMES`].
    pub const ALL: [Illuminant; 4] = [
        Illuminant::D65,
        Illuminant::D50,
        Illuminant::A,
        Illuminant::E,
    ];
    /// The names [`Illuminant::from_name`] accepts.
    pub const NAMES: [&'static str; 4] = ["d65", "d50", "a", "e"];

    /// Parse `d65`, `d50`, `a` or `e` (case-insensitive); anything else is an error that
    /// lists the valid names.
    pub fn from_name(name: &str) -> Result<Self, PigmentError> {
        let lower = name.trim().to_ascii_lowercase();
        Self::NAMES
            .iter()
            .position(|n| *n == lower)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| PigmentError::UnknownIlluminant {
                name: name.to_string(),
            })
    }

    /// The lower-case name, as accepted by [`Illuminant::from_name`].
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|i| *i == self).unwrap_or(0)]
    }

    /// Relative spectral power distribution at the band centres.
    pub fn spd(self) -> Spectrum {
        match self {
            Illuminant::D65 => D65,
            Illuminant::D50 => D50,
            Illuminant::A => illuminant_a(),
            Illuminant::E => [100.0; BANDS],
        }
    }
}

impl std::str::FromStr for Illuminant {
    type Err = PigmentError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::from_name(s)
    }
}

impl std::fmt::Display for Illuminant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_380_to_730() {
        assert_eq!(wavelength_nm(0), 380.0);
        assert_eq!(wavelength_nm(BANDS - 1), 730.0);
    }

    #[test]
    fn illuminant_a_matches_cie_table() {
        // CIE 015 Table T.1 values of S_A, to the table's 6 significant digits.
        for (nm, want) in [
            (380.0, 9.7951),
            (450.0, 33.0859),
            (560.0, 100.0),
            (730.0, 216.12),
        ] {
            let got = planck_a(nm);
            assert!(
                (got - want).abs() / want < 5e-6,
                "A({nm}) = {got}, CIE {want}"
            );
        }
    }

    #[test]
    fn illuminant_names_round_trip_and_errors_list_valid_names() {
        for ill in Illuminant::ALL {
            assert_eq!(Illuminant::from_name(ill.name()).unwrap(), ill);
        }
        assert_eq!(Illuminant::from_name("D65").unwrap(), Illuminant::D65);
        let msg = Illuminant::from_name("f2").unwrap_err().to_string();
        assert!(
            msg.contains("f2") && msg.contains("d65, d50, a, e"),
            "{msg}"
        );
    }

    #[test]
    fn tabulated_spds_are_normalised_at_560() {
        for ill in Illuminant::ALL {
            assert!((ill.spd()[18] - 100.0).abs() < 1e-9, "{ill}");
        }
    }
}
