//! The problem as it was parsed, with the unit of every dimensional key:
//! `front.json`'s `input`, so that a result says what produced it, and
//! what `check --from` compares to tell whether a `front.json` belongs to
//! a problem file.

use std::collections::BTreeMap;

use optimizer::problem::{Problem, Range};
use optimizer::requirement::ModeRequirements;
use serde::Serialize;

/// `input`: the keys of the problem file, as read (after defaults), and
/// `units_of`, the unit of each dimensional key by its dotted path.
#[derive(Serialize)]
pub(crate) struct InputRecord {
    name: String,
    units: &'static str,
    load: LoadRecord,
    aero: AeroRecord,
    envelope: EnvelopeRecord,
    wheel: WheelBoundsRecord,
    stability: StabilityRecord,
    front: FrontRecord,
    units_of: BTreeMap<String, &'static str>,
}

#[derive(Serialize)]
struct LoadRecord {
    length: f64,
    width: f64,
    height: f64,
    weight: f64,
    /// `null`: a uniform solid box.
    gyration: Option<[f64; 3]>,
}

#[derive(Serialize)]
struct AeroRecord {
    reference_area: f64,
    reference_length: f64,
    cd: f64,
    cl_alpha: f64,
    cm_alpha: f64,
    cy_beta: f64,
    cn_beta: f64,
    air_density: f64,
}

/// `drag_to_weight` always; `airspeed` only when the file gave airspeeds,
/// and then `drag_to_weight` is their equivalent.
#[derive(Serialize)]
struct EnvelopeRecord {
    drag_to_weight: [f64; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    airspeed: Option<[f64; 2]>,
    cable_length: [f64; 2],
}

#[derive(Serialize)]
struct WheelBoundsRecord {
    shape: &'static str,
    radius: [f64; 2],
    weight_fraction: [f64; 2],
    max_tip_speed: f64,
}

#[derive(Serialize)]
struct StabilityRecord {
    lateral: BTreeMap<&'static str, f64>,
    longitudinal: BTreeMap<&'static str, f64>,
}

#[derive(Serialize)]
struct FrontRecord {
    points: usize,
}

fn pair(range: &Range) -> [f64; 2] {
    [range.lo, range.hi]
}

fn requirements(mode: &ModeRequirements) -> BTreeMap<&'static str, f64> {
    mode.list.iter().map(|r| (r.kind.name(), r.value)).collect()
}

impl InputRecord {
    pub(crate) fn new(problem: &Problem) -> Self {
        let system = &problem.system;
        let (load, aero, units) = (&system.load, &system.aero, system.units);
        let length = units.length();
        let mut units_of: BTreeMap<String, &'static str> = [
            ("load.length", length),
            ("load.width", length),
            ("load.height", length),
            ("load.weight", units.force()),
            ("load.gyration", length),
            ("aero.reference_area", area(units)),
            ("aero.reference_length", length),
            ("aero.cl_alpha", "1/rad"),
            ("aero.cm_alpha", "1/rad"),
            ("aero.cy_beta", "1/rad"),
            ("aero.cn_beta", "1/rad"),
            ("aero.air_density", units.density()),
            ("envelope.cable_length", length),
            ("wheel.radius", length),
            ("wheel.max_tip_speed", units.speed()),
        ]
        .into_iter()
        .map(|(key, unit)| (key.to_owned(), unit))
        .collect();
        if problem.airspeed.is_some() {
            units_of.insert("envelope.airspeed".to_owned(), units.airspeed());
        }
        for (mode, list) in [
            ("stability.lateral", &problem.stability.lateral),
            ("stability.longitudinal", &problem.stability.longitudinal),
        ] {
            for requirement in &list.list {
                let unit = requirement.kind.unit();
                if !unit.is_empty() {
                    units_of.insert(format!("{mode}.{}", requirement.kind.name()), unit);
                }
            }
        }
        InputRecord {
            name: problem.name.clone(),
            units: units.name(),
            load: LoadRecord {
                length: load.length,
                width: load.width,
                height: load.height,
                weight: load.weight,
                gyration: load.gyration,
            },
            aero: AeroRecord {
                reference_area: aero.reference_area,
                reference_length: aero.reference_length,
                cd: aero.cd,
                cl_alpha: aero.cl_alpha,
                cm_alpha: aero.cm_alpha,
                cy_beta: aero.cy_beta,
                cn_beta: aero.cn_beta,
                air_density: aero.air_density,
            },
            envelope: EnvelopeRecord {
                drag_to_weight: pair(&problem.envelope.drag_to_weight),
                airspeed: problem.airspeed.as_ref().map(pair),
                cable_length: pair(&problem.envelope.cable_length),
            },
            wheel: WheelBoundsRecord {
                shape: problem.wheel.shape.name(),
                radius: pair(&problem.wheel.radius),
                weight_fraction: pair(&problem.wheel.weight_fraction),
                max_tip_speed: problem.wheel.max_tip_speed,
            },
            stability: StabilityRecord {
                lateral: requirements(&problem.stability.lateral),
                longitudinal: requirements(&problem.stability.longitudinal),
            },
            front: FrontRecord {
                points: problem.front.points,
            },
            units_of,
        }
    }
}

/// The unit of an area: ft² or m².
fn area(units: model::Units) -> &'static str {
    match units {
        model::Units::Imperial => "ft²",
        model::Units::Si => "m²",
    }
}

/// The `input` record of `problem` as a JSON value, for comparing with the
/// `input` of a `front.json`.
pub fn input_json(problem: &Problem) -> serde_json::Value {
    serde_json::to_value(InputRecord::new(problem)).expect("plain structs serialise to JSON")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{container, container_si};

    #[test]
    fn input_holds_every_key_of_the_file_with_units() {
        let problem = container();
        let input = input_json(&problem);
        assert_eq!(input["units"], "imperial");
        assert_eq!(input["load"]["weight"], 10_000.0);
        assert_eq!(input["load"]["gyration"], serde_json::Value::Null);
        assert_eq!(input["aero"]["air_density"], 0.002377);
        assert_eq!(
            input["envelope"]["drag_to_weight"],
            serde_json::json!([0.03, 0.1])
        );
        assert!(input["envelope"].get("airspeed").is_none());
        assert_eq!(
            input["wheel"]["weight_fraction"],
            serde_json::json!([0.002, 0.2])
        );
        assert_eq!(input["stability"]["lateral"]["hurwitz"], 0.01);
        assert_eq!(input["front"]["points"], 30);
        assert_eq!(input["units_of"]["wheel.max_tip_speed"], "ft/s");
        assert_eq!(input["units_of"]["aero.reference_area"], "ft²");
        let si = input_json(&container_si());
        assert_eq!(si["units_of"]["load.weight"], "N");
        assert_eq!(si["units_of"]["aero.air_density"], "kg/m³");
    }

    #[test]
    fn a_requirement_with_a_unit_has_its_unit() {
        let mut problem = container();
        problem.stability.longitudinal =
            ModeRequirements::one(optimizer::requirement::Kind::HalfTime, 600.0);
        let input = input_json(&problem);
        assert_eq!(input["stability"]["longitudinal"]["half_time"], 600.0);
        assert_eq!(input["units_of"]["stability.longitudinal.half_time"], "s");
        assert!(input["units_of"].get("stability.lateral.hurwitz").is_none());
    }
}
