//! The equations of motion of Micale and Poli, matrices (1) and (2), as polynomial
//! matrices in λ = d/dt. Their determinants are the characteristic
//! equations; expanding them here, independently of [`crate::quartic`],
//! is what proves Eqs. (3) and (4).

use stability::Poly;

use crate::system::{FlightCondition, MassProperties};

/// A square matrix whose entries are polynomials in λ.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyMatrix {
    /// Entries, row by row.
    pub rows: Vec<Vec<Poly>>,
}

impl PolyMatrix {
    /// Number of rows (and columns).
    pub fn size(&self) -> usize {
        self.rows.len()
    }

    /// The determinant, by cofactor expansion along the first row.
    ///
    /// Exponential in the size, which is at most 6 here; chosen because it
    /// shares nothing with the hand expansion it checks.
    pub fn determinant(&self) -> Poly {
        let columns: Vec<usize> = (0..self.size()).collect();
        self.minor(0, &columns)
    }

    /// Determinant of the sub-matrix of rows `row..` and the given columns.
    fn minor(&self, row: usize, columns: &[usize]) -> Poly {
        if columns.is_empty() {
            return Poly::constant(1.0);
        }
        let mut sum = Poly::constant(0.0);
        for (k, &col) in columns.iter().enumerate() {
            let entry = &self.rows[row][col];
            if entry.coeffs.iter().all(|&c| c == 0.0) {
                continue;
            }
            let rest: Vec<usize> = columns.iter().copied().filter(|&c| c != col).collect();
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            sum = sum.add(&entry.mul(&self.minor(row + 1, &rest)).scale(sign));
        }
        sum
    }
}

/// `c1 λ + c0`.
pub(crate) fn linear(c1: f64, c0: f64) -> Poly {
    Poly::new(vec![c1, c0])
}

/// `c2 λ²`.
pub(crate) fn quadratic(c2: f64) -> Poly {
    Poly::new(vec![c2, 0.0, 0.0])
}

/// A constant entry.
pub(crate) fn k(c: f64) -> Poly {
    Poly::constant(c)
}

/// Matrix (1), the longitudinal equations of motion, for unknowns
/// `(u, w, ΔT, θ, x', z')`, with the steady-state zeros `Xw = Zu = Mu = Z0 = 0`.
pub fn longitudinal_matrix(mass: &MassProperties, flight: &FlightCondition, l: f64) -> PolyMatrix {
    let f = flight;
    let m = mass.m;
    let a = l * f.sin_gamma;
    let h = l * f.cos_gamma;
    let (xw, zu, mu, z0) = (0.0, 0.0, 0.0, 0.0);
    PolyMatrix {
        rows: vec![
            vec![
                linear(m, -f.xu),
                k(-xw),
                k(-a / l),
                k(-z0),
                k(-f.x0 / a),
                k(0.0),
            ],
            vec![
                k(-zu),
                linear(m, -f.zw),
                k(h / l),
                linear(-m * f.u0, f.x0),
                k(0.0),
                k(-f.x0 / a),
            ],
            vec![
                k(mu),
                k(f.mw),
                k(0.0),
                quadratic(-mass.b_pitch),
                k(0.0),
                k(0.0),
            ],
            vec![k(-1.0), k(0.0), k(0.0), k(0.0), linear(1.0, 0.0), k(0.0)],
            vec![k(0.0), k(-1.0), k(0.0), k(f.u0), k(0.0), linear(1.0, 0.0)],
            vec![k(0.0), k(0.0), k(0.0), k(0.0), k(-a), k(h)],
        ],
    }
}

/// Matrix (2), the lateral equations of motion, for unknowns
/// `(v, ψ, φ, y')`, with the steady-state zeros `Lv = Z0 = 0`.
pub fn lateral_matrix(mass: &MassProperties, flight: &FlightCondition, l: f64) -> PolyMatrix {
    let f = flight;
    let m = mass.m;
    let a = l * f.sin_gamma;
    let (lv, z0) = (0.0, 0.0);
    let h = mass.h;
    PolyMatrix {
        rows: vec![
            vec![
                linear(m, -f.yv),
                linear(m * f.u0, -f.x0),
                k(z0),
                k(-f.x0 / a),
            ],
            vec![k(-lv), linear(-h, 0.0), quadratic(mass.a_roll), k(0.0)],
            vec![k(-f.nv), quadratic(mass.c_yaw), linear(h, 0.0), k(0.0)],
            vec![k(-1.0), k(-f.u0), k(0.0), linear(1.0, 0.0)],
        ],
    }
}
