//! Polynomials, Routh–Hurwitz stability and stability margins.
//!
//! A characteristic polynomial is stored with the convention of Micale and
//! Poli (1973),
//! highest power first: `a0 λⁿ + a1 λⁿ⁻¹ + … + an` is `[a0, a1, …, an]`.
//!
//! It is *Hurwitz* (asymptotically stable) when every root has `Re λ < 0`.
//! With `a0 > 0` that holds iff every leading principal minor `Δk` of the
//! `n × n` Hurwitz matrix `H[i][j] = a_{2j−i+1}` (0-based, zero outside
//! `0…n`) is positive ([`hurwitz_minors`]), or equally iff the first column
//! of the Routh array is positive ([`is_hurwitz`]). For the quartic, their
//! Eq. (5): every `ai > 0` and
//!
//! `Δ3 = a3(a1a2 − a0a3) − a1²a4 > 0` ([`quartic_delta3`]).
//!
//! Margins, each positive exactly when stable and unchanged when the
//! polynomial is multiplied by a positive constant:
//! - `hurwitz` ([`hurwitz_margin`]): `η = min Δk/(a1⋯ak)` over the
//!   Liénard–Chipart minors `k = n−1, n−3, …`; for the quartic
//!   `η = Δ3/(a1a2a3) = 1 − a0a3/(a1a2) − a1a4/(a2a3)` ([`quartic_eta`]).
//!   `−∞` when some `ai ≤ 0`. Also unchanged by `λ → sλ`.
//! - `decay_rate` ([`decay_rate`]): `σ = −max Re λ`, in 1/s. All roots have
//!   `Re λ ≤ −σ`, i.e. `p(λ − σ')` is Hurwitz for every `σ' < σ`
//!   ([`Poly::shift`]).
//! - `damping` ([`min_damping`]): `ζ = min −Re λ/|λ|` over the roots,
//!   which come from the companion matrix ([`roots()`]).
//!
//! ```
//! use slungwheel_stability::{Poly, decay_rate, hurwitz_margin, is_hurwitz, quartic_delta3};
//!
//! // (λ + 1)(λ + 2)(λ² + λ + 4): stable, the slowest mode decays as e^(−t/2).
//! let p = Poly::new(vec![1.0, 3.0, 2.0]).mul(&Poly::new(vec![1.0, 1.0, 4.0]));
//! let a: [f64; 5] = p.coeffs.clone().try_into().unwrap();
//! assert_eq!(a, [1.0, 4.0, 9.0, 14.0, 8.0]);
//!
//! // Seed Eq. (5): Δ3 = 14·(4·9 − 14) − 16·8 = 180 > 0.
//! assert_eq!(quartic_delta3(&a), 180.0);
//! assert!(is_hurwitz(&a));
//!
//! // η = Δ3/(a1a2a3) = 180/504.
//! let margin = hurwitz_margin(&a);
//! assert!((margin.eta - 180.0 / 504.0).abs() < 1e-15);
//! assert!(margin.failed.is_none());
//! assert!((decay_rate(&a) - 0.5).abs() < 1e-12);
//! ```
#![warn(missing_docs)]

pub mod affine_family;
pub mod complex_interval;
pub mod dual;
pub mod error;
pub mod hurwitz;
pub mod interval;
pub mod margin;
pub mod poly;
pub mod regions;
pub mod roots;
pub mod scalar;
pub mod spin_poly;

pub use complex_interval::ComplexInterval;
pub use dual::Dual;
pub use error::StabilityError;
pub use hurwitz::{hurwitz_matrix, hurwitz_minors, is_hurwitz};
pub use interval::Interval;
pub use margin::{
    Failure, HurwitzMargin, MarginKind, decay_rate, hurwitz_margin, min_damping, quartic_eta,
};
pub use nalgebra::Complex;
pub use poly::Poly;
pub use regions::{Condition, quartic_delta3};
pub use roots::{Root, roots, try_roots};
pub use scalar::{Real, Ring};
pub use spin_poly::SpinPoly;
