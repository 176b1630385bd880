//! `cargo xtask browser-test`: a report page with 3-D run views
//! (`runtime/cli/assets/viewer.js`) in headless Chromium, no WebDriver.
//!
//! The page measures itself (`?selftest`: what each view drew, through its own slider,
//! play button, mouse handlers and figure cursors; a picture of each view at its first and
//! last time) and writes a JSON verdict into the DOM; Chromium's `--dump-dom` hands it
//! over. This file judges the raw measurements (it does not trust the page's own opinion;
//! it counts the page's runs itself), fails on any console message or failed or non-local
//! request, and writes the pictures as PNG files plus a screenshot of the page's top.
//!
//! [`ci`] is what `cargo xtask test` runs: a `maarco paper` report and a `maarco simulate`
//! report of a run with swinging arms, a moving sliding mass and a current
//! (`xtask/browser-scenario.toml`) must pass; a copy of the second with five faults put in
//! must fail, naming every fault.

use crate::json::{self, Value};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Marker file: a screenshot folder that holds it is ours to overwrite.
const MARKER: &str = ".browser-test";
/// Console lines that are not the page's fault: the self-test's `readPixels` makes the
/// GPU process print a performance hint.
const HARMLESS_CONSOLE: &[&str] = &["GL Driver Message (OpenGL, Performance,"];
/// How the report embeds a run's view data (counted here, independently of the page).
const DATA_TAG: &str = "<script type=\"application/json\" class=\"rv-data\">";

/// One Chromium run: the page's DOM (stdout) and Chromium's log (stderr).
struct Output {
    dom: String,
    log: String,
}

/// Chromium as a process: fresh profile each time, no network, WebGL on SwiftShader.
pub struct Chromium {
    program: String,
}

impl Chromium {
    /// The installed Chromium (`chromium`, Debian's package name, or `chromium-browser`).
    pub fn find() -> Option<Chromium> {
        ["chromium", "chromium-browser"]
            .into_iter()
            .find(|p| crate::have(p))
            .map(|p| Chromium { program: p.into() })
    }

    fn run(&self, url: &str, extra: &[String]) -> Result<Output, String> {
        // A fresh profile per run: nothing carries over from one page load to the next.
        static RUNS: AtomicU64 = AtomicU64::new(0);
        let tmp = std::env::temp_dir().join(format!(
            "maarco-browser-test-{}-{}",
            std::process::id(),
            RUNS.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&tmp);
        fs::create_dir_all(tmp.join("profile"))
            .map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
        let result = self.run_in(&tmp, url, extra);
        let _ = fs::remove_dir_all(&tmp);
        result
    }

    fn run_in(&self, tmp: &Path, url: &str, extra: &[String]) -> Result<Output, String> {
        let (out_path, err_path) = (tmp.join("stdout"), tmp.join("stderr"));
        let file = |p: &Path| {
            fs::File::create(p).map_err(|e| format!("cannot create {}: {e}", p.display()))
        };
        let mut cmd = Command::new(&self.program);
        cmd.args([
            "--headless",
            "--no-sandbox",
            // WebGL without a GPU: ANGLE on SwiftShader (Chromium 156 needs the "unsafe" opt-in).
            "--disable-gpu",
            "--enable-unsafe-swiftshader",
            "--use-angle=swiftshader",
            // The machine has no network: keep Chromium's own background requests quiet.
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", tmp.join("profile").display()))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::from(file(&out_path)?))
        .stderr(Stdio::from(file(&err_path)?));
        let mut child = cmd
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", self.program))?;
        // Virtual time bounds the page; this bounds Chromium itself.
        let deadline = Instant::now() + Duration::from_secs(120);
        let status = loop {
            if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
                break s;
            }
            if Instant::now() > deadline {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "{} did not finish within 120 s on {url}",
                    self.program
                ));
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        let read = |p: &Path| {
            fs::read(p)
                .map(|b| String::from_utf8_lossy(&b).into_owned())
                .unwrap_or_default()
        };
        let out = Output {
            dom: read(&out_path),
            log: read(&err_path),
        };
        if !status.success() {
            return Err(format!(
                "{} failed ({status}) on {url}:\n{}",
                self.program,
                tail(&out.log)
            ));
        }
        Ok(out)
    }
}

fn tail(log: &str) -> String {
    let lines: Vec<&str> = log.lines().collect();
    lines[lines.len().saturating_sub(15)..].join("\n")
}

/// `file://` URL of an existing file, with a query.
fn file_url(path: &Path, query: &str) -> Result<String, String> {
    let abs = fs::canonicalize(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut url = String::from("file://");
    for b in abs.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/._-~".contains(&b) {
            url.push(b as char);
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url.push_str(query);
    Ok(url)
}

/// The page's console output (every line: the viewer logs nothing when all is well).
fn console_lines(log: &str) -> Vec<String> {
    log.lines()
        .filter(|l| l.contains(":CONSOLE"))
        .filter(|l| !HARMLESS_CONSOLE.iter().any(|h| l.contains(h)))
        .map(|l| l.chars().take(400).collect())
        .collect()
}

/// The self-test verdict embedded in the dumped DOM.
fn verdict(dom: &str) -> Result<Value, String> {
    let open = "<script type=\"application/json\" id=\"rv-selftest\">";
    let start = dom.find(open).ok_or(
        "no self-test verdict in the page (the viewer script did not run to the end: see the console lines)",
    )? + open.len();
    let end = dom[start..]
        .find("</script>")
        .ok_or("unterminated verdict")?
        + start;
    json::parse(&dom[start..end])
}

/// Below `min`, or missing (NaN): a measurement that fails.
fn short(x: f64, min: f64) -> bool {
    x.is_nan() || x < min
}

/// Judge a verdict of a page holding `blocks` runs; every failure is listed, each naming
/// its view.
pub fn judge(v: &Value, blocks: usize) -> Vec<String> {
    let mut bad = Vec::new();
    for p in v.get("problems").and_then(Value::as_array).unwrap_or(&[]) {
        bad.push(format!("page: {}", p.as_str().unwrap_or("?")));
    }
    for r in v.get("resources").and_then(Value::as_array).unwrap_or(&[]) {
        let url = r.as_str().unwrap_or("");
        if !(url.starts_with("file:") || url.starts_with("data:") || url.starts_with("blob:")) {
            bad.push(format!(
                "page: network request to {url} (the report must be self-contained)"
            ));
        }
    }
    let views = v.get("views").and_then(Value::as_array).unwrap_or(&[]);
    if blocks == 0 {
        bad.push("page: no run data (script.rv-data) found".into());
    }
    if views.len() != blocks {
        bad.push(format!(
            "page: {blocks} run data blocks but {} views were built",
            views.len()
        ));
    }
    for w in views {
        let name = w.get("name").and_then(Value::as_str).unwrap_or("?");
        let n = |k: &str| w.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let yes = |k: &str| w.get(k).and_then(Value::as_bool).unwrap_or(false);
        let mut fail = |m: String| bad.push(format!("view {name}: {m}"));
        if short(n("drawn_before_test"), 1.0) {
            fail("never drew itself".into());
        }
        // The rover (a flat-colour pass of the bodies alone) must cover a fair patch of the
        // canvas at both ends of the run, and show in the real frame where it covers.
        let need = (0.002 * n("pixels")).max(50.0);
        for end in ["start", "end"] {
            let px = n(&format!("rover_px_{end}"));
            if short(px, need) {
                fail(format!(
                    "rover covers {px} pixels at the {end}, fewer than {need}"
                ));
            }
            let vis = n(&format!("rover_visible_{end}"));
            if short(vis, 0.9) {
                fail(format!(
                    "rover shows in only {:.0}% of its pixels at the {end}",
                    100.0 * vis
                ));
            }
        }
        // The slider must take the view to the end, and the rover as far as the data does.
        let (moved, should) = (n("slider_motion_m"), n("chassis_motion_m"));
        if !yes("seek_ok") || (should > 1e-3 && short(moved, 0.9 * should)) {
            fail(format!(
                "the time slider did not move the rover to the end (it moved {moved:.3} m of {should:.3} m)"
            ));
        }
        if n("frames") >= 2.0 && !yes("played") {
            fail("Play did not advance the time".into());
        }
        for (k, what) in [("orbit_diff", "dragging"), ("zoom_diff", "the wheel")] {
            if short(n(k), 0.001) {
                fail(format!("{what} did not change the picture"));
            }
        }
        if !yes("reset_ok") {
            fail("double-click did not reset the camera".into());
        }
        if n("data_motion_m") > 1e-3 && short(n("frame_diff"), 0.001) {
            fail(format!(
                "the run moves (by {:.3} m) but the first and last frames differ in only {:.4}% of pixels",
                n("data_motion_m"),
                100.0 * n("frame_diff")
            ));
        }
        // The view's time on the figures: a cursor per time axis, at the end with the view.
        if n("cursors") != n("axes") {
            fail(format!(
                "{} figure cursors for {} time axes",
                n("cursors"),
                n("axes")
            ));
        }
        if n("axes") > 0.0 {
            let err = n("cursor_error_px");
            if err.is_nan() || err > 2.0 {
                fail(format!("a figure cursor is {err} px from the view's time"));
            }
            if !yes("figure_seek_ok") {
                fail("a click on a figure's time axis did not move the view there".into());
            }
        }
    }
    bad
}

/// The bytes of a `data:image/png;base64,...` URL.
fn png_of_data_url(url: &str) -> Result<Vec<u8>, String> {
    let b64 = url
        .strip_prefix("data:image/png;base64,")
        .ok_or("not a PNG data URL")?;
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let data = b64.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(data.len() * 3 / 4);
    let (mut acc, mut bits) = (0u32, 0);
    for &c in data {
        acc = acc << 6 | u32::from(value(c).ok_or("not base64")?);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    if out.len() < 100 || !out.starts_with(b"\x89PNG\r\n\x1a\n") {
        return Err("not a PNG image".into());
    }
    Ok(out)
}

fn is_png(p: &Path) -> bool {
    fs::read(p)
        .map(|b| b.len() > 1000 && b.starts_with(b"\x89PNG"))
        .unwrap_or(false)
}

/// Test the page `dir/index.html`; the verdict, the views' pictures and (with `page_shot`)
/// a screenshot of the page's top go to `out`.
pub fn browser_test(
    chromium: &Chromium,
    dir: &Path,
    out: &Path,
    page_shot: bool,
) -> Result<(), String> {
    let page = dir.join("index.html");
    let html = fs::read_to_string(&page).map_err(|e| format!("{}: {e}", page.display()))?;
    let blocks = html.matches(DATA_TAG).count();
    prepare_out(out)?;
    let url = file_url(&page, "?selftest")?;
    eprintln!("browser-test: {url}");
    let run = chromium.run(
        &url,
        &[
            "--window-size=1200,900".into(),
            "--virtual-time-budget=30000".into(),
            "--dump-dom".into(),
        ],
    )?;
    let mut bad: Vec<String> = console_lines(&run.log)
        .into_iter()
        .map(|l| format!("console: {l}"))
        .collect();
    let mut shots = 0;
    match verdict(&run.dom) {
        Ok(v) => {
            bad.extend(judge(&v, blocks));
            for w in v.get("views").and_then(Value::as_array).unwrap_or(&[]) {
                let name = safe(w.get("name").and_then(Value::as_str).unwrap_or("?"));
                for end in ["start", "end"] {
                    let shot = out.join(format!("{name}-{end}.png"));
                    let data = w.get(&format!("shot_{end}")).and_then(Value::as_str);
                    match data.map(png_of_data_url) {
                        Some(Ok(png)) => {
                            fs::write(&shot, png)
                                .map_err(|e| format!("cannot write {}: {e}", shot.display()))?;
                            shots += 1;
                        }
                        Some(Err(e)) => bad.push(format!("view {name}: picture at the {end}: {e}")),
                        None => bad.push(format!("view {name}: no picture at the {end}")),
                    }
                }
            }
            // The verdict without the pictures (they are the PNG files).
            let text = dom_slice(&run.dom);
            let _ = fs::write(out.join("verdict.json"), strip_pictures(text));
        }
        Err(e) => bad.push(e),
    }
    // What a reader sees first: the page's top (the table, the first run's view).
    if page_shot {
        let shot = out.join("page.png");
        let _ = fs::remove_file(&shot);
        let r = chromium.run(
            &file_url(&page, "")?,
            &[
                "--window-size=1200,1500".into(),
                "--virtual-time-budget=5000".into(),
                format!("--screenshot={}", shot.display()),
            ],
        )?;
        bad.extend(
            console_lines(&r.log)
                .into_iter()
                .map(|l| format!("console (page screenshot): {l}")),
        );
        if !is_png(&shot) {
            bad.push(format!("no screenshot written: {}", shot.display()));
        }
    }
    if bad.is_empty() {
        eprintln!(
            "browser-test: {blocks} views passed; {shots} pictures{} in {}",
            if page_shot { " and page.png" } else { "" },
            out.display()
        );
        Ok(())
    } else {
        Err(format!(
            "browser test of {} failed:\n  {}",
            page.display(),
            bad.join("\n  ")
        ))
    }
}

fn dom_slice(dom: &str) -> &str {
    let open = "<script type=\"application/json\" id=\"rv-selftest\">";
    dom.find(open)
        .map(|s| &dom[s + open.len()..])
        .and_then(|r| r.find("</script>").map(|e| &r[..e]))
        .unwrap_or("")
}

/// `text` with every `"data:image/png;base64,..."` string shortened.
fn strip_pictures(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("\"data:image/png;base64,") {
        out.push_str(&rest[..at]);
        out.push_str("\"(picture)\"");
        let after = &rest[at + 1..];
        rest = after.find('"').map_or("", |e| &after[e + 1..]);
    }
    out.push_str(rest);
    out
}

fn safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Create `out`, or reuse it if it is empty or ours (never write into someone's folder).
fn prepare_out(out: &Path) -> Result<(), String> {
    if out.exists() {
        let empty = fs::read_dir(out)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty && !out.join(MARKER).exists() {
            return Err(format!(
                "{} exists and was not written by the browser test: choose another --out",
                out.display()
            ));
        }
    }
    fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    fs::write(
        out.join(MARKER),
        "pictures and verdict of `cargo xtask browser-test`\n",
    )
    .map_err(|e| format!("cannot write in {}: {e}", out.display()))
}

/// The faults put into a copy of a good page, each with what the test must say about it.
/// `head` goes before the page's first script, `body` after its last.
const FAULTS: &[(&str, &str, &str, &str)] = &[
    (
        "a script error",
        "",
        "<script>throw new Error('deliberate error');</script>\n",
        "deliberate error",
    ),
    (
        // Nothing the viewer draws reaches the canvas (a driver that draws nothing).
        "WebGL draws nothing",
        "<script>WebGLRenderingContext.prototype.drawArrays = function () {};</script>\n",
        "",
        "rover covers 0 pixels",
    ),
    (
        "a missing image",
        "",
        "<img src=\"missing.png\" alt=\"\">\n",
        "failed to load",
    ),
    (
        // Data the viewer cannot read: the view says so, and that is an error.
        "run data in an unknown format",
        "",
        "<script type=\"application/json\" class=\"rv-data\">{\"version\": 1, \"name\": \"old\"}</script>\n",
        "run \"old\": version must be 2",
    ),
    (
        // The slider's handler dropped once the views are built: moving it does nothing.
        "a dead time slider",
        "",
        "<script>addEventListener('DOMContentLoaded', () => document.querySelectorAll('.rv-slider').forEach((s) => { s.oninput = null; }));</script>\n",
        "the time slider did not move the rover",
    ),
];

/// A copy of the good report in `good` with every fault of [`FAULTS`] put in must fail, and
/// name each: the test is shown to catch what it is for. One copy, one Chromium run; each
/// fault is named by its own message, none needs another.
pub fn self_check(chromium: &Chromium, good: &Path, broken: &Path) -> Result<(), String> {
    prepare_out(broken)?;
    let read = |p: PathBuf| fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()));
    let mut html = read(good.join("index.html"))?;
    let head: String = FAULTS.iter().map(|f| f.1).collect();
    let body: String = FAULTS.iter().map(|f| f.2).collect();
    let first = html.find("<script").ok_or("the good page has no script")?;
    html.insert_str(first, &head);
    let last = html
        .rfind("</body>")
        .ok_or("the good page has no </body>")?;
    html.insert_str(last, &body);
    // The figures beside the page come along (a missing figure would be a fault of its own).
    for e in fs::read_dir(good).map_err(|e| format!("{}: {e}", good.display()))? {
        let p = e.map_err(|e| e.to_string())?.path();
        if p.extension().is_some_and(|x| x == "svg") {
            let to = broken.join(p.file_name().unwrap_or_default());
            fs::copy(&p, &to).map_err(|e| format!("cannot copy {}: {e}", p.display()))?;
        }
    }
    fs::write(broken.join("index.html"), html)
        .map_err(|e| format!("cannot write in {}: {e}", broken.display()))?;
    match browser_test(chromium, broken, &broken.join("shots"), false) {
        Ok(()) => Err(format!(
            "the browser test passed {} with five faults in it: it cannot fail",
            broken.display()
        )),
        Err(e) => {
            let missed: Vec<&str> = FAULTS
                .iter()
                .filter(|f| !e.contains(f.3))
                .map(|f| f.0)
                .collect();
            if missed.is_empty() {
                eprintln!(
                    "browser-test: the faulty copy failed, naming each of its {} faults:\n{e}",
                    FAULTS.len()
                );
                Ok(())
            } else {
                Err(format!(
                    "the browser test missed {} in the faulty copy; it said:\n{e}",
                    missed.join(", ")
                ))
            }
        }
    }
}

/// Where [`ci`] writes, under the workspace root.
const CI_DIR: &str = "target/browser-test";
/// The `maarco simulate` run of [`ci`]: arms swinging, a sliding mass moving, a current.
const CI_SCENARIO: &str = "xtask/browser-scenario.toml";

/// What `cargo xtask test` runs: `maarco paper` (20 s cases) and `maarco simulate` of
/// [`CI_SCENARIO`] write reports under [`CI_DIR`]; both must pass, and a faulty copy of the
/// second must fail naming every fault ([`self_check`]). Prints the time each step took.
pub fn ci(chromium: &Chromium, root: &Path) -> Result<(), String> {
    let base = root.join(CI_DIR);
    let (paper, sim) = (base.join("paper"), base.join("simulate"));
    let maarco = |args: &[&str], out: &Path| {
        let mut c = crate::cargo();
        c.args([
            "run",
            "--quiet",
            "-p",
            "maarco-cli",
            "--bin",
            "maarco",
            "--",
            "--quiet",
        ])
        .args(args)
        .arg("--out")
        .arg(out);
        crate::run(&mut c)
    };
    let clock = Instant::now();
    maarco(&["paper", "--duration", "20"], &paper)?;
    maarco(
        &["simulate", &root.join(CI_SCENARIO).display().to_string()],
        &sim,
    )?;
    let reports = clock.elapsed();
    browser_test(chromium, &paper, &base.join("shots/paper"), true)?;
    browser_test(chromium, &sim, &base.join("shots/simulate"), false)?;
    let good = clock.elapsed() - reports;
    self_check(chromium, &sim, &base.join("faulty"))?;
    eprintln!(
        "browser-test: reports {:.1} s, their tests {:.1} s, the faulty copy {:.1} s",
        reports.as_secs_f64(),
        good.as_secs_f64(),
        (clock.elapsed() - reports - good).as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{console_lines, judge, png_of_data_url, strip_pictures};
    use crate::json::parse;

    fn view(extra: &str) -> String {
        let mut v = r#"{"name":"a","frames":3,"pixels":100000,"drawn_before_test":1,
            "rover_px_start":5000,"rover_px_end":5000,"rover_visible_start":1,"rover_visible_end":1,
            "frame_diff":0.1,"data_motion_m":1,"chassis_motion_m":1,"slider_motion_m":1,
            "seek_ok":true,"played":true,"axes":6,"cursors":6,"cursor_error_px":0,
            "figure_seek_ok":true,"orbit_diff":0.1,"zoom_diff":0.1,"reset_ok":true}"#
            .to_string();
        for kv in extra.split(';').filter(|s| !s.is_empty()) {
            let (k, val) = kv.split_once('=').unwrap();
            let key = format!("\"{k}\":");
            let at = v.find(&key).unwrap() + key.len();
            let end = at + v[at..].find([',', '}']).unwrap();
            v.replace_range(at..end, val);
        }
        v
    }

    fn verdict(views: &[String], extra: &str) -> Vec<String> {
        let doc = format!(
            r#"{{"views":[{}],"problems":[],"resources":["file:///x/a.svg"]{extra}}}"#,
            views.join(",")
        );
        judge(&parse(&doc).unwrap(), views.len())
    }

    #[test]
    fn a_good_verdict_passes() {
        assert_eq!(verdict(&[view(""), view("")], ""), Vec::<String>::new());
        // A run that does not move needs no frame difference nor slider motion; a run
        // without figures needs no cursors.
        assert!(
            verdict(
                &[view(
                    "data_motion_m=0;chassis_motion_m=0;slider_motion_m=0;frame_diff=0"
                )],
                ""
            )
            .is_empty()
        );
        assert!(verdict(&[view("axes=0;cursors=0;figure_seek_ok=null")], "").is_empty());
    }

    #[test]
    fn each_measurement_can_fail_the_test() {
        for (bad, says) in [
            ("rover_px_end=0", "rover covers 0 pixels at the end"),
            ("rover_visible_start=0.5", "shows in only 50%"),
            ("seek_ok=false", "time slider did not move"),
            ("slider_motion_m=0.5", "moved 0.500 m of 1.000 m"),
            ("played=false", "Play"),
            ("frame_diff=0", "differ in only"),
            ("drawn_before_test=0", "never drew"),
            ("orbit_diff=0", "dragging"),
            ("zoom_diff=0", "the wheel"),
            ("reset_ok=false", "double-click"),
            ("cursors=5", "5 figure cursors for 6 time axes"),
            ("cursor_error_px=3", "3 px from the view's time"),
            ("figure_seek_ok=false", "a click on a figure"),
        ] {
            let got = verdict(&[view(bad)], "");
            assert!(got.len() == 1 && got[0].contains(says), "{bad}: {got:?}");
        }
        assert!(verdict(&[], "")[0].contains("no run data"));
        let none_built = r#"{"views":[],"problems":[],"resources":[]}"#;
        assert!(
            judge(&parse(none_built).unwrap(), 2)
                .iter()
                .any(|m| m.contains("2 run data blocks but 0 views"))
        );
    }

    #[test]
    fn page_problems_and_network_requests_fail() {
        let doc = format!(
            r#"{{"views":[{}],"problems":["failed to load file:///x/m.png"],
                "resources":["https://cdn.example/x.js"]}}"#,
            view("")
        );
        let got = judge(&parse(&doc).unwrap(), 1);
        assert!(got.iter().any(|m| m.contains("failed to load")), "{got:?}");
        assert!(
            got.iter()
                .any(|m| m.contains("network request to https://cdn.example/x.js")),
            "{got:?}"
        );
    }

    #[test]
    fn console_lines_except_the_readpixels_hint() {
        let log = "[1:1:1215/1:INFO:CONSOLE:5] \"Uncaught Error: x\", source: file:///a (5)\n\
                   [1:1:1215/1:INFO:CONSOLE:0] \"[.WebGL-0x1]GL Driver Message (OpenGL, Performance, GL_CLOSE_PATH_NV, High): GPU stall due to ReadPixels\"\n\
                   [1:1:1215/1:ERROR:dbus/bus.cc:405] Failed to connect to the bus\n";
        let got = console_lines(log);
        assert_eq!(got.len(), 1);
        assert!(got[0].contains("Uncaught Error: x"));
    }

    #[test]
    fn pictures_are_decoded_and_left_out_of_the_verdict_file() {
        // The 8-byte PNG signature and 100 zero bytes, base64 by hand (3 bytes -> 4 letters):
        // the signature and one zero byte, then 99 zero bytes.
        let mut url = String::from("data:image/png;base64,iVBORw0KGgoA");
        url.push_str(&"A".repeat(132));
        let png = png_of_data_url(&url).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(png.len(), 8 + 100);
        assert!(png[8..].iter().all(|&b| b == 0));
        assert!(png_of_data_url("data:image/png;base64,AAAA").is_err());
        assert!(png_of_data_url("data:text/plain,x").is_err());
        assert_eq!(
            strip_pictures(&format!(r#"{{"a":"{url}","b":1}}"#)),
            r#"{"a":"(picture)","b":1}"#
        );
    }
}
