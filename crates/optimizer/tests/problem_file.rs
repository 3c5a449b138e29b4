//! Reading problem files (docs/formats.md, "Problem file"): the shipped examples
//! parse to the values they state, and each kind of bad input is an error
//! that says where it is and, for a value out of range, what is allowed.
//! Bad inputs are the imperial example with one edit.

use std::path::{Path, PathBuf};

use model::{Aero, Load, Units, WheelShape};
use slungwheel_optimizer::error::ProblemError;
use slungwheel_optimizer::problem::{Problem, Range};
use slungwheel_optimizer::requirement::{Kind, ModeRequirements, Requirement};

const IMPERIAL: &str = include_str!("../../../problems/container-8x8x20.toml");
const SI: &str = include_str!("../../../problems/container-si.toml");

const METRES_PER_FOOT: f64 = 0.3048;
const NEWTONS_PER_POUND: f64 = 4.448_221_615_260_5;

/// `base` with `from` replaced by `to`. `from` must occur exactly once, so
/// that a change to the example cannot silently turn a test into a no-op.
fn edit(base: &str, from: &str, to: &str) -> String {
    assert_eq!(base.matches(from).count(), 1, "`{from}` must occur once");
    base.replacen(from, to, 1)
}

/// The imperial example with one edit.
fn edited(from: &str, to: &str) -> String {
    edit(IMPERIAL, from, to)
}

/// The imperial example without the line that starts with `prefix`.
fn without_line(prefix: &str) -> String {
    let line = IMPERIAL
        .lines()
        .find(|line| line.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starts with `{prefix}`"));
    edited(&format!("{line}\n"), "")
}

fn parsed(text: &str) -> Problem {
    Problem::from_toml_str(text).unwrap_or_else(|error| panic!("{error}"))
}

/// Asserts that `text` is rejected for the value at `expected_path`, with a
/// reason containing `phrase`.
fn assert_field_error(text: &str, expected_path: &str, phrase: &str) {
    match Problem::from_toml_str(text) {
        Err(ProblemError::Field { path, why }) => {
            assert_eq!(path, expected_path, "reason: {why}");
            assert!(why.contains(phrase), "`{why}` lacks `{phrase}`");
        }
        other => panic!("expected an error at {expected_path}, got {other:?}"),
    }
}

/// Asserts the whole message, path included, as a user reads it.
fn assert_message(text: &str, message: &str) {
    let error = Problem::from_toml_str(text).expect_err("the edit must be rejected");
    assert_eq!(error.to_string(), message);
}

fn assert_relatively_close(actual: f64, expected: f64, what: &str) {
    let relative = ((actual - expected) / expected).abs();
    assert!(relative < 1e-6, "{what}: {actual} vs {expected}");
}

#[test]
fn imperial_example_has_the_stated_values() {
    let problem = parsed(IMPERIAL);
    assert_eq!(problem.name, "8x8x20 ft container, single-point suspension");
    assert_eq!(problem.system.units, Units::Imperial);
    assert_eq!(
        problem.system.load,
        Load {
            length: 20.0,
            width: 8.0,
            height: 8.0,
            weight: 10000.0,
            gyration: None,
        }
    );
    assert_eq!(
        problem.system.aero,
        Aero {
            reference_area: 64.0,
            reference_length: 20.0,
            cd: 0.8,
            cl_alpha: 0.5,
            cm_alpha: -1.0,
            cy_beta: -1.5,
            cn_beta: 0.3,
            air_density: 0.002377,
        }
    );
    assert_eq!(
        problem.envelope.drag_to_weight,
        Range { lo: 0.03, hi: 0.10 }
    );
    assert_eq!(
        problem.envelope.cable_length,
        Range {
            lo: 60.0,
            hi: 150.0
        }
    );
    assert_eq!(problem.wheel.shape, WheelShape::Disk);
    assert_eq!(problem.wheel.radius, Range { lo: 0.3, hi: 3.5 });
    assert_eq!(problem.wheel.weight_fraction, Range { lo: 0.002, hi: 0.2 });
    assert_eq!(problem.wheel.max_tip_speed, 600.0);
    assert_eq!(
        problem.stability.lateral,
        ModeRequirements::one(Kind::Hurwitz, 0.01)
    );
    assert_eq!(
        problem.stability.longitudinal,
        ModeRequirements::one(Kind::Hurwitz, 0.0)
    );
    assert_eq!(problem.front.points, 30);
}

#[test]
fn si_example_is_the_imperial_example_converted() {
    let imperial = parsed(IMPERIAL);
    let si = parsed(SI);
    assert!(si.name.contains("SI"), "{}", si.name);
    assert_eq!(si.system.units, Units::Si);

    let feet = |imperial: f64, si: f64, what: &str| {
        assert_relatively_close(si, imperial * METRES_PER_FOOT, what);
    };
    let (load_ft, load_m) = (imperial.system.load, si.system.load);
    feet(load_ft.length, load_m.length, "length");
    feet(load_ft.width, load_m.width, "width");
    feet(load_ft.height, load_m.height, "height");
    assert_relatively_close(load_m.weight, load_ft.weight * NEWTONS_PER_POUND, "weight");
    assert_eq!(load_m.gyration, None);

    let (aero_ft, aero_m) = (imperial.system.aero, si.system.aero);
    assert_relatively_close(
        aero_m.reference_area,
        aero_ft.reference_area * METRES_PER_FOOT * METRES_PER_FOOT,
        "reference_area",
    );
    feet(
        aero_ft.reference_length,
        aero_m.reference_length,
        "reference_length",
    );
    // Both files use their system's sea-level standard, which differ in
    // the fifth digit.
    assert_eq!(aero_m.air_density, 1.225);
    let dimensionless = |aero: Aero| {
        [
            aero.cd,
            aero.cl_alpha,
            aero.cm_alpha,
            aero.cy_beta,
            aero.cn_beta,
        ]
    };
    assert_eq!(dimensionless(aero_m), dimensionless(aero_ft));

    let ranges_in_feet = [
        (imperial.envelope.cable_length, si.envelope.cable_length),
        (imperial.wheel.radius, si.wheel.radius),
    ];
    for (range_ft, range_m) in ranges_in_feet {
        feet(range_ft.lo, range_m.lo, "low end");
        feet(range_ft.hi, range_m.hi, "high end");
    }
    feet(
        imperial.wheel.max_tip_speed,
        si.wheel.max_tip_speed,
        "max_tip_speed",
    );

    assert_eq!(si.envelope.drag_to_weight, imperial.envelope.drag_to_weight);
    assert_eq!(si.wheel.shape, imperial.wheel.shape);
    assert_eq!(si.wheel.weight_fraction, imperial.wheel.weight_fraction);
    assert_eq!(si.stability, imperial.stability);
    assert_eq!(si.front, imperial.front);
}

#[test]
fn from_file_reads_the_shipped_example() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../problems/container-8x8x20.toml");
    let problem = Problem::from_file(&path).unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(problem, parsed(IMPERIAL));
}

#[test]
fn integer_where_a_number_is_expected_is_accepted() {
    let problem = parsed(&edited("weight = 10000.0", "weight = 10000"));
    assert_eq!(problem.system.load.weight, 10000.0);
}

#[test]
fn gyration_when_given_is_read() {
    let problem = parsed(&edited("# gyration = ", "gyration = "));
    assert_eq!(problem.system.load.gyration, Some([3.27, 6.22, 6.22]));
}

#[test]
fn front_points_default_to_30() {
    let without_table = IMPERIAL.split("[front]").next().unwrap();
    assert_eq!(parsed(without_table).front.points, 30);
    assert_eq!(parsed(&without_line("points = ")).front.points, 30);
}

#[test]
fn every_margin_kind_is_read() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { decay_rate = 0.05 }",
    );
    let text = edit(
        &text,
        "longitudinal = { hurwitz = 0.0 }",
        "longitudinal = { damping = 0.1 }",
    );
    let problem = parsed(&text);
    assert_eq!(
        problem.stability.lateral,
        ModeRequirements::one(Kind::DecayRate, 0.05)
    );
    assert_eq!(
        problem.stability.longitudinal,
        ModeRequirements::one(Kind::Damping, 0.1)
    );
}

#[test]
fn syntax_error_gives_line_and_column() {
    let text = edited("cd = 0.8\n", "cd = = 0.8\n");
    let line = text
        .lines()
        .position(|line| line.starts_with("cd = "))
        .unwrap()
        + 1;
    let error = Problem::from_toml_str(&text).expect_err("a doubled `=`");
    match &error {
        ProblemError::Syntax {
            line: at_line,
            column,
            ..
        } => {
            // The second `=` of `cd = = 0.8` is in column 6.
            assert_eq!((*at_line, *column), (line, 6));
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
    assert!(
        error
            .to_string()
            .starts_with(&format!("line {line}, column 6: "))
    );
}

#[test]
fn unreadable_file_is_named() {
    let path = PathBuf::from("no/such/problem.toml");
    let error = Problem::from_file(&path).expect_err("the file does not exist");
    assert!(matches!(error, ProblemError::Io { .. }), "{error:?}");
    assert!(
        error
            .to_string()
            .starts_with("cannot read no/such/problem.toml: "),
        "{error}"
    );
}

#[test]
fn unknown_top_level_key() {
    let text = edited("units = ", "colour = \"red\"\nunits = ");
    assert_message(
        &text,
        "colour: unknown key; expected one of name, units, load, aero, envelope, wheel, stability, front, drive",
    );
}

#[test]
fn unknown_nested_key() {
    let text = edited("radius = [", "radious = [");
    assert_message(
        &text,
        "wheel.radious: unknown key; expected one of shape, radius, weight_fraction, wheel_fraction, \
         max_tip_speed, axis",
    );
}

#[test]
fn missing_top_level_key() {
    assert_message(&without_line("units = "), "units: missing");
}

#[test]
fn missing_nested_key() {
    assert_message(&without_line("weight = "), "load.weight: missing");
}

#[test]
fn wrong_type() {
    let text = edited("weight = 10000.0", "weight = \"10000\"");
    assert_message(&text, "load.weight: expected a number, found a string");
}

#[test]
fn nan_is_rejected() {
    let text = edited("cd = 0.8", "cd = nan");
    assert_message(&text, "aero.cd: expected a finite number, found nan");
}

#[test]
fn inf_is_rejected() {
    let text = edited("weight = 10000.0", "weight = inf");
    assert_field_error(&text, "load.weight", "expected a finite number, found inf");
}

#[test]
fn non_finite_range_end_names_the_element() {
    let text = edited(
        "cable_length = [60.0, 150.0]",
        "cable_length = [60.0, -inf]",
    );
    assert_field_error(&text, "envelope.cable_length[1]", "found -inf");
}

#[test]
fn range_element_of_wrong_type_names_the_element() {
    let text = edited(
        "cable_length = [60.0, 150.0]",
        "cable_length = [\"60\", 150.0]",
    );
    assert_field_error(
        &text,
        "envelope.cable_length[0]",
        "expected a number, found a string",
    );
}

#[test]
fn range_that_is_not_an_array() {
    let text = edited("cable_length = [60.0, 150.0]", "cable_length = 60.0");
    assert_field_error(
        &text,
        "envelope.cable_length",
        "expected an array of 2 numbers [low, high], found a float",
    );
}

#[test]
fn empty_range() {
    let text = edited("cable_length = [60.0, 150.0]", "cable_length = []");
    assert_field_error(&text, "envelope.cable_length", "found an empty array");
}

#[test]
fn one_element_range() {
    let text = edited("cable_length = [60.0, 150.0]", "cable_length = [60.0]");
    assert_message(
        &text,
        "envelope.cable_length: expected an array of 2 numbers [low, high], found an array of 1 element",
    );
}

#[test]
fn reversed_range() {
    let text = edited(
        "cable_length = [60.0, 150.0]",
        "cable_length = [150.0, 60.0]",
    );
    assert_message(
        &text,
        "envelope.cable_length: range is reversed (150 > 60); expected [low, high] with low <= high",
    );
}

#[test]
fn negative_weight() {
    let text = edited("weight = 10000.0", "weight = -10000.0");
    assert_message(
        &text,
        "load.weight: -10000 is out of range; expected a weight in [1e-50, 1e50] lbf (beyond \
         that the quartics' coefficients leave the floating-point range)",
    );
}

#[test]
fn zero_drag_to_weight() {
    let text = edited(
        "drag_to_weight = [0.03, 0.10]",
        "drag_to_weight = [0.0, 0.10]",
    );
    assert_message(
        &text,
        "envelope.drag_to_weight: low end 0 is out of range; expected 0 < low <= high",
    );
}

#[test]
fn negative_drag_to_weight() {
    let text = edited(
        "drag_to_weight = [0.03, 0.10]",
        "drag_to_weight = [-0.03, 0.10]",
    );
    assert_field_error(
        &text,
        "envelope.drag_to_weight",
        "low end -0.03 is out of range",
    );
}

#[test]
fn radius_that_does_not_fit_in_the_box() {
    let text = edited("radius = [0.3, 3.5]", "radius = [0.3, 5.0]");
    assert_message(
        &text,
        "wheel.radius: 5 ft does not fit in the box: at most 4 ft \
         (half the smaller of length and height, since the wheel spins about the y axis)",
    );
}

#[test]
fn radius_that_does_not_fit_is_told_in_the_problem_units() {
    let text = edit(SI, "radius = [0.09144, 1.0668]", "radius = [0.09144, 1.3]");
    assert_field_error(
        &text,
        "wheel.radius",
        "1.3 m does not fit in the box: at most 1.2192 m",
    );
}

#[test]
fn weight_fraction_of_one_or_more() {
    let text = edited(
        "weight_fraction = [0.002, 0.2]",
        "weight_fraction = [0.002, 1.0]",
    );
    assert_field_error(
        &text,
        "wheel.weight_fraction",
        "high end 1 is out of range; expected 0 <= low <= high < 1",
    );
}

#[test]
fn negative_weight_fraction() {
    let text = edited(
        "weight_fraction = [0.002, 0.2]",
        "weight_fraction = [-0.1, 0.2]",
    );
    assert_message(
        &text,
        "wheel.weight_fraction: low end -0.1 is out of range; expected 0 <= low <= high < 1",
    );
}

#[test]
fn unknown_units() {
    let text = edited("units = \"imperial\"", "units = \"metric\"");
    assert_message(
        &text,
        "units: unknown value \"metric\"; expected one of \"imperial\", \"si\"",
    );
}

#[test]
fn unknown_wheel_shape() {
    let text = edited("shape = \"disk\"", "shape = \"cube\"");
    assert_field_error(
        &text,
        "wheel.shape",
        "unknown value \"cube\"; expected one of \"disk\", \"ring\"",
    );
}

#[test]
fn margin_with_no_kind() {
    let text = edited("lateral = { hurwitz = 0.01 }", "lateral = {}");
    assert_message(
        &text,
        "stability.lateral: expected at least one of hurwitz, decay_rate, half_time, damping, found none",
    );
}

#[test]
fn several_kinds_are_all_required() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { damping = 0.1, half_time = 120.0, hurwitz = 0.01 }",
    );
    let problem = parsed(&text);
    assert_eq!(
        problem.stability.lateral.list,
        vec![
            Requirement {
                kind: Kind::Hurwitz,
                value: 0.01
            },
            Requirement {
                kind: Kind::HalfTime,
                value: 120.0
            },
            Requirement {
                kind: Kind::Damping,
                value: 0.1
            },
        ]
    );
}

#[test]
fn a_half_time_must_be_positive() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { half_time = 0.0 }",
    );
    assert_field_error(
        &text,
        "stability.lateral.half_time",
        "0 is out of range; expected a number > 0 (s)",
    );
}

#[test]
fn margin_of_unknown_kind() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwtiz = 0.01 }",
    );
    assert_field_error(
        &text,
        "stability.lateral.hurwtiz",
        "unknown key; expected one of hurwitz, decay_rate, half_time, damping",
    );
}

#[test]
fn margin_that_is_not_a_table() {
    let text = edited("lateral = { hurwitz = 0.01 }", "lateral = 0.01");
    assert_field_error(
        &text,
        "stability.lateral",
        "expected a table such as { hurwitz = 0.01 }, found a float",
    );
}

#[test]
fn hurwitz_margin_of_one() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { hurwitz = 1.0 }",
    );
    assert_field_error(
        &text,
        "stability.lateral.hurwitz",
        "1 is out of range; expected a number in [0, 1)",
    );
}

#[test]
fn negative_hurwitz_margin() {
    let text = edited(
        "longitudinal = { hurwitz = 0.0 }",
        "longitudinal = { hurwitz = -0.01 }",
    );
    assert_field_error(
        &text,
        "stability.longitudinal.hurwitz",
        "-0.01 is out of range; expected a number in [0, 1)",
    );
}

#[test]
fn negative_decay_rate() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { decay_rate = -0.05 }",
    );
    assert_field_error(
        &text,
        "stability.lateral.decay_rate",
        "-0.05 is out of range; expected a number >= 0",
    );
}

#[test]
fn damping_ratio_of_one() {
    let text = edited(
        "lateral = { hurwitz = 0.01 }",
        "lateral = { damping = 1.0 }",
    );
    assert_field_error(
        &text,
        "stability.lateral.damping",
        "1 is out of range; expected a number in [0, 1)",
    );
}

#[test]
fn too_few_front_points() {
    let text = edited("points = 30", "points = 1");
    assert_message(
        &text,
        "front.points: 1 is out of range; expected an integer in [2, 10000]",
    );
}

#[test]
fn too_many_front_points() {
    let text = edited("points = 30", "points = 10001");
    assert_field_error(&text, "front.points", "expected an integer in [2, 10000]");
}

#[test]
fn front_points_that_are_not_an_integer() {
    let text = edited("points = 30", "points = 30.0");
    assert_field_error(&text, "front.points", "expected an integer, found a float");
}

#[test]
fn gyration_of_wrong_length() {
    let text = edited("# gyration = [3.27, 6.22, 6.22]", "gyration = [3.27, 6.22]");
    assert_message(
        &text,
        "load.gyration: expected an array of 3 numbers [kx, ky, kz], found an array of 2 elements",
    );
}

#[test]
fn non_positive_gyration() {
    let text = edited(
        "# gyration = [3.27, 6.22, 6.22]",
        "gyration = [3.27, 0.0, 6.22]",
    );
    assert_field_error(
        &text,
        "load.gyration[1]",
        "0 is out of range; expected a length in [0.001, 1000000] ft",
    );
}

/// A box of 1e303 ft made the cable scan loop for ever; every dimension
/// has a range, stated in the message.
#[test]
fn box_dimensions_out_of_range() {
    for (from, key) in [
        ("\nlength = 20.0", "\nlength"),
        ("width = 8.0", "width"),
        ("height = 8.0", "height"),
    ] {
        for value in ["1e303", "1000000.5", "0.000999", "0.0", "-8.0"] {
            let text = edited(from, &format!("{key} = {value}"));
            let shown: f64 = value.parse().unwrap();
            assert_field_error(
                &text,
                &format!("load.{}", key.trim()),
                &format!(
                    "{} is out of range; expected a length in [0.001, 1000000] ft",
                    optimizer_shown(shown)
                ),
            );
        }
    }
    let text = edited(
        "# gyration = [3.27, 6.22, 6.22]",
        "gyration = [3.27, 6.22, 1e303]",
    );
    assert_field_error(
        &text,
        "load.gyration[2]",
        "1e303 is out of range; expected a length in [0.001, 1000000] ft",
    );
    // The SI example says metres, and the ends of the range are accepted.
    let text = edit(SI, "\nlength = 6.096", "\nlength = 1e-9");
    assert_field_error(
        &text,
        "load.length",
        "1e-9 is out of range; expected a length in [0.001, 1000000] m",
    );
    let largest = edited(
        "cable_length = [60.0, 150.0]",
        "cable_length = [60.0, 61.0]",
    )
    .replace("width = 8.0", "width = 1000000.0");
    assert_eq!(parsed(&largest).system.load.width, 1e6);
}

fn optimizer_shown(x: f64) -> String {
    slungwheel_optimizer::shown::Shown(x).to_string()
}

#[test]
fn names_with_control_characters_or_noncharacters_are_refused() {
    // TOML escapes, so that the file itself is plain text.
    for (bad, code, at) in [
        (r"a\u0000b", "U+0000", 2),
        (r"\u001b[31mred", "U+001B", 1),
        (r"bell\u0007", "U+0007", 5),
        (r"tab\tname", "U+0009", 4),
        (r"line\nbreak", "U+000A", 5),
        (r"del\u007f", "U+007F", 4),
        (r"c1\u0085", "U+0085", 3),
        (r"x\uFFFE", "U+FFFE", 2),
        (r"x\uFFFF", "U+FFFF", 2),
        (r"x\uFDD0", "U+FDD0", 2),
        (r"x\U0010FFFF", "U+10FFFF", 2),
    ] {
        let text = edited(
            "name = \"8x8x20 ft container, single-point suspension\"",
            &format!("name = \"{bad}\""),
        );
        assert_field_error(
            &text,
            "name",
            &format!(
                "contains {code} at character {at}; a name may not contain control characters"
            ),
        );
    }
    // Everything else of Unicode is a fine name, XML's specials included.
    let text = edited(
        "name = \"8x8x20 ft container, single-point suspension\"",
        r#"name = "Ünïcödé <box> & \"quotes\" 'apostrophes' ω1 ½ 𝛚 \u200d \uFFFD""#,
    );
    assert_eq!(
        parsed(&text).name,
        "Ünïcödé <box> & \"quotes\" 'apostrophes' ω1 ½ 𝛚 \u{200d} \u{fffd}"
    );
}

#[test]
fn messages_quote_user_text_without_raw_control_characters() {
    let text = edited("cd = 0.8", "cd = 0.8\n\"\\u001b[2J\" = 1");
    let error = Problem::from_toml_str(&text).unwrap_err().to_string();
    assert!(!error.contains('\u{1b}'), "{error:?}");
    assert!(error.starts_with(r"aero.\u{1b}[2J: unknown key"), "{error}");

    let text = edited("shape = \"disk\"", r#"shape = "di\u0007sk""#);
    let error = Problem::from_toml_str(&text).unwrap_err().to_string();
    assert!(!error.contains('\u{7}'), "{error:?}");
    assert!(error.contains(r#"unknown value "di\u{7}sk""#), "{error}");
}

#[test]
fn front_points_beyond_any_integer_type_are_refused() {
    for points in ["-9223372036854775808", "9223372036854775807", "-1", "10001"] {
        let text = edited("points = 30", &format!("points = {points}"));
        assert_field_error(
            &text,
            "front.points",
            &format!("{points} is out of range; expected an integer in [2, 10000]"),
        );
    }
}

fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "slungwheel-problem-file-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("problem.toml");
    std::fs::write(&path, bytes).unwrap();
    path
}

#[test]
fn a_file_over_one_mebibyte_is_refused_naming_the_limit() {
    // Valid TOML throughout, so that only the size can be the reason.
    let mut text = IMPERIAL.to_owned();
    while text.len() <= 1 << 20 {
        text.push_str("# padding padding padding padding padding padding padding padding\n");
    }
    let path = scratch_file("large", text.as_bytes());
    let error = Problem::from_file(&path).unwrap_err();
    assert!(
        matches!(
            error,
            ProblemError::TooLarge {
                limit: 1_048_576,
                ..
            }
        ),
        "{error:?}"
    );
    assert!(
        error
            .to_string()
            .contains("larger than 1 MiB (1048576 bytes)"),
        "{error}"
    );
    // Exactly at the limit is still read.
    let mut text = IMPERIAL.to_owned();
    text.push_str(&"#".repeat((1 << 20) - IMPERIAL.len() - 1));
    text.push('\n');
    assert_eq!(text.len(), 1 << 20);
    let path = scratch_file("at-limit", text.as_bytes());
    assert!(Problem::from_file(&path).is_ok());
}

#[test]
fn an_endless_file_is_refused_without_reading_it_all() {
    let error = Problem::from_file(Path::new("/dev/zero")).unwrap_err();
    assert!(matches!(error, ProblemError::TooLarge { .. }), "{error:?}");
}

#[test]
fn invalid_utf8_is_a_syntax_error_at_its_place() {
    let mut bytes = IMPERIAL.as_bytes().to_vec();
    let at = IMPERIAL.find("cd = 0.8").unwrap() + 5;
    bytes[at] = 0xff;
    let path = scratch_file("utf8", &bytes);
    let line = IMPERIAL[..at].matches('\n').count() + 1;
    match Problem::from_file(&path).unwrap_err() {
        ProblemError::Syntax {
            line: l,
            column,
            message,
        } => {
            assert_eq!((l, column), (line, 6));
            assert!(message.contains("UTF-8"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn cable_longer_than_any_sling() {
    let text = edited(
        "cable_length = [60.0, 150.0]",
        "cable_length = [60.0, 1e50]",
    );
    assert_message(
        &text,
        "envelope.cable_length: high end 1e50 ft is out of range; expected 0 < low <= high <= 2000000 ft \
         (1e5 times the box's largest dimension)",
    );
}

#[test]
fn drag_to_weight_beyond_any_flight() {
    let text = edited(
        "drag_to_weight = [0.03, 0.10]",
        "drag_to_weight = [0.03, 20.0]",
    );
    assert_message(
        &text,
        "envelope.drag_to_weight: high end 20 is out of range; expected 0 < low <= high <= 10 \
         (beyond that the cable trails within 6° of the horizontal)",
    );
}

const DRIVE: &str = include_str!("../../../problems/container-drive.toml");

#[test]
fn the_drive_example_reads_its_drive_and_the_others_have_none() {
    use slungwheel_optimizer::drive::{DriveSpec, Supply};
    assert_eq!(parsed(IMPERIAL).drive, None);
    assert_eq!(parsed(SI).drive, None);
    assert_eq!(
        parsed(DRIVE).drive,
        Some(DriveSpec {
            rim_density: 15.2315,
            rim_allowable_stress: 2_088_543.0,
            poisson_ratio: Some(0.3),
            motor_torque_density: 53.8196,
            motor_max_power: 14_751.2,
            max_spin_up_time: 600.0,
            supply: Supply::Storage {
                specific_energy: 5.8125e6,
                efficiency: 0.85,
            },
            housing_fraction: 0.5,
            max_body_rate: 0.5,
            max_bearing_moment: None,
        })
    );
    // Everything else is the imperial example's.
    let (with, without) = (parsed(DRIVE), parsed(IMPERIAL));
    assert_eq!(
        (with.system, with.envelope, with.wheel, with.stability),
        (
            without.system,
            without.envelope,
            without.wheel,
            without.stability
        )
    );
}

#[test]
fn drive_values_out_of_range_name_their_key() {
    let drive = |from: &str, to: &str| edit(DRIVE, from, to);
    assert_message(
        &drive("poisson_ratio = 0.3", "poisson_ratio = 0.6"),
        "drive.poisson_ratio: 0.6 is out of range; expected a number in (-1, 0.5]",
    );
    assert_message(
        &drive("poisson_ratio = 0.3\n", ""),
        "drive.poisson_ratio: missing",
    );
    assert_message(
        &drive("housing_fraction = 0.5", "housing_fraction = -0.1"),
        "drive.housing_fraction: -0.1 is out of range; expected a number >= 0",
    );
    assert_message(
        &drive("rim_density = 15.2315", "rim_density = 0"),
        "drive.rim_density: 0 is out of range; expected a number > 0",
    );
    assert_message(
        &drive(
            "# max_bearing_moment = 2000.0",
            "max_bearing_moment = \"big\"",
        ),
        "drive.max_bearing_moment: expected a number, found a string",
    );
    assert_message(
        &drive("max_spin_up_time = 600.0", "max_spin_up_time = inf"),
        "drive.max_spin_up_time: expected a finite number, found inf",
    );
}

/// D/W at airspeed `knots` for the imperial example, from the definition
/// of drag, D = ½ρU²·S·CD, with 1 kt = 6076.115… ft/h.
fn drag_to_weight_at_knots(knots: f64) -> f64 {
    let u = knots * 6_076.115_485_564_304 / 3600.0;
    0.5 * 0.002377 * u * u * 64.0 * 0.8 / 10_000.0
}

#[test]
fn an_airspeed_range_is_read_as_its_drag_to_weight_range() {
    let problem = parsed(&edited(
        "drag_to_weight = [0.03, 0.10]",
        "airspeed = [40, 75]",
    ));
    assert_eq!(problem.airspeed, Some(Range { lo: 40.0, hi: 75.0 }));
    let d = problem.envelope.drag_to_weight;
    assert_relatively_close(d.lo, drag_to_weight_at_knots(40.0), "low end");
    assert_relatively_close(d.hi, drag_to_weight_at_knots(75.0), "high end");
    assert!((d.lo - drag_to_weight_at_knots(40.0)).abs() <= 1e-15);
    assert_eq!(parsed(IMPERIAL).airspeed, None);
    // SI airspeeds are in m/s.
    let si = parsed(&edit(
        SI,
        "drag_to_weight = [0.03, 0.10]",
        "airspeed = [20, 40]",
    ));
    let u: f64 = 20.0;
    let expected = 0.5 * 1.225 * u * u * 5.94579 * 0.8 / 44_482.2;
    assert_relatively_close(si.envelope.drag_to_weight.lo, expected, "SI low end");
}

#[test]
fn exactly_one_of_drag_to_weight_and_airspeed_is_given() {
    assert_field_error(
        &edited(
            "drag_to_weight = [0.03, 0.10]",
            "drag_to_weight = [0.03, 0.10]\nairspeed = [40, 75]",
        ),
        "envelope.drag_to_weight",
        "give either envelope.drag_to_weight (D/W) or envelope.airspeed, not both",
    );
    assert_field_error(
        &without_line("drag_to_weight"),
        "envelope.drag_to_weight",
        "missing; give envelope.drag_to_weight = [low, high] (D/W) or envelope.airspeed = \
         [low, high] (kt)",
    );
    assert_field_error(
        &edited("drag_to_weight = [0.03, 0.10]", "airspeed = [40, 2000]"),
        "envelope.airspeed",
        "expected 0 < D/W <= 10, that is airspeeds up to",
    );
    assert_field_error(
        &edited("drag_to_weight = [0.03, 0.10]", "airspeed = [-40, 75]"),
        "envelope.airspeed",
        "low end -40 is out of range",
    );
}

#[test]
fn wheel_fraction_is_another_spelling_of_weight_fraction() {
    let problem = parsed(&edited("weight_fraction = [", "wheel_fraction = ["));
    assert_eq!(problem.wheel, parsed(IMPERIAL).wheel);
    assert_field_error(
        &edited(
            "weight_fraction = [0.002, 0.2]",
            "weight_fraction = [0.002, 0.2]\nwheel_fraction = [0.002, 0.2]",
        ),
        "wheel.wheel_fraction",
        "another spelling of wheel.weight_fraction; give one",
    );
    assert_field_error(
        &without_line("weight_fraction"),
        "wheel.weight_fraction",
        "missing",
    );
}

#[test]
fn the_problem_records_the_sha256_of_its_text() {
    // SHA-256 of "abc", FIPS 180-2 appendix B.1.
    assert_eq!(
        slungwheel_optimizer::problem::sha256_hex(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let problem = parsed(IMPERIAL);
    assert_eq!(
        problem.sha256,
        slungwheel_optimizer::problem::sha256_hex(IMPERIAL.as_bytes())
    );
    assert_ne!(problem.sha256, parsed(&format!("# x\n{IMPERIAL}")).sha256);
}

const TILTED: &str = include_str!("../../../problems/container-tilted.toml");

#[test]
fn empty_coupled_requirements_list_only_the_kinds_coupled_allows() {
    let text = edit(TILTED, "coupled = { decay_rate = 0.0002 }", "coupled = { }");
    assert_field_error(
        &text,
        "stability.coupled",
        "expected at least one of decay_rate, half_time, damping, found none",
    );
}

#[test]
fn a_mode_requirement_off_the_pitch_axis_is_named_even_without_coupled() {
    for key in ["lateral", "longitudinal"] {
        let text = edit(
            TILTED,
            "coupled = { decay_rate = 0.0002 }",
            &format!("{key} = {{ hurwitz = 0.01 }}"),
        );
        assert_field_error(
            &text,
            &format!("stability.{key}"),
            "applies only to a wheel about the pitch axis",
        );
    }
}
