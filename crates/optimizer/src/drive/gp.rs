//! A small geometric-programming layer over clarabel's exponential cone.
//!
//! A geometric program minimises a posynomial subject to posynomials
//! bounded by monomials, all in positive variables. With every variable
//! written `x = scale·e^y`, a monomial `c·Π x_i^a_i` is `e^(a·y + b)`, so
//! a monomial constraint is one linear inequality in `y`, and a
//! posynomial constraint `Σ_k e^(a_k·y + b_k) ≤ 1` is the exponential
//! cones `(a_k·y + b_k, 1, t_k) ∈ K_exp` with the linear `Σ_k t_k ≤ 1`
//! (Boyd, Kim, Vandenberghe & Hassibi, "A tutorial on geometric
//! programming", Optimization and Engineering 8, 2007). clarabel's cone is
//! `K_exp = {(x, y, z) : y > 0, y·e^(x/y) ≤ z}` on the rows of `b − A·x`,
//! so each term takes three rows. The objective is minimised through its
//! logarithm: `min y_T` with `objective/T ≤ 1`, which makes the solver's
//! absolute gap a relative one on the objective.
//!
//! Every constraint carries a tag of the caller's choosing, so that an
//! infeasible program can say which constraints its certificate involves
//! and a solved one can report each constraint's multiplier.

use std::collections::BTreeMap;
use std::ops::{Add, Div, Mul};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// A positive variable of a [`Program`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Variable(usize);

impl Variable {
    /// `x^power` as a monomial.
    pub fn pow(self, power: f64) -> Monomial {
        Monomial {
            log_coefficient: 0.0,
            exponents: BTreeMap::from([(self, power)]),
        }
    }
}

/// `c·Π x_i^a_i` with `c > 0`, kept as `ln c` and the exponents.
#[derive(Debug, Clone, PartialEq)]
pub struct Monomial {
    log_coefficient: f64,
    exponents: BTreeMap<Variable, f64>,
}

impl Monomial {
    /// The constant `c`.
    ///
    /// # Panics
    /// If `c` is not a positive finite number: a geometric program has
    /// none other.
    #[track_caller]
    pub fn constant(c: f64) -> Monomial {
        assert!(
            c > 0.0 && c.is_finite(),
            "a monomial's coefficient is positive and finite, not {c}"
        );
        Monomial {
            log_coefficient: c.ln(),
            exponents: BTreeMap::new(),
        }
    }

    /// The monomial raised to `power`.
    pub fn powf(&self, power: f64) -> Monomial {
        Monomial {
            log_coefficient: self.log_coefficient * power,
            exponents: self
                .exponents
                .iter()
                .map(|(&v, &a)| (v, a * power))
                .collect(),
        }
    }

    /// The monomial's value with each variable `v` at `at(v)`.
    pub fn value(&self, at: &impl Fn(Variable) -> f64) -> f64 {
        let log: f64 = self.exponents.iter().map(|(&v, a)| a * at(v).ln()).sum();
        (self.log_coefficient + log).exp()
    }

    /// `ln` of the monomial at `log_values` (`ln x_i` of every variable).
    fn log_at(&self, log_values: &[f64]) -> f64 {
        self.log_coefficient
            + self
                .exponents
                .iter()
                .map(|(v, a)| a * log_values[v.0])
                .sum::<f64>()
    }
}

impl From<Variable> for Monomial {
    fn from(v: Variable) -> Monomial {
        v.pow(1.0)
    }
}

impl<R: Into<Monomial>> Mul<R> for Monomial {
    type Output = Monomial;
    fn mul(mut self, rhs: R) -> Monomial {
        let rhs = rhs.into();
        self.log_coefficient += rhs.log_coefficient;
        for (v, a) in rhs.exponents {
            *self.exponents.entry(v).or_insert(0.0) += a;
        }
        self
    }
}

impl<R: Into<Monomial>> Div<R> for Monomial {
    type Output = Monomial;
    fn div(self, rhs: R) -> Monomial {
        self * rhs.into().powf(-1.0)
    }
}

impl Mul<f64> for Variable {
    type Output = Monomial;
    fn mul(self, c: f64) -> Monomial {
        Monomial::constant(c) * self
    }
}

impl<R: Into<Monomial>> Mul<R> for Variable {
    type Output = Monomial;
    fn mul(self, rhs: R) -> Monomial {
        Monomial::from(self) * rhs
    }
}

impl<R: Into<Monomial>> Div<R> for Variable {
    type Output = Monomial;
    fn div(self, rhs: R) -> Monomial {
        Monomial::from(self) / rhs
    }
}

impl Mul<f64> for Monomial {
    type Output = Monomial;
    fn mul(self, c: f64) -> Monomial {
        self * Monomial::constant(c)
    }
}

/// A sum of monomials.
#[derive(Debug, Clone, PartialEq)]
pub struct Posynomial(Vec<Monomial>);

impl From<Monomial> for Posynomial {
    fn from(m: Monomial) -> Posynomial {
        Posynomial(vec![m])
    }
}

impl From<Variable> for Posynomial {
    fn from(v: Variable) -> Posynomial {
        Posynomial(vec![v.into()])
    }
}

impl<R: Into<Posynomial>> Add<R> for Monomial {
    type Output = Posynomial;
    fn add(self, rhs: R) -> Posynomial {
        Posynomial::from(self) + rhs
    }
}

impl<R: Into<Posynomial>> Add<R> for Posynomial {
    type Output = Posynomial;
    fn add(mut self, rhs: R) -> Posynomial {
        self.0.extend(rhs.into().0);
        self
    }
}

/// A geometric program whose constraints are tagged with `T`.
#[derive(Debug, Clone)]
pub struct Program<T> {
    /// `ln scale` of each variable: the solver works in `ln(x/scale)`,
    /// which keeps its unknowns near zero whatever the units.
    log_scales: Vec<f64>,
    objective: Option<Posynomial>,
    /// Each `posynomial ≤ 1`.
    constraints: Vec<(T, Posynomial)>,
}

impl<T> Default for Program<T> {
    fn default() -> Self {
        Program {
            log_scales: Vec::new(),
            objective: None,
            constraints: Vec::new(),
        }
    }
}

/// How a solve ended, read from clarabel's status (every status has a
/// place here; none is unwrapped).
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome<T> {
    /// Solved, to full or to reduced accuracy.
    Solved(Optimum<T>),
    /// No point meets every constraint; the tags of the constraints that
    /// clarabel's certificate of infeasibility puts weight on, heaviest
    /// first.
    Infeasible(Vec<T>),
    /// clarabel stopped without an answer: iteration or time limit,
    /// numerical trouble, an unbounded program (which a program whose
    /// variables are all bounded cannot be) or no run at all.
    Failed(Failure),
}

/// Why clarabel gave no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// Iteration or time limit reached.
    IterationLimit(SolverStatus),
    /// Numerical error, insufficient progress, an unbounded program, or a
    /// solver that did not run.
    Numerical(SolverStatus),
}

impl Failure {
    /// clarabel's own status.
    pub fn status(self) -> SolverStatus {
        match self {
            Failure::IterationLimit(status) | Failure::Numerical(status) => status,
        }
    }
}

/// What a solved program found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum<T> {
    values: Vec<f64>,
    /// The objective's value.
    pub objective: f64,
    /// Each constraint's tag and its Lagrange multiplier (of the
    /// constraint in log form); zero for a constraint that does not bind.
    pub multipliers: Vec<(T, f64)>,
    /// clarabel said `AlmostSolved`: reduced accuracy.
    pub reduced_accuracy: bool,
}

impl<T> Optimum<T> {
    /// The value of `v` at the optimum.
    pub fn value(&self, v: Variable) -> f64 {
        self.values[v.0]
    }
}

/// What clarabel's status means here.
fn classify(status: SolverStatus) -> Result<bool, Option<Failure>> {
    match status {
        SolverStatus::Solved => Ok(false),
        SolverStatus::AlmostSolved => Ok(true),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Err(None),
        SolverStatus::MaxIterations | SolverStatus::MaxTime => {
            Err(Some(Failure::IterationLimit(status)))
        }
        SolverStatus::DualInfeasible
        | SolverStatus::AlmostDualInfeasible
        | SolverStatus::NumericalError
        | SolverStatus::InsufficientProgress
        | SolverStatus::CallbackTerminated
        | SolverStatus::Unsolved => Err(Some(Failure::Numerical(status))),
    }
}

/// clarabel's iteration limit: these programs take 10–40 iterations.
const MAX_ITERATIONS: u32 = 200;
/// clarabel's gap and feasibility tolerances, a hundred times tighter
/// than its defaults: the objective is a logarithm, so its gap is
/// relative, and the design margin of the drive must exceed it.
const TOLERANCE: f64 = 1e-10;
/// A certificate entry below this share of the largest does not count as
/// involving its constraint.
const CERTIFICATE_SHARE: f64 = 1e-6;

/// One row block of the conic program: `b − A·x` in a cone.
struct Rows {
    /// `(row, column, value)` of `A`.
    triplets: Vec<(usize, usize, f64)>,
    b: Vec<f64>,
}

impl Rows {
    fn push(&mut self, coefficients: &[(usize, f64)], rhs: f64) {
        let row = self.b.len();
        self.triplets.extend(
            coefficients
                .iter()
                .map(|&(column, value)| (row, column, value)),
        );
        self.b.push(rhs);
    }
}

impl<T: Copy> Program<T> {
    /// An empty program.
    pub fn new() -> Self {
        Program::default()
    }

    /// A new positive variable of typical size `scale`.
    ///
    /// # Panics
    /// If `scale` is not positive and finite.
    #[track_caller]
    pub fn variable(&mut self, scale: f64) -> Variable {
        assert!(
            scale > 0.0 && scale.is_finite(),
            "a variable's scale is positive and finite, not {scale}"
        );
        self.log_scales.push(scale.ln());
        Variable(self.log_scales.len() - 1)
    }

    /// Minimise `objective`.
    pub fn minimize(&mut self, objective: impl Into<Posynomial>) {
        self.objective = Some(objective.into());
    }

    /// `lhs ≤ rhs`, tagged `tag`.
    pub fn constrain(&mut self, tag: T, lhs: impl Into<Posynomial>, rhs: impl Into<Monomial>) {
        let inverse = rhs.into().powf(-1.0);
        let Posynomial(terms) = lhs.into();
        let terms = terms.into_iter().map(|m| m * inverse.clone()).collect();
        self.constraints.push((tag, Posynomial(terms)));
    }

    /// Each term of `p` as `(coefficients over the scaled log variables, constant)`.
    fn affine_terms(&self, p: &Posynomial) -> Vec<(Vec<(usize, f64)>, f64)> {
        p.0.iter()
            .map(|m| {
                let coefficients = m.exponents.iter().map(|(v, &a)| (v.0, a)).collect();
                (coefficients, m.log_at(&self.log_scales))
            })
            .collect()
    }

    /// Solves the program with clarabel.
    ///
    /// # Panics
    /// If no objective was set: a program without one is a programming error.
    #[track_caller]
    pub fn solve(&self) -> Outcome<T> {
        let objective = self
            .objective
            .as_ref()
            .expect("a program has an objective before it is solved");
        let n = self.log_scales.len();
        let log_objective = n; // y_T, the objective's logarithm
        let mut columns = n + 1;
        let mut linear = Rows {
            triplets: Vec::new(),
            b: Vec::new(),
        };
        let mut cones = Rows {
            triplets: Vec::new(),
            b: Vec::new(),
        };
        // Where each constraint's multiplier is read: its linear row.
        let mut multiplier_rows = Vec::with_capacity(self.constraints.len());
        // Every constraint `p ≤ 1`, then the objective as `p/T ≤ 1`.
        let bounded_by_one = self
            .constraints
            .iter()
            .map(|(_, p)| (p, 0.0))
            .chain([(objective, 1.0)]);
        for (p, objective_weight) in bounded_by_one {
            let terms = self.affine_terms(p);
            if let [(coefficients, constant)] = terms.as_slice() {
                // One monomial: a·y + b − w·y_T ≤ 0.
                let mut row = coefficients.clone();
                if objective_weight != 0.0 {
                    row.push((log_objective, -objective_weight));
                }
                linear.push(&row, -constant);
            } else {
                // (a·y + b − w·y_T, 1, t) ∈ K_exp for each term, Σ t ≤ 1.
                let mut sum = Vec::with_capacity(terms.len());
                for (coefficients, constant) in &terms {
                    let t = columns;
                    columns += 1;
                    let mut row: Vec<(usize, f64)> =
                        coefficients.iter().map(|&(j, a)| (j, -a)).collect();
                    if objective_weight != 0.0 {
                        row.push((log_objective, objective_weight));
                    }
                    cones.push(&row, *constant);
                    cones.push(&[], 1.0);
                    cones.push(&[(t, -1.0)], 0.0);
                    sum.push((t, 1.0));
                }
                linear.push(&sum, 1.0);
            }
            multiplier_rows.push(linear.b.len() - 1);
        }
        multiplier_rows.pop(); // the objective's row

        let linear_rows = linear.b.len();
        let cone_count = cones.b.len() / 3;
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (r, c, v) in linear.triplets.iter().copied().chain(
            cones
                .triplets
                .iter()
                .map(|&(r, c, v)| (r + linear_rows, c, v)),
        ) {
            rows.push(r);
            cols.push(c);
            vals.push(v);
        }
        let m = linear_rows + cones.b.len();
        let a = CscMatrix::new_from_triplets(m, columns, rows, cols, vals);
        let b: Vec<f64> = linear.b.iter().chain(&cones.b).copied().collect();
        let p = CscMatrix::<f64>::zeros((columns, columns));
        let mut q = vec![0.0; columns];
        q[log_objective] = 1.0;
        let mut cone_list = vec![SupportedConeT::NonnegativeConeT(linear_rows)];
        cone_list.extend((0..cone_count).map(|_| SupportedConeT::ExponentialConeT()));

        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(MAX_ITERATIONS)
            .tol_gap_abs(TOLERANCE)
            .tol_gap_rel(TOLERANCE)
            .tol_feas(TOLERANCE)
            .presolve_enable(false)
            .build();
        let Ok(settings) = settings else {
            return Outcome::Failed(Failure::Numerical(SolverStatus::Unsolved));
        };
        let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &b, &cone_list, settings) else {
            return Outcome::Failed(Failure::Numerical(SolverStatus::Unsolved));
        };
        solver.solve();
        let solution = &solver.solution;
        match classify(solution.status) {
            Ok(reduced_accuracy) => {
                let values = (0..n)
                    .map(|j| (solution.x[j] + self.log_scales[j]).exp())
                    .collect();
                let multipliers = self
                    .constraints
                    .iter()
                    .zip(&multiplier_rows)
                    .map(|((tag, _), &row)| (*tag, solution.z[row]))
                    .collect();
                Outcome::Solved(Optimum {
                    values,
                    objective: solution.x[log_objective].exp(),
                    multipliers,
                    reduced_accuracy,
                })
            }
            Err(None) => {
                let weights: Vec<(T, f64)> = self
                    .constraints
                    .iter()
                    .zip(&multiplier_rows)
                    .map(|((tag, _), &row)| (*tag, solution.z[row]))
                    .collect();
                let largest = weights.iter().map(|w| w.1).fold(0.0, f64::max);
                let mut involved: Vec<(T, f64)> = weights
                    .into_iter()
                    .filter(|w| w.1 > CERTIFICATE_SHARE * largest)
                    .collect();
                involved.sort_by(|a, b| b.1.total_cmp(&a.1));
                Outcome::Infeasible(involved.into_iter().map(|w| w.0).collect())
            }
            Err(Some(failure)) => Outcome::Failed(failure),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solved<T: std::fmt::Debug>(outcome: Outcome<T>) -> Optimum<T> {
        match outcome {
            Outcome::Solved(optimum) => optimum,
            other => panic!("expected a solution, got {other:?}"),
        }
    }

    #[test]
    fn x_plus_y_with_xy_at_least_one_is_two_at_one_one() {
        let mut gp = Program::new();
        let x = gp.variable(1.0);
        let y = gp.variable(1.0);
        gp.minimize(Monomial::from(x) + y);
        gp.constrain("xy", Monomial::constant(1.0), x * y);
        let optimum = solved(gp.solve());
        // The objective to the solver's tolerance; the point, where the
        // objective is flat to second order, to its square root.
        assert!((optimum.objective - 2.0).abs() < 1e-9);
        assert!(optimum.value(x) * optimum.value(y) > 1.0 - 1e-9);
        assert!((optimum.value(x) - 1.0).abs() < 1e-4);
        assert!((optimum.value(y) - 1.0).abs() < 1e-4);
    }

    /// The box of Boyd et al.'s tutorial without its aspect limits:
    /// `max h·w·d` with wall area `2hw + 2hd ≤ Aw` and floor `wd ≤ Af`.
    /// By symmetry and Lagrange, `w = d = sqrt(Af)` and `h = Aw/(4 sqrt(Af))`.
    #[test]
    fn a_box_of_largest_volume_matches_its_closed_form() {
        let (wall, floor) = (200.0_f64, 50.0_f64);
        let mut gp = Program::new();
        let h = gp.variable(5.0);
        let w = gp.variable(5.0);
        let d = gp.variable(5.0);
        gp.minimize((h * w * d).powf(-1.0));
        gp.constrain("wall", h * w * 2.0 + h * d * 2.0, Monomial::constant(wall));
        gp.constrain("floor", w * d, Monomial::constant(floor));
        let optimum = solved(gp.solve());
        let side = floor.sqrt();
        let height = wall / (4.0 * side);
        // The objective to the solver's tolerance, the point (flat to
        // second order along w = d) to its square root.
        assert!((optimum.objective * height * floor - 1.0).abs() < 1e-9);
        for (v, want) in [(h, height), (w, side), (d, side)] {
            assert!(
                (optimum.value(v) / want - 1.0).abs() < 1e-4,
                "{} vs {want}",
                optimum.value(v)
            );
        }
        for (tag, multiplier) in &optimum.multipliers {
            assert!(*multiplier > 1e-3, "{tag} binds");
        }
    }

    #[test]
    fn contradictory_bounds_are_infeasible_and_named() {
        let mut gp = Program::new();
        let x = gp.variable(1.0);
        let y = gp.variable(1.0);
        gp.minimize(Monomial::from(x) + y);
        gp.constrain("x at most 1", x, Monomial::constant(1.0));
        gp.constrain("x at least 2", Monomial::constant(2.0), x);
        gp.constrain("y at most 3", y, Monomial::constant(3.0));
        match gp.solve() {
            Outcome::Infeasible(tags) => {
                assert!(tags.contains(&"x at most 1") && tags.contains(&"x at least 2"));
                assert!(!tags.contains(&"y at most 3"), "{tags:?}");
            }
            other => panic!("expected infeasible, got {other:?}"),
        }
    }

    #[test]
    fn every_clarabel_status_has_a_meaning() {
        use SolverStatus::*;
        for status in [
            Unsolved,
            Solved,
            PrimalInfeasible,
            DualInfeasible,
            AlmostSolved,
            AlmostPrimalInfeasible,
            AlmostDualInfeasible,
            MaxIterations,
            MaxTime,
            NumericalError,
            InsufficientProgress,
            CallbackTerminated,
        ] {
            let meaning = classify(status);
            match status {
                Solved => assert_eq!(meaning, Ok(false)),
                AlmostSolved => assert_eq!(meaning, Ok(true)),
                PrimalInfeasible | AlmostPrimalInfeasible => assert_eq!(meaning, Err(None)),
                MaxIterations | MaxTime => {
                    assert_eq!(meaning, Err(Some(Failure::IterationLimit(status))))
                }
                _ => assert_eq!(meaning, Err(Some(Failure::Numerical(status)))),
            }
        }
    }
}
