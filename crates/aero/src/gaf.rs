//! Generalized aerodynamic forces Q_hh(M, k): for each mode s, the normalwash of its motion at the
//! control points, w_j/V = −(∂z/∂x + i (ω/V) z) (the surface z e^(iωt) moving in the flow), the
//! pressures Δcp = AJJ⁻¹ w/V, and their work on each mode r at the load points:
//! Q_rs = Σ_j z_r(load_j) Δcp_j(s) A_j, so that the aerodynamic force is q Q_hh u_h (Nastran's sign:
//! the flutter equation reads M p² + K − q Q_hh = 0).

use crate::dlm::Matrix;
use crate::panels::AeroBox;
use faer::prelude::Solve;
use faer::Mat;
use num_complex::Complex64 as C;

/// One mode's motion on the boxes: normal displacement at each box's load point, and the
/// displacement and slope ∂z/∂x at its control point.
#[derive(Debug, Clone, Default)]
pub struct ModeOnBoxes {
    pub z_load: Vec<f64>,
    pub z_control: Vec<f64>,
    pub slope_control: Vec<f64>,
}

/// Q_hh (modes × modes, row-major) at ω/V = `kr` from AJJ at that frequency.
pub fn qhh(boxes: &[AeroBox], modes: &[ModeOnBoxes], a: &Matrix, kr: f64) -> Vec<C> {
    let n = a.n;
    let h = modes.len();
    let m = Mat::<C>::from_fn(n, n, |i, j| a.get(i, j));
    let lu = m.partial_piv_lu();
    let w = Mat::<C>::from_fn(n, h, |j, s| {
        -C::new(modes[s].slope_control[j], kr * modes[s].z_control[j])
    });
    let dcp = lu.solve(&w);
    let mut q = vec![C::new(0.0, 0.0); h * h];
    for r in 0..h {
        for s in 0..h {
            q[r * h + s] = (0..n)
                .map(|j| modes[r].z_load[j] * boxes[j].area * dcp[(j, s)])
                .sum();
        }
    }
    q
}
