//! The sizing problem and its solver: a [`problem::Problem`] read from a
//! problem file states what must hold — requirements on both modes over
//! the whole flight envelope, bounds on the wheel — and the solver finds
//! the Pareto front between wheel weight and spin energy, each design
//! proven to meet its requirements over the continuous envelope
//! ([`proof`]).
#![warn(missing_docs)]

pub mod cable;
pub mod check;
pub mod coupled;
pub mod drive;
pub mod envelope;
pub mod error;
pub mod margins;
pub mod problem;
pub mod proof;
pub mod requirement;
pub mod sensitivity;
pub mod shown;
pub mod solver;
pub mod spin;

pub use solver::{
    Active, Conflict, CoupledCheck, CoupledReport, CoupledVerdict, Diagnosis, FrontPoint, Info,
    ModeReport, Optimality, PROOF_METHOD, Progress, Proof, RequirementCheck, SAMPLED_METHOD,
    Sampled, Solution, SolveError, SolveSettings, Status, Verdict, design_at_weight,
    lightest_design, solve,
};
