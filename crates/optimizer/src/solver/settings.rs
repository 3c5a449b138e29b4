//! How a front is computed: plain settings with defaults, validated
//! before use.

use crate::envelope::GridSize;
use crate::problem::Problem;

/// How the front is computed. Every field has a sensible default.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveSettings {
    /// Pareto points to report (the problem file's `front.points` unless
    /// overridden), in `[1, 10000]`.
    pub points: usize,
    /// Envelope grid on which each design's worst cases are first sought
    /// (and critical points found); proofs cover the continuous envelope.
    pub grid: GridSize,
    /// Radius intervals the global search over radius starts from, `≥ 2`.
    pub radius_scan: usize,
    /// Relative gap to which the lightest wheel and each point's energy
    /// are shown globally optimal, in `(0, 0.01]`.
    pub optimality_gap: f64,
    /// Relative accuracy to which the lightest wheel is then polished, in
    /// `(0, optimality_gap]`.
    pub weight_tolerance: f64,
    /// How far inside its requirement each design is placed, as a relative
    /// increase of the gyroscopic stiffness `s = H²/A'` (hence of the spin
    /// energy) over the cheapest spin, so that proofs hold despite
    /// rounding; in `(0, 1e-9]`.
    pub spin_slack: f64,
    /// How far inside each requirement designs are sized, relative to the
    /// requirement's value (a bound of 0 stays 0): the design then meets
    /// the requirement itself by a margin a proof can resolve, even where
    /// a spin window closes (there the margin is flat in spin, and a
    /// relative spin slack alone leaves it within rounding of its bound);
    /// in `(0, 1e-6]`. Proofs are of the requirement as given.
    pub requirement_slack: f64,
}

impl Default for SolveSettings {
    fn default() -> Self {
        SolveSettings {
            points: 30,
            grid: GridSize::default(),
            radius_scan: 16,
            optimality_gap: 1e-6,
            weight_tolerance: 1e-10,
            spin_slack: 1e-9,
            requirement_slack: 1e-9,
        }
    }
}

/// A setting out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("solver setting `{name}` = {value} is out of range; expected {allowed}")]
pub struct SettingsError {
    /// The field.
    pub name: &'static str,
    /// Its value, as written.
    pub value: String,
    /// What is allowed.
    pub allowed: &'static str,
}

impl SolveSettings {
    /// The settings for a problem: its `front.points`, defaults otherwise.
    pub fn for_problem(problem: &Problem) -> Self {
        SolveSettings {
            points: problem.front.points,
            ..SolveSettings::default()
        }
    }

    /// Checks every field against its range; a zero tolerance would loop
    /// for ever, a huge one would return nonsense.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let error = |name, value: String, allowed| {
            Err(SettingsError {
                name,
                value,
                allowed,
            })
        };
        if !(1..=10_000).contains(&self.points) {
            return error(
                "points",
                self.points.to_string(),
                "an integer in [1, 10000]",
            );
        }
        if self.grid.drag_to_weight < 2 || self.grid.cable_length < 2 {
            return error(
                "grid",
                format!("{}×{}", self.grid.drag_to_weight, self.grid.cable_length),
                "at least 2 × 2",
            );
        }
        if self.grid.points() > 1_000_000 {
            return error(
                "grid",
                self.grid.points().to_string(),
                "at most 10^6 points",
            );
        }
        if !(2..=10_000).contains(&self.radius_scan) {
            return error(
                "radius_scan",
                self.radius_scan.to_string(),
                "an integer in [2, 10000]",
            );
        }
        if !(self.optimality_gap > 0.0 && self.optimality_gap <= 0.01) {
            return error(
                "optimality_gap",
                self.optimality_gap.to_string(),
                "a number in (0, 0.01]",
            );
        }
        if !(self.weight_tolerance > 0.0 && self.weight_tolerance <= self.optimality_gap) {
            return error(
                "weight_tolerance",
                self.weight_tolerance.to_string(),
                "a number in (0, optimality_gap]",
            );
        }
        if !(self.spin_slack > 0.0 && self.spin_slack <= 1e-9) {
            return error(
                "spin_slack",
                self.spin_slack.to_string(),
                "a number in (0, 1e-9]",
            );
        }
        if !(self.requirement_slack > 0.0 && self.requirement_slack <= 1e-6) {
            return error(
                "requirement_slack",
                self.requirement_slack.to_string(),
                "a number in (0, 1e-6]",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_zero_tolerances_are_refused() {
        assert_eq!(SolveSettings::default().validate(), Ok(()));
        for broken in [
            SolveSettings {
                weight_tolerance: 0.0,
                ..SolveSettings::default()
            },
            SolveSettings {
                optimality_gap: f64::NAN,
                ..SolveSettings::default()
            },
            SolveSettings {
                spin_slack: 1e-6,
                ..SolveSettings::default()
            },
            SolveSettings {
                requirement_slack: 0.0,
                ..SolveSettings::default()
            },
            SolveSettings {
                points: 0,
                ..SolveSettings::default()
            },
        ] {
            assert!(broken.validate().is_err(), "{broken:?}");
        }
    }
}
