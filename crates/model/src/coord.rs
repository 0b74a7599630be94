//! Coordinate systems: rectangular, cylindrical (r, θ, z) and spherical (r, θ, φ), angles in degrees.

use serde::Serialize;

pub type Vec3 = [f64; 3];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum CoordKind {
    Rectangular,
    Cylindrical,
    Spherical,
}

/// A coordinate system resolved to the basic system: its origin and unit axes (rows) in basic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoordSys {
    pub cid: i32,
    pub kind: CoordKind,
    pub origin: Vec3,
    /// Rows: the unit x, y and z axes in basic.
    pub axes: [Vec3; 3],
}

pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

fn unit(a: Vec3) -> Option<Vec3> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

impl CoordSys {
    pub fn basic() -> CoordSys {
        CoordSys {
            cid: 0,
            kind: CoordKind::Rectangular,
            origin: [0.0; 3],
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    /// The system with origin A, z-axis towards B and xz-plane through C (points in basic):
    /// z = (B − A)/|B − A|, y = z × (C − A)/|…|, x = y × z (MSC QRG, CORD2R).
    /// None when the points do not define a system (coincident or collinear).
    pub fn from_points(cid: i32, kind: CoordKind, a: Vec3, b: Vec3, c: Vec3) -> Option<CoordSys> {
        let z = unit(sub(b, a))?;
        let ac = sub(c, a);
        let y = cross(z, ac);
        // Collinear within round-off: |z × AC| tiny relative to |AC|.
        if norm(y) <= 1e-10 * norm(ac) {
            return None;
        }
        let y = unit(y)?;
        let x = cross(y, z);
        Some(CoordSys {
            cid,
            kind,
            origin: a,
            axes: [x, y, z],
        })
    }

    /// Local coordinates (as written on a GRID in this system) → rectangular components in this system.
    pub fn local_to_rect(&self, p: Vec3) -> Vec3 {
        match self.kind {
            CoordKind::Rectangular => p,
            CoordKind::Cylindrical => {
                let t = p[1].to_radians();
                [p[0] * t.cos(), p[0] * t.sin(), p[2]]
            }
            CoordKind::Spherical => {
                let (t, f) = (p[1].to_radians(), p[2].to_radians());
                [
                    p[0] * t.sin() * f.cos(),
                    p[0] * t.sin() * f.sin(),
                    p[0] * t.cos(),
                ]
            }
        }
    }

    /// Local coordinates → basic.
    pub fn to_basic(&self, p: Vec3) -> Vec3 {
        let r = self.local_to_rect(p);
        let mut out = self.origin;
        for (i, ax) in self.axes.iter().enumerate() {
            for k in 0..3 {
                out[k] += r[i] * ax[k];
            }
        }
        out
    }

    /// Basic → rectangular components in this system.
    pub fn rect_from_basic(&self, x: Vec3) -> Vec3 {
        let d = sub(x, self.origin);
        [
            dot(d, self.axes[0]),
            dot(d, self.axes[1]),
            dot(d, self.axes[2]),
        ]
    }

    /// The displacement directions of this system at a point (given in basic), as unit rows in basic:
    /// (x, y, z), (r, θ, z) or (r, θ, φ).
    pub fn axes_at(&self, x: Vec3) -> [Vec3; 3] {
        let [ex, ey, ez] = self.axes;
        let comb = |a: f64, u: Vec3, b: f64, v: Vec3, c: f64, w: Vec3| {
            [
                a * u[0] + b * v[0] + c * w[0],
                a * u[1] + b * v[1] + c * w[1],
                a * u[2] + b * v[2] + c * w[2],
            ]
        };
        let r = self.rect_from_basic(x);
        match self.kind {
            CoordKind::Rectangular => self.axes,
            CoordKind::Cylindrical => {
                let t = r[1].atan2(r[0]);
                let (s, c) = t.sin_cos();
                [
                    comb(c, ex, s, ey, 0.0, ez),
                    comb(-s, ex, c, ey, 0.0, ez),
                    ez,
                ]
            }
            CoordKind::Spherical => {
                let rho = norm(r);
                let th = if rho > 0.0 {
                    (r[2] / rho).clamp(-1.0, 1.0).acos()
                } else {
                    0.0
                };
                let ph = r[1].atan2(r[0]);
                let (st, ct) = th.sin_cos();
                let (sp, cp) = ph.sin_cos();
                let er = comb(st * cp, ex, st * sp, ey, ct, ez);
                let et = comb(ct * cp, ex, ct * sp, ey, -st, ez);
                let ep = comb(-sp, ex, cp, ey, 0.0, ez);
                [er, et, ep]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12)
    }

    #[test]
    fn cylindrical_and_spherical_points() {
        let c = CoordSys::from_points(
            1,
            CoordKind::Cylindrical,
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 1.0],
            [2.0, 0.0, 0.0],
        )
        .unwrap();
        assert!(close(c.to_basic([2.0, 90.0, 3.0]), [1.0, 2.0, 3.0]));
        let s = CoordSys::from_points(
            2,
            CoordKind::Spherical,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
        )
        .unwrap();
        assert!(close(s.to_basic([2.0, 90.0, 90.0]), [0.0, 2.0, 0.0]));
        let ax = c.axes_at([1.0, 2.0, 0.0]);
        assert!(close(ax[0], [0.0, 1.0, 0.0]));
        assert!(close(ax[1], [-1.0, 0.0, 0.0]));
    }

    #[test]
    fn swept_system_of_pt145() {
        // CORD2R 1: A = 0, B = (0,0,1), C = (.96593, -.25882, 0): x is swept back by 15 degrees.
        let c = CoordSys::from_points(
            1,
            CoordKind::Rectangular,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [0.96593, -0.25882, 0.0],
        )
        .unwrap();
        let p = c.to_basic([0.0, 5.72, 0.0]);
        assert!((p[0] - 5.72 * 0.25882).abs() < 1e-4 && (p[1] - 5.72 * 0.96593).abs() < 1e-4);
        assert!(CoordSys::from_points(
            3,
            CoordKind::Rectangular,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 2.0]
        )
        .is_none());
    }
}
