//! The sizing problem and its solver (DESIGN §3): a [`problem::Problem`]
//! read from a problem file states what must hold — margins of both modes
//! over the whole flight envelope, bounds on the wheel — and the solver
//! finds the Pareto front between wheel weight and spin energy.
#![warn(missing_docs)]

pub mod cable;
pub mod check;
pub mod envelope;
pub mod error;
pub mod problem;
pub mod solver;
pub mod spin;

pub use solver::{
    Active, Certificate, Diagnosis, FrontPoint, Solution, SolveSettings, Status, design_at_weight,
    solve,
};
