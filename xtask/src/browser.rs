//! `cargo xtask browser-test`: a page with 3-D run views (`runtime/viewer/viewer.js`) in
//! headless Chromium, no WebDriver.
//!
//! The page measures itself (`?selftest`: what each view drew, through its own slider and
//! play button) and writes a JSON verdict into the DOM; Chromium's `--dump-dom` hands it
//! over. This file judges the raw measurements (it does not trust the page's own opinion),
//! fails on any console message or failed or non-local request, and writes a screenshot of
//! every run at its first and last time.

use crate::json::{self, Value};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Where the viewer lives, relative to the workspace root.
const VIEWER: &str = "runtime/viewer";
/// Marker file: a screenshot folder that holds it is ours to overwrite.
const MARKER: &str = ".browser-test";
/// Console lines that are not the page's fault: the self-test's `readPixels` makes the
/// GPU process print a performance hint.
const HARMLESS_CONSOLE: &[&str] = &["GL Driver Message (OpenGL, Performance,"];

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

/// Judge a verdict; every failure is listed, each naming its view.
pub fn judge(v: &Value) -> Vec<String> {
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
    let blocks = v.get("data_blocks").and_then(Value::as_f64).unwrap_or(0.0);
    if blocks < 1.0 {
        bad.push("page: no run data (script.rv-data) found".into());
    }
    if views.len() as f64 != blocks {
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
        if !yes("seek_ok") {
            fail("the time slider did not move the view to the end".into());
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
    }
    bad
}

fn is_png(p: &Path) -> bool {
    fs::read(p)
        .map(|b| b.len() > 1000 && b.starts_with(b"\x89PNG"))
        .unwrap_or(false)
}

/// Test the page `dir/index.html`; the verdict and (with `shots`) the screenshots go to `out`.
pub fn browser_test(
    chromium: &Chromium,
    dir: &Path,
    out: &Path,
    shots: bool,
) -> Result<(), String> {
    let page = dir.join("index.html");
    if !page.is_file() {
        return Err(format!("{}: no such page", page.display()));
    }
    prepare_out(out)?;
    let url = file_url(&page, "?selftest")?;
    eprintln!("browser-test: {url}");
    let run = chromium.run(
        &url,
        &[
            "--window-size=1200,900".into(),
            "--virtual-time-budget=20000".into(),
            "--dump-dom".into(),
        ],
    )?;
    let mut bad: Vec<String> = console_lines(&run.log)
        .into_iter()
        .map(|l| format!("console: {l}"))
        .collect();
    let names: Vec<String> = match verdict(&run.dom) {
        Ok(v) => {
            let _ = fs::write(out.join("verdict.json"), dom_slice(&run.dom));
            bad.extend(judge(&v));
            v.get("views")
                .and_then(Value::as_array)
                .unwrap_or(&[])
                .iter()
                .filter_map(|w| w.get("name").and_then(Value::as_str).map(String::from))
                .collect()
        }
        Err(e) => {
            bad.push(e);
            Vec::new()
        }
    };
    for name in names.iter().filter(|_| shots) {
        for (t, tag) in [("0", "start"), ("end", "end")] {
            let shot = out.join(format!("{}-{tag}.png", safe(name)));
            let _ = fs::remove_file(&shot);
            let q = format!("?case={}&t={t}", query_escape(name));
            let r = chromium.run(
                &file_url(&page, &q)?,
                &[
                    "--window-size=1000,750".into(),
                    "--virtual-time-budget=5000".into(),
                    format!("--screenshot={}", shot.display()),
                ],
            )?;
            bad.extend(
                console_lines(&r.log)
                    .into_iter()
                    .map(|l| format!("console ({name}, t={t}): {l}")),
            );
            if !is_png(&shot) {
                bad.push(format!("no screenshot written: {}", shot.display()));
            }
        }
    }
    if bad.is_empty() {
        eprintln!(
            "browser-test: {} views passed; screenshots in {}",
            names.len(),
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

fn query_escape(s: &str) -> String {
    s.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"._-".contains(&b) {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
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
        "screenshots and verdict of `cargo xtask browser-test`\n",
    )
    .map_err(|e| format!("cannot write in {}: {e}", out.display()))
}

/// A page of the committed fixtures (`runtime/viewer/dev/fixtures/*.json`), embedded the
/// way the report embeds its runs; `inject_head` / `inject_body` go in verbatim.
pub fn fixture_page(
    root: &Path,
    dir: &Path,
    inject_head: &str,
    inject_body: &str,
) -> Result<(), String> {
    let read = |p: PathBuf| fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()));
    let viewer = root.join(VIEWER);
    let js = read(viewer.join("viewer.js"))?;
    let css = read(viewer.join("viewer.css"))?;
    for (name, text) in [("viewer.js", &js), ("viewer.css", &css)] {
        if text.to_ascii_lowercase().contains("</script")
            || text.to_ascii_lowercase().contains("</style")
        {
            return Err(format!(
                "{VIEWER}/{name} contains a closing script or style tag: it cannot be inlined"
            ));
        }
    }
    let fixtures = viewer.join("dev/fixtures");
    let mut files: Vec<PathBuf> = fs::read_dir(&fixtures)
        .map_err(|e| format!("{}: {e}", fixtures.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut runs = String::new();
    for f in &files {
        let name = f.file_stem().unwrap_or_default().to_string_lossy();
        // "</" inside the JSON would end the element early; "<\/" is the same JSON string.
        runs.push_str(&format!(
            "<h2>{name}</h2>\n<script type=\"application/json\" class=\"rv-data\">{}</script>\n",
            read(f.clone())?.trim().replace("</", "<\\/")
        ));
    }
    let html = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n\
<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src 'self' file: data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n\
<title>viewer fixtures</title>{inject_head}\n<style>\n{css}</style></head><body>\n<h1>Viewer fixtures ({VIEWER}/dev/fixtures)</h1>\n\
{runs}<script>\n{js}</script>\n{inject_body}</body></html>\n"
    );
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    fs::write(dir.join("index.html"), html)
        .map_err(|e| format!("cannot write {}: {e}", dir.display()))
}

/// The fixture page must pass, and four broken copies of it must fail, each for its reason:
/// the test is shown to catch what it is for.
pub fn self_check(chromium: &Chromium, root: &Path) -> Result<(), String> {
    let base = root.join("target/browser-test");
    let good = base.join("fixture");
    fixture_page(root, &good, "", "")?;
    browser_test(chromium, &good, &good.join("shots"), true)?;
    let broken = [
        (
            "js-error",
            "",
            "<script>throw new Error('deliberate error');</script>\n",
            "deliberate error",
        ),
        (
            // Nothing the viewer draws reaches the canvas (a driver that draws nothing).
            "empty-canvas",
            "<script>WebGLRenderingContext.prototype.drawArrays = function () {};</script>",
            "",
            "rover covers 0 pixels",
        ),
        (
            "missing-image",
            "",
            "<img src=\"missing.png\" alt=\"\">\n",
            "failed to load",
        ),
        (
            // Data the viewer cannot read: the view says so, and that is an error.
            "bad-data",
            "",
            "<script type=\"application/json\" class=\"rv-data\">{\"version\": 2, \"name\": \"future\"}</script>\n",
            "run \"future\": version must be 1",
        ),
    ];
    for (name, head, body, reason) in broken {
        let dir = base.join(format!("broken-{name}"));
        fixture_page(root, &dir, head, body)?;
        match browser_test(chromium, &dir, &dir.join("shots"), false) {
            Ok(()) => {
                return Err(format!(
                    "browser test passed the broken page {name}: it cannot fail"
                ));
            }
            Err(e) if e.contains(reason) => {
                eprintln!("browser-test: broken page {name} failed as it must ({reason}):\n{e}")
            }
            Err(e) => {
                return Err(format!(
                    "broken page {name} failed, but not for `{reason}`:\n{e}"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{console_lines, judge};
    use crate::json::parse;

    fn view(extra: &str) -> String {
        let mut v = r#"{"name":"a","frames":3,"pixels":100000,"drawn_before_test":1,
            "rover_px_start":5000,"rover_px_end":5000,"rover_visible_start":1,"rover_visible_end":1,
            "frame_diff":0.1,"data_motion_m":1,"seek_ok":true,"played":true,
            "orbit_diff":0.1,"zoom_diff":0.1,"reset_ok":true}"#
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
            r#"{{"data_blocks":{},"views":[{}],"problems":[],"resources":["file:///x/a.svg"]{extra}}}"#,
            views.len(),
            views.join(",")
        );
        judge(&parse(&doc).unwrap())
    }

    #[test]
    fn a_good_verdict_passes() {
        assert_eq!(verdict(&[view(""), view("")], ""), Vec::<String>::new());
        // A run that does not move needs no frame difference.
        assert!(verdict(&[view("data_motion_m=0;frame_diff=0")], "").is_empty());
    }

    #[test]
    fn each_measurement_can_fail_the_test() {
        for (bad, says) in [
            ("rover_px_end=0", "rover covers 0 pixels at the end"),
            ("rover_visible_start=0.5", "shows in only 50%"),
            ("seek_ok=false", "slider"),
            ("played=false", "Play"),
            ("frame_diff=0", "differ in only"),
            ("drawn_before_test=0", "never drew"),
            ("orbit_diff=0", "dragging"),
            ("zoom_diff=0", "the wheel"),
            ("reset_ok=false", "double-click"),
        ] {
            let got = verdict(&[view(bad)], "");
            assert!(got.len() == 1 && got[0].contains(says), "{bad}: {got:?}");
        }
        assert!(verdict(&[], "")[0].contains("no run data"));
        let two_blocks_one_view = r#"{"data_blocks":2,"views":[],"problems":[],"resources":[]}"#;
        assert!(
            judge(&parse(two_blocks_one_view).unwrap())
                .iter()
                .any(|m| m.contains("2 run data blocks"))
        );
    }

    #[test]
    fn page_problems_and_network_requests_fail() {
        let doc = format!(
            r#"{{"data_blocks":1,"views":[{}],"problems":["failed to load file:///x/m.png"],
                "resources":["https://cdn.example/x.js"]}}"#,
            view("")
        );
        let got = judge(&parse(&doc).unwrap());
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
}
