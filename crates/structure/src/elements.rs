//! Element stiffness and mass matrices, in the displacement coordinate systems (CD) of their grids.

use aeroflutter_model::coord::{cross, norm, sub, Vec3};

/// A dense square matrix stored by rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Dense {
    pub n: usize,
    pub a: Vec<f64>,
}

impl Dense {
    pub fn zeros(n: usize) -> Dense {
        Dense {
            n,
            a: vec![0.0; n * n],
        }
    }
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.a[i * self.n + j] += v;
    }
    /// Bᵀ A B for a square B of the same size.
    pub fn congruence(&self, b: &Dense) -> Dense {
        let n = self.n;
        let mut ab = Dense::zeros(n);
        for i in 0..n {
            for k in 0..n {
                let aik = self.get(i, k);
                if aik != 0.0 {
                    for j in 0..n {
                        ab.a[i * n + j] += aik * b.get(k, j);
                    }
                }
            }
        }
        let mut out = Dense::zeros(n);
        for k in 0..n {
            for i in 0..n {
                let bki = b.get(k, i);
                if bki != 0.0 {
                    for j in 0..n {
                        out.a[i * n + j] += bki * ab.get(k, j);
                    }
                }
            }
        }
        out
    }
}

/// The skew matrix S(w) with S(w) θ = w × θ.
fn skew(w: Vec3) -> [[f64; 3]; 3] {
    [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]]
}

/// The 6×6 transformation from a grid's CD components (u, θ) to the basic components of a point
/// rigidly attached at offset `w` (basic): u_p = u + θ × w = u − S(w) θ, θ_p = θ.
pub fn grid_to_point(cd_axes: &[Vec3; 3], w: Vec3) -> [[f64; 6]; 6] {
    // u_basic = Cᵀ u_cd, with the rows of C the CD axes in basic.
    let mut ct = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            ct[i][j] = cd_axes[j][i];
        }
    }
    let s = skew(w);
    let mut t = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = ct[i][j];
            t[i + 3][j + 3] = ct[i][j];
            // −S(w) Cᵀ θ_cd
            let mut v = 0.0;
            for k in 0..3 {
                v -= s[i][k] * ct[k][j];
            }
            t[i][j + 3] = v;
        }
    }
    t
}

/// The CD components (u, θ) of a grid at offset `r` (basic) from a point whose rigid motion is
/// (u, θ) in basic: u_g = C (u + θ × r), θ_g = C θ, C the CD axes as rows.
pub fn rigid_motion_at(cd_axes: &[Vec3; 3], r: Vec3) -> [[f64; 6]; 6] {
    const BASIC: [Vec3; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let t = grid_to_point(&BASIC, r);
    let mut out = [[0.0; 6]; 6];
    for blk in 0..2 {
        for i in 0..3 {
            for j in 0..6 {
                out[blk * 3 + i][j] = (0..3).map(|k| cd_axes[i][k] * t[blk * 3 + k][j]).sum();
            }
        }
    }
    out
}

/// Section and material data of a line element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    pub e: f64,
    pub g: f64,
    pub a: f64,
    /// Bending in plane 1 (element x–y plane).
    pub i1: f64,
    /// Bending in plane 2 (element x–z plane).
    pub i2: f64,
    pub j: f64,
    /// Shear area factors of planes 1 and 2; `None`: no transverse shear flexibility.
    pub k1: Option<f64>,
    pub k2: Option<f64>,
    /// Mass per unit length: ρA + NSM (before WTMASS).
    pub mass_per_length: f64,
}

/// The element frame of a line element from its end points and orientation vector (basic):
/// x from A to B, y in the plane of x and v, z = x × y. None if degenerate.
pub fn beam_frame(xa: Vec3, xb: Vec3, v: Vec3) -> Option<(f64, [Vec3; 3])> {
    let d = sub(xb, xa);
    let l = norm(d);
    if l.is_nan() || l <= 0.0 {
        return None;
    }
    let ex = [d[0] / l, d[1] / l, d[2] / l];
    let z = cross(ex, v);
    let nz = norm(z);
    if nz.is_nan() || nz <= 1e-10 * norm(v) {
        return None;
    }
    let ez = [z[0] / nz, z[1] / nz, z[2] / nz];
    let ey = cross(ez, ex);
    Some((l, [ex, ey, ez]))
}

/// Local 12×12 stiffness of a beam, DOFs (u, v, w, θx, θy, θz) at A then B: axial, torsion, and
/// bending in both planes with transverse shear flexibility φ = 12EI/(kGAL²) (Przemieniecki, §5.6).
pub fn beam_stiffness_local(s: &BeamSection, l: f64) -> Dense {
    let mut k = Dense::zeros(12);
    let mut put = |i: usize, j: usize, v: f64| {
        k.add(i, j, v);
        if i != j {
            k.add(j, i, v);
        }
    };
    let ea = s.e * s.a / l;
    put(0, 0, ea);
    put(6, 6, ea);
    put(0, 6, -ea);
    let gj = s.g * s.j / l;
    put(3, 3, gj);
    put(9, 9, gj);
    put(3, 9, -gj);
    let phi = |i: f64, kf: Option<f64>| match kf {
        Some(kf) if kf > 0.0 && s.g > 0.0 && s.a > 0.0 => 12.0 * s.e * i / (kf * s.g * s.a * l * l),
        _ => 0.0,
    };
    // Plane 1: v (1, 7) and θz (5, 11).
    let (p, c) = (phi(s.i1, s.k1), s.e * s.i1 / (l * l * l));
    let c = c / (1.0 + p);
    put(1, 1, 12.0 * c);
    put(7, 7, 12.0 * c);
    put(1, 7, -12.0 * c);
    put(1, 5, 6.0 * l * c);
    put(1, 11, 6.0 * l * c);
    put(7, 5, -6.0 * l * c);
    put(7, 11, -6.0 * l * c);
    put(5, 5, (4.0 + p) * l * l * c);
    put(11, 11, (4.0 + p) * l * l * c);
    put(5, 11, (2.0 - p) * l * l * c);
    // Plane 2: w (2, 8) and θy (4, 10); a positive θy turns w negative.
    let (p, c) = (phi(s.i2, s.k2), s.e * s.i2 / (l * l * l));
    let c = c / (1.0 + p);
    put(2, 2, 12.0 * c);
    put(8, 8, 12.0 * c);
    put(2, 8, -12.0 * c);
    put(2, 4, -6.0 * l * c);
    put(2, 10, -6.0 * l * c);
    put(8, 4, 6.0 * l * c);
    put(8, 10, 6.0 * l * c);
    put(4, 4, (4.0 + p) * l * l * c);
    put(10, 10, (4.0 + p) * l * l * c);
    put(4, 10, (2.0 - p) * l * l * c);
    k
}

/// Local 12×12 mass of a beam of mass `m` and torsional inertia `i_polar` per length: lumped (half
/// of each at either end: translations and twist) or coupled (the consistent matrices of linear
/// axial/torsion and cubic bending shape functions, Przemieniecki §11.3, without rotary inertia).
pub fn beam_mass_local(m: f64, i_polar: f64, l: f64, coupled: bool) -> Dense {
    let mut ms = Dense::zeros(12);
    if !coupled {
        for i in [0, 1, 2, 6, 7, 8] {
            ms.add(i, i, 0.5 * m * l);
        }
        ms.add(3, 3, 0.5 * i_polar * l);
        ms.add(9, 9, 0.5 * i_polar * l);
        return ms;
    }
    let mut put = |i: usize, j: usize, v: f64| {
        ms.add(i, j, v);
        if i != j {
            ms.add(j, i, v);
        }
    };
    let a = m * l / 6.0;
    put(0, 0, 2.0 * a);
    put(6, 6, 2.0 * a);
    put(0, 6, a);
    let t = i_polar * l / 6.0;
    put(3, 3, 2.0 * t);
    put(9, 9, 2.0 * t);
    put(3, 9, t);
    let c = m * l / 420.0;
    // Plane 1: v (1, 7), θz (5, 11).
    put(1, 1, 156.0 * c);
    put(7, 7, 156.0 * c);
    put(1, 7, 54.0 * c);
    put(1, 5, 22.0 * l * c);
    put(1, 11, -13.0 * l * c);
    put(7, 5, 13.0 * l * c);
    put(7, 11, -22.0 * l * c);
    put(5, 5, 4.0 * l * l * c);
    put(11, 11, 4.0 * l * l * c);
    put(5, 11, -3.0 * l * l * c);
    // Plane 2: w (2, 8), θy (4, 10), with the signs of θy = −dw/dx.
    put(2, 2, 156.0 * c);
    put(8, 8, 156.0 * c);
    put(2, 8, 54.0 * c);
    put(2, 4, -22.0 * l * c);
    put(2, 10, 13.0 * l * c);
    put(8, 4, -13.0 * l * c);
    put(8, 10, 22.0 * l * c);
    put(4, 4, 4.0 * l * l * c);
    put(10, 10, 4.0 * l * l * c);
    put(4, 10, -3.0 * l * l * c);
    ms
}

/// The 12×12 transformation from the grids' CD components to a beam's local DOFs.
pub fn beam_transform(frame: &[Vec3; 3], cd: [&[Vec3; 3]; 2], offsets: [Vec3; 2]) -> Dense {
    element_transform(frame, &cd, &offsets)
}

/// The 6n×6n transformation from the CD components of an element's n grids to its local DOFs:
/// local = blockdiag(R, R) · (grid → offset point) for each node, R the element frame (rows).
pub fn element_transform(frame: &[Vec3; 3], cd: &[&[Vec3; 3]], offsets: &[Vec3]) -> Dense {
    let n = cd.len();
    let mut a = Dense::zeros(6 * n);
    for node in 0..n {
        let t = grid_to_point(cd[node], offsets[node]);
        for blk in 0..2 {
            for i in 0..3 {
                for j in 0..6 {
                    let mut v = 0.0;
                    for k in 0..3 {
                        v += frame[i][k] * t[blk * 3 + k][j];
                    }
                    a.a[(node * 6 + blk * 3 + i) * 6 * n + node * 6 + j] = v;
                }
            }
        }
    }
    a
}

/// Mass of a concentrated mass with CG offset `r` (basic) and inertia `i_cg` about the CG (basic),
/// as a 6×6 matrix in the grid's CD components: M = Tᵀ diag(m I, I_cg) T with T = grid → CG.
pub fn point_mass(m: f64, i_cg: [[f64; 3]; 3], r: Vec3, cd: &[Vec3; 3]) -> [[f64; 6]; 6] {
    let t = grid_to_point(cd, r);
    let mut d = [[0.0; 6]; 6];
    for i in 0..3 {
        d[i][i] = m;
        for j in 0..3 {
            d[3 + i][3 + j] = i_cg[i][j];
        }
    }
    let mut out = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            let mut v = 0.0;
            for k in 0..6 {
                for l in 0..6 {
                    v += t[k][i] * d[k][l] * t[l][j];
                }
            }
            out[i][j] = v;
        }
    }
    out
}

/// Rotates a 3×3 tensor given in a frame with rows `axes` (in basic) to basic: Aᵀ I A.
pub fn tensor_to_basic(i: [[f64; 3]; 3], axes: &[Vec3; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for p in 0..3 {
        for q in 0..3 {
            let mut v = 0.0;
            for k in 0..3 {
                for l in 0..3 {
                    v += axes[k][p] * i[k][l] * axes[l][q];
                }
            }
            out[p][q] = v;
        }
    }
    out
}

/// A vector given in a frame with rows `axes` → basic.
pub fn vector_to_basic(v: Vec3, axes: &[Vec3; 3]) -> Vec3 {
    let mut out = [0.0; 3];
    for (k, ax) in axes.iter().enumerate() {
        for i in 0..3 {
            out[i] += v[k] * ax[i];
        }
    }
    out
}

/// The 12×12 local transformation from the shear-centre axis to the neutral axis at (n1, n2)
/// (element y, z) of each end, u_n = u + θ × r with r = (0, n1, n2): the axial DOF only
/// (u_n = u + n2 θy − n1 θz), or, `rigid`, all three translations (for the mass at the centroid).
pub fn neutral_axis_transform(n: [[f64; 2]; 2], rigid: bool) -> Dense {
    let mut t = Dense::zeros(12);
    for i in 0..12 {
        t.a[i * 12 + i] = 1.0;
    }
    for (end, [n1, n2]) in n.iter().enumerate() {
        let o = 6 * end;
        t.a[o * 12 + o + 4] = *n2;
        t.a[o * 12 + o + 5] = -*n1;
        if rigid {
            t.a[(o + 1) * 12 + o + 3] = -*n2;
            t.a[(o + 2) * 12 + o + 3] = *n1;
        }
    }
    t
}

/// The section of a beam at a station x/L (0 at end A, 1 at end B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub x: f64,
    pub a: f64,
    pub i1: f64,
    pub i2: f64,
    pub i12: f64,
    pub j: f64,
    /// Mass per length, ρA + NSM.
    pub m: f64,
    /// Torsional mass inertia per length, ρ(I1 + I2).
    pub ip: f64,
}

/// The section at x/L, linear between the stations.
fn station_at(st: &[Station], x: f64) -> Station {
    let k = st
        .windows(2)
        .position(|w| x <= w[1].x)
        .unwrap_or(st.len().saturating_sub(2));
    let (a, b) = (&st[k], &st[(k + 1).min(st.len() - 1)]);
    let t = if b.x > a.x {
        ((x - a.x) / (b.x - a.x)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |p: f64, q: f64| p + t * (q - p);
    Station {
        x,
        a: lerp(a.a, b.a),
        i1: lerp(a.i1, b.i1),
        i2: lerp(a.i2, b.i2),
        i12: lerp(a.i12, b.i12),
        j: lerp(a.j, b.j),
        m: lerp(a.m, b.m),
        ip: lerp(a.ip, b.ip),
    }
}

/// Gauss–Legendre points and weights on [0, 1], 8 per station interval.
fn quadrature(st: &[Station]) -> Vec<(f64, f64)> {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let mut breaks: Vec<f64> = st.iter().map(|s| s.x.clamp(0.0, 1.0)).collect();
    breaks.push(0.0);
    breaks.push(1.0);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let mut q = Vec::new();
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        for k in 0..4 {
            q.push((c - h * X[k], h * W[k]));
            q.push((c + h * X[k], h * W[k]));
        }
    }
    q
}

/// Local 12×12 stiffness of a beam whose section varies along it (and may have I12), by the
/// flexibility of the cantilever clamped at A: F_B = ∫ Φᵀ C Φ dx, K_BB = F_B⁻¹, and equilibrium
/// for end A (Przemieniecki, §6.2). Bending M = E [[I2, −I12], [−I12, I1]] κ; transverse shear
/// from k1, k2 unless I12 ≠ 0 anywhere (then rigid, as in Nastran). None if F_B is singular.
pub fn beam_stiffness_varying(
    e: f64,
    g: f64,
    k1: Option<f64>,
    k2: Option<f64>,
    st: &[Station],
    l: f64,
) -> Option<Dense> {
    let any_i12 = st.iter().any(|s| s.i12 != 0.0);
    let mut f = [[0.0f64; 6]; 6];
    for (xi, w) in quadrature(st) {
        let s = station_at(st, xi);
        let mut c = [[0.0f64; 6]; 6];
        c[0][0] = 1.0 / (e * s.a);
        let shear = |k: Option<f64>| match k {
            Some(k) if k > 0.0 && g > 0.0 && !any_i12 => 1.0 / (k * g * s.a),
            _ => 0.0,
        };
        c[1][1] = shear(k1);
        c[2][2] = shear(k2);
        c[3][3] = 1.0 / (g * s.j);
        let det = s.i1 * s.i2 - s.i12 * s.i12;
        // Inverse of E [[I2, −I12], [−I12, I1]].
        c[4][4] = s.i1 / (e * det);
        c[5][5] = s.i2 / (e * det);
        c[4][5] = s.i12 / (e * det);
        c[5][4] = c[4][5];
        // Φ: section resultants (N, Vy, Vz, Mx, My, Mz) from the tip loads at B.
        let a = (1.0 - xi) * l;
        let mut phi = [[0.0f64; 6]; 6];
        for d in 0..6 {
            phi[d][d] = 1.0;
        }
        phi[4][2] = -a;
        phi[5][1] = a;
        for p in 0..6 {
            for q in 0..6 {
                let mut v = 0.0;
                for r in 0..6 {
                    for t in 0..6 {
                        v += phi[r][p] * c[r][t] * phi[t][q];
                    }
                }
                f[p][q] += v * w * l;
            }
        }
    }
    let kbb = invert6(f)?;
    // Γ: u_B = Γ u_A for a rigid motion, u_B = u_A + θ_A × (L e_x).
    let mut gam = [[0.0f64; 6]; 6];
    for d in 0..6 {
        gam[d][d] = 1.0;
    }
    gam[1][5] = l;
    gam[2][4] = -l;
    let mut k = Dense::zeros(12);
    for p in 0..6 {
        for q in 0..6 {
            let kg: f64 = (0..6).map(|r| kbb[p][r] * gam[r][q]).sum();
            let gk: f64 = (0..6).map(|r| gam[r][p] * kbb[r][q]).sum();
            let gkg: f64 = (0..6)
                .map(|r| gam[r][p] * (0..6).map(|t| kbb[r][t] * gam[t][q]).sum::<f64>())
                .sum();
            k.a[(6 + p) * 12 + 6 + q] = kbb[p][q];
            k.a[(6 + p) * 12 + q] = -kg;
            k.a[p * 12 + 6 + q] = -gk;
            k.a[p * 12 + q] = gkg;
        }
    }
    Some(k)
}

/// The inverse of a symmetric positive definite 6×6 matrix (Gauss–Jordan); None if singular.
fn invert6(a: [[f64; 6]; 6]) -> Option<[[f64; 6]; 6]> {
    let mut m = a;
    let mut inv = [[0.0f64; 6]; 6];
    for d in 0..6 {
        inv[d][d] = 1.0;
    }
    let scale = (0..6).map(|i| a[i][i].abs()).fold(0.0, f64::max);
    for c in 0..6 {
        let p = (c..6).max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs()))?;
        if !(m[p][c].abs() > 1e-300 && m[p][c].abs() > 1e-14 * scale) {
            return None;
        }
        m.swap(c, p);
        inv.swap(c, p);
        let d = m[c][c];
        for q in 0..6 {
            m[c][q] /= d;
            inv[c][q] /= d;
        }
        for r in 0..6 {
            if r != c {
                let f = m[r][c];
                for q in 0..6 {
                    m[r][q] -= f * m[c][q];
                    inv[r][q] -= f * inv[c][q];
                }
            }
        }
    }
    Some(inv)
}

/// Local 12×12 mass of a beam whose mass per length varies: lumped (∫ m N dx at each end, which
/// keeps the first moment, in translations and twist) or coupled (∫ Nᵀ m N dx with linear axial
/// and torsion and cubic bending shape functions).
pub fn beam_mass_varying(st: &[Station], l: f64, coupled: bool) -> Dense {
    let mut ms = Dense::zeros(12);
    for (xi, w) in quadrature(st) {
        let s = station_at(st, xi);
        let dx = w * l;
        let (na, nb) = (1.0 - xi, xi);
        if !coupled {
            for (o, n) in [(0, na), (6, nb)] {
                for d in 0..3 {
                    ms.add(o + d, o + d, s.m * n * dx);
                }
                ms.add(o + 3, o + 3, s.ip * n * dx);
            }
            continue;
        }
        // Hermite cubics: v = h1 v_A + h2 L θz_A + h3 v_B + h4 L θz_B; w likewise with −θy.
        let h = [
            1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
            l * (xi - 2.0 * xi * xi + xi.powi(3)),
            3.0 * xi * xi - 2.0 * xi.powi(3),
            l * (-xi * xi + xi.powi(3)),
        ];
        let mut rows: Vec<[f64; 12]> = Vec::new();
        let mut u = [0.0; 12];
        u[0] = na;
        u[6] = nb;
        let mut t = [0.0; 12];
        t[3] = na;
        t[9] = nb;
        let mut v = [0.0; 12];
        v[1] = h[0];
        v[5] = h[1];
        v[7] = h[2];
        v[11] = h[3];
        let mut wz = [0.0; 12];
        wz[2] = h[0];
        wz[4] = -h[1];
        wz[8] = h[2];
        wz[10] = -h[3];
        rows.push(u);
        rows.push(v);
        rows.push(wz);
        for r in &rows {
            for p in 0..12 {
                if r[p] == 0.0 {
                    continue;
                }
                for q in 0..12 {
                    if r[q] != 0.0 {
                        ms.add(p, q, s.m * r[p] * r[q] * dx);
                    }
                }
            }
        }
        for p in [3, 9] {
            for q in [3, 9] {
                ms.add(p, q, s.ip * t[p] * t[q] * dx);
            }
        }
    }
    ms
}

/// Static condensation of the released DOFs `r` (pin flags): K' = K_kk − K_kr K_rr⁻¹ K_rk, with
/// zero rows and columns for `r`. None when K_rr is singular (a released rigid-body motion).
pub fn release(k: &Dense, r: &[usize]) -> Option<Dense> {
    let n = k.n;
    let m = r.len();
    // K_rr⁻¹ K_rk by Gaussian elimination with partial pivoting on [K_rr | K_r·].
    let mut a: Vec<Vec<f64>> = r
        .iter()
        .map(|&i| r.iter().map(|&j| k.get(i, j)).collect())
        .collect();
    let mut rhs: Vec<Vec<f64>> = r
        .iter()
        .map(|&i| (0..n).map(|j| k.get(i, j)).collect())
        .collect();
    let scale = (0..n).map(|i| k.get(i, i).abs()).fold(0.0, f64::max);
    for c in 0..m {
        let p = (c..m).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))?;
        if a[p][c].abs() <= 1e-10 * scale {
            return None;
        }
        a.swap(c, p);
        rhs.swap(c, p);
        for row in 0..m {
            if row != c {
                let f = a[row][c] / a[c][c];
                for q in 0..m {
                    a[row][q] -= f * a[c][q];
                }
                for q in 0..n {
                    rhs[row][q] -= f * rhs[c][q];
                }
            }
        }
    }
    for c in 0..m {
        let d = a[c][c];
        for q in 0..n {
            rhs[c][q] /= d;
        }
    }
    let mut out = k.clone();
    for i in 0..n {
        for j in 0..n {
            let v: f64 = (0..m).map(|c| k.get(i, r[c]) * rhs[c][j]).sum();
            out.a[i * n + j] -= v;
        }
    }
    for &i in r {
        for j in 0..n {
            out.a[i * n + j] = 0.0;
            out.a[j * n + i] = 0.0;
        }
    }
    Some(out)
}

/// Dense solve for the unit tests of the element matrices.
#[cfg(test)]
pub(crate) fn tests_solve(a: Vec<Vec<f64>>, b: Vec<f64>) -> Vec<f64> {
    tests::solve(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASIC: [Vec3; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    /// A beam section with shear flexibility in both planes.
    fn test_section() -> BeamSection {
        BeamSection {
            e: 7e10,
            g: 2.7e10,
            a: 1e-3,
            i1: 2e-7,
            i2: 3e-7,
            j: 1e-7,
            k1: Some(0.8),
            k2: Some(0.9),
            mass_per_length: 2.7,
        }
    }

    fn sym(m: &Dense) -> bool {
        (0..m.n).all(|i| {
            (0..m.n).all(|j| (m.get(i, j) - m.get(j, i)).abs() <= 1e-12 * (1.0 + m.get(i, j).abs()))
        })
    }

    #[test]
    fn beam_matrices_are_symmetric_and_rigid_motions_cost_nothing() {
        let s = test_section();
        // Offsets: the element runs between the offset points, not the grids.
        let (wa, wb) = ([0.1, 0.0, 0.0], [0.0, -0.2, 0.05]);
        let (l, frame) =
            beam_frame(wa, [1.0 + wb[0], 2.0 + wb[1], 0.5 + wb[2]], [0.0, 0.0, 1.0]).unwrap();
        let kl = beam_stiffness_local(&s, l);
        let a = beam_transform(&frame, [&BASIC, &BASIC], [wa, wb]);
        let k = kl.congruence(&a);
        assert!(sym(&k));
        // Six rigid-body motions of the two grids (translations and small rotations about the origin).
        let xg = [[0.0, 0.0, 0.0], [1.0, 2.0, 0.5]];
        for mode in 0..6 {
            let mut u = [0.0; 12];
            for (g, x) in xg.iter().enumerate() {
                if mode < 3 {
                    u[g * 6 + mode] = 1.0;
                } else {
                    let mut th = [0.0; 3];
                    th[mode - 3] = 1.0;
                    let t = cross(th, *x);
                    for i in 0..3 {
                        u[g * 6 + i] = t[i];
                        u[g * 6 + 3 + i] = th[i];
                    }
                }
            }
            let f: f64 = (0..12)
                .map(|i| (0..12).map(|j| k.get(i, j) * u[j]).sum::<f64>().abs())
                .sum();
            assert!(f < 1e-3 * s.e * s.a, "mode {mode}: residual force {f}");
        }
        let m = beam_mass_local(2.7, 0.0, l, true).congruence(&a);
        assert!(sym(&m));
        // The consistent mass carries the element's mass in each translation.
        let total: f64 = (0..12)
            .step_by(6)
            .flat_map(|i| (0..12).step_by(6).map(move |j| (i, j)))
            .map(|(i, j)| m.get(i, j))
            .sum();
        assert!((total - 2.7 * l).abs() < 1e-9, "{total}");
    }

    #[test]
    fn point_mass_offset_gives_parallel_axis_inertia() {
        let m = point_mass(2.0, [[0.0; 3]; 3], [0.0, 0.0, 3.0], &BASIC);
        // Rotation about x: m r² = 18; coupling of y-translation and x-rotation: −m z = −6.
        assert!(
            (m[3][3] - 18.0).abs() < 1e-12
                && (m[4][4] - 18.0).abs() < 1e-12
                && m[5][5].abs() < 1e-12
        );
        assert!((m[1][3] + 6.0).abs() < 1e-12 && (m[0][4] - 6.0).abs() < 1e-12);
    }

    pub(crate) fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
        let n = b.len();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
                .unwrap();
            a.swap(c, p);
            b.swap(c, p);
            for r in c + 1..n {
                let f = a[r][c] / a[c][c];
                for k in c..n {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
        let mut x = vec![0.0; n];
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
            x[r] = (b[r] - s) / a[r][r];
        }
        x
    }

    #[test]
    fn neutral_axis_offset_bends_about_the_neutral_axis() {
        // A cantilever (end A clamped) whose neutral axis lies n2 from the shear-centre axis in
        // element z, loaded at B by a moment about y: no axial force at the neutral axis, so
        // u_B = −n2 θy and θy = M L / (E I2); a force along x adds the moment P·n2.
        let (l, n2) = (2.0, 0.05);
        let s = BeamSection {
            e: 7e10,
            g: 2.7e10,
            a: 1e-3,
            i1: 2e-7,
            i2: 3e-7,
            j: 1e-7,
            k1: None,
            k2: None,
            mass_per_length: 2.7,
        };
        let t = neutral_axis_transform([[0.0, n2], [0.0, n2]], false);
        let k = beam_stiffness_local(&s, l).congruence(&t);
        assert!(sym(&k));
        let kbb: Vec<Vec<f64>> = (6..12)
            .map(|i| (6..12).map(|j| k.get(i, j)).collect())
            .collect();
        let m = 1e3;
        let x = solve(kbb.clone(), vec![0.0, 0.0, 0.0, 0.0, m, 0.0]);
        let theta = m * l / (s.e * s.i2);
        assert!((x[4] - theta).abs() < 1e-9 * theta, "{} {theta}", x[4]);
        assert!((x[0] + n2 * x[4]).abs() < 1e-9 * theta * n2);
        let p = 1e4;
        let x = solve(kbb, vec![p, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let theta = -p * n2 * l / (s.e * s.i2);
        assert!(
            (x[4] - theta).abs() < 1e-9 * theta.abs(),
            "{} {theta}",
            x[4]
        );
        let u = p * l / (s.e * s.a) - n2 * theta;
        assert!((x[0] - u).abs() < 1e-9 * u);
        // The mass sits at the neutral axis: twist inertia gains m n2² and couples with w.
        let mm = beam_mass_local(2.7, 0.4, l, false)
            .congruence(&neutral_axis_transform([[0.0, n2], [0.0, n2]], true));
        assert!((mm.get(3, 3) - 0.5 * l * (0.4 + 2.7 * n2 * n2)).abs() < 1e-12);
        assert!((mm.get(1, 3) + 0.5 * l * 2.7 * n2).abs() < 1e-12);
        assert!((mm.get(0, 0) - 0.5 * l * 2.7).abs() < 1e-12);
    }

    #[test]
    fn pin_flags_release_end_moments() {
        let s = BeamSection {
            e: 7e10,
            g: 2.7e10,
            a: 1e-3,
            i1: 2e-7,
            i2: 3e-7,
            j: 1e-7,
            k1: None,
            k2: None,
            mass_per_length: 0.0,
        };
        let l = 1.5;
        let k = beam_stiffness_local(&s, l);
        // PB = 6: the tip of a cantilever clamped at A carries no moment, lateral stiffness 3EI/L³.
        let kb = release(&k, &[11]).unwrap();
        let c = s.e * s.i1 / l.powi(3);
        assert!(
            (kb.get(7, 7) - 3.0 * c).abs() < 1e-9 * c,
            "{}",
            kb.get(7, 7)
        );
        assert!((0..12).all(|j| kb.get(11, j) == 0.0));
        // PA = PB = 6: a link with no lateral stiffness in plane 1, the rest untouched.
        let kab = release(&k, &[5, 11]).unwrap();
        assert!(kab.get(1, 1).abs() < 1e-9 * c && kab.get(1, 7).abs() < 1e-9 * c);
        assert!((kab.get(2, 2) - k.get(2, 2)).abs() < 1e-9 * k.get(2, 2));
        assert!((kab.get(0, 0) - s.e * s.a / l).abs() < 1e-6);
        // Releasing the twist at both ends leaves the twist free: refused.
        assert!(release(&k, &[3, 9]).is_none());
    }

    #[test]
    fn varying_section_element_reduces_to_the_uniform_one() {
        let s = test_section();
        let l = 0.7;
        let st = |x: f64| Station {
            x,
            a: s.a,
            i1: s.i1,
            i2: s.i2,
            i12: 0.0,
            j: s.j,
            m: 2.7,
            ip: 0.02,
        };
        let kv = beam_stiffness_varying(s.e, s.g, s.k1, s.k2, &[st(0.0), st(1.0)], l).unwrap();
        let ku = beam_stiffness_local(&s, l);
        let scale = ku.a.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for (a, b) in kv.a.iter().zip(&ku.a) {
            assert!((a - b).abs() < 1e-9 * scale, "{a} vs {b}");
        }
        for coupled in [false, true] {
            let mv = beam_mass_varying(&[st(0.0), st(1.0)], l, coupled);
            let mu = beam_mass_local(2.7, 0.02, l, coupled);
            for (a, b) in mv.a.iter().zip(&mu.a) {
                assert!((a - b).abs() < 1e-12, "coupled {coupled}: {a} vs {b}");
            }
        }
        // A width-tapered cantilever (A and I linear, ratio 2 to 1): the tip deflection under a
        // tip load, ∫ (L − x)² / (E I(x)) dx in closed form.
        let (i0, i1) = (2e-7, 1e-7);
        let tap = [
            Station {
                x: 0.0,
                i1: i0,
                ..st(0.0)
            },
            Station {
                x: 1.0,
                i1,
                ..st(1.0)
            },
        ];
        let k = beam_stiffness_varying(s.e, s.g, None, None, &tap, l).unwrap();
        let kbb: Vec<Vec<f64>> = (6..12)
            .map(|i| (6..12).map(|j| k.get(i, j)).collect())
            .collect();
        let x = solve(kbb, vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        // I(x) = i0 (1 − c x / L), c = 1 − i1/i0: ∫0^L (L − x)²/(E i0 (1 − c x/L)) dx.
        let c = 1.0 - i1 / i0;
        // ∫0^1 (1 − ξ)² / (1 − c ξ) dξ = [(1 − q²)/2 − 2q(1 − q) + q² ln(1/q)] / c³, q = 1 − c.
        let q = 1.0 - c;
        let integral = ((1.0 - q * q) / 2.0 - 2.0 * q * (1.0 - q) - q * q * q.ln()) / c.powi(3);
        let exact = l.powi(3) / (s.e * i0) * integral;
        assert!((x[1] - exact).abs() < 1e-9 * exact, "{} vs {exact}", x[1]);
    }
}
