//! The kernel of the subsonic oscillating lifting surface: Landahl's planar and nonplanar parts
//! K1, K2 with the integrals I1, I2 of Laschka's exponential approximation (Rodden, Giesing &
//! Kalman 1971; Blair 1992, §§ 8–9).

use num_complex::Complex64 as C;

/// Laschka's 11 coefficients: 1 − u/√(1+u²) ≈ Σ aₙ e^(−n c u), c = 0.372 (Blair 1992, p. 89).
const A: [f64; 11] = [
    0.241_861_98,
    -2.791_802_7,
    24.991_079,
    -111.591_96,
    271.435_49,
    -305.752_88,
    -41.183_630,
    545.985_37,
    -644.781_55,
    328.727_55,
    -64.279_511,
];
const CL: f64 = 0.372;

/// Desmarais's 12 coefficients: 1 − u/√(1+u²) ≈ Σ aₙ e^(−pₙ u), pₙ = b 2ⁿ, b = 0.009054814793
/// (Desmarais 1982), used with the quartic numerator (Rodden, Taylor & McIntosh 1998).
const AD: [f64; 12] = [
    0.000_319_759_140,
    -0.000_055_461_471,
    0.002_726_074_362,
    0.005_749_551_566,
    0.031_455_895_072,
    0.106_031_126_212,
    0.406_838_011_567,
    0.798_112_357_155,
    -0.417_749_229_098,
    0.077_480_713_894,
    -0.012_677_284_771,
    0.001_787_032_960,
];
const BD: f64 = 0.009_054_814_793;

/// The exponential fit of 1 − u/√(1+u²) used for I1 and I2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fit {
    /// Laschka's 11 terms, with the parabolic numerator (Albano & Rodden 1969).
    Laschka,
    /// Desmarais's 12 terms, with the quartic numerator (Rodden, Taylor & McIntosh 1998).
    Desmarais,
}

/// I1 = ∫_u^∞ e^(−iku)/(1+u²)^(3/2) du and I2 = ∫_u^∞ e^(−iku)/(1+u²)^(5/2) du for u ≥ 0, by
/// parts from f(u) = 1 − u/√(1+u²) ≈ Σ aₙ e^(−ncu): I1 = e^(−iku)[f − ik S1],
/// 3 I2 = 2 I1 − e^(−iku) u/(1+u²)^(3/2) + ik e^(−iku) [u f + S1 − ik S2],
/// S1 = Σ aₙ e^(−ncu)/pₙ, S2 = Σ aₙ e^(−ncu)(u/pₙ + 1/pₙ²), pₙ = nc + ik.
fn integrals_positive(u: f64, k: f64, fit: Fit) -> (C, C) {
    let ik = C::new(0.0, k);
    let (mut s1, mut s2) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    let mut term = |a: f64, e: f64, pn: f64| {
        let e = a * e;
        // 1/(pₙ + ik) = (pₙ − ik)/(pₙ² + k²).
        let d = pn * pn + k * k;
        let inv = C::new(pn / d, -k / d);
        s1 += e * inv;
        s2 += e * (u * inv + inv * inv);
    };
    match fit {
        Fit::Laschka => {
            // e^(−ncu) = (e^(−cu))ⁿ: one exponential for the eleven terms.
            let base = (-CL * u).exp();
            let mut pow = 1.0;
            for (n, a) in A.iter().enumerate() {
                pow *= base;
                term(*a, pow, (n as f64 + 1.0) * CL);
            }
        }
        Fit::Desmarais => {
            // e^(−b 2ⁿ u): each the square of the one before.
            let mut pow = (-2.0 * BD * u).exp();
            let mut pn = 2.0 * BD;
            for a in AD {
                term(a, pow, pn);
                pow *= pow;
                pn *= 2.0;
            }
        }
    }
    let q = (1.0 + u * u).sqrt();
    let f = 1.0 - u / q;
    let phase = C::new(0.0, -k * u).exp();
    let i1 = phase * (f - ik * s1);
    let i2 = (2.0 * i1 - phase * (u / (q * q * q)) + ik * phase * (u * f + s1 - ik * s2)) / 3.0;
    (i1, i2)
}

/// I1 and I2 for any u: for u < 0, I(u) = 2 Re I(0) − conj I(−u) (the integrands are even).
pub fn integrals(u: f64, k: f64, fit: Fit) -> (C, C) {
    if u >= 0.0 {
        return integrals_positive(u, k, fit);
    }
    let (a1, a2) = integrals_positive(0.0, k, fit);
    let (b1, b2) = integrals_positive(-u, k, fit);
    (2.0 * a1.re - b1.conj(), 2.0 * a2.re - b2.conj())
}

/// Landahl's kernel numerators at the offset (x0, r1) from a doublet, Mach M, ω/V = `kr` (per
/// length): K1 e^(−iωx0/V) and K2 e^(−iωx0/V), and their steady values K10, K20.
/// K1 = −I1 − (M r1/R) e^(−ik1u1)/√(1+u1²),
/// K2 = 3 I2 + ik1 (M² r1²/R²) e^(−ik1u1)/√(1+u1²)
///      + (M r1/R) [(1+u1²) β² r1²/R² + 2 + M r1 u1/R] e^(−ik1u1)/(1+u1²)^(3/2),
/// with β² = 1 − M², R = √(x0² + β² r1²), k1 = ω r1/V, u1 = (M R − x0)/(β² r1).
pub fn numerators(x0: f64, r1: f64, mach: f64, kr: f64, fit: Fit) -> (C, C, f64, f64) {
    numerators_with(x0, r1, mach, kr, true, fit)
}

/// [`numerators`], skipping K2 (returned as zero) when `nonplanar` is false.
pub fn numerators_with(
    x0: f64,
    r1: f64,
    mach: f64,
    kr: f64,
    nonplanar: bool,
    fit: Fit,
) -> (C, C, f64, f64) {
    let b2 = 1.0 - mach * mach;
    let r = (x0 * x0 + b2 * r1 * r1).sqrt();
    let k10 = -1.0 - x0 / r;
    let k20 = 2.0 + (x0 / r) * (2.0 + b2 * r1 * r1 / (r * r));
    if r1 <= 1e-12 * r.max(1e-300) {
        // On the line of the doublet: the limits for r1 → 0 (u1 → ±∞).
        let (k1, k2) = if x0 > 0.0 {
            (C::new(-2.0, 0.0), C::new(4.0, 0.0))
        } else {
            (C::new(0.0, 0.0), C::new(0.0, 0.0))
        };
        let shift = C::new(0.0, -kr * x0).exp();
        return (k1 * shift, k2 * shift, k10, k20);
    }
    let k1r = kr * r1;
    let u1 = (mach * r - x0) / (b2 * r1);
    let (i1, i2) = integrals(u1, k1r, fit);
    let q2 = 1.0 + u1 * u1;
    let q = q2.sqrt();
    let e = C::new(0.0, -k1r * u1).exp();
    let mr = mach * r1 / r;
    let k1 = -i1 - mr * e / q;
    let shift = C::new(0.0, -kr * x0).exp();
    if !nonplanar {
        return (k1 * shift, C::new(0.0, 0.0), k10, k20);
    }
    let k2 = 3.0 * i2
        + C::new(0.0, k1r) * (mr * mr) * e / q
        + mr * (q2 * b2 * r1 * r1 / (r * r) + 2.0 + mach * r1 * u1 / r) * e / (q2 * q);
    (k1 * shift, k2 * shift, k10, k20)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_u^∞ e^(−iks)/(1+s²)^p ds by substitution s = u + t/(1 − t) and Gauss–Legendre.
    fn quad(u: f64, k: f64, p: f64) -> C {
        let n = 4000;
        let mut sum = C::new(0.0, 0.0);
        for i in 0..n {
            let t = (i as f64 + 0.5) / n as f64;
            let s = u + t / (1.0 - t);
            let ds = 1.0 / ((1.0 - t) * (1.0 - t)) / n as f64;
            sum += C::new(0.0, -k * s).exp() / (1.0 + s * s).powf(p) * ds;
        }
        sum
    }

    #[test]
    fn laschka_and_desmarais_integrals_against_quadrature() {
        for &(u, k) in &[
            (0.0, 0.0),
            (0.3, 0.5),
            (2.0, 1.5),
            (-1.2, 0.8),
            (5.0, 0.1),
            (-4.0, 2.0),
        ] {
            let (q1, q2) = (quad(u, k, 1.5), quad(u, k, 2.5));
            // Desmarais's fit is the closer one.
            let (d1, d2) = integrals(u, k, Fit::Desmarais);
            assert!(
                (d1 - q1).norm() < 2e-4 && (d2 - q2).norm() < 5e-4,
                "Desmarais ({u}, {k}): {d1} {d2} vs {q1} {q2}"
            );
            let (i1, i2) = integrals(u, k, Fit::Laschka);
            // Laschka's fit of f is good to 4e-4; I2, which also integrates u·f, to a few 1e-3
            // (the same approximation as Nastran's; Rodden, Giesing & Kalman 1971, eq. A.8).
            assert!((i1 - q1).norm() < 2e-3, "I1({u}, {k}) = {i1} vs {q1}");
            assert!((i2 - q2).norm() < 5e-3, "I2({u}, {k}) = {i2} vs {q2}");
        }
    }

    #[test]
    fn steady_limit_of_the_kernel() {
        for &(x0, r1, m) in &[(0.3, 0.2, 0.0), (-0.5, 0.7, 0.5), (2.0, 0.1, 0.8)] {
            let (k1, k2, k10, k20) = numerators(x0, r1, m, 0.0, Fit::Laschka);
            // The Laschka fit limits the agreement to its accuracy.
            assert!(
                (k1.re - k10).abs() < 2e-3 && k1.im.abs() < 1e-12,
                "{k1} vs {k10}"
            );
            assert!(
                (k2.re - k20).abs() < 6e-3 && k2.im.abs() < 1e-12,
                "{k2} vs {k20}"
            );
        }
    }
}
