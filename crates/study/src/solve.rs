//! What a case computes: its lightest feasible wheel (proven over the
//! continuous envelope, like a front point) and the minimum spin energy at
//! each requested wheel weight, or the key numbers of the diagnosis when
//! no allowed wheel meets the requirements.

use model::Mode;
use optimizer::problem::Problem;
use optimizer::requirement::Requirement;
use optimizer::{SolveError, SolveSettings, design_at_weight, lightest_design};

/// The lightest feasible wheel of a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lightest {
    /// `W1`, in the problem's force unit.
    pub wheel_weight: f64,
    /// `r`.
    pub radius: f64,
    /// `ω1`, rad/s.
    pub spin_rate: f64,
    /// `E = ½ C1 ω1²`.
    pub spin_energy: f64,
}

/// How a case came out.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A wheel meets every requirement.
    Feasible {
        /// The lightest.
        lightest: Lightest,
        /// The minimum spin energy at each requested wheel weight; `None`
        /// where no allowed wheel of that weight meets the requirements
        /// (lighter than the lightest, or outside the weight fractions).
        energies: Vec<Option<f64>>,
    },
    /// None does.
    Infeasible {
        /// The mode that cannot be made to meet its requirements.
        mode: Mode,
        /// The requirement that fails.
        requirement: Requirement,
        /// The best worst-case value of its margin that any allowed wheel
        /// reaches (sampled), in the requirement's terms.
        best_value: f64,
    },
}

/// Sizes one case; `weights` are wheel weights in the problem's force unit.
pub fn solve_case(problem: &Problem, weights: &[f64]) -> Result<Outcome, SolveError> {
    let settings = SolveSettings::for_problem(problem);
    let lightest = match lightest_design(problem, &settings)? {
        Ok(point) => point,
        Err(diagnosis) => {
            return Ok(Outcome::Infeasible {
                mode: diagnosis.mode,
                requirement: diagnosis.requirement,
                best_value: diagnosis.best_value,
            });
        }
    };
    let fractions = problem.wheel.weight_fraction;
    let mut energies = Vec::with_capacity(weights.len());
    for &weight in weights {
        let fraction = weight / problem.system.load.weight;
        let reachable = fraction >= lightest.wheel.fraction && fraction <= fractions.hi;
        energies.push(if reachable {
            design_at_weight(problem, &settings, fraction)?.map(|point| point.spin_energy)
        } else {
            None
        });
    }
    Ok(Outcome::Feasible {
        lightest: Lightest {
            wheel_weight: lightest.wheel_weight,
            radius: lightest.wheel.radius,
            spin_rate: lightest.wheel.spin,
            spin_energy: lightest.spin_energy,
        },
        energies,
    })
}
