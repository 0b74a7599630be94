//! The doublet lattice matrices of Nastran's formulation around AJJ (MSC Aeroelastic Analysis
//! User's Guide, § 2.3): each box j has a k-set point at the middle of its chord at mid-span with two
//! DOFs, the normal displacement z (T3) and the pitch θ (R2, nose up), so that
//! w_j/V = D1JK u_k + ik D2JK u_k (k = ωb/V), and the forces on the k-set are
//! P_k = q SKJ Δcp_j. Here, for box j at its k point:
//! the control point lies c/4 aft: z_c = z − (c/4) θ and ∂z/∂x = −θ, so D1JK[j, θ] = 1,
//! D2JK[j, z] = −1/b, D2JK[j, θ] = c/(4b); the pressure acts at the load point c/4 ahead:
//! SKJ[z, j] = A_j and SKJ[θ, j] = A_j c/4 (the nose-up moment about the k point).

use crate::panels::AeroBox;

/// SKJ (2n × n), D1JK and D2JK (n × 2n), row-major; `b` the reference semichord (REFC/2).
pub fn matrices(boxes: &[AeroBox], b: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = boxes.len();
    let mut skj = vec![0.0; 2 * n * n];
    let mut d1 = vec![0.0; n * 2 * n];
    let mut d2 = vec![0.0; n * 2 * n];
    for (j, bx) in boxes.iter().enumerate() {
        let c = bx.chord;
        skj[(2 * j) * n + j] = bx.area;
        skj[(2 * j + 1) * n + j] = bx.area * c / 4.0;
        d1[j * 2 * n + 2 * j + 1] = 1.0;
        d2[j * 2 * n + 2 * j] = -1.0 / b;
        d2[j * 2 * n + 2 * j + 1] = c / (4.0 * b);
    }
    (skj, d1, d2)
}
