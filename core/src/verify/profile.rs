//! Steady film profiles down an incline (docs/verification.md, film cases) for any viscosity
//! law, by integrating du/dy = s(τ(y)) with τ(y) = G(h − y) and s the engineering shear rate that
//! solves τ = μ(γ̇) s, where γ̇ = √2 s is the paper's shear rate of a simple shear
//! (docs/method.md §3). Used for Carreau–Yasuda (no closed form) and checked against the
//! closed forms for Newtonian and Beverly–Tanner (q = 1) films.

use crate::rheology::ViscosityLaw;

/// Engineering shear rate s ≥ 0 with μ(√2 s)·s = τ (bisection; stress is monotone in s for
/// the laws used here).
pub fn shear_rate_for_stress(law: &ViscosityLaw, tau: f64) -> f64 {
    if tau <= 0.0 {
        return 0.0;
    }
    let stress = |s: f64| law.viscosity(std::f64::consts::SQRT_2 * s) * s;
    let mut hi = 1.0;
    while stress(hi) < tau {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if stress(mid) < tau {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// u(y) on `samples + 1` equally spaced heights from 0 to h (trapezoid rule on a fine grid).
pub fn film_profile(law: &ViscosityLaw, g: f64, h: f64, samples: usize) -> Vec<f64> {
    let dy = h / samples as f64;
    let rate: Vec<f64> = (0..=samples)
        .map(|k| shear_rate_for_stress(law, g * (h - k as f64 * dy)))
        .collect();
    let mut u = vec![0.0; samples + 1];
    for k in 1..=samples {
        u[k] = u[k - 1] + 0.5 * dy * (rate[k - 1] + rate[k]);
    }
    u
}

/// Linear interpolation in a profile from [`film_profile`].
pub fn interpolate(profile: &[f64], h: f64, y: f64) -> f64 {
    let n = profile.len() - 1;
    let t = (y / h).clamp(0.0, 1.0) * n as f64;
    let k = (t.floor() as usize).min(n - 1);
    let f = t - k as f64;
    profile[k] * (1.0 - f) + profile[k + 1] * f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newtonian_profile_matches_nusselt() {
        let (g, h, mu) = (4905.0, 0.01, 20.0);
        let p = film_profile(&ViscosityLaw::Newtonian { mu }, g, h, 4000);
        for (k, &u) in p.iter().enumerate() {
            let y = h * k as f64 / 4000.0;
            let exact = g / mu * (h * y - y * y / 2.0);
            assert!((u - exact).abs() <= 1e-6 * (g * h * h / mu), "y={y}");
        }
    }

    #[test]
    fn bingham_profile_matches_beverly_tanner_closed_form() {
        // The closed form of docs/verification.md (film-bingham) with the engineering
        // critical rate s_c = γ̇c/√2 and the engineering yield stress τ0/√2 (q = 1).
        let (g, h, mu0, mu_inf) = (4905.0, 0.01, 200.0, 10.0);
        let sc = g * h / 2.0 / mu0;
        let gamma_c = std::f64::consts::SQRT_2 * sc;
        let law = ViscosityLaw::Bingham {
            mu0,
            mu_inf,
            gamma_c,
            q: 1.0,
            tau0: None,
        };
        let p = film_profile(&law, g, h, 8000);
        let tau0 = sc * (mu0 - mu_inf);
        let yc = h - mu0 * sc / g;
        let lower = |y: f64| (g * (h * y - y * y / 2.0) - tau0 * y) / mu_inf;
        let scale = lower(yc);
        for (k, &u) in p.iter().enumerate() {
            let y = h * k as f64 / 8000.0;
            let exact = if y <= yc {
                lower(y)
            } else {
                lower(yc) + g / mu0 * ((h * y - y * y / 2.0) - (h * yc - yc * yc / 2.0))
            };
            assert!((u - exact).abs() <= 1e-5 * scale, "y={y}: {u} vs {exact}");
        }
    }
}
