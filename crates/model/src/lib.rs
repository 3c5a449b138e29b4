//! The slung load with a reaction wheel: mass properties, aerodynamics,
//! stability derivatives and the characteristic quartics of Micale and Poli,
//! "Dynamics of Slung Bodies Utilizing a Rotating Wheel for Stability".
//!
//! * Longitudinal quartic, Eq. (3) with `B' = Bb + C1`:
//!   `a0 = m B' l²`, `a1 = −(a²B'Zw + h²B'Xu)`, `a2 = −(l² m U0 Mw + (l²/a) B' X0)`,
//!   `a3 = h² U0 Xu Mw + a² Mw X0`, `a4 = (l²/a) X0 U0 Mw`.
//! * Lateral quartic, Eq. (4) with `H = C1 ω1`:
//!   `a0 = m C'`, `a1 = −Yv C'`, `a2 = −X0 C'/a + Nv m U0 + H² m/A'`,
//!   `a3 = −(Nv X0 + H² Yv/A')`, `a4 = −(Nv U0 X0/a + H² X0/(a A'))`.
//!
//! Both are the determinants of the paper's matrices (1) and (2), which
//! [`eom`] builds as polynomial matrices in λ so that the expansions can be
//! checked rather than trusted. [`state_space`] writes the same equations
//! as `ẋ = A x`, with the tension change and the rigid-cable row eliminated,
//! and integrates them exactly with the matrix exponential.
//!
//! A wheel whose spin axis is not the pitch axis couples the two motions:
//! [`coupled`] joins Eqs. (1) and (2) into one 10 × 10 matrix with the full
//! inertia tensor and the gyroscopic moment `−ω × h`, and gives its
//! characteristic polynomial of degree 8, which along the pitch axis is
//! Eq. (3) times Eq. (4).
//!
//! ```
//! use slungwheel_model::{SlungLoad, Wheel};
//! let system = SlungLoad::container_8x8x20();
//! let flight = system.flight(0.05);
//! let mass = system.mass(&Wheel::none());
//! let lateral = slungwheel_model::lateral_quartic(&mass, &flight, 100.0);
//! assert!(lateral.iter().all(|&a| a > 0.0));
//! ```
#![warn(missing_docs)]

pub mod coupled;
pub mod eom;
pub mod error;
pub mod family;
pub mod quartic;
pub mod state_space;
pub mod system;

pub use coupled::{
    CoupledMass, SpinAxis, coupled_characteristic, coupled_matrix, coupled_polynomial,
};
pub use error::ModelError;
pub use family::{AeroConstants, Inertias, MassParts, Quartic, Scales};
pub use quartic::{Mode, QuarticInCable, lateral_quartic, longitudinal_quartic, quartic};
pub use state_space::{Quantity, StateSpace, StateVariable};
pub use system::{
    Aero, FlightCondition, Load, MassProperties, SlungLoad, Units, Wheel, WheelShape,
};
