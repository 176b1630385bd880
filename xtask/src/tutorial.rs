//! The steps of a tutorial page (`docs/writing-a-model.md`), read out of its Markdown so
//! that a test runs exactly what the page tells a reader to do:
//!
//! - a fenced block with the info string `console`: each line starting with `$ ` is a
//!   command (run by `sh -c` at the workspace root), the lines after it, up to the next
//!   command, what it must print: each (trimmed) must appear in its output, in order, a
//!   line `...` standing for anything;
//! - a line `<!-- edit PATH: end of fn NAME -->`: the fenced block after it goes into the
//!   file `PATH`, before the closing line of its function `NAME`;
//! - a line `<!-- from PATH -->`: the fenced block after it is quoted from `PATH` and must
//!   stand there, line by line (indentation aside), when the step is reached.

use std::path::Path;
use std::process::Command;

/// One thing the page tells a reader to do.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// Run `command`; `expect` are the lines it must print.
    Run {
        /// The command line.
        command: String,
        /// Lines of its output, in order (`...`: anything).
        expect: Vec<String>,
        /// Its line in the page (1-based).
        line: usize,
    },
    /// `text` must stand in `file`.
    Quote {
        /// The file, relative to the workspace root.
        file: String,
        /// The quoted lines.
        text: String,
        /// The marker's line in the page (1-based).
        line: usize,
    },
    /// Insert `text` at the end of the function `function` of `file`.
    Edit {
        /// The file, relative to the workspace root.
        file: String,
        /// The function's name.
        function: String,
        /// The lines to insert.
        text: String,
        /// The marker's line in the page (1-based).
        line: usize,
    },
}

const EDIT: &str = "<!-- edit ";
const FROM: &str = "<!-- from ";
const END_OF_FN: &str = ": end of fn ";

/// The steps of `page`, in order; an error names the line that cannot be read.
pub fn steps(page: &str) -> Result<Vec<Step>, String> {
    let lines: Vec<&str> = page.lines().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let line = lines[k].trim();
        if let Some(spec) = line.strip_prefix(EDIT) {
            let spec = spec
                .strip_suffix("-->")
                .ok_or_else(|| format!("line {}: `{EDIT}` without `-->`", k + 1))?
                .trim();
            let (file, function) = spec.split_once(END_OF_FN).ok_or_else(|| {
                format!("line {}: expected `{EDIT}PATH{END_OF_FN}NAME -->`", k + 1)
            })?;
            let (body, next) = fenced(&lines, k + 1)
                .ok_or_else(|| format!("line {}: no code block after the edit marker", k + 1))?;
            out.push(Step::Edit {
                file: file.trim().to_string(),
                function: function.trim().to_string(),
                text: body.join("\n") + "\n",
                line: k + 1,
            });
            k = next;
        } else if let Some(file) = line.strip_prefix(FROM) {
            let file = file
                .strip_suffix("-->")
                .ok_or_else(|| format!("line {}: `{FROM}` without `-->`", k + 1))?
                .trim();
            let (body, next) = fenced(&lines, k + 1)
                .ok_or_else(|| format!("line {}: no code block after the quote marker", k + 1))?;
            out.push(Step::Quote {
                file: file.to_string(),
                text: body.join("\n"),
                line: k + 1,
            });
            k = next;
        } else if line == "```console" {
            let (body, next) = fenced(&lines, k)
                .ok_or_else(|| format!("line {}: unclosed console block", k + 1))?;
            for (j, l) in body.iter().enumerate() {
                if let Some(command) = l.strip_prefix("$ ") {
                    out.push(Step::Run {
                        command: command.to_string(),
                        expect: Vec::new(),
                        line: k + 2 + j,
                    });
                } else if let Some(Step::Run { expect, .. }) = out.last_mut() {
                    if !l.trim().is_empty() {
                        expect.push(l.trim().to_string());
                    }
                } else {
                    return Err(format!("line {}: output before any command", k + 2 + j));
                }
            }
            k = next;
        } else {
            k += 1;
        }
    }
    Ok(out)
}

/// The lines of the fenced block that opens at or after line `from` (skipping blank
/// lines), and the line after it.
fn fenced<'a>(lines: &[&'a str], from: usize) -> Option<(Vec<&'a str>, usize)> {
    let open = (from..lines.len()).find(|&i| !lines[i].trim().is_empty())?;
    if !lines[open].trim_start().starts_with("```") {
        return None;
    }
    let close = (open + 1..lines.len()).find(|&i| lines[i].trim() == "```")?;
    Some((lines[open + 1..close].to_vec(), close + 1))
}

/// `source` with `text` inserted before the closing line (`}` at the start of a line) of
/// its one function `function`.
pub fn insert_at_end_of(source: &str, function: &str, text: &str) -> Result<String, String> {
    let heads: Vec<usize> = source
        .match_indices(&format!("fn {function}("))
        .map(|(i, _)| i)
        .filter(|&i| {
            let start = source[..i].rfind('\n').map_or(0, |n| n + 1);
            let before = &source[start..i];
            before.is_empty() || before == "pub "
        })
        .collect();
    let head = match heads.as_slice() {
        [h] => *h,
        found => {
            return Err(format!(
                "expected one function `{function}` at the start of a line, found {}",
                found.len()
            ));
        }
    };
    let close = source[head..]
        .find("\n}\n")
        .ok_or_else(|| format!("function `{function}` has no closing `}}` line"))?
        + head
        + 1;
    Ok(format!("{}{text}{}", &source[..close], &source[close..]))
}

/// True when the lines of `quote` stand in `source` one after the other, each compared
/// without its leading and trailing white space.
pub fn quoted(source: &str, quote: &str) -> bool {
    let src: Vec<&str> = source.lines().map(str::trim).collect();
    let q: Vec<&str> = quote.lines().map(str::trim).collect();
    !q.is_empty() && src.windows(q.len()).any(|w| w == q.as_slice())
}

/// `expect` found in `output`, line by line in order (`...` skipped): `None` when all are,
/// else the first that is not.
pub fn missing<'a>(output: &str, expect: &'a [String]) -> Option<&'a str> {
    let mut lines = output.lines().map(str::trim);
    expect
        .iter()
        .filter(|w| w.as_str() != "...")
        .find(|want| !lines.any(|l| l == want.as_str()))
        .map(String::as_str)
}

/// Apply `step` in the workspace `root`; commands run with `env` added.
pub fn apply(step: &Step, root: &Path, env: &[(&str, &Path)]) -> Result<(), String> {
    match step {
        Step::Quote { file, text, line } => {
            let path = root.join(file);
            let source =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            if quoted(&source, text) {
                Ok(())
            } else {
                Err(format!(
                    "line {line}: the block quoted from {file} is not in it (any more):\n{text}"
                ))
            }
        }
        Step::Edit {
            file,
            function,
            text,
            line,
        } => {
            let path = root.join(file);
            let source =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let edited = insert_at_end_of(&source, function, text)
                .map_err(|e| format!("the edit of line {line}: {file}: {e}"))?;
            std::fs::write(&path, edited).map_err(|e| format!("{}: {e}", path.display()))
        }
        Step::Run {
            command,
            expect,
            line,
        } => {
            eprintln!("$ {command}");
            let mut c = Command::new("sh");
            c.args(["-c", command]).current_dir(root);
            for (k, v) in env {
                c.env(k, v);
            }
            let out = c
                .output()
                .map_err(|e| format!("line {line}: cannot run `{command}`: {e}"))?;
            let text = format!(
                "{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
            if !out.status.success() {
                return Err(format!(
                    "line {line}: `{command}` failed ({}):\n{text}",
                    out.status
                ));
            }
            match missing(&text, expect) {
                None => Ok(()),
                Some(want) => Err(format!(
                    "line {line}: `{command}` did not print `{want}`; it printed:\n{text}"
                )),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAGE: &str = "Intro.\n\n```console\n$ echo one\none\n$ true\n```\n\n\
        <!-- edit src/a.rs: end of fn loads -->\n```rust\n    x();\n```\n\ntail\n";

    #[test]
    fn commands_outputs_and_edits_are_read_in_order() {
        let s = steps(PAGE).unwrap();
        assert_eq!(
            s,
            vec![
                Step::Run {
                    command: "echo one".into(),
                    expect: vec!["one".into()],
                    line: 4
                },
                Step::Run {
                    command: "true".into(),
                    expect: vec![],
                    line: 6
                },
                Step::Edit {
                    file: "src/a.rs".into(),
                    function: "loads".into(),
                    text: "    x();\n".into(),
                    line: 9
                },
            ]
        );
    }

    #[test]
    fn a_marker_without_its_block_is_an_error() {
        let e = steps("<!-- edit a.rs: end of fn f -->\ntext\n").unwrap_err();
        assert!(e.contains("line 1"), "{e}");
        let e = steps("<!-- edit a.rs fn f -->\n```rust\nx\n```\n").unwrap_err();
        assert!(e.contains("end of fn"), "{e}");
    }

    #[test]
    fn an_edit_goes_before_the_closing_line_of_its_function() {
        let src = "fn other() {\n}\n\npub fn loads(m: &mut M) {\n    a();\n}\n\nfn z() {}\n";
        let out = insert_at_end_of(src, "loads", "    b();\n").unwrap();
        assert_eq!(
            out,
            "fn other() {\n}\n\npub fn loads(m: &mut M) {\n    a();\n    b();\n}\n\nfn z() {}\n"
        );
        assert!(insert_at_end_of(src, "gone", "x").is_err());
        // A call is not the function.
        assert!(insert_at_end_of("    fn loads(x)\n", "loads", "x").is_err());
    }

    #[test]
    fn a_quote_must_stand_in_its_file() {
        let s = steps("<!-- from a.rs -->\n```rust\nlet x = 1;\n  f(x);\n```\n").unwrap();
        assert_eq!(
            s,
            vec![Step::Quote {
                file: "a.rs".into(),
                text: "let x = 1;\n  f(x);".into(),
                line: 1
            }]
        );
        let src = "fn g() {\n    let x = 1;\n    f(x);\n}\n";
        assert!(quoted(src, "let x = 1;\nf(x);"));
        assert!(!quoted(src, "let x = 1;\ng(x);"));
        assert!(!quoted(src, "f(x);\nlet x = 1;"));
    }

    #[test]
    fn output_must_contain_the_shown_lines_in_order() {
        let want = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let out = "a\n  b  \nc\nd\n";
        assert_eq!(missing(out, &want(&["a", "...", "c"])), None);
        assert_eq!(missing(out, &want(&["b", "d"])), None);
        assert_eq!(missing(out, &want(&["c", "b"])), Some("b"));
        assert_eq!(missing(out, &want(&["e"])), Some("e"));
    }

    #[test]
    fn a_failing_command_or_a_missing_line_fails_the_step() {
        let root = std::env::temp_dir();
        let run = |command: &str, expect: &[&str]| {
            let step = Step::Run {
                command: command.into(),
                expect: expect.iter().map(|s| s.to_string()).collect(),
                line: 7,
            };
            apply(&step, &root, &[])
        };
        assert!(run("echo hello", &["hello"]).is_ok());
        let e = run("echo hello", &["goodbye"]).unwrap_err();
        assert!(e.contains("line 7") && e.contains("goodbye"), "{e}");
        assert!(run("exit 3", &[]).unwrap_err().contains("failed"));
    }
}
