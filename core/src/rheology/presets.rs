//! Built-in materials: [`preset`], [`preset_names`] and [`try_preset`].

use super::{Behaviour, Material, RheologyError, ViscosityLaw};

// ---------------------------------------------------------------------------------------------
// Presets
// ---------------------------------------------------------------------------------------------

const PRESET_NAMES: &[&str] = &[
    "mayonnaise",
    "toothpaste",
    "cylinder-paint",
    "pizza-cheese",
    "brush-paint",
    "water-like",
    "honey",
];

/// Names accepted by [`preset`].
pub fn preset_names() -> &'static [&'static str] {
    PRESET_NAMES
}

/// Built-in materials.
///
/// The five paper materials (§10) use the **self-consistent** parameters: μ0 and μ∞ swapped
/// relative to the printed values, and the brush paint's n = 4 read as n = 0.4 (see the module
/// docs' table and docs/method.md §3). Shear rates are in the paper's convention (its
/// parameters were used with its own γ̇), so no conversion is applied. The paper gives no
/// densities; values are typical ones (1000 kg/m³ where nothing better is known).
///
/// * `mayonnaise` — Bingham μ0 = 1e3, μ∞ = 1, γ̇c = 1, q = 2; ρ ≈ 920 kg/m³ (oil-in-water
///   emulsion, mostly oil).
/// * `toothpaste` — Bingham μ0 = 2e3, μ∞ = 1, γ̇c = 20, q = 1 (τ0 = 20·1999, exactly
///   continuous); ρ ≈ 1300 kg/m³.
/// * `cylinder-paint` — Carreau–Yasuda μ0 = 20, μ∞ = 0.2, Λ = 0.05, α = 0.8, n = 0.2; thinning.
/// * `pizza-cheese` — Carreau–Yasuda μ0 = 4, μ∞ = 2, Λ = 1, α = 1, n = 0.4; thinning. Viscous
///   part only: the paper's cheese is also elastic with μe = 1.2e3 and β = 2 (§3, §6, §10),
///   which belong to the elasticity model, not to this record.
/// * `brush-paint` — Carreau–Yasuda μ0 = 40, μ∞ = 2, Λ = 1, α = 1, n = 0.4; thinning.
/// * `water-like` — Newtonian 1e-3 Pa·s, ρ = 998 kg/m³ (water at 20 °C).
/// * `honey` — Newtonian 1.0 Pa·s, ρ = 1420 kg/m³: warm honey; room-temperature honey is
///   several Pa·s.
pub fn preset(name: &str) -> Option<Material> {
    let m = match name {
        "mayonnaise" => Material::new(
            name,
            920.0,
            ViscosityLaw::Bingham {
                mu0: 1.0e3,
                mu_inf: 1.0,
                gamma_c: 1.0,
                q: 2.0,
                tau0: None,
            },
        )
        .with_behaviour(Behaviour::Plastic),
        "toothpaste" => Material::new(
            name,
            1300.0,
            ViscosityLaw::Bingham {
                mu0: 2.0e3,
                mu_inf: 1.0,
                gamma_c: 20.0,
                q: 1.0,
                tau0: None,
            },
        )
        .with_behaviour(Behaviour::Plastic),
        "cylinder-paint" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 20.0,
                mu_inf: 0.2,
                lambda: 0.05,
                alpha: 0.8,
                n: 0.2,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "pizza-cheese" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 4.0,
                mu_inf: 2.0,
                lambda: 1.0,
                alpha: 1.0,
                n: 0.4,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "brush-paint" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 40.0,
                mu_inf: 2.0,
                lambda: 1.0,
                alpha: 1.0,
                n: 0.4,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "water-like" => Material::new(name, 998.0, ViscosityLaw::Newtonian { mu: 1.0e-3 })
            .with_behaviour(Behaviour::Newtonian),
        "honey" => Material::new(name, 1420.0, ViscosityLaw::Newtonian { mu: 1.0 })
            .with_behaviour(Behaviour::Newtonian),
        _ => return None,
    };
    Some(m)
}

/// Like [`preset`], but an unknown name is an error listing the valid names.
pub fn try_preset(name: &str) -> Result<Material, RheologyError> {
    preset(name).ok_or_else(|| RheologyError::UnknownPreset {
        name: name.to_string(),
        known: PRESET_NAMES.join(", "),
    })
}
