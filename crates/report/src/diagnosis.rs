//! Why a problem is infeasible, in words and in the problem's units: printed
//! by the command line, and the `diagnosis.message` of `front.json`.

use model::Mode;
use optimizer::problem::{Problem, Range};
use optimizer::requirement::{Kind, Requirement};
use optimizer::shown::Shown;
use optimizer::{Conflict, Diagnosis};

use crate::text::prose;

/// The diagnosis as sentences, starting with `infeasible:`; names the mode,
/// where in the envelope the best allowed wheel still fails, how far off it
/// is and what would help.
pub fn diagnosis_message(problem: &Problem, diagnosis: &Diagnosis) -> String {
    if let Some(axis) = diagnosis.coupled_axis {
        return coupled_shortfall(problem, diagnosis, axis);
    }
    if let Some(conflict) = &diagnosis.conflict {
        return modes_in_conflict(problem, diagnosis, conflict);
    }
    match diagnosis.mode {
        Mode::Longitudinal => longitudinal_floor(problem, diagnosis),
        Mode::Lateral => lateral_shortfall(problem, diagnosis),
    }
}

/// The longitudinal margin depends on the wheel only through `B' = Bb + C1`,
/// so no spin can help; only longer cables do.
fn longitudinal_floor(problem: &Problem, diagnosis: &Diagnosis) -> String {
    let units = problem.system.units;
    let ft = units.length();
    let cables = range_in_words(&problem.envelope.cable_length, ft);
    let requirement = &diagnosis.requirement;
    let plain_stability = requirement.value == 0.0 && requirement.kind != Kind::HalfTime;
    let what = requirement.kind.describe();
    let bound = bound_in_words(requirement);
    let goal = if plain_stability {
        "be stabilised".to_owned()
    } else {
        format!("reach a {what} {bound}")
    };
    let worst = &diagnosis.worst;
    // Stable, but by less than the margin a bound of 0 is sized with.
    let at_the_edge = plain_stability && diagnosis.best_value >= 0.0;
    let (state, why) = if at_the_edge {
        (
            "is too close to neutral".to_owned(),
            format!(
                " A requirement of 0 is sized as η ≥ {}, so that no design is placed where \
                 rounding decides stability.",
                prose(optimizer::SolveSettings::default().requirement_slack)
            ),
        )
    } else {
        (format!("cannot {goal}"), String::new())
    };
    let mut message = format!(
        "infeasible: the longitudinal mode {state} on cables of {cables}: \
         no spin changes it (spin does not enter Eq. 3) and even the best allowed wheel \
         reaches a worst-case {what} of {} at D/W {}, cable {} {ft} (required {bound}).{why}",
        value_in_words(requirement.kind, diagnosis.best_value),
        prose(worst.drag_to_weight),
        prose(worst.cable_length),
    );
    let (floor_words, interval_words) = if plain_stability {
        (
            "shortest stable cable".to_owned(),
            "Stable cables".to_owned(),
        )
    } else {
        (
            format!("shortest cable with a {what} {bound}"),
            format!("Cables with a {what} {bound}"),
        )
    };
    // The usual case, a floor on cable length, reads as "the shortest …";
    // anything else (stable only below a length, or between two) is spelled out.
    let only_floors = diagnosis.stable_cables.iter().all(|(_, cables)| {
        cables.intervals.len() <= 1
            && cables
                .intervals
                .iter()
                .all(|&(lo, hi)| lo > 0.0 && hi.is_infinite())
    });
    let per_drag: Vec<String> = diagnosis
        .stable_cables
        .iter()
        .map(|(drag_to_weight, cables)| {
            let lengths = if only_floors {
                match cables.intervals.first() {
                    Some(&(lo, _)) => format!("{} {ft}", prose(lo)),
                    None => "none".to_owned(),
                }
            } else {
                intervals_in_words(&cables.intervals, ft)
            };
            format!("{lengths} at D/W {}", prose(*drag_to_weight))
        })
        .collect();
    if !per_drag.is_empty() {
        if only_floors {
            message.push_str(&format!(" The {floor_words} is {}.", and_list(&per_drag)));
        } else {
            message.push_str(&format!(" {interval_words}: {}.", and_list(&per_drag)));
        }
    }
    message
}

/// Stable cable intervals in words: "none", "shorter than 51.6 ft",
/// "longer than 51.6 ft", "between 10 ft and 40 ft", joined by "or".
fn intervals_in_words(intervals: &[(f64, f64)], ft: &str) -> String {
    if intervals.is_empty() {
        return "none".to_owned();
    }
    let words: Vec<String> = intervals
        .iter()
        .map(|&(lo, hi)| match (lo > 0.0, hi.is_finite()) {
            (false, false) => "any length".to_owned(),
            (false, true) => format!("shorter than {} {ft}", prose(hi)),
            (true, false) => format!("longer than {} {ft}", prose(lo)),
            (true, true) => format!("between {} {ft} and {} {ft}", prose(lo), prose(hi)),
        })
        .collect();
    words.join(" or ")
}

/// Spin raises the lateral margin up to the tip-speed limit; the message
/// names the best wheel so that the user sees which bound to relax.
fn lateral_shortfall(problem: &Problem, diagnosis: &Diagnosis) -> String {
    let units = problem.system.units;
    let wheel = &diagnosis.best_wheel;
    let max_tip_speed = problem.wheel.max_tip_speed;
    let spin = if (wheel.tip_speed() - max_tip_speed).abs() <= 1e-6 * max_tip_speed {
        format!("{} rad/s at the tip-speed limit", prose(wheel.spin))
    } else {
        format!(
            "{} rad/s, tip speed {} {}",
            prose(wheel.spin),
            prose(wheel.tip_speed()),
            units.speed()
        )
    };
    let requirement = &diagnosis.requirement;
    let what = requirement.kind.describe();
    let alone = if !requirement.met_by(diagnosis.best_value) {
        ""
    } else if problem.stability.lateral.list.len() > 1 {
        " Each lateral requirement can be met alone where it was sampled, but no design was \
         found that meets all of them together and every longitudinal one, proven over the \
         whole envelope."
    } else {
        // The proof that stayed undecided may be either mode's.
        " That wheel meets it where it was sampled, but no design was found that meets every \
         requirement of both modes, proven over the whole envelope: a proof stays undecided \
         where a margin is within rounding of its requirement, or where a spin window is too \
         narrow for a design placed in it."
    };
    // When the best wheel reaches this requirement where it was sampled,
    // what fails is meeting it with the others, or proving it.
    let headline = if requirement.met_by(diagnosis.best_value) {
        "no allowed wheel could be shown to meet"
    } else {
        "no allowed wheel reaches"
    };
    format!(
        "infeasible: {headline} a lateral {what} {}: the best worst-case \
         lateral {what} any allowed wheel reaches is {} (wheel {} {}, radius {} {}, {spin}), \
         at D/W {}, cable {} {}.{alone} \
         Allow a heavier wheel, a larger radius or a higher tip speed, or fly longer cables.",
        bound_in_words(requirement),
        value_in_words(requirement.kind, diagnosis.best_value),
        prose(wheel.fraction * problem.system.load.weight),
        units.force(),
        prose(wheel.radius),
        units.length(),
        prose(diagnosis.worst.drag_to_weight),
        prose(diagnosis.worst.cable_length),
        units.length(),
    )
}

/// The wheels that meet the lateral requirement fail a longitudinal one:
/// the longitudinal mode sees the wheel only through the pitch inertia
/// `B' = Bb + C1` (Eq. 3), which the wheel's weight, taken from the box,
/// and its radius change. Names both sides: how the best lateral wheel
/// fails longitudinally, and the best lateral value of the wheels that do
/// not, both as found by the search (sampled).
fn modes_in_conflict(problem: &Problem, diagnosis: &Diagnosis, conflict: &Conflict) -> String {
    let units = problem.system.units;
    let ft = units.length();
    // Spin does not enter the longitudinal mode, so a wheel that only it
    // judges is named without one.
    let wheel_in_words = |wheel: &model::Wheel, mode: Mode| {
        let spin = match mode {
            Mode::Lateral => format!(", {} rad/s", prose(wheel.spin)),
            Mode::Longitudinal => String::new(),
        };
        format!(
            "wheel {} {}, radius {} {ft}{spin}",
            prose(wheel.fraction * problem.system.load.weight),
            units.force(),
            prose(wheel.radius),
        )
    };
    let mode = diagnosis.mode;
    let named = &diagnosis.requirement;
    let longitudinal = &conflict.requirement;
    let (what, lwhat) = (named.kind.describe(), longitudinal.kind.describe());
    // Stable, but by less than the margin a bound of 0 is sized with.
    let sized = if longitudinal.kind == Kind::Hurwitz
        && longitudinal.value == 0.0
        && conflict.worst.value >= 0.0
    {
        format!(
            " (a requirement of 0 is sized as η ≥ {})",
            prose(optimizer::SolveSettings::default().requirement_slack)
        )
    } else {
        String::new()
    };
    // A higher tip speed helps only a lateral wheel that is at it.
    let max_tip_speed = problem.wheel.max_tip_speed;
    let at_tip_limit = mode == Mode::Lateral
        && (diagnosis.best_wheel.tip_speed() - max_tip_speed).abs() <= 1e-6 * max_tip_speed;
    let advice = if mode == Mode::Longitudinal {
        "Relax one of the two requirements, or change the range of cable lengths."
    } else if at_tip_limit {
        "Allow a higher tip speed (more angular momentum from the same wheel), relax one of the \
         two requirements, or fly longer cables."
    } else {
        "Relax one of the two requirements, or fly longer cables."
    };
    let (which, others) = match mode {
        Mode::Lateral => (
            "the lateral and longitudinal requirements conflict",
            "the longitudinal requirements",
        ),
        Mode::Longitudinal => (
            "two longitudinal requirements conflict",
            "the other longitudinal requirement",
        ),
    };
    let spin = match mode {
        Mode::Lateral => "",
        Mode::Longitudinal => ", and spin does not enter it",
    };
    let m = mode.name();
    format!(
        "infeasible: {which}. The wheels found to reach a {m} {what} {} fail the longitudinal \
         {lwhat} {}{sized}: the best of them ({}) has a worst-case longitudinal {lwhat} of {} at \
         D/W {}, cable {} {ft}. The longitudinal mode sees the wheel only through the pitch \
         inertia B' = Bb + C1 (Eq. 3), which the wheel's weight, taken from the box, and its \
         radius change{spin}. Of the wheels that meet {others}, the best worst-case {m} {what} \
         found is {} ({}), at D/W {}, cable {} {ft}. {advice}",
        bound_in_words(named),
        bound_in_words(longitudinal),
        wheel_in_words(&conflict.wheel, mode),
        value_in_words(longitudinal.kind, conflict.worst.value),
        prose(conflict.worst.drag_to_weight),
        prose(conflict.worst.cable_length),
        value_in_words(named.kind, diagnosis.best_value),
        wheel_in_words(&diagnosis.best_wheel, mode),
        prose(diagnosis.worst.drag_to_weight),
        prose(diagnosis.worst.cable_length),
    )
}

/// A requirement on the coupled motion that the search met with no
/// wheel and axis: the closest it came, sampled. The search over the
/// radius and the axis is not exhaustive, so the words claim no more.
fn coupled_shortfall(problem: &Problem, diagnosis: &Diagnosis, axis: [f64; 3]) -> String {
    let units = problem.system.units;
    let wheel = &diagnosis.best_wheel;
    let requirement = &diagnosis.requirement;
    let what = requirement.kind.describe();
    let [ex, ey, ez] = axis.map(prose);
    let tilt = if problem.wheel.axis.is_pitch() {
        " Allow the axis to tilt (wheel.axis = { tilt_to_yaw = [lo, hi], tilt_to_roll = [lo, hi] }),"
    } else {
        " Allow wider tilt angles,"
    };
    format!(
        "infeasible: no allowed wheel and spin axis was found that gives the coupled motion a \
         {what} {}: the closest, sampled, is a worst-case {what} of {} (wheel {} {}, radius {} {}, \
         {} rad/s, spin axis ({ex}, {ey}, {ez})), at D/W {}, cable {} {}.{tilt} a heavier \
         wheel, a larger radius or a higher tip speed, or fly longer cables.",
        bound_in_words(requirement),
        value_in_words(requirement.kind, diagnosis.best_value),
        prose(wheel.fraction * problem.system.load.weight),
        units.force(),
        prose(wheel.radius),
        units.length(),
        prose(wheel.spin),
        prose(diagnosis.worst.drag_to_weight),
        prose(diagnosis.worst.cable_length),
        units.length(),
    )
}

/// `≥ 0.01`, `≥ 0.002 1/s`, `≤ 300 s`.
fn bound_in_words(requirement: &Requirement) -> String {
    let sign = if requirement.kind.larger_is_better() {
        "≥"
    } else {
        "≤"
    };
    // The requirement as the file states it, not rounded as the values
    // found are (a half time of 3001 s read `≤ 3000 s`, and 0.9999999
    // would read 1).
    let value = Shown(requirement.value)
        .to_string()
        .replace('-', "\u{2212}");
    match requirement.kind.unit() {
        "" => format!("{sign} {value}"),
        unit => format!("{sign} {value} {unit}"),
    }
}

/// A value of a kind with its unit.
fn value_in_words(kind: Kind, value: f64) -> String {
    match kind.unit() {
        "" => prose(value),
        unit => format!("{} {unit}", prose(value)),
    }
}

/// `10–40 ft`, or `60 ft` for a single length.
fn range_in_words(range: &Range, unit: &str) -> String {
    if range.lo == range.hi {
        format!("{} {unit}", prose(range.lo))
    } else {
        format!("{}–{} {unit}", prose(range.lo), prose(range.hi))
    }
}

/// `a`, `a and b`, `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [only] => only.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{
        container, lateral_diagnosis, longitudinal_diagnosis, modes_in_conflict_diagnosis,
    };

    #[test]
    fn a_pitch_mode_stable_by_less_than_the_sizing_margin_is_not_called_unstable() {
        let mut diagnosis = longitudinal_diagnosis();
        diagnosis.best_value = 3e-10;
        diagnosis.worst.value = 3e-10;
        let message = diagnosis_message(&container(), &diagnosis);
        assert!(
            message.starts_with(
                "infeasible: the longitudinal mode is too close to neutral on cables of 60–150 ft"
            ),
            "{message}"
        );
        assert!(
            message.contains("η of 3.00e−10") && message.contains("sized as η ≥ 1.00e−9"),
            "{message}"
        );
        assert!(!message.contains("cannot be stabilised"), "{message}");
    }

    #[test]
    fn longitudinal_message_names_the_floor_and_the_shortest_cables() {
        let message = diagnosis_message(&container(), &longitudinal_diagnosis());
        assert_eq!(
            message,
            "infeasible: the longitudinal mode cannot be stabilised on cables of 60–150 ft: \
             no spin changes it (spin does not enter Eq. 3) and even the best allowed wheel \
             reaches a worst-case Hurwitz margin η of \u{2212}0.531 at D/W 0.03, cable 10 ft \
             (required ≥ 0). The shortest stable cable is 51.6 ft at D/W 0.03 and none at D/W 0.1."
        );
    }

    #[test]
    fn lateral_message_names_the_best_wheel_and_what_to_relax() {
        let message = diagnosis_message(&container(), &lateral_diagnosis());
        assert_eq!(
            message,
            "infeasible: no allowed wheel reaches a lateral Hurwitz margin η ≥ 0.01: the best \
             worst-case lateral Hurwitz margin η any allowed wheel reaches is 0.004 (wheel \
             2000 lbf, radius 3.5 ft, 171 rad/s at the tip-speed limit), at D/W 0.03, cable 60 ft. \
             Allow a heavier wheel, a larger radius or a higher tip speed, or fly longer cables."
        );
    }

    #[test]
    fn conflicting_modes_name_both_wheels_and_both_requirements() {
        let message = diagnosis_message(&container(), &modes_in_conflict_diagnosis());
        assert_eq!(
            message,
            "infeasible: the lateral and longitudinal requirements conflict. The wheels found to \
             reach a lateral Hurwitz margin η ≥ 0.01 fail the longitudinal Hurwitz margin η ≥ 0: \
             the best of them (wheel 2000 lbf, radius 3.5 ft, 171 rad/s) has a worst-case \
             longitudinal Hurwitz margin η of \u{2212}0.02 at D/W 0.1, cable 60 ft. The \
             longitudinal mode sees the wheel only through the pitch inertia B' = Bb + C1 (Eq. 3), \
             which the wheel's weight, taken from the box, and its radius change. Of the wheels \
             that meet the longitudinal requirements, the best worst-case lateral Hurwitz margin η \
             found is 0.004 (wheel 500 lbf, radius 3.5 ft, 171 rad/s), at D/W 0.03, cable 60 ft. \
             Allow a higher tip speed (more angular momentum from the same wheel), relax one of \
             the two requirements, or fly longer cables."
        );
    }

    #[test]
    fn a_conflict_below_the_tip_speed_limit_does_not_ask_for_a_higher_one() {
        let mut diagnosis = modes_in_conflict_diagnosis();
        diagnosis.best_wheel.spin *= 0.5;
        let message = diagnosis_message(&container(), &diagnosis);
        assert!(!message.contains("tip speed"), "{message}");
        assert!(
            message.ends_with("Relax one of the two requirements, or fly longer cables."),
            "{message}"
        );
    }

    #[test]
    fn conflicting_longitudinal_requirements_are_named_without_a_spin() {
        let mut diagnosis = modes_in_conflict_diagnosis();
        diagnosis.mode = Mode::Longitudinal;
        diagnosis.requirement = Requirement {
            kind: Kind::Damping,
            value: 6.4e-6,
        };
        diagnosis.best_value = 6.0e-6;
        let message = diagnosis_message(&container(), &diagnosis);
        assert!(
            message.starts_with(
                "infeasible: two longitudinal requirements conflict. The wheels found to reach \
                 a longitudinal damping ratio ≥ 6.4e−6 fail the longitudinal Hurwitz margin η ≥ 0"
            ),
            "{message}"
        );
        assert!(
            !message.contains("rad/s") && !message.contains("tip speed"),
            "{message}"
        );
        assert!(message.contains("spin does not enter it"), "{message}");
        assert!(
            message.ends_with("or change the range of cable lengths."),
            "{message}"
        );
    }
}
