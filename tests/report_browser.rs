//! `report.html` in a real browser (Chromium, headless): it renders, its
//! script runs without an error and finds every front point, and it asks
//! for nothing over the network. Each detector is first shown to catch a
//! page that does fail, so a silent browser cannot pass for a good page.
//!
//! These tests need `chromium-headless-shell` or `chromium` on the PATH
//! (`.ci/run` installs it) and fail without one: a report that was never
//! opened is not a tested report.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{EXAMPLE, run, scratch, stderr};

/// Longest a browser run may take before the test calls it hung.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(120);

/// The headless browser: the first of these names found on the PATH.
fn browser() -> PathBuf {
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in ["chromium-headless-shell", "chromium", "chromium-browser"] {
        for dir in std::env::split_paths(&path) {
            let candidate = dir.join(name);
            if candidate.is_file() {
                return candidate;
            }
        }
    }
    panic!(
        "no headless browser on the PATH: install Debian's chromium-headless-shell \
         (apt-get install -y chromium-headless-shell), as .ci/run does"
    );
}

/// What a browser run printed.
struct Printed {
    success: bool,
    stdout: String,
    stderr: String,
}

/// Runs the browser on `page` with `flags`, a fresh profile in `work`, no
/// background traffic of its own, and console messages on stderr. Its
/// output goes to files, which never fill up and stall it as a pipe can.
fn open(page: &Path, work: &Path, flags: &[String]) -> Printed {
    let runs = std::fs::read_dir(work).unwrap().count();
    let profile = work.join(format!("profile-{runs}"));
    let (stdout_path, stderr_path) = (
        work.join(format!("stdout-{runs}")),
        work.join(format!("stderr-{runs}")),
    );
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let mut child = Command::new(browser())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-default-apps",
            "--disable-sync",
            "--no-first-run",
            "--no-default-browser-check",
            "--enable-logging=stderr",
            "--v=0",
            &format!("--user-data-dir={}", profile.display()),
        ])
        .args(flags)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&stdout_path).unwrap())
        .stderr(std::fs::File::create(&stderr_path).unwrap())
        .spawn()
        .expect("the browser starts");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > BROWSER_TIMEOUT {
            child.kill().unwrap();
            panic!("the browser did not finish within {BROWSER_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Printed {
        success: status.success(),
        stdout: std::fs::read_to_string(stdout_path).unwrap(),
        stderr: std::fs::read_to_string(stderr_path).unwrap(),
    }
}

/// `solve` on the shipped example into a fresh folder; returns the folder
/// and the number of front points in its front.json.
fn solved(name: &str) -> (PathBuf, usize) {
    solved_from(EXAMPLE, name)
}

/// `solve` on `problem` into a fresh folder, as [`solved`].
fn solved_from(problem: &str, name: &str) -> (PathBuf, usize) {
    let dir = scratch(name);
    let out = run(&["solve", problem, "--out", dir.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let front: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("front.json")).unwrap()).unwrap();
    let points = front["points"].as_array().unwrap().len();
    assert!(points >= 2);
    (dir, points)
}

/// The DOM after the scripts ran, and the browser's console lines.
fn dom_and_console(page: &Path, work: &Path) -> (String, Vec<String>) {
    let out = open(page, work, &["--dump-dom".to_owned()]);
    assert!(out.success, "{}", out.stderr);
    let console = out
        .stderr
        .lines()
        .filter(|line| line.contains(":CONSOLE"))
        .map(str::to_owned)
        .collect();
    (out.stdout, console)
}

/// The value of `attribute` on the `<html>` element of a dumped DOM.
fn root_attribute(dom: &str, attribute: &str) -> Option<String> {
    let start = dom.find("<html")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let key = format!("{attribute}=\"");
    let at = tag.find(&key)? + key.len();
    Some(tag[at..at + tag[at..].find('"')?].to_owned())
}

/// The 1-based indices in the `data-point` attributes, in DOM order.
fn data_points(dom: &str) -> Vec<usize> {
    dom.split("data-point=\"")
        .skip(1)
        .map(|rest| rest[..rest.find('"').unwrap()].parse().unwrap())
        .collect()
}

#[test]
fn the_report_renders_with_every_front_point_and_no_script_error() {
    let (dir, points) = solved("render");
    let page = dir.join("report.html");

    // Detectors first: the same page with a failing script must be caught
    // by both the page's error marker and the console scan.
    let broken = dir.join("broken.html");
    let html = std::fs::read_to_string(&page).unwrap();
    std::fs::write(
        &broken,
        html.replace("</body>", "<script>undefinedFunction();</script></body>"),
    )
    .unwrap();
    let (dom, console) = dom_and_console(&broken, &dir);
    assert!(root_attribute(&dom, "data-error").is_some(), "error marker");
    assert!(
        console.iter().any(|line| line.contains("Uncaught")),
        "{console:?}"
    );

    let (dom, console) = dom_and_console(&page, &dir);
    assert!(console.is_empty(), "console output: {console:?}");
    assert_eq!(root_attribute(&dom, "data-error"), None);
    // The script ran to its end and found every point.
    assert_eq!(root_attribute(&dom, "data-ready"), Some(points.to_string()));
    assert_eq!(data_points(&dom), (1..=points).collect::<Vec<_>>());
    // One design panel per point, only the first shown.
    assert_eq!(dom.matches("data-design=\"").count(), points);
    assert_eq!(
        dom.matches("<section class=\"design\" data-design=\"1\">")
            .count(),
        1
    );

    let shot = dir.join("shot.png");
    let out = open(
        &page,
        &dir,
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1280,1000".to_owned(),
        ],
    );
    assert!(out.success, "{}", out.stderr);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let frame = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((frame.width, frame.height), (1280, 1000));
    let channels = frame.color_type.samples();
    let rgb: Vec<&[u8]> = pixels[..frame.buffer_size()]
        .chunks(channels)
        .map(|p| &p[..3])
        .collect();
    let mut distinct: Vec<&[u8]> = rgb.clone();
    distinct.sort_unstable();
    distinct.dedup();
    let not_white = rgb.iter().filter(|p| **p != [255, 255, 255]).count();
    assert!(distinct.len() > 200, "{} distinct colours", distinct.len());
    assert!(
        not_white > rgb.len() / 50,
        "{not_white} of {} pixels drawn",
        rgb.len()
    );
}

#[test]
fn the_tilted_report_renders_its_figures_against_tilt_angle() {
    let (dir, points) = solved_from("problems/container-tilted.toml", "tilted");
    let page = dir.join("report.html");
    let (dom, console) = dom_and_console(&page, &dir);
    assert!(console.is_empty(), "console output: {console:?}");
    assert_eq!(root_attribute(&dom, "data-error"), None);
    assert_eq!(root_attribute(&dom, "data-ready"), Some(points.to_string()));
    // The browser parsed each panel as SVG, curve and ring inside it: the
    // lightest, middle and heaviest designs, each against both angles.
    let panels: Vec<&str> = dom.split("<svg class=\"tilt\"").skip(1).collect();
    assert_eq!(panels.len(), 6);
    for panel in panels {
        let panel = &panel[..panel.find("</svg>").unwrap()];
        assert!(
            panel.contains("<polyline class=\"line\" points=\""),
            "{panel}"
        );
        assert!(panel.contains("<circle class=\"design-root\""), "{panel}");
        assert!(panel.contains("<line class=\"required\""), "{panel}");
    }
}

/// Every URL the network stack was asked for, from a net log.
fn requested_urls(net_log: &Path) -> Vec<String> {
    let log: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(net_log).unwrap()).unwrap();
    let mut urls: Vec<String> = log["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|event| event["params"]["url"].as_str())
        .map(str::to_owned)
        .collect();
    urls.sort();
    urls.dedup();
    urls
}

#[test]
fn the_report_makes_no_network_request() {
    let (dir, _) = solved("offline");
    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();

    // Statically: no address of anything outside the file.
    for forbidden in [
        "http:",
        "https:",
        "ws:",
        "wss:",
        "ftp:",
        "//",
        "@import",
        "<link",
        "<iframe",
        "<object",
        "<embed",
        "fetch(",
        "XMLHttpRequest",
        "WebSocket",
        "EventSource",
        "sendBeacon",
        "import(",
    ] {
        // `//` also rules out protocol-relative addresses; the page has no
        // comments of that form either.
        assert!(
            !html.contains(forbidden),
            "report.html contains {forbidden:?}"
        );
    }
    for attribute in ["src=", "href=", "url(", "srcset=", "action=", "poster="] {
        for (at, _) in html.match_indices(attribute) {
            let value = html[at + attribute.len()..].trim_start_matches(['"', '\'']);
            assert!(
                value.starts_with("data:") || value.starts_with('#'),
                "{attribute} refers to {}",
                &value[..value.len().min(40)]
            );
        }
    }

    // Dynamically: the net log of a real load lists no URL. The detector
    // first sees a page that does ask for one (on the local discard port,
    // so that nothing leaves the machine).
    let control = dir.join("control.html");
    std::fs::write(
        &control,
        "<!DOCTYPE html><img src=\"http://127.0.0.1:9/probe.png\">",
    )
    .unwrap();
    let log = |name: &str| {
        [
            "--dump-dom".to_owned(),
            format!("--log-net-log={}", dir.join(name).display()),
            "--net-log-capture-mode=Default".to_owned(),
        ]
    };
    let out = open(&control, &dir, &log("control.json"));
    assert!(out.success, "{}", out.stderr);
    let urls = requested_urls(&dir.join("control.json"));
    assert!(
        urls.iter()
            .any(|url| url.starts_with("http://127.0.0.1:9/")),
        "the net log shows requests: {urls:?}"
    );

    let out = open(&page, &dir, &log("report.json"));
    assert!(out.success, "{}", out.stderr);
    let urls = requested_urls(&dir.join("report.json"));
    assert!(urls.is_empty(), "report.html asked for {urls:?}");
}
