//! Problems and solutions for the tests: the paper's container, and small
//! hand-made fronts and diagnoses (the solver is too slow in debug builds).

use std::path::Path;

use model::{Mode, Wheel, WheelShape};
use optimizer::cable::StableCables;
use optimizer::envelope::EnvelopePoint;
use optimizer::problem::Problem;
use optimizer::requirement::{Kind, Requirement};
use optimizer::{
    Active, Conflict, Diagnosis, FrontPoint, Info, ModeReport, Optimality, PROOF_METHOD, Proof,
    RequirementCheck, Solution, Status, Verdict,
};

fn problem_file(name: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../problems")
        .join(name);
    Problem::from_file(&path).unwrap()
}

pub(crate) fn container() -> Problem {
    problem_file("container-8x8x20.toml")
}

pub(crate) fn container_si() -> Problem {
    problem_file("container-si.toml")
}

/// A design whose weight, angular momentum and energy follow from the model.
pub(crate) fn front_point(
    problem: &Problem,
    fraction: f64,
    spin: f64,
    active: Vec<Active>,
) -> FrontPoint {
    let wheel = Wheel {
        shape: WheelShape::Disk,
        fraction,
        radius: 3.5,
        spin,
    };
    let mass = problem.system.mass(&wheel);
    FrontPoint {
        wheel,
        wheel_weight: fraction * problem.system.load.weight,
        angular_momentum: mass.h,
        spin_energy: mass.spin_energy(),
        lateral: mode_report(
            Mode::Lateral,
            0.01,
            Requirement {
                kind: Kind::Hurwitz,
                value: 0.01,
            },
        ),
        longitudinal: mode_report(
            Mode::Longitudinal,
            0.2,
            Requirement {
                kind: Kind::Hurwitz,
                value: 0.0,
            },
        ),
        active,
        coupled: None,
    }
}

/// A mode's worst cases: `η` as given, `ζ` and `σ` made up, at the
/// envelope's short-cable, low-D/W corner; the requirement proven at `η`.
fn mode_report(mode: Mode, eta: f64, requirement: Requirement) -> ModeReport {
    let at = |value| EnvelopePoint {
        value,
        drag_to_weight: 0.03,
        cable_length: 60.0,
    };
    ModeReport {
        mode,
        eta: at(eta),
        decay_rate: at(0.0025),
        damping: at(0.003),
        checks: vec![RequirementCheck {
            requirement,
            verdict: Verdict::Proven(Proof {
                method: PROOF_METHOD,
                bound: eta,
                boxes: 21,
            }),
        }],
    }
}

fn info(seconds: f64, margin_evaluations: u64) -> Info {
    Info {
        seconds,
        margin_evaluations,
        proof_boxes: 70,
        proofs: 6,
        critical_points: 4,
    }
}

/// Three designs whose energies span about 1.3 decades, like the container's front.
pub(crate) fn optimal(problem: &Problem) -> Solution {
    Solution {
        status: Status::Optimal,
        points: vec![
            front_point(
                problem,
                0.01,
                600.0 / 3.5,
                vec![
                    Active::LateralMargin,
                    Active::MaxRadius,
                    Active::MaxTipSpeed,
                ],
            ),
            front_point(
                problem,
                0.05,
                30.0,
                vec![Active::LateralMargin, Active::MaxRadius],
            ),
            front_point(
                problem,
                0.2,
                8.2,
                vec![
                    Active::LateralMargin,
                    Active::MaxRadius,
                    Active::MaxFraction,
                ],
            ),
        ],
        optimality: Optimality::Proven { gap: 1e-6 },
        info: info(4.25, 123_456),
    }
}

pub(crate) fn infeasible(diagnosis: Diagnosis) -> Solution {
    Solution {
        status: Status::Infeasible(diagnosis),
        points: Vec::new(),
        optimality: Optimality::Searched,
        info: info(0.5, 789),
    }
}

pub(crate) fn longitudinal_diagnosis() -> Diagnosis {
    Diagnosis {
        mode: Mode::Longitudinal,
        worst: EnvelopePoint {
            value: -0.5312,
            drag_to_weight: 0.03,
            cable_length: 10.0,
        },
        best_value: -0.5312,
        requirement: Requirement {
            kind: Kind::Hurwitz,
            value: 0.0,
        },
        best_wheel: Wheel {
            shape: WheelShape::Disk,
            fraction: 0.2,
            radius: 3.5,
            spin: 0.0,
        },
        stable_cables: vec![
            (
                0.03,
                StableCables {
                    intervals: vec![(51.62, f64::INFINITY)],
                },
            ),
            (
                0.1,
                StableCables {
                    intervals: Vec::new(),
                },
            ),
        ],
        coupled_axis: None,
        conflict: None,
    }
}

pub(crate) fn lateral_diagnosis() -> Diagnosis {
    Diagnosis {
        mode: Mode::Lateral,
        worst: EnvelopePoint {
            value: 0.004,
            drag_to_weight: 0.03,
            cable_length: 60.0,
        },
        best_value: 0.004,
        requirement: Requirement {
            kind: Kind::Hurwitz,
            value: 0.01,
        },
        best_wheel: Wheel {
            shape: WheelShape::Disk,
            fraction: 0.2,
            radius: 3.5,
            spin: 600.0 / 3.5,
        },
        stable_cables: Vec::new(),
        coupled_axis: None,
        conflict: None,
    }
}

/// A lateral requirement met only by wheels that fail the longitudinal one.
pub(crate) fn modes_in_conflict_diagnosis() -> Diagnosis {
    let lateral = lateral_diagnosis();
    Diagnosis {
        best_wheel: Wheel {
            fraction: 0.05,
            ..lateral.best_wheel
        },
        conflict: Some(Box::new(Conflict {
            requirement: Requirement {
                kind: Kind::Hurwitz,
                value: 0.0,
            },
            wheel: lateral.best_wheel,
            worst: EnvelopePoint {
                value: -0.02,
                drag_to_weight: 0.1,
                cable_length: 60.0,
            },
        })),
        ..lateral
    }
}
