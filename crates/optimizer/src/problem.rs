//! The sizing problem as a problem file states it (every key is listed in
//! docs/formats.md): the slung system, the flight envelope every design
//! must survive, the bounds on the wheel, the margins required of each mode
//! and how many Pareto points to report.
//!
//! Reading validates everything once, so that the solver can trust what it
//! is given: unknown, missing and mistyped keys, non-finite numbers, empty
//! or reversed ranges and physically impossible values are
//! [`ProblemError`]s that name the dotted key path (or, for bad TOML, the
//! line and column), and a value out of range says what is allowed.
//! An integer is accepted wherever a number is expected (`weight = 10000`).

use std::io::Read;
use std::path::Path;

use model::{Aero, Load, Mode, SlungLoad, Units, WheelShape};
use toml::{Table, Value};

use crate::drive::spec::{DriveSpec, Supply};
use crate::error::ProblemError;
use crate::requirement::{Kind, ModeRequirements, Requirement};
use crate::shown::Shown;

mod orientation;
pub use orientation::{AxisBounds, MAX_TILT_DEGREES};

/// A closed interval `[lo, hi]` with `lo <= hi`. `lo == hi` is allowed and
/// fixes the quantity: a single flight condition or cable length, a single
/// wheel radius or weight fraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end, included.
    pub lo: f64,
    /// Upper end, included.
    pub hi: f64,
}

/// The flight conditions every design must be stable in: the whole
/// rectangle `drag_to_weight × cable_length`, not only grid points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// δ = D/W flown, `0 < lo`.
    pub drag_to_weight: Range,
    /// Cable lengths `l`, `0 < lo`.
    pub cable_length: Range,
}

/// What the wheel may be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelBounds {
    /// Disk or ring.
    pub shape: WheelShape,
    /// Radius `r`, `0 < lo` and `hi` at most [`Load::max_wheel_radius`].
    pub radius: Range,
    /// `w = W1/W`, `0 <= lo` and `hi < 1`.
    pub weight_fraction: Range,
    /// Largest rim speed `ω1 r` (rim stress), `> 0`.
    pub max_tip_speed: f64,
    /// Where the spin axis may point (`axis`, default the pitch axis).
    pub axis: AxisBounds,
}

/// The margins each mode must keep everywhere in the envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct Requirements {
    /// Lateral quartic, Eq. (4).
    pub lateral: ModeRequirements,
    /// Longitudinal quartic, Eq. (3).
    pub longitudinal: ModeRequirements,
    /// Every root of the coupled motion of Eqs. (1)–(2) together
    /// (`coupled`), if given; `lateral` and `longitudinal` may then be
    /// empty, and off the pitch axis they are.
    pub coupled: Option<ModeRequirements>,
}

impl Requirements {
    /// The requirements on `mode`.
    pub fn of(&self, mode: Mode) -> &ModeRequirements {
        match mode {
            Mode::Lateral => &self.lateral,
            Mode::Longitudinal => &self.longitudinal,
        }
    }
}

/// How the Pareto front is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrontSettings {
    /// Number of Pareto points, in `[2, 10000]`.
    pub points: usize,
}

impl Default for FrontSettings {
    fn default() -> Self {
        FrontSettings { points: 30 }
    }
}

/// A validated problem file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Human-readable name, copied into the reports.
    pub name: String,
    /// Units, box and aerodynamics.
    pub system: SlungLoad,
    /// Flight conditions to survive.
    pub envelope: Envelope,
    /// Bounds on the design variables.
    pub wheel: WheelBounds,
    /// Required margins.
    pub stability: Requirements,
    /// Reporting of the front.
    pub front: FrontSettings,
    /// The installed drive to size with the wheel (`[drive]`), if given.
    pub drive: Option<DriveSpec>,
    /// `envelope.airspeed` as the file gave it, in [`Units::airspeed`]
    /// (kt or m/s), when it gave airspeeds instead of D/W;
    /// `envelope.drag_to_weight` then holds the equivalent D/W range.
    pub airspeed: Option<Range>,
    /// SHA-256 of the file's bytes, in lowercase hexadecimal: which file
    /// produced a result.
    pub sha256: String,
}

const TOP_KEYS: &[&str] = &[
    "name",
    "units",
    "load",
    "aero",
    "envelope",
    "wheel",
    "stability",
    "front",
    "drive",
];
const LOAD_KEYS: &[&str] = &["length", "width", "height", "weight", "gyration"];
const AERO_KEYS: &[&str] = &[
    "reference_area",
    "reference_length",
    "cd",
    "cl_alpha",
    "cm_alpha",
    "cy_beta",
    "cn_beta",
    "air_density",
];
const ENVELOPE_KEYS: &[&str] = &["drag_to_weight", "airspeed", "cable_length"];
const WHEEL_KEYS: &[&str] = &[
    "shape",
    "radius",
    "weight_fraction",
    "wheel_fraction",
    "max_tip_speed",
    "axis",
];
const STABILITY_KEYS: &[&str] = &["lateral", "longitudinal", "coupled"];
const MARGIN_KINDS: &[&str] = &["hurwitz", "decay_rate", "half_time", "damping"];
const FRONT_KEYS: &[&str] = &["points"];
const DRIVE_KEYS: &[&str] = &[
    "rim_density",
    "rim_allowable_stress",
    "poisson_ratio",
    "motor_torque_density",
    "motor_max_power",
    "max_spin_up_time",
    "supply",
    "storage_specific_energy",
    "drive_efficiency",
    "housing_fraction",
    "max_body_rate",
    "max_bearing_moment",
];

/// Each Pareto point is a full energy minimisation; more than this is a
/// typo, not a request.
pub const MAX_FRONT_POINTS: usize = 10_000;
/// A front needs its two ends.
pub const MIN_FRONT_POINTS: usize = 2;

/// The largest problem file read, in bytes (1 MiB): a problem file is a
/// few hundred bytes, and reading stops here, so that `/dev/zero` or a
/// wrong file is refused at once instead of filling the memory.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The smallest and largest box dimension (and radius of gyration)
/// accepted, in the file's length unit: far beyond any slung load at
/// both ends, and small enough that the cable-length scan (up to 10⁶ box
/// lengths, `cable` module) and the inertias stay well inside the range of
/// floating-point numbers.
pub const BOX_DIMENSION_RANGE: [f64; 2] = [1e-3, 1e6];

/// Allowed load weights (lbf or N). The physics is scale-free, but products
/// of the weight in the quartics' coefficients leave the floating-point
/// range beyond this (a weight of 10²⁰⁰ made the report's simulation
/// panic, and one of 10⁻²⁰⁰ a front infeasible).
pub const LOAD_WEIGHT_RANGE: [f64; 2] = [1e-50, 1e50];

impl Problem {
    /// Reads and validates a problem file's text.
    ///
    /// ```
    /// use slungwheel_optimizer::problem::Problem;
    /// use slungwheel_optimizer::requirement::{Kind, ModeRequirements};
    /// let text = include_str!("../../../problems/container-8x8x20.toml");
    /// let problem = Problem::from_toml_str(text).unwrap();
    /// assert_eq!(problem.system.load.weight, 10_000.0);
    /// assert_eq!(problem.stability.lateral, ModeRequirements::one(Kind::Hurwitz, 0.01));
    ///
    /// let typo = text.replace("max_tip_speed", "max_tip_sped");
    /// let error = Problem::from_toml_str(&typo).unwrap_err();
    /// assert!(error.to_string().starts_with("wheel.max_tip_sped: unknown key"));
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Problem, ProblemError> {
        Problem::read_table(&parse_table(text)?, || sha256_hex(text.as_bytes()))
    }

    /// Validates a problem file already parsed as TOML (a study edits the
    /// parsed base problem per case, then reads it as a problem file). Its
    /// [`Problem::sha256`] is that of the table written out as TOML, the
    /// file it stands for.
    pub fn from_table(table: &Table) -> Result<Problem, ProblemError> {
        Problem::read_table(table, || sha256_hex(table.to_string().as_bytes()))
    }

    /// Reads `table`; `sha256` gives the hash of the text it came from,
    /// worked out only when the table is valid.
    fn read_table(table: &Table, sha256: impl FnOnce() -> String) -> Result<Problem, ProblemError> {
        let root = Section::new(String::new(), table, TOP_KEYS)?;
        let name = read_name(&root.required("name")?)?;
        let units = root
            .required("units")?
            .one_of(&[Units::Imperial, Units::Si], Units::name)?;
        let load = read_load(&root.section("load", LOAD_KEYS)?, units)?;
        let aero = read_aero(&root.section("aero", AERO_KEYS)?)?;
        let system = SlungLoad { units, load, aero };
        let (envelope, airspeed) =
            read_envelope(&root.section("envelope", ENVELOPE_KEYS)?, &system)?;
        let wheel = read_wheel(&root.section("wheel", WHEEL_KEYS)?, &load, units)?;
        let stability = read_stability(&root.section("stability", STABILITY_KEYS)?, &wheel.axis)?;
        let front = match root.optional("front") {
            Some(front) => read_front(&front.section(FRONT_KEYS)?)?,
            None => FrontSettings::default(),
        };
        let drive = root
            .optional("drive")
            .map(|field| {
                orientation::check_drive_axis(&field, &wheel.axis, stability.coupled.is_some())?;
                read_drive(&field.section(DRIVE_KEYS)?, wheel.shape)
            })
            .transpose()?;
        Ok(Problem {
            name,
            system,
            envelope,
            wheel,
            stability,
            front,
            drive,
            airspeed,
            sha256: sha256(),
        })
    }

    /// Reads and validates a problem file; a read error names the file. At
    /// most [`MAX_FILE_BYTES`] are read: a longer file is refused without
    /// reading the rest.
    pub fn from_file(path: &Path) -> Result<Problem, ProblemError> {
        let file = std::fs::File::open(path).map_err(|source| ProblemError::Io {
            path: path.to_owned(),
            source,
        })?;
        Problem::from_reader(file, path)
    }

    /// Reads and validates a problem from `reader` (standard input, say),
    /// with the limit of [`Problem::from_file`]; `name` stands for it in
    /// messages.
    pub fn from_reader(reader: impl Read, name: &Path) -> Result<Problem, ProblemError> {
        Problem::from_toml_str(&read_limited(reader, name)?)
    }
}

/// A problem file's text (or a study file's): at most [`MAX_FILE_BYTES`]
/// are read, a longer file is refused without reading the rest, and
/// invalid UTF-8 is a syntax error at its place; a read error names the
/// file.
pub fn read_text(path: &Path) -> Result<String, ProblemError> {
    let file = std::fs::File::open(path).map_err(|source| ProblemError::Io {
        path: path.to_owned(),
        source,
    })?;
    read_limited(file, path)
}

/// The text of `reader`, read as [`read_text`] reads a file; `name` stands
/// for it in messages.
fn read_limited(reader: impl Read, name: &Path) -> Result<String, ProblemError> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|source| ProblemError::Io {
            path: name.to_owned(),
            source,
        })?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ProblemError::TooLarge {
            path: name.to_owned(),
            limit: MAX_FILE_BYTES,
        });
    }
    utf8(&bytes)
}

/// A problem file's text as TOML, before its keys are read; bad TOML is a
/// syntax error at its line and column.
pub fn parse_table(text: &str) -> Result<Table, ProblemError> {
    text.parse().map_err(|error| syntax_error(text, &error))
}

/// SHA-256 of `bytes` as 64 lowercase hexadecimal digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest as _;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}

/// The file's bytes as text; invalid UTF-8 is a syntax error at its place.
fn utf8(bytes: &[u8]) -> Result<String, ProblemError> {
    String::from_utf8(bytes.to_vec()).map_err(|error| {
        let valid = &bytes[..error.utf8_error().valid_up_to()];
        let text = std::str::from_utf8(valid).expect("valid up to here");
        let line_start = text.rfind('\n').map_or(0, |newline| newline + 1);
        ProblemError::Syntax {
            line: text.matches('\n').count() + 1,
            column: text[line_start..].chars().count() + 1,
            message: "invalid UTF-8: a problem file is UTF-8 text".to_owned(),
        }
    })
}

/// Whether `c` is one of Unicode's 66 noncharacters (U+FDD0–U+FDEF and the
/// last two code points of every plane, U+FFFE and U+FFFF among them),
/// which XML, and so the SVG reports, does not allow.
fn is_noncharacter(c: char) -> bool {
    let code = c as u32;
    (0xFDD0..=0xFDEF).contains(&code) || code & 0xFFFE == 0xFFFE
}

/// Whether `c` may not appear in a name: a control character (it would
/// reach the terminal raw and make the SVG reports ill-formed) or a
/// noncharacter.
fn is_forbidden_in_name(c: char) -> bool {
    c.is_control() || is_noncharacter(c)
}

fn read_name(field: &Field) -> Result<String, ProblemError> {
    let name = field.string()?;
    match name
        .chars()
        .enumerate()
        .find(|(_, c)| is_forbidden_in_name(*c))
    {
        Some((position, c)) => Err(field.error(format!(
            "contains U+{:04X} at character {}; a name may not contain control characters \
             (tab, newline, escape, …) or Unicode noncharacters (U+FFFE, U+FFFF, …)",
            c as u32,
            position + 1
        ))),
        None => Ok(name.to_owned()),
    }
}

/// User text quoted in a message, with control characters and
/// noncharacters escaped (`\u{1b}`), so that a message never sends raw
/// escape sequences to the terminal.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if is_forbidden_in_name(c) {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn read_load(load: &Section, units: Units) -> Result<Load, ProblemError> {
    let dimension = |key: &str| load.required(key)?.box_dimension(units);
    Ok(Load {
        length: dimension("length")?,
        width: dimension("width")?,
        height: dimension("height")?,
        weight: {
            let [lo, hi] = LOAD_WEIGHT_RANGE;
            load.required("weight")?.number_where(
                &format!(
                    "a weight in [{}, {}] {} (beyond that the quartics' coefficients leave the \
                     floating-point range)",
                    Shown(lo),
                    Shown(hi),
                    units.force()
                ),
                |x| (lo..=hi).contains(&x),
            )?
        },
        gyration: load
            .optional("gyration")
            .map(|field| read_gyration(field, units))
            .transpose()?,
    })
}

fn read_gyration(field: Field, units: Units) -> Result<[f64; 3], ProblemError> {
    let [kx, ky, kz] = field.elements("[kx, ky, kz]")?;
    Ok([
        kx.box_dimension(units)?,
        ky.box_dimension(units)?,
        kz.box_dimension(units)?,
    ])
}

fn read_aero(aero: &Section) -> Result<Aero, ProblemError> {
    Ok(Aero {
        reference_area: aero.required("reference_area")?.positive()?,
        reference_length: aero.required("reference_length")?.positive()?,
        cd: aero.required("cd")?.positive()?,
        cl_alpha: aero.required("cl_alpha")?.number()?,
        cm_alpha: aero.required("cm_alpha")?.number()?,
        cy_beta: aero.required("cy_beta")?.number()?,
        cn_beta: aero.required("cn_beta")?.number()?,
        air_density: aero.required("air_density")?.positive()?,
    })
}

/// The largest D/W accepted: beyond it the cable trails within 6° of the
/// horizontal, which no slung-load flight does.
pub const MAX_DRAG_TO_WEIGHT: f64 = 10.0;
/// The longest cable accepted, in multiples of the box's largest dimension:
/// far beyond any real sling, and inside the range in which stable cable
/// lengths are searched (`cable` module) and margins stay representable.
pub const MAX_CABLE_IN_BOX_LENGTHS: f64 = 1e5;

/// The envelope, and the airspeed range when the file gave airspeeds: it
/// gives exactly one of `drag_to_weight` and `airspeed` (kt or m/s), the
/// latter converted through `D = ½ρU0²·S·CD`, which is increasing in `U0`,
/// so that a range of airspeeds is the range of D/W between its ends'.
fn read_envelope(
    envelope: &Section,
    system: &SlungLoad,
) -> Result<(Envelope, Option<Range>), ProblemError> {
    let (load, units) = (&system.load, system.units);
    let (drag_to_weight, airspeed) = match (
        envelope.optional("drag_to_weight"),
        envelope.optional("airspeed"),
    ) {
        (Some(delta_field), None) => {
            let drag_to_weight = delta_field.positive_range()?;
            if drag_to_weight.hi > MAX_DRAG_TO_WEIGHT {
                return Err(delta_field.error(format!(
                    "high end {} is out of range; expected 0 < low <= high <= \
                     {MAX_DRAG_TO_WEIGHT} (beyond that the cable trails within 6° of the \
                     horizontal)",
                    Shown(drag_to_weight.hi)
                )));
            }
            (drag_to_weight, None)
        }
        (None, Some(speed_field)) => {
            let speeds = speed_field.positive_range()?;
            let drag_to_weight = Range {
                lo: system.drag_to_weight_at(speeds.lo),
                hi: system.drag_to_weight_at(speeds.hi),
            };
            let unit = units.airspeed();
            if !(drag_to_weight.lo > 0.0 && drag_to_weight.hi <= MAX_DRAG_TO_WEIGHT) {
                return Err(speed_field.error(format!(
                    "[{}, {}] {unit} is D/W [{}, {}] for this box (D = ½ρU0²·S·CD); expected \
                     0 < D/W <= {MAX_DRAG_TO_WEIGHT}, that is airspeeds up to {} {unit}",
                    Shown(speeds.lo),
                    Shown(speeds.hi),
                    Shown(drag_to_weight.lo),
                    Shown(drag_to_weight.hi),
                    Shown(system.airspeed(MAX_DRAG_TO_WEIGHT)),
                )));
            }
            (drag_to_weight, Some(speeds))
        }
        (Some(_), Some(_)) => {
            return Err(field_error(
                child_path(&envelope.path, "drag_to_weight"),
                "give either envelope.drag_to_weight (D/W) or envelope.airspeed, not both",
            ));
        }
        (None, None) => {
            return Err(field_error(
                child_path(&envelope.path, "drag_to_weight"),
                format!(
                    "missing; give envelope.drag_to_weight = [low, high] (D/W) or \
                     envelope.airspeed = [low, high] ({})",
                    units.airspeed()
                ),
            ));
        }
    };
    let cable_field = envelope.required("cable_length")?;
    let cable_length = cable_field.positive_range()?;
    let longest = MAX_CABLE_IN_BOX_LENGTHS * load.length.max(load.width).max(load.height);
    if cable_length.hi > longest {
        let unit = units.length();
        return Err(cable_field.error(format!(
            "high end {} {unit} is out of range; expected 0 < low <= high <= {} {unit} \
             ({MAX_CABLE_IN_BOX_LENGTHS:e} times the box's largest dimension)",
            Shown(cable_length.hi),
            Shown(longest),
        )));
    }
    Ok((
        Envelope {
            drag_to_weight,
            cable_length,
        },
        airspeed,
    ))
}

fn read_wheel(wheel: &Section, load: &Load, units: Units) -> Result<WheelBounds, ProblemError> {
    let shape = wheel
        .required("shape")?
        .one_of(&[WheelShape::Disk, WheelShape::Ring], WheelShape::name)?;

    let radius_field = wheel.required("radius")?;
    let radius = radius_field.positive_range()?;
    let axis = orientation::read_axis(wheel)?;
    orientation::check_radius(&radius_field, radius, &axis, load, units)?;
    let max_radius = load.max_wheel_radius();
    if axis.is_pitch() && radius.hi > max_radius {
        let unit = units.length();
        return Err(radius_field.error(format!(
            "{} {unit} does not fit in the box: at most {} {unit} \
             (half the smaller of length and height, since the wheel spins about the y axis)",
            Shown(radius.hi),
            Shown(max_radius),
        )));
    }

    // `wheel_fraction`, the name of the quantity everywhere else, is
    // accepted as another spelling of the file's `weight_fraction`.
    let fraction_field = match (
        wheel.optional("weight_fraction"),
        wheel.optional("wheel_fraction"),
    ) {
        (Some(field), None) | (None, Some(field)) => field,
        (Some(_), Some(_)) => {
            return Err(field_error(
                child_path(&wheel.path, "wheel_fraction"),
                "wheel.wheel_fraction is another spelling of wheel.weight_fraction; give one",
            ));
        }
        (None, None) => wheel.required("weight_fraction")?,
    };
    let weight_fraction = fraction_field.range()?;
    let allowed = "expected 0 <= low <= high < 1";
    if weight_fraction.lo < 0.0 {
        return Err(fraction_field.error(format!(
            "low end {} is out of range; {allowed}",
            Shown(weight_fraction.lo)
        )));
    }
    if weight_fraction.hi >= 1.0 {
        return Err(fraction_field.error(format!(
            "high end {} is out of range; {allowed} (the wheel is part of the slung weight)",
            Shown(weight_fraction.hi)
        )));
    }

    Ok(WheelBounds {
        shape,
        radius,
        weight_fraction,
        max_tip_speed: wheel.required("max_tip_speed")?.positive()?,
        axis,
    })
}

fn read_stability(stability: &Section, axis: &AxisBounds) -> Result<Requirements, ProblemError> {
    let coupled = orientation::read_coupled(stability)?;
    let mode = |key| orientation::read_mode(stability, key, axis, coupled.is_some());
    Ok(Requirements {
        lateral: mode("lateral")?,
        longitudinal: mode("longitudinal")?,
        coupled,
    })
}

fn read_margin(field: Field) -> Result<ModeRequirements, ProblemError> {
    let Value::Table(table) = field.value else {
        return Err(field.wrong_type("a table such as { hurwitz = 0.01 }"));
    };
    let margin = Section::new(field.path.clone(), table, MARGIN_KINDS)?;
    let below_one = |x: f64| (0.0..1.0).contains(&x);
    let mut list = Vec::new();
    for kind in Kind::ALL {
        let Some(value) = margin.optional(kind.name()) else {
            continue;
        };
        let value = match kind {
            Kind::Hurwitz => value.number_where(
                "a number in [0, 1) (eta is below 1 for every stable quartic)",
                below_one,
            )?,
            Kind::DecayRate => value.number_where("a number >= 0 (1/s)", |x| x >= 0.0)?,
            Kind::HalfTime => value.number_where("a number > 0 (s)", |x| x > 0.0)?,
            Kind::Damping => value.number_where(
                "a number in [0, 1) (a complex pair has a damping ratio below 1)",
                below_one,
            )?,
        };
        list.push(Requirement { kind, value });
    }
    if list.is_empty() {
        return Err(field.error(format!(
            "expected at least one of {}, found none",
            MARGIN_KINDS.join(", ")
        )));
    }
    Ok(ModeRequirements { list })
}

fn read_front(front: &Section) -> Result<FrontSettings, ProblemError> {
    let points = match front.optional("points") {
        Some(field) => {
            let points = field.integer()?;
            match usize::try_from(points) {
                Ok(points) if (MIN_FRONT_POINTS..=MAX_FRONT_POINTS).contains(&points) => points,
                _ => {
                    return Err(field.error(format!(
                        "{points} is out of range; expected an integer in \
                         [{MIN_FRONT_POINTS}, {MAX_FRONT_POINTS}]"
                    )));
                }
            }
        }
        None => FrontSettings::default().points,
    };
    Ok(FrontSettings { points })
}

/// `[drive]`: every number positive unless said otherwise; the storage
/// keys belong to `supply = "storage"` only, and `poisson_ratio` to a disk
/// only, so that no value given is silently ignored.
fn read_drive(drive: &Section, shape: WheelShape) -> Result<DriveSpec, ProblemError> {
    let poisson_ratio = match (shape, drive.optional("poisson_ratio")) {
        (WheelShape::Disk, _) => Some(
            drive
                .required("poisson_ratio")?
                .number_where("a number in (-1, 0.5]", |nu| nu > -1.0 && nu <= 0.5)?,
        ),
        (WheelShape::Ring, None) => None,
        (WheelShape::Ring, Some(field)) => {
            return Err(field.error(
                "only for wheel.shape = \"disk\": a thin ring's hoop stress does not depend on it",
            ));
        }
    };
    let supply_field = drive.required("supply")?;
    let supply_name = supply_field.one_of(&["storage", "aircraft"], |name| name)?;
    let storage_keys = ["storage_specific_energy", "drive_efficiency"];
    let supply = if supply_name == "storage" {
        Supply::Storage {
            specific_energy: drive.required(storage_keys[0])?.positive()?,
            efficiency: drive
                .required(storage_keys[1])?
                .number_where("a number in (0, 1]", |eta| eta > 0.0 && eta <= 1.0)?,
        }
    } else {
        if let Some(field) = storage_keys.iter().find_map(|key| drive.optional(key)) {
            return Err(field
                .error("only for supply = \"storage\": with \"aircraft\" no energy is carried"));
        }
        Supply::Aircraft
    };
    Ok(DriveSpec {
        rim_density: drive.required("rim_density")?.positive()?,
        rim_allowable_stress: drive.required("rim_allowable_stress")?.positive()?,
        poisson_ratio,
        motor_torque_density: drive.required("motor_torque_density")?.positive()?,
        motor_max_power: drive.required("motor_max_power")?.positive()?,
        max_spin_up_time: drive.required("max_spin_up_time")?.positive()?,
        supply,
        housing_fraction: drive
            .required("housing_fraction")?
            .number_where("a number >= 0", |f| f >= 0.0)?,
        max_body_rate: drive.required("max_body_rate")?.positive()?,
        max_bearing_moment: drive
            .optional("max_bearing_moment")
            .map(|field| field.positive())
            .transpose()?,
    })
}

/// A TOML parse error at its 1-based line and column.
fn syntax_error(text: &str, error: &toml::de::Error) -> ProblemError {
    // Without a span the parser ran out of input.
    let mut offset = error
        .span()
        .map_or(text.len(), |span| span.start)
        .min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |newline| newline + 1);
    ProblemError::Syntax {
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
        message: printable(error.message()),
    }
}

fn field_error(path: String, why: impl Into<String>) -> ProblemError {
    ProblemError::Field {
        path,
        why: why.into(),
    }
}

fn child_path(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_owned()
    } else {
        format!("{parent}.{key}")
    }
}

/// A table being read, with its path and the keys it may hold.
struct Section<'a> {
    path: String,
    table: &'a Table,
    keys: &'static [&'static str],
}

impl<'a> Section<'a> {
    /// Rejects unknown keys first, so that a misspelt key is reported as
    /// such and not as the missing key it was meant to be.
    fn new(
        path: String,
        table: &'a Table,
        keys: &'static [&'static str],
    ) -> Result<Self, ProblemError> {
        if let Some(unknown) = table.keys().find(|key| !keys.contains(&key.as_str())) {
            return Err(field_error(
                child_path(&path, &printable(unknown)),
                format!("unknown key; expected one of {}", keys.join(", ")),
            ));
        }
        Ok(Section { path, table, keys })
    }

    fn optional(&self, key: &str) -> Option<Field<'a>> {
        assert!(
            self.keys.contains(&key),
            "`{key}` is not a declared key of `{}`",
            self.path
        );
        self.table.get(key).map(|value| Field {
            path: child_path(&self.path, key),
            value,
        })
    }

    fn required(&self, key: &str) -> Result<Field<'a>, ProblemError> {
        self.optional(key)
            .ok_or_else(|| field_error(child_path(&self.path, key), "missing"))
    }

    fn section(
        &self,
        key: &str,
        keys: &'static [&'static str],
    ) -> Result<Section<'a>, ProblemError> {
        self.required(key)?.section(keys)
    }
}

/// One value with its path.
struct Field<'a> {
    path: String,
    value: &'a Value,
}

impl<'a> Field<'a> {
    fn error(&self, why: impl Into<String>) -> ProblemError {
        field_error(self.path.clone(), why)
    }

    fn wrong_type(&self, expected: &str) -> ProblemError {
        self.error(format!(
            "expected {expected}, found {}",
            describe(self.value)
        ))
    }

    fn section(self, keys: &'static [&'static str]) -> Result<Section<'a>, ProblemError> {
        match self.value {
            Value::Table(table) => Section::new(self.path, table, keys),
            _ => Err(self.wrong_type("a table")),
        }
    }

    fn string(&self) -> Result<&'a str, ProblemError> {
        match self.value {
            Value::String(text) => Ok(text),
            _ => Err(self.wrong_type("a string")),
        }
    }

    /// One of a fixed set of names, each given by `name`.
    fn one_of<T: Copy>(
        &self,
        options: &[T],
        name: fn(T) -> &'static str,
    ) -> Result<T, ProblemError> {
        let text = self.string()?;
        options
            .iter()
            .copied()
            .find(|&option| name(option) == text)
            .ok_or_else(|| {
                let names: Vec<String> = options
                    .iter()
                    .map(|&option| format!("\"{}\"", name(option)))
                    .collect();
                self.error(format!(
                    "unknown value \"{}\"; expected one of {}",
                    printable(text),
                    names.join(", ")
                ))
            })
    }

    fn integer(&self) -> Result<i64, ProblemError> {
        match self.value {
            Value::Integer(integer) => Ok(*integer),
            _ => Err(self.wrong_type("an integer")),
        }
    }

    /// A finite number; an integer counts, as users write `weight = 10000`.
    fn number(&self) -> Result<f64, ProblemError> {
        let number = match self.value {
            Value::Float(float) => *float,
            Value::Integer(integer) => *integer as f64,
            _ => return Err(self.wrong_type("a number")),
        };
        if number.is_finite() {
            Ok(number)
        } else {
            Err(self.error(format!(
                "expected a finite number, found {}",
                toml_spelling(number)
            )))
        }
    }

    /// A finite number for which `allowed` holds; `description` says which
    /// numbers those are.
    fn number_where(
        &self,
        description: &str,
        allowed: impl FnOnce(f64) -> bool,
    ) -> Result<f64, ProblemError> {
        let number = self.number()?;
        if allowed(number) {
            Ok(number)
        } else {
            Err(self.error(format!(
                "{} is out of range; expected {description}",
                Shown(number)
            )))
        }
    }

    fn positive(&self) -> Result<f64, ProblemError> {
        self.number_where("a number > 0", |x| x > 0.0)
    }

    /// A length of the box, within [`BOX_DIMENSION_RANGE`].
    fn box_dimension(&self, units: Units) -> Result<f64, ProblemError> {
        let [lo, hi] = BOX_DIMENSION_RANGE;
        let unit = units.length();
        self.number_where(
            &format!(
                "a length in [{}, {}] {unit} (a box beyond that is a typo; the limit keeps \
                 the cable-length scan and the inertias finite)",
                Shown(lo),
                Shown(hi)
            ),
            |x| (lo..=hi).contains(&x),
        )
    }

    /// The elements of an array of exactly `N` values; `shape` names them
    /// for the message, e.g. `[low, high]`.
    fn elements<const N: usize>(&self, shape: &str) -> Result<[Field<'a>; N], ProblemError> {
        let expected = format!("an array of {N} numbers {shape}");
        let Value::Array(array) = self.value else {
            return Err(self.wrong_type(&expected));
        };
        if array.len() != N {
            let found = match array.len() {
                0 => "an empty array".to_owned(),
                1 => "an array of 1 element".to_owned(),
                many => format!("an array of {many} elements"),
            };
            return Err(self.error(format!("expected {expected}, found {found}")));
        }
        Ok(std::array::from_fn(|index| Field {
            path: format!("{}[{index}]", self.path),
            value: &array[index],
        }))
    }

    /// `[lo, hi]` with `lo <= hi`.
    fn range(&self) -> Result<Range, ProblemError> {
        let [lo, hi] = self.elements("[low, high]")?;
        let range = Range {
            lo: lo.number()?,
            hi: hi.number()?,
        };
        if range.lo > range.hi {
            return Err(self.error(format!(
                "range is reversed ({} > {}); expected [low, high] with low <= high",
                Shown(range.lo),
                Shown(range.hi)
            )));
        }
        Ok(range)
    }

    /// `[lo, hi]` with `0 < lo <= hi`.
    fn positive_range(&self) -> Result<Range, ProblemError> {
        let range = self.range()?;
        if range.lo <= 0.0 {
            return Err(self.error(format!(
                "low end {} is out of range; expected 0 < low <= high",
                Shown(range.lo)
            )));
        }
        Ok(range)
    }
}

/// What a value is, with its article, for "expected …, found …".
fn describe(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// A non-finite number as the user wrote it in TOML.
fn toml_spelling(number: f64) -> &'static str {
    if number.is_nan() {
        "nan"
    } else if number > 0.0 {
        "inf"
    } else {
        "-inf"
    }
}
