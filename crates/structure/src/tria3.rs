//! The CTRIA3 flat shell: constant-strain membrane, the discrete Kirchhoff triangle for bending
//! (DKT: Batoz, Bathe & Ho, IJNME 15, 1980; thin plate, no transverse shear flexibility) and the
//! drilling penalty of the quadrilateral. Local DOFs per node: u, v, w, θx, θy, θz in the element frame.

use crate::elements::Dense;
use crate::quad4::{add_btdb, add_coupling, add_drilling, membrane_b, ShellSection};
use aeroflutter_model::coord::{cross, dot, norm, sub, Vec3};

/// The element frame (x along edge 1-2, z the normal) and the nodes' coordinates in it.
pub fn tria_frame(x: [Vec3; 3]) -> Option<([Vec3; 3], [[f64; 2]; 3])> {
    let n = cross(sub(x[1], x[0]), sub(x[2], x[0]));
    let nn = norm(n);
    let e12 = sub(x[1], x[0]);
    let l = norm(e12);
    if nn.is_nan() || nn == 0.0 || l == 0.0 {
        return None;
    }
    let ez = [n[0] / nn, n[1] / nn, n[2] / nn];
    let ex = [e12[0] / l, e12[1] / l, e12[2] / l];
    let ey = cross(ez, ex);
    let local = x.map(|xi| {
        let d = sub(xi, x[0]);
        [dot(d, ex), dot(d, ey)]
    });
    Some(([ex, ey, ez], local))
}

/// The DKT curvature matrix (3×9 over w, θx, θy of the three nodes) at area coordinates (ξ, η):
/// κ = B U with the derivatives of Batoz's Hx, Hy (1980, appendix).
fn dkt_b(xy: &[[f64; 2]; 3], xi: f64, eta: f64) -> [[f64; 9]; 3] {
    let x = |i: usize, j: usize| xy[i][0] - xy[j][0];
    let y = |i: usize, j: usize| xy[i][1] - xy[j][1];
    // Sides k = 4, 5, 6 join nodes 2-3, 3-1, 1-2.
    let sides = [(1, 2), (2, 0), (0, 1)];
    let (mut p, mut q, mut r, mut t) = ([0.0; 7], [0.0; 7], [0.0; 7], [0.0; 7]);
    for (k, &(i, j)) in sides.iter().enumerate() {
        let (xij, yij) = (x(i, j), y(i, j));
        let l2 = xij * xij + yij * yij;
        p[4 + k] = -6.0 * xij / l2;
        q[4 + k] = 3.0 * xij * yij / l2;
        r[4 + k] = 3.0 * yij * yij / l2;
        t[4 + k] = -6.0 * yij / l2;
    }
    let (a, b) = (1.0 - 2.0 * xi, 1.0 - 2.0 * eta);
    let hx_xi = [
        p[6] * a + (p[5] - p[6]) * eta,
        q[6] * a - (q[5] + q[6]) * eta,
        -4.0 + 6.0 * (xi + eta) + r[6] * a - eta * (r[5] + r[6]),
        -p[6] * a + eta * (p[4] + p[6]),
        q[6] * a - eta * (q[6] - q[4]),
        -2.0 + 6.0 * xi + r[6] * a + eta * (r[4] - r[6]),
        -eta * (p[5] + p[4]),
        eta * (q[4] - q[5]),
        -eta * (r[5] - r[4]),
    ];
    let hy_xi = [
        t[6] * a + eta * (t[5] - t[6]),
        1.0 + r[6] * a - eta * (r[5] + r[6]),
        -q[6] * a + eta * (q[5] + q[6]),
        -t[6] * a + eta * (t[4] + t[6]),
        -1.0 + r[6] * a + eta * (r[4] - r[6]),
        -q[6] * a - eta * (q[4] - q[6]),
        -eta * (t[4] + t[5]),
        eta * (r[4] - r[5]),
        -eta * (q[4] - q[5]),
    ];
    let hx_eta = [
        -p[5] * b - xi * (p[6] - p[5]),
        q[5] * b - xi * (q[5] + q[6]),
        -4.0 + 6.0 * (xi + eta) + r[5] * b - xi * (r[5] + r[6]),
        xi * (p[4] + p[6]),
        xi * (q[4] - q[6]),
        -xi * (r[6] - r[4]),
        p[5] * b - xi * (p[4] + p[5]),
        q[5] * b + xi * (q[4] - q[5]),
        -2.0 + 6.0 * eta + r[5] * b + xi * (r[4] - r[5]),
    ];
    let hy_eta = [
        -t[5] * b - xi * (t[6] - t[5]),
        1.0 + r[5] * b - xi * (r[5] + r[6]),
        -q[5] * b + xi * (q[5] + q[6]),
        xi * (t[4] + t[6]),
        xi * (r[4] - r[6]),
        -xi * (q[4] - q[6]),
        t[5] * b - xi * (t[4] + t[5]),
        -1.0 + r[5] * b + xi * (r[4] - r[5]),
        -q[5] * b - xi * (q[4] - q[5]),
    ];
    let two_a = x(2, 0) * y(0, 1) - x(0, 1) * y(2, 0);
    let (x31, x12, y31, y12) = (x(2, 0), x(0, 1), y(2, 0), y(0, 1));
    let mut bm = [[0.0; 9]; 3];
    for k in 0..9 {
        bm[0][k] = (y31 * hx_xi[k] + y12 * hx_eta[k]) / two_a;
        bm[1][k] = (-x31 * hy_xi[k] - x12 * hy_eta[k]) / two_a;
        bm[2][k] = (-x31 * hx_xi[k] - x12 * hx_eta[k] + y31 * hy_xi[k] + y12 * hy_eta[k]) / two_a;
    }
    bm
}

/// Stiffness (18×18, local DOFs) and area; None for a degenerate or inverted triangle.
pub fn tria3_stiffness(xy: &[[f64; 2]; 3], s: &ShellSection) -> Option<(Dense, f64)> {
    let g_r = [xy[1][0] - xy[0][0], xy[1][1] - xy[0][1]];
    let g_s = [xy[2][0] - xy[0][0], xy[2][1] - xy[0][1]];
    let det = g_r[0] * g_s[1] - g_r[1] * g_s[0];
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    let area = 0.5 * det;
    let inv = [[g_s[1] / det, -g_r[1] / det], [-g_s[0] / det, g_r[0] / det]];
    let (dn_dr, dn_ds) = ([-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]);
    let nx: Vec<f64> = (0..3)
        .map(|i| inv[0][0] * dn_dr[i] + inv[0][1] * dn_ds[i])
        .collect();
    let ny: Vec<f64> = (0..3)
        .map(|i| inv[1][0] * dn_dr[i] + inv[1][1] * dn_ds[i])
        .collect();
    let d = |node: usize, comp: usize| node * 6 + comp;
    let mut k = Dense::zeros(18);
    let bm = membrane_b::<18>(&nx, &ny);
    if let Some(a) = &s.a {
        add_btdb(&mut k, &bm, a, area);
    }
    if s.d.is_some() || s.b.is_some() {
        for &(xi, eta) in &[
            (1.0 / 6.0, 1.0 / 6.0),
            (2.0 / 3.0, 1.0 / 6.0),
            (1.0 / 6.0, 2.0 / 3.0),
        ] {
            let bk = dkt_b(xy, xi, eta);
            let mut b = [[0.0; 18]; 3];
            for r in 0..3 {
                for node in 0..3 {
                    // DKT DOFs per node: w, θx, θy → local components 2, 3, 4.
                    for (c, comp) in [2, 3, 4].into_iter().enumerate() {
                        b[r][d(node, comp)] = bk[r][node * 3 + c];
                    }
                }
            }
            if let Some(db) = &s.d {
                add_btdb(&mut k, &b, db, area / 3.0);
            }
            if let Some(c) = &s.b {
                add_coupling(&mut k, &bm, c, &b, area / 3.0);
            }
        }
    }
    if s.drill_et > 0.0 {
        add_drilling(&mut k, &nx, &ny, 1e-6 * s.drill_et * area);
    }
    Some((k, area))
}

/// Mass (18×18, local DOFs): lumped (a third at each node) or consistent (A/12 (1 + δij) per translation).
pub fn tria3_mass(area: f64, m_area: f64, coupled: bool) -> Dense {
    let mut mm = Dense::zeros(18);
    for a in 0..3 {
        for c in 0..3 {
            if coupled {
                for b in 0..3 {
                    let f = if a == b { 2.0 } else { 1.0 };
                    mm.add(a * 6 + c, b * 6 + c, m_area * area * f / 12.0);
                }
            } else {
                mm.add(a * 6 + c, a * 6 + c, m_area * area / 3.0);
            }
        }
    }
    mm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_body_motions_are_free_and_constant_curvature_is_exact() {
        let xy = [[0.0, 0.0], [1.0, 0.1], [0.3, 0.8]];
        let s =
            ShellSection::isotropic(0.01, Some((7e10, 0.3)), Some((7e10, 0.3, 1.0)), None, 27.0);
        let (k, _) = tria3_stiffness(&xy, &s).unwrap();
        let scale = k.a.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for m in 0..6 {
            let mut u = [0.0; 18];
            for (i, p) in xy.iter().enumerate() {
                let (x, y) = (p[0], p[1]);
                let v = match m {
                    0 => [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                    1 => [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                    2 => [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
                    3 => [0.0, 0.0, y, 1.0, 0.0, 0.0],
                    4 => [0.0, 0.0, -x, 0.0, 1.0, 0.0],
                    _ => [-y, x, 0.0, 0.0, 0.0, 1.0],
                };
                u[i * 6..i * 6 + 6].copy_from_slice(&v);
            }
            let f: f64 = (0..18)
                .map(|i| (0..18).map(|j| k.get(i, j) * u[j]).sum::<f64>().abs())
                .sum();
            assert!(f < 1e-9 * scale, "rigid motion {m}: {f}");
        }
        // w = x²/2: θx = w,y = 0, θy = −w,x = −x; the curvature βx,x = −w,xx = −1 at every point.
        let mut uw = [0.0; 9];
        for (i, p) in xy.iter().enumerate() {
            uw[i * 3] = 0.5 * p[0] * p[0];
            uw[i * 3 + 2] = -p[0];
        }
        for &(a, b) in &[(0.2, 0.3), (0.6, 0.1)] {
            let bk = dkt_b(&xy, a, b);
            let kappa: Vec<f64> = (0..3)
                .map(|r| (0..9).map(|c| bk[r][c] * uw[c]).sum())
                .collect();
            assert!(
                (kappa[0] + 1.0).abs() < 1e-9 && kappa[1].abs() < 1e-9 && kappa[2].abs() < 1e-9,
                "{kappa:?}"
            );
        }
    }
}
