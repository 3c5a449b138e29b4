//! The linearised lateral motion after a disturbance, integrated exactly
//! ([`model::StateSpace::response`]): `simulate.csv`, `simulate.svg`, the
//! summary `simulate` prints, and the report's time-response figure.
//!
//! The disturbance is a side gust: at `t = 0` the load has a sway velocity
//! of `U0·tan 1°` (a sideslip of 1°) and a yaw rate of 1°/s, and every
//! displacement and angle is zero. The motion is linear, so the size only
//! scales the curves. It leaves the wheel's roll momentum `A′p − Hψ` at
//! zero, so the load does not end up rolling at a constant rate; only its
//! roll angle, which nothing restores, settles at an offset.

use model::state_space::lateral::{SWAY_VELOCITY, YAW_RATE};
use model::{Mode, Quantity, SlungLoad, StateSpace, Units, Wheel};
use nalgebra::DVector;
use plotters::prelude::*;
use stability::Root;

use crate::ReportError;
use crate::plot::{CAPTION_SIZE, FONT, LABEL_SIZE, padded};
use crate::text::{prose, significant};

/// The gust's sideslip, `β0 = v0/U0`, in degrees.
pub const GUST_SIDESLIP_DEG: f64 = 1.0;
/// The gust's yaw rate, in degrees per second.
pub const GUST_YAW_RATE_DEG: f64 = 1.0;
/// The default duration, in periods of the slowest oscillatory mode.
pub const PERIODS: f64 = 6.0;
/// The longest default duration, in seconds: a mode with almost no
/// frequency would otherwise ask for hours.
pub const MAX_DEFAULT_DURATION: f64 = 600.0;
/// Size of `simulate.svg`, in pixels: three rows of panels, up to two columns.
pub const FIGURE_SIZE: (u32, u32) = (1200, 900);
/// Samples per period of the fastest oscillatory mode, so that the curves
/// follow it; the sample values are exact whatever the step.
const SAMPLES_PER_FASTEST_PERIOD: f64 = 20.0;
/// Fewest samples of a run.
const MIN_STEPS: usize = 400;
/// Most samples of a run written to `simulate.csv`.
pub const MAX_STEPS: usize = 20_000;

/// One integrated motion: a wheel (or none) and its states over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The wheel; [`Wheel::none`] for the box alone.
    pub wheel: Wheel,
    /// Roots of the lateral quartic, Eq. (4), least stable first.
    pub roots: Vec<Root>,
    /// The state at `k · step`, `k = 0, 1, …`.
    pub states: Vec<DVector<f64>>,
}

impl Run {
    /// The root with the largest real part: the late-time behaviour.
    pub fn slowest(&self) -> &Root {
        &self.roots[0]
    }
}

/// The response of the load with a wheel and, for comparison, without.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Unit system of the lengths and speeds.
    pub units: Units,
    /// δ = D/W of the flight condition.
    pub drag_to_weight: f64,
    /// Cable length `l`.
    pub cable_length: f64,
    /// Speed `U0` there.
    pub speed: f64,
    /// Time between samples, s.
    pub step: f64,
    /// The design's run first (the box alone when there is no wheel), then
    /// the box alone when a wheel was given.
    pub runs: Vec<Run>,
}

/// The initial state: the gust of [`GUST_SIDESLIP_DEG`] and [`GUST_YAW_RATE_DEG`].
pub fn gust(speed: f64) -> DVector<f64> {
    let mut x = DVector::zeros(model::state_space::LATERAL_STATES.len());
    x[SWAY_VELOCITY] = speed * GUST_SIDESLIP_DEG.to_radians().tan();
    x[YAW_RATE] = GUST_YAW_RATE_DEG.to_radians();
    x
}

/// [`PERIODS`] periods of the slowest oscillatory mode (the longest
/// period) of any run, capped at [`MAX_DEFAULT_DURATION`]; with no
/// oscillatory mode, as many time constants `1/|Re λ|` of the slowest
/// nonzero root.
pub fn default_duration(roots: &[&[Root]]) -> f64 {
    let all = roots.iter().flat_map(|run| run.iter());
    let longest_period = all
        .clone()
        .filter_map(|root| root.period)
        .fold(0.0, f64::max);
    let longest_time_constant = all
        .map(|root| root.value.re.abs())
        .filter(|&rate| rate > 0.0)
        .map(|rate| 1.0 / rate)
        .fold(0.0, f64::max);
    let duration = if longest_period > 0.0 {
        PERIODS * longest_period
    } else {
        PERIODS * longest_time_constant
    };
    if duration > 0.0 {
        duration.min(MAX_DEFAULT_DURATION)
    } else {
        MAX_DEFAULT_DURATION
    }
}

impl Simulation {
    /// The response at δ = `drag_to_weight` on a cable of `cable_length`
    /// to the gust, for `wheel` and the box alone, over `duration` seconds
    /// ([`default_duration`] when `None`), in at most `max_steps` steps.
    pub fn new(
        system: &SlungLoad,
        wheel: Option<&Wheel>,
        drag_to_weight: f64,
        cable_length: f64,
        duration: Option<f64>,
        max_steps: usize,
    ) -> Simulation {
        let flight = system.flight(drag_to_weight);
        let wheels: Vec<Wheel> = match wheel {
            Some(wheel) => vec![*wheel, Wheel::none()],
            None => vec![Wheel::none()],
        };
        let models: Vec<(Wheel, StateSpace, Vec<Root>)> = wheels
            .into_iter()
            .map(|wheel| {
                let mass = system.mass(&wheel);
                let quartic = model::quartic(Mode::Lateral, &mass, &flight, cable_length);
                (
                    wheel,
                    StateSpace::lateral(&mass, &flight, cable_length),
                    // A design too extreme to solve for has no roots to show.
                    stability::try_roots(&quartic).unwrap_or_default(),
                )
            })
            .collect();
        let all_roots: Vec<&[Root]> = models.iter().map(|(_, _, roots)| &roots[..]).collect();
        let duration = duration.unwrap_or_else(|| default_duration(&all_roots));
        let shortest_period = all_roots
            .iter()
            .flat_map(|roots| roots.iter().filter_map(|root| root.period))
            .fold(f64::INFINITY, f64::min);
        let steps = ((duration / shortest_period * SAMPLES_PER_FASTEST_PERIOD).ceil() as usize)
            .clamp(MIN_STEPS.min(max_steps), max_steps);
        let step = duration / steps as f64;
        let initial = gust(flight.u0);
        let runs = models
            .into_iter()
            .map(|(wheel, model, roots)| Run {
                wheel,
                roots,
                states: model.response(&initial, step, steps),
            })
            .collect();
        Simulation {
            units: system.units,
            drag_to_weight,
            cable_length,
            speed: flight.u0,
            step,
            runs,
        }
    }

    /// The time of sample `k`, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.step
    }

    /// The duration, s.
    pub fn duration(&self) -> f64 {
        self.time(self.runs[0].states.len() - 1)
    }

    /// `(time, value)` of state `state` of run `run`, in its display unit.
    pub(crate) fn series(&self, run: usize, state: usize) -> Vec<(f64, f64)> {
        let quantity = model::state_space::LATERAL_STATES[state].quantity;
        let (_, factor) = display_unit(self.units, quantity);
        self.runs[run]
            .states
            .iter()
            .enumerate()
            .map(|(k, x)| (self.time(k), x[state] * factor))
            .collect()
    }
}

/// The unit a quantity is written in, and the factor from the model's.
pub(crate) fn display_unit(units: Units, quantity: Quantity) -> (&'static str, f64) {
    match quantity {
        Quantity::Length => (units.length(), 1.0),
        Quantity::Speed => (units.speed(), 1.0),
        Quantity::Angle => ("deg", 1f64.to_degrees()),
        Quantity::AngularRate => ("deg/s", 1f64.to_degrees()),
    }
}

/// Column prefix of the comparison run.
const NO_WHEEL_PREFIX: &str = "no_wheel_";

/// `simulate.csv`: `time [s]`, then each lateral state with its unit
/// (angles in degrees); when a wheel was given, the same states of the box
/// alone follow, prefixed `no_wheel_`.
pub fn simulate_csv(simulation: &Simulation) -> Vec<u8> {
    let states = &model::state_space::LATERAL_STATES;
    let mut header = vec!["time [s]".to_owned()];
    for run in 0..simulation.runs.len() {
        let prefix = if run == 0 { "" } else { NO_WHEEL_PREFIX };
        for state in states {
            let (unit, _) = display_unit(simulation.units, state.quantity);
            header.push(format!("{prefix}{} [{unit}]", state.name));
        }
    }
    let mut csv = header.join(",");
    csv.push('\n');
    for k in 0..simulation.runs[0].states.len() {
        let mut fields = vec![simulation.time(k).to_string()];
        for run in &simulation.runs {
            for (state, value) in states.iter().zip(run.states[k].iter()) {
                let (_, factor) = display_unit(simulation.units, state.quantity);
                fields.push((value * factor).to_string());
            }
        }
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    csv.into_bytes()
}

/// The states each figure shows, one panel row each: what an observer
/// sees of the load.
pub(crate) const PLOTTED: [usize; 3] = [
    model::state_space::lateral::SWAY_DISPLACEMENT,
    model::state_space::lateral::YAW_ANGLE,
    model::state_space::lateral::ROLL_ANGLE,
];

pub(crate) fn run_title(units: Units, run: &Run) -> String {
    let root = run.slowest();
    let behaviour = if root.value.re < 0.0 {
        format!("decays, slowest Re λ {} 1/s", prose(root.value.re))
    } else {
        format!("UNSTABLE, Re λ {} 1/s", prose(root.value.re))
    };
    if run.wheel.fraction > 0.0 {
        format!(
            "wheel W1/W {}, r {} {}, {} rad/s: {behaviour}",
            prose(run.wheel.fraction),
            prose(run.wheel.radius),
            units.length(),
            prose(run.wheel.spin)
        )
    } else {
        format!("box alone: {behaviour}")
    }
}

/// The sway displacement, yaw and roll angles against time, one column of
/// panels per run, each panel scaled to its own curve; `size` in pixels.
pub fn simulate_svg(
    simulation: &Simulation,
    title: &str,
    size: (u32, u32),
) -> Result<String, ReportError> {
    let units = simulation.units;
    let mut svg = String::new();
    {
        let figure = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        figure.fill(&WHITE)?;
        let caption = format!(
            "{title}: response to a side gust at D/W {}, cable {} {}",
            significant(simulation.drag_to_weight, 3),
            significant(simulation.cable_length, 4),
            units.length()
        );
        let body = figure.titled(&caption, (FONT, CAPTION_SIZE))?;
        let panels = body.split_evenly((PLOTTED.len(), simulation.runs.len()));
        let duration = simulation.duration();
        for (k, panel) in panels.iter().enumerate() {
            let (row, column) = (k / simulation.runs.len(), k % simulation.runs.len());
            let run = &simulation.runs[column];
            let state = model::state_space::LATERAL_STATES[PLOTTED[row]];
            let (unit, _) = display_unit(units, state.quantity);
            let values = simulation.series(column, PLOTTED[row]);
            let lowest = values.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
            let highest = values.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max);
            let mut chart = ChartBuilder::on(panel);
            chart.margin(8).x_label_area_size(34).y_label_area_size(70);
            if row == 0 {
                chart.caption(run_title(units, run), (FONT, LABEL_SIZE));
            }
            let mut chart = chart.build_cartesian_2d(0.0..duration, padded(lowest, highest))?;
            chart
                .configure_mesh()
                .x_desc(if row + 1 == PLOTTED.len() {
                    "time [s]"
                } else {
                    ""
                })
                .y_desc(format!(
                    "{} {} [{unit}]",
                    state.name.replace('_', " "),
                    state.symbol
                ))
                .max_light_lines(1)
                .x_label_formatter(&|t| significant(*t, 3))
                .y_label_formatter(&|v| significant(*v, 3))
                .axis_desc_style((FONT, LABEL_SIZE - 2))
                .draw()?;
            let color = if column == 0 && run.wheel.fraction > 0.0 {
                RGBColor(31, 119, 180)
            } else {
                RGBColor(214, 39, 40)
            };
            chart.draw_series(LineSeries::new(values, color.stroke_width(2)))?;
        }
        figure.present()?;
    }
    Ok(svg)
}

/// What `simulate` prints: the flight condition, the disturbance, each
/// run's slowest root and the duration.
pub fn simulate_summary(simulation: &Simulation) -> String {
    let units = simulation.units;
    let mut out = format!(
        "lateral response at D/W {}, cable {} {}, speed U0 {} {}\n\
         disturbance: a side gust, sway velocity {} {} (sideslip {GUST_SIDESLIP_DEG}°) \
         and yaw rate {GUST_YAW_RATE_DEG} deg/s, everything else at rest\n",
        simulation.drag_to_weight,
        simulation.cable_length,
        units.length(),
        significant(simulation.speed, 4),
        units.speed(),
        significant(simulation.speed * GUST_SIDESLIP_DEG.to_radians().tan(), 4),
        units.speed(),
    );
    for run in &simulation.runs {
        let root = run.slowest();
        let value = root.value;
        let rate = if value.re < 0.0 {
            format!(
                "decays, amplitude halves every {} s",
                significant(std::f64::consts::LN_2 / -value.re, 4)
            )
        } else if value.re > 0.0 {
            format!(
                "UNSTABLE, amplitude doubles every {} s",
                significant(std::f64::consts::LN_2 / value.re, 4)
            )
        } else {
            "neutral".to_owned()
        };
        let period = root
            .period
            .map_or_else(String::new, |p| format!(", period {} s", significant(p, 4)));
        let label = if run.wheel.fraction > 0.0 {
            "with the wheel"
        } else {
            "box alone"
        };
        let root_text = if value.im == 0.0 {
            significant(value.re, 4)
        } else {
            format!(
                "{} ± {}i",
                significant(value.re, 4),
                significant(value.im.abs(), 4)
            )
        };
        out += &format!("{label:<15} slowest root {root_text} 1/s{period}: {rate}\n");
    }
    out += &format!(
        "{} s in {} steps of {} s (exact: matrix exponential)\n",
        significant(simulation.duration(), 4),
        simulation.runs[0].states.len() - 1,
        significant(simulation.step, 4)
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::WheelShape;
    use nalgebra::Complex;

    fn root(re: f64, im: f64) -> Root {
        Root::new(Complex::new(re, im))
    }

    #[test]
    fn the_default_duration_is_six_longest_periods_capped() {
        let roots = [root(-0.1, 0.5), root(-0.1, -0.5), root(-1.0, 2.0)];
        let period = std::f64::consts::TAU / 0.5;
        assert!((default_duration(&[&roots]) - 6.0 * period).abs() < 1e-12);
        let slow = [root(-0.01, 0.001)];
        assert_eq!(default_duration(&[&roots, &slow]), MAX_DEFAULT_DURATION);
        // No oscillation: six time constants of the slowest real root.
        let real = [root(-0.5, 0.0), root(-2.0, 0.0)];
        assert!((default_duration(&[&real]) - 12.0).abs() < 1e-12);
    }

    #[test]
    fn csv_has_time_then_every_state_with_units_and_the_box_alone_after() {
        let system = SlungLoad::container_8x8x20();
        let wheel = Wheel {
            shape: WheelShape::Disk,
            fraction: 0.05,
            radius: 3.0,
            spin: 60.0,
        };
        let simulation = Simulation::new(&system, Some(&wheel), 0.05, 90.0, Some(30.0), 500);
        let csv = String::from_utf8(simulate_csv(&simulation)).unwrap();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time [s],sway_velocity [ft/s],yaw_angle [deg],yaw_rate [deg/s],roll_angle [deg],\
             roll_rate [deg/s],sway_displacement [ft],no_wheel_sway_velocity [ft/s],\
             no_wheel_yaw_angle [deg],no_wheel_yaw_rate [deg/s],no_wheel_roll_angle [deg],\
             no_wheel_roll_rate [deg/s],no_wheel_sway_displacement [ft]"
        );
        // At least MIN_STEPS steps, at most the 500 asked for.
        let rows = simulation.runs[0].states.len();
        assert!((MIN_STEPS + 1..=501).contains(&rows), "{rows}");
        assert_eq!(lines.count(), rows);
        assert!((simulation.duration() - 30.0).abs() < 1e-12);
        // The box alone has no wheel to tip roll, which stays at rest.
        let bare = &simulation.runs[1];
        assert!(bare.states.iter().all(|x| x[3] == 0.0 && x[4] == 0.0));
        let svg = simulate_svg(&simulation, "test", FIGURE_SIZE).unwrap();
        assert!(svg.contains("box alone") && svg.contains("wheel W1/W 0.05"));
    }
}
