//! The shipped problem files, mutated thousands of times by a deterministic
//! generator: bytes flipped, keys renamed or dropped, values replaced by
//! strings, `nan`, `inf`, huge, zero or negative numbers, lines duplicated,
//! the text truncated. Reading a mutant must never panic: it is either a
//! valid problem (a mutation can be harmless) whose every number the solver
//! can trust, or an error that names a key path or a line and column — and,
//! for a value out of range, says what is allowed. A sample goes through
//! the real binary: exit 2 with the error on stderr and nothing written for
//! an invalid file, 0 or 1 for a valid one, and never a panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use optimizer::error::ProblemError;
use optimizer::problem::{AxisBounds, Problem, Range};
use optimizer::requirement::Kind;

mod common;
use common::root;

/// Mutants read in process, per shipped file.
const MUTANTS_PER_FILE: usize = 10_000;
/// Mutants also run through the binary, over all files.
const BINARY_SAMPLE: usize = 200;
/// A valid mutant asking for more Pareto points than this is not run
/// through the binary: each point is a full solve.
const BINARY_MAX_POINTS: usize = 60;
/// Longest a single `solve` of a mutant may take.
const BINARY_DEADLINE: Duration = Duration::from_secs(60);

/// xorshift64* (Vigna 2016): small, fast, and the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `0..n`, `n > 0`.
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }
}

/// The shipped problem files, by name.
fn shipped() -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = std::fs::read_dir(root().join("problems"))
        .expect("problems/ exists")
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            (
                path.file_name().unwrap().to_string_lossy().into_owned(),
                text,
            )
        })
        .collect();
    files.sort();
    assert!(files.len() >= 2, "problems/ holds the shipped files");
    files
}

/// Values that replace a value: wrong types, non-finite, out of range,
/// malformed.
const REPLACEMENTS: &[&str] = &[
    "\"high\"",
    "\"\"",
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "1e308",
    "1.7976931348623157e308",
    "1e400",
    "-1e308",
    "5e-324",
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "-1e-9",
    "99999999999999999999",
    "9223372036854775807",
    "-9223372036854775808",
    "1",
    "2",
    "0.999999",
    "1.0",
    "true",
    "1979-05-27",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "[\"a\", \"b\"]",
    "[nan, 1.0]",
    "[1.0, inf]",
    "[-1.0, 1.0]",
    "[2.0, 1.0]",
    "[0.0, 0.0]",
    "[1e308, 1e308]",
    "{}",
    "{ hurwitz = 0.01, damping = 0.1 }",
    "{ decay_rate = -1.0 }",
    "{ damping = 1.0 }",
    "{ hurwitz = 1.0 }",
    "{ hurwitz = nan }",
    "{ margin = 0.1 }",
    "\"disk\"",
    "\"ring\"",
    "\"si\"",
    "\"imperial\"",
    "= 1",
    "",
];

/// Junk spliced into the text.
const JUNK: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    "'",
    "#",
    ",",
    ".",
    "\n",
    "[[load]]\n",
    "[load]\n",
    "x = 1\n",
    "é",
    "\u{0}",
    "\u{feff}",
    "\t",
    "\r\n",
    "\"\"\"",
    "0x",
    "_",
];

/// A line's key and where its value starts and ends (before any comment
/// and the line's end).
fn key_and_value(line: &str) -> Option<(&str, usize, usize)> {
    let eq = line.find('=')?;
    let key = line[..eq].trim();
    if key.is_empty() || key.starts_with('#') || key.starts_with('[') {
        return None;
    }
    let content = line.trim_end_matches(['\n', '\r']).len();
    let end = line.find('#').filter(|&hash| hash > eq).unwrap_or(content);
    Some((key, eq + 1, end))
}

/// What a mutation did, for the messages of failing checks.
#[derive(Debug, Clone)]
struct Mutation {
    description: String,
    /// `Some((table, key))` when a single value was replaced by a number,
    /// so that an out-of-range error must say what is allowed.
    numeric_value_of: Option<(String, String)>,
}

/// The table each line is in (`""` before the first header).
fn tables(lines: &[&str]) -> Vec<String> {
    let mut current = String::new();
    lines
        .iter()
        .map(|line| {
            let t = line.trim();
            if t.starts_with('[')
                && !t.starts_with("[[")
                && let Some(end) = t.find(']')
            {
                current = t[1..end].trim().to_owned();
            }
            current.clone()
        })
        .collect()
}

/// One random mutation of `text` (as bytes: a flip may leave UTF-8).
fn mutate_once(text: &[u8], rng: &mut Rng) -> (Vec<u8>, Mutation) {
    let plain = |description: String| Mutation {
        description,
        numeric_value_of: None,
    };
    let Ok(utf8) = std::str::from_utf8(text) else {
        // Already not UTF-8: only byte-level mutations.
        let mut bytes = text.to_vec();
        let at = rng.below(bytes.len().max(1));
        bytes.truncate(at);
        return (bytes, plain(format!("truncated at byte {at}")));
    };
    let lines: Vec<&str> = utf8.split_inclusive('\n').collect();
    let in_table = tables(&lines);
    let valued: Vec<usize> = (0..lines.len())
        .filter(|&i| key_and_value(lines[i]).is_some())
        .collect();
    let rebuild = |replace: usize, with: &str| -> Vec<u8> {
        let mut out = String::new();
        for (i, line) in lines.iter().enumerate() {
            out.push_str(if i == replace { with } else { line });
        }
        out.into_bytes()
    };
    // Mutations of a `key = value` line need one.
    let op = match rng.below(9) {
        2..=5 if valued.is_empty() => 8,
        op => op,
    };
    match op {
        0 => {
            let mut bytes = text.to_vec();
            let at = rng.below(bytes.len());
            let new = if rng.chance(4) {
                rng.next() as u8
            } else {
                b' ' + rng.below(95) as u8
            };
            bytes[at] = new;
            (
                bytes,
                plain(format!("byte {at} {:#04x} → {new:#04x}", text[at])),
            )
        }
        1 => {
            let at = rng.below(text.len() + 1);
            (
                text[..at].to_vec(),
                plain(format!("truncated at byte {at}")),
            )
        }
        2 | 3 => {
            let i = *rng.pick(&valued);
            let (key, start, end) = key_and_value(lines[i]).unwrap();
            let replacement = *rng.pick(REPLACEMENTS);
            let line = format!("{} {replacement} {}", &lines[i][..start], &lines[i][end..]);
            let numeric = replacement.parse::<f64>().is_ok()
                && !replacement.contains("nan")
                && !replacement.contains("inf");
            (
                rebuild(i, &line),
                Mutation {
                    description: format!("[{}] {key} = {replacement}", in_table[i]),
                    numeric_value_of: numeric.then(|| (in_table[i].clone(), key.to_owned())),
                },
            )
        }
        4 => {
            // One element of an array, or a value inside an inline table.
            let i = *rng.pick(&valued);
            let (key, start, end) = key_and_value(lines[i]).unwrap();
            let value = &lines[i][start..end];
            let numbers: Vec<(usize, usize)> = number_spans(value);
            if numbers.is_empty() {
                return mutate_once(text, rng);
            }
            let (a, b) = *rng.pick(&numbers);
            let replacement = *rng.pick(REPLACEMENTS);
            let line = format!(
                "{}{}{replacement}{}{}",
                &lines[i][..start],
                &value[..a],
                &value[b..],
                &lines[i][end..]
            );
            (
                rebuild(i, &line),
                plain(format!(
                    "[{}] {key}: {} → {replacement}",
                    in_table[i],
                    &value[a..b]
                )),
            )
        }
        5 => {
            let i = *rng.pick(&valued);
            let (key, _, _) = key_and_value(lines[i]).unwrap();
            let renamed = match rng.below(4) {
                0 => format!("{key}s"),
                1 => key.chars().skip(1).collect(),
                2 => key.to_uppercase(),
                _ => {
                    let other = lines[*rng.pick(&valued)];
                    key_and_value(other).unwrap().0.to_owned()
                }
            };
            let line = lines[i].replacen(key, &renamed, 1);
            (
                rebuild(i, &line),
                plain(format!("[{}] {key} renamed {renamed}", in_table[i])),
            )
        }
        6 => {
            let i = rng.below(lines.len());
            (
                rebuild(i, ""),
                plain(format!("dropped line {}: {}", i + 1, lines[i].trim_end())),
            )
        }
        7 => {
            let i = rng.below(lines.len());
            let doubled = format!("{}{}", lines[i], lines[i]);
            (
                rebuild(i, &doubled),
                plain(format!("doubled line {}: {}", i + 1, lines[i].trim_end())),
            )
        }
        _ => {
            let mut at = rng.below(utf8.len() + 1);
            while !utf8.is_char_boundary(at) {
                at -= 1;
            }
            let junk = *rng.pick(JUNK);
            let mut out = utf8[..at].to_owned();
            out.push_str(junk);
            out.push_str(&utf8[at..]);
            (
                out.into_bytes(),
                plain(format!("inserted {junk:?} at byte {at}")),
            )
        }
    }
}

/// Byte spans of the numbers in a value such as `[0.3, 3.5]` or `{ hurwitz = 0.01 }`.
fn number_spans(value: &str) -> Vec<(usize, usize)> {
    let bytes = value.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() || (bytes[i] == b'-' && i + 1 < bytes.len()) {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || b".+-_".contains(&bytes[i]))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// One to three mutations; the last single numeric replacement is kept for
/// the out-of-range check only when it is the only mutation.
fn mutant(name: &str, text: &str, rng: &mut Rng) -> (Vec<u8>, Mutation) {
    let rounds = 1 + rng.below(3);
    let mut bytes = text.as_bytes().to_vec();
    let mut all: Vec<Mutation> = Vec::new();
    for _ in 0..rounds {
        if bytes.is_empty() {
            break;
        }
        let (next, mutation) = mutate_once(&bytes, rng);
        bytes = next;
        all.push(mutation);
    }
    let numeric_value_of = match all.as_slice() {
        [only] => only.numeric_value_of.clone(),
        _ => None,
    };
    let steps: Vec<&str> = all.iter().map(|m| m.description.as_str()).collect();
    let description = format!("{name}: {}", steps.join("; "));
    (
        bytes,
        Mutation {
            description,
            numeric_value_of,
        },
    )
}

/// How reading a mutant turned out.
enum Read {
    Valid(Box<Problem>),
    Invalid(String),
    NotUtf8,
}

/// Reads a mutant in process; panics (the test failing) if reading panics
/// or the error does not say where.
fn read(bytes: &[u8], mutation: &Mutation) -> Read {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Read::NotUtf8;
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| Problem::from_toml_str(text)));
    let result = outcome
        .unwrap_or_else(|_| panic!("reading panicked after: {}\n{text}", mutation.description));
    match result {
        Ok(problem) => {
            assert_trustworthy(&problem, text, mutation);
            Read::Valid(Box::new(problem))
        }
        Err(error) => {
            assert_says_where(&error, text, mutation);
            Read::Invalid(error.to_string())
        }
    }
}

/// An error names a key path, or the line and column of bad TOML; a value
/// out of range says what is allowed.
fn assert_says_where(error: &ProblemError, text: &str, mutation: &Mutation) {
    let message = error.to_string();
    let context = || format!("{message}\nafter: {}\n{text}", mutation.description);
    assert!(!message.trim().is_empty(), "empty message: {}", context());
    match error {
        ProblemError::Field { path, why } => {
            assert!(!path.is_empty(), "no key path: {}", context());
            assert!(!why.trim().is_empty(), "no reason: {}", context());
            assert!(message.starts_with(&format!("{path}: ")), "{}", context());
            if why.contains("out of range") || why.contains("does not fit") {
                assert!(
                    why.contains("expected") || why.contains("at most"),
                    "an out-of-range error must say what is allowed: {}",
                    context()
                );
            }
            if let Some((table, key)) = &mutation.numeric_value_of {
                let full = if table.is_empty() {
                    key.clone()
                } else {
                    format!("{table}.{key}")
                };
                // A number of the right type: any complaint about that key
                // says what the key allows.
                if path.starts_with(&full) && why != "missing" {
                    assert!(
                        why.contains("expected") || why.contains("at most"),
                        "the error for {full} does not say what is allowed: {}",
                        context()
                    );
                }
            }
        }
        ProblemError::Syntax {
            line,
            column,
            message: why,
        } => {
            let lines = text.split('\n').count();
            assert!(
                (1..=lines).contains(line) && *column >= 1,
                "line {line}, column {column} is not in the text ({lines} lines): {}",
                context()
            );
            assert!(!why.trim().is_empty(), "no reason: {}", context());
            assert!(
                message.starts_with(&format!("line {line}, column {column}: ")),
                "{}",
                context()
            );
        }
        ProblemError::Io { .. } | ProblemError::TooLarge { .. } => {
            panic!("a read error from text: {}", context())
        }
    }
}

fn assert_range(range: &Range, positive: bool, what: &str, context: &dyn Fn() -> String) {
    assert!(
        range.lo.is_finite() && range.hi.is_finite() && range.lo <= range.hi,
        "{what} {range:?}: {}",
        context()
    );
    if positive {
        assert!(range.lo > 0.0, "{what} {range:?}: {}", context());
    }
}

/// A valid problem holds only what the solver may trust.
fn assert_trustworthy(problem: &Problem, text: &str, mutation: &Mutation) {
    let context = || format!("accepted after: {}\n{text}", mutation.description);
    let load = &problem.system.load;
    for (what, x) in [
        ("length", load.length),
        ("width", load.width),
        ("height", load.height),
        ("weight", load.weight),
    ] {
        assert!(x.is_finite() && x > 0.0, "load.{what} = {x}: {}", context());
    }
    if let Some(k) = load.gyration {
        assert!(
            k.iter().all(|k| k.is_finite() && *k > 0.0),
            "{k:?}: {}",
            context()
        );
    }
    let a = &problem.system.aero;
    for (what, x, positive) in [
        ("reference_area", a.reference_area, true),
        ("reference_length", a.reference_length, true),
        ("cd", a.cd, true),
        ("air_density", a.air_density, true),
        ("cl_alpha", a.cl_alpha, false),
        ("cm_alpha", a.cm_alpha, false),
        ("cy_beta", a.cy_beta, false),
        ("cn_beta", a.cn_beta, false),
    ] {
        assert!(
            x.is_finite() && (!positive || x > 0.0),
            "aero.{what} = {x}: {}",
            context()
        );
    }
    assert_range(&problem.envelope.drag_to_weight, true, "D/W", &context);
    assert_range(&problem.envelope.cable_length, true, "cable", &context);
    let w = &problem.wheel;
    assert_range(&w.radius, true, "radius", &context);
    // A tilted wheel must fit at some allowed axis at its least radius;
    // larger ones are limited axis by axis as they are sized.
    let fits = w.axis.largest_radius(load);
    match w.axis {
        AxisBounds::Tilt { .. } => assert!(w.radius.lo <= fits, "{}", context()),
        _ => assert!(w.radius.hi <= fits, "{}", context()),
    }
    assert_range(&w.weight_fraction, false, "fraction", &context);
    assert!(
        w.weight_fraction.lo >= 0.0 && w.weight_fraction.hi < 1.0,
        "{}",
        context()
    );
    assert!(
        w.max_tip_speed.is_finite() && w.max_tip_speed > 0.0,
        "{}",
        context()
    );
    // With requirements on the coupled motion, the modes' own may be absent.
    let coupled = problem.stability.coupled.as_ref();
    for requirements in [&problem.stability.lateral, &problem.stability.longitudinal]
        .into_iter()
        .chain(coupled)
    {
        assert!(
            !requirements.list.is_empty() || coupled.is_some(),
            "{}",
            context()
        );
        for requirement in &requirements.list {
            let x = requirement.value;
            let ok = match requirement.kind {
                Kind::Hurwitz | Kind::Damping => (0.0..1.0).contains(&x),
                Kind::DecayRate => x.is_finite() && x >= 0.0,
                Kind::HalfTime => x.is_finite() && x > 0.0,
            };
            assert!(ok, "{requirement:?}: {}", context());
        }
    }
    assert!(
        (2..=10_000).contains(&problem.front.points),
        "{}",
        context()
    );
}

/// A fresh empty folder for this test.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slungwheel-malformed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `solve FILE --out DIR --quiet`, killed after [`BINARY_DEADLINE`].
fn solve_file(file: &Path, out: &Path) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_slungwheel"))
        .args([
            "solve",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > BINARY_DEADLINE {
            child.kill().unwrap();
            panic!("solve {} ran past {BINARY_DEADLINE:?}", file.display());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let output = child.wait_with_output().unwrap();
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn mutated_problem_files_are_read_or_rejected_with_a_location_never_a_panic() {
    let files = shipped();
    let mut rng = Rng(0x5EED_F11E_5EED_F11E);
    let (mut valid, mut invalid, mut not_utf8) = (0, 0, 0);
    for (name, text) in &files {
        for _ in 0..MUTANTS_PER_FILE {
            let (bytes, mutation) = mutant(name, text, &mut rng);
            match read(&bytes, &mutation) {
                Read::Valid(_) => valid += 1,
                Read::Invalid(_) => invalid += 1,
                Read::NotUtf8 => not_utf8 += 1,
            }
        }
    }
    let total = files.len() * MUTANTS_PER_FILE;
    assert_eq!(valid + invalid + not_utf8, total);
    // The mutations must mostly break the files, but not only trivially.
    assert!(invalid > total / 2, "{invalid} of {total} invalid");
    assert!(valid > total / 50, "{valid} of {total} valid");
    println!("{total} mutants: {valid} valid, {invalid} invalid, {not_utf8} not UTF-8");
}

#[test]
fn the_binary_rejects_invalid_mutants_with_exit_2_and_writes_nothing() {
    let files = shipped();
    let dir = scratch();
    let mut rng = Rng(0xB1BA_2E5A_4D1E_0001);
    let mut exits = [0usize; 3];
    // Every run is checked, and every failure reported at the end.
    let mut failures: Vec<String> = Vec::new();
    let mut run = 0;
    while run < BINARY_SAMPLE {
        let (name, text) = &files[run % files.len()];
        let (bytes, mutation) = mutant(name, text, &mut rng);
        let read = read(&bytes, &mutation);
        // One run in four solves a valid mutant; most mutants are invalid.
        let wanted = match &read {
            Read::Valid(problem) => run % 4 == 0 && problem.front.points <= BINARY_MAX_POINTS,
            _ => run % 4 != 0,
        };
        if !wanted {
            continue;
        }
        let file = dir.join(format!("mutant-{run}.toml"));
        std::fs::write(&file, &bytes).unwrap();
        let out = dir.join(format!("out-{run}"));
        let (code, stderr) = solve_file(&file, &out);
        let mut check = |ok: bool, what: &str| {
            if !ok {
                failures.push(format!(
                    "{what} after {}: exit {code:?}\n{stderr}",
                    mutation.description
                ));
            }
        };
        check(!stderr.contains("panicked"), "a panic");
        match read {
            Read::Valid(_) => {
                check(matches!(code, Some(0 | 1)), "a valid file not solved");
                for name in ["front.json", "front.csv", "front.svg"] {
                    match std::fs::read_to_string(out.join(name)) {
                        Ok(written) => check(!written.contains("NaN"), &format!("NaN in {name}")),
                        Err(error) => check(false, &format!("{name} not written ({error})")),
                    }
                }
            }
            Read::Invalid(message) => {
                check(code == Some(2), "an invalid file not exit 2");
                check(stderr.contains(&message), "the error not on stderr");
                check(!out.exists(), "output written for an invalid file");
            }
            Read::NotUtf8 => {
                check(code == Some(2), "a file that is not UTF-8 not exit 2");
                check(
                    stderr.contains(file.to_str().unwrap()) && stderr.contains("UTF-8"),
                    "a file that is not UTF-8 not named as such",
                );
                check(!out.exists(), "output written for a file that is not UTF-8");
            }
        }
        if let Some(code @ 0..=2) = code {
            exits[code as usize] += 1;
        }
        run += 1;
    }
    println!("{BINARY_SAMPLE} mutants through the binary, exits 0/1/2: {exits:?}");
    assert!(
        failures.is_empty(),
        "{} of {BINARY_SAMPLE} runs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(exits[2] > BINARY_SAMPLE / 2, "exit codes 0/1/2: {exits:?}");
    assert!(exits[0] + exits[1] > 0, "exit codes 0/1/2: {exits:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
