//! `select`: one design picked from a front by a rule, and its one-page
//! summary: the requirements proven again, the limits, the active
//! constraints' multipliers and the others' slack, and `dE/dW1`, the last
//! two measured by solving again.

use anyhow::{Result, bail};
use optimizer::check::check_design;
use optimizer::sensitivity::{energy_slope, multipliers, slacks};
use optimizer::shown::{Rounded, Shown};
use report::select::{Selection, select_json, select_text};

use super::front_file::{FrontDesign, read_front};
use super::{Outcome, emit, load, out_dir};
use crate::cli::SelectArgs;

pub fn run(args: SelectArgs) -> Result<Outcome> {
    let problem = load(&args.problem)?;
    super::pitch_axis_only(&problem, "select")?;
    let source = args
        .from
        .clone()
        .unwrap_or_else(|| out_dir(&None, &args.problem).join("front.json"));
    let front = read_front(&source, &problem)?;
    let points = &front.points;
    let units = problem.system.units;
    let (index, rule) = if args.lightest {
        (lightest(points), "the lightest wheel".to_owned())
    } else if args.knee {
        (
            knee(points),
            "the knee: farthest from the line between the front's ends, with log W1 and \
             log E each scaled to [0, 1]"
                .to_owned(),
        )
    } else if let Some(target) = args.wheel_weight {
        if !(target.is_finite() && target > 0.0) {
            bail!(
                "--wheel-weight: {} is out of range; expected a wheel weight > 0 {}",
                Shown(target),
                units.force()
            );
        }
        let index = nearest(points, target);
        (
            index,
            format!(
                "the point nearest to W1 = {} {} (nothing is interpolated)",
                Shown(target),
                units.force()
            ),
        )
    } else if let Some(budget) = args.energy {
        if !(budget.is_finite() && budget >= 0.0) {
            bail!(
                "--energy: {} is out of range; expected an energy >= 0 {}",
                Shown(budget),
                units.energy()
            );
        }
        match within_budget(points, budget) {
            Some(index) => (
                index,
                format!(
                    "the lightest wheel storing at most E = {} {}",
                    Shown(budget),
                    units.energy()
                ),
            ),
            None => {
                let least = points
                    .iter()
                    .map(|p| p.spin_energy)
                    .fold(f64::INFINITY, f64::min);
                emit(&format!(
                    "no point of {} stores at most {} {}: the least energy on the front is {} {} \
                     (its heaviest wheel)\n",
                    source.display(),
                    Shown(budget),
                    units.energy(),
                    Rounded(least, 0),
                    units.energy()
                ))?;
                return Ok(Outcome::Negative);
            }
        }
    } else {
        unreachable!("clap requires one rule")
    };
    let chosen = &points[index];
    let check = check_design(&problem, &chosen.wheel);
    let slack = slacks(
        &problem,
        &chosen.wheel,
        &[&check.lateral, &check.longitudinal],
        &chosen.active,
    );
    let slope = energy_slope(&problem, chosen.wheel.fraction, chosen.spin_energy)?;
    let multipliers = multipliers(
        &problem,
        chosen.wheel.fraction,
        chosen.spin_energy,
        &chosen.active,
    )?;
    let source_text = source.display().to_string();
    let selection = Selection {
        problem: &problem,
        source: &source_text,
        point: index + 1,
        of: points.len(),
        rule,
        wheel: chosen.wheel,
        check: &check,
        active: &chosen.active,
        slacks: &slack,
        slope,
        front_slope: front_slope(points, index),
        multipliers: &multipliers,
    };
    emit(&if args.json {
        String::from_utf8_lossy(&select_json(&selection)).into_owned()
    } else {
        select_text(&selection)
    })?;
    Ok(if check.pass() {
        Outcome::Success
    } else {
        Outcome::Negative
    })
}

fn lightest(points: &[FrontDesign]) -> usize {
    (0..points.len())
        .min_by(|&a, &b| points[a].wheel_weight.total_cmp(&points[b].wheel_weight))
        .expect("a front has points")
}

fn nearest(points: &[FrontDesign], target: f64) -> usize {
    (0..points.len())
        .min_by(|&a, &b| {
            (points[a].wheel_weight - target)
                .abs()
                .total_cmp(&(points[b].wheel_weight - target).abs())
        })
        .expect("a front has points")
}

fn within_budget(points: &[FrontDesign], budget: f64) -> Option<usize> {
    (0..points.len())
        .filter(|&k| points[k].spin_energy <= budget)
        .min_by(|&a, &b| points[a].wheel_weight.total_cmp(&points[b].wheel_weight))
}

/// The knee of a front: in coordinates `x = log W1`, `y = log E`, each
/// scaled so that the front's ends are 0 and 1, the point farthest from
/// the chord between the ends (on either side). Logarithms, because the
/// energy spans decades; where an energy is 0 (no spin needed) the plain
/// values are scaled instead. The ends themselves are the knee of a front
/// of two points or of a straight one.
fn knee(points: &[FrontDesign]) -> usize {
    let logs = points
        .iter()
        .all(|p| p.wheel_weight > 0.0 && p.spin_energy > 0.0);
    let coordinate = |p: &FrontDesign| {
        if logs {
            (p.wheel_weight.ln(), p.spin_energy.ln())
        } else {
            (p.wheel_weight, p.spin_energy)
        }
    };
    let (first, last) = (0, points.len() - 1);
    let (x0, y0) = coordinate(&points[first]);
    let (x1, y1) = coordinate(&points[last]);
    let scale = |v: f64, lo: f64, hi: f64| if hi != lo { (v - lo) / (hi - lo) } else { 0.0 };
    // In scaled coordinates the ends are (0, 0) and (1, 1) (or a
    // degenerate axis at 0), and the chord is x = y: the distance to it is
    // |x − y|/√2, so |x − y| orders the points.
    let distance = |p: &FrontDesign| {
        let (x, y) = coordinate(p);
        (scale(x, x0, x1) - scale(y, y0, y1)).abs()
    };
    (0..points.len())
        .max_by(|&a, &b| distance(&points[a]).total_cmp(&distance(&points[b])))
        .expect("a front has points")
}

/// `dE/dW1` of the front at `index` from its neighbouring points.
fn front_slope(points: &[FrontDesign], index: usize) -> Option<f64> {
    optimizer::sensitivity::front_slopes_of(
        &points
            .iter()
            .map(|p| (p.wheel_weight, p.spin_energy))
            .collect::<Vec<_>>(),
    )[index]
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::{Wheel, WheelShape};

    fn front(pairs: &[(f64, f64)]) -> Vec<FrontDesign> {
        pairs
            .iter()
            .map(|&(wheel_weight, spin_energy)| FrontDesign {
                wheel: Wheel {
                    shape: WheelShape::Disk,
                    fraction: wheel_weight / 10_000.0,
                    radius: 3.5,
                    spin: 1.0,
                },
                wheel_weight,
                spin_energy,
                axis: None,
                active: Vec::new(),
            })
            .collect()
    }

    #[test]
    fn the_knee_is_where_the_front_bends() {
        // A front that falls slowly, then steeply, bends at its late point.
        let late = [(1.0, 1000.0), (2.0, 900.0), (4.0, 800.0), (8.0, 10.0)];
        assert_eq!(knee(&front(&late)), 2);
        // An L: the energy falls steeply, then barely.
        let l_shape = [(1.0, 1000.0), (2.0, 20.0), (4.0, 12.0), (8.0, 10.0)];
        assert_eq!(knee(&front(&l_shape)), 1);
        // An energy of 0 uses the plain values: (0, 1), (0.5, 0.2), (1, 0).
        let with_zero = [(1.0, 10.0), (1.5, 2.0), (2.0, 0.0)];
        assert_eq!(knee(&front(&with_zero)), 1);
    }

    #[test]
    fn the_rules_pick_the_documented_points() {
        let points = front(&[(100.0, 50.0), (200.0, 30.0), (400.0, 20.0)]);
        assert_eq!(lightest(&points), 0);
        assert_eq!(nearest(&points, 260.0), 1);
        assert_eq!(nearest(&points, 1e9), 2);
        assert_eq!(within_budget(&points, 30.0), Some(1));
        assert_eq!(within_budget(&points, 50.0), Some(0));
        assert_eq!(within_budget(&points, 19.9), None);
    }
}
