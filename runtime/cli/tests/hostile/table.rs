//! The table of hostile inputs: scenario files, command-line flags, `eval`
//! input and output folders, each with its exit code and what the message must name.

use super::*;

pub fn cases() -> Vec<Case> {
    let long_name = format!("name = \"{}\"\nduration = 0.1\n", "x".repeat(300));
    let mut v = vec![
        // --- scenario files ---------------------------------------------------------
        scenario(
            "duplicate top-level key",
            "duration = 1\nduration = 2\n",
            2,
            &["s.toml:2", "`duration`", "twice"],
        ),
        scenario(
            "duplicate parameter",
            "duration = 1\n[params]\nrho = 1000\nrho = 2\n",
            2,
            &["s.toml:4", "params.rho", "twice"],
        ),
        scenario(
            "duplicate table",
            "duration = 1\n[inputs]\n[inputs]\n",
            2,
            &["s.toml:3", "[inputs]", "twice"],
        ),
        scenario(
            "unknown top-level key",
            "duration = 1\nspeed = 2\n",
            2,
            &["s.toml:2", "speed"],
        ),
        scenario(
            "initial not a table",
            "duration = 1\ninitial = 5\n",
            2,
            &["s.toml:2", "`initial`", "expected a table"],
        ),
        scenario(
            "params not a table",
            "duration = 1\nparams = 5\n",
            2,
            &["`params`", "expected a table"],
        ),
        scenario(
            "max_steps fractional",
            "duration = 1\nmax_steps = 1.5\n",
            2,
            &["`max_steps`", "expected an integer"],
        ),
        scenario(
            "max_steps zero",
            "duration = 1\nmax_steps = 0\n",
            2,
            &["`max_steps`", "at least 1"],
        ),
        scenario(
            "duration zero",
            "duration = 0\n",
            2,
            &["s.toml:1", "`duration`", "positive"],
        ),
        scenario(
            "duration negative",
            "duration = -1\n",
            2,
            &["`duration`", "positive"],
        ),
        scenario(
            "duration nan",
            "duration = nan\n",
            2,
            &["`duration`", "non-finite"],
        ),
        scenario(
            "duration inf",
            "duration = inf\n",
            2,
            &["`duration`", "non-finite"],
        ),
        scenario(
            "duration missing",
            "rtol = 1e-9\n",
            2,
            &["s.toml", "duration"],
        ),
        scenario(
            "duration 1e300 (capacity overflow before)",
            "duration = 1e300\n",
            2,
            &["`duration`", "rows", "100000000"],
        ),
        scenario(
            "duration 1e9 (allocation abort before)",
            "duration = 1e9\n",
            2,
            &["`duration`", "rows"],
        ),
        scenario(
            "output_interval 1e-300",
            "duration = 1\noutput_interval = 1e-300\n",
            2,
            &["`output_interval`", "rows"],
        ),
        scenario(
            "output_interval 1e-7",
            "duration = 20\noutput_interval = 1e-7\n",
            2,
            &["`output_interval`", "rows"],
        ),
        scenario(
            "output_interval beyond duration",
            "duration = 1\noutput_interval = 3\n",
            2,
            &["`output_interval`"],
        ),
        scenario(
            "output_interval negative",
            "duration = 1\noutput_interval = -0.1\n",
            2,
            &["`output_interval`"],
        ),
        scenario(
            "rtol out of range",
            "duration = 1\nrtol = 2\n",
            2,
            &["`rtol`", "out of range"],
        ),
        scenario("atol zero", "duration = 1\natol = 0\n", 2, &["`atol`"]),
        scenario(
            "unknown integrator",
            "duration = 1\nintegrator = \"rk4\"\n",
            2,
            &["`integrator`", "rk4"],
        ),
        scenario(
            "unknown attitude",
            "duration = 1\nattitude = \"matrix\"\n",
            2,
            &["`attitude`", "matrix"],
        ),
        scenario(
            "attitude not a string",
            "duration = 1\nattitude = 3\n",
            2,
            &["`attitude`"],
        ),
        scenario(
            "300-character name",
            &long_name,
            2,
            &["`name`", "300 characters"],
        ),
        scenario(
            "name with a path",
            "name = \"../escape\"\nduration = 1\n",
            2,
            &["`name`", "letters, digits"],
        ),
        scenario("empty name", "name = \"\"\nduration = 1\n", 2, &["`name`"]),
        scenario(
            "unknown model",
            "model = \"maarco_wide\"\nduration = 1\n",
            2,
            &["`model`", "maarco_strip"],
        ),
        scenario(
            "unknown parameter",
            "duration = 1\n[params]\nmass = 2\n",
            2,
            &["params.mass", "unknown parameter"],
        ),
        scenario(
            "negative added mass cm_x",
            "duration = 1\n[params]\ncm_x = -0.1\n",
            2,
            &["params.cm_x", "non-negative"],
        ),
        scenario(
            "negative added inertia cI",
            "duration = 1\n[params]\ncI = -0.2\n",
            2,
            &["params.cI", "non-negative"],
        ),
        scenario(
            "negative k_add",
            "duration = 1\n[params]\nk_add = -1\n",
            2,
            &["params.k_add", "non-negative"],
        ),
        scenario(
            "negative drag CD_basic",
            "duration = 1\n[params]\nCD_basic = -1.1\n",
            2,
            &["params.CD_basic", "non-negative"],
        ),
        scenario(
            "negative drag Cdn",
            "duration = 1\n[params]\nCdn = -1\n",
            2,
            &["params.Cdn", "non-negative"],
        ),
        scenario(
            "negative gravity",
            "duration = 1\n[params]\ng = -9.81\n",
            2,
            &["params.g", "non-negative"],
        ),
        scenario(
            "zero density",
            "duration = 1\n[params]\nrho = 0\n",
            2,
            &["params.rho", "positive"],
        ),
        scenario(
            "parameter as text",
            "duration = 1\n[params]\nrho = \"water\"\n",
            2,
            &["params.rho", "expected a number"],
        ),
        scenario(
            "derived mass overflows",
            "duration = 1\n[params]\nrho = 1e300\nl1 = 1e300\n",
            2,
            &["s.toml:3", "params.rho", "m1", "rho = 1e300"],
        ),
        scenario(
            "derived m_rov from tiny a",
            "duration = 1\n[params]\na = 1e-200\n",
            2,
            &["params.a", "m_rov", "a = 1e-200"],
        ),
        scenario(
            "indefinite M",
            "duration = 1\n[params]\nm_px = 1e20\nm_rov = 1e-20\n[inputs]\nx_p = 0.02\n",
            2,
            &["params.m_rov", "not positive definite", "x_p = 0.02"],
        ),
        scenario(
            "unknown input",
            "duration = 1\n[inputs]\nT3 = 4\n",
            2,
            &["s.toml:3", "inputs.T3"],
        ),
        scenario(
            "derivative as input",
            "duration = 1\n[inputs]\nx_p_d = 0.1\n",
            2,
            &["inputs.x_p_d", "derivatives come from"],
        ),
        scenario(
            "step for a prescribed motion",
            "duration = 1\n[inputs]\ny_p = { step = [[0, 0], [1, 0.07]] }\n",
            2,
            &["inputs.y_p", "derivatives"],
        ),
        scenario(
            "vector of two",
            "duration = 1\n[inputs]\nvF = [1, 2]\n",
            2,
            &["inputs.vF", "expected 3"],
        ),
        scenario(
            "times not increasing",
            "duration = 1\n[inputs]\nT2 = { step = [[1, 0], [0, 1]] }\n",
            2,
            &["inputs.T2.step[1]", "increasing"],
        ),
        scenario(
            "sine without frequency",
            "duration = 1\n[inputs]\nT2 = { sine = { amplitude = 1 } }\n",
            2,
            &["inputs.T2.sine.frequency", "missing"],
        ),
        scenario(
            "non-finite knot",
            "duration = 1\n[inputs]\nT2 = { table = [[0, 1], [1, -inf]] }\n",
            2,
            &["inputs.T2.table[1]", "non-finite"],
        ),
        scenario(
            "initial state of five",
            "duration = 1\n[initial]\nq = [0, 0, 0, 0, 0]\n",
            2,
            &["initial.q", "expected 6"],
        ),
        scenario(
            "initial nan",
            "duration = 1\n[initial]\nu = [0, 0, nan, 0, 0, 0]\n",
            2,
            &["initial.u[2]"],
        ),
        scenario("garbage", "\u{1}\u{2}[[[ = = =\n", 2, &["s.toml:1"]),
        scenario("empty file", "", 2, &["s.toml", "duration"]),
        case(
            "not UTF-8",
            "simulate @/s.toml --out @/out",
            2,
            &["s.toml", "UTF-8"],
        )
        .file("s.toml", vec![0xff, 0xfe, 0x00, 0x41]),
        case(
            "a directory as the file",
            "simulate @/d --out @/out",
            2,
            &["d", "directory"],
        )
        .setup(|d| fs::create_dir(d.join("d")).unwrap()),
        case(
            "a missing file",
            "simulate @/missing.toml --out @/out",
            2,
            &["missing.toml"],
        ),
        case(
            "a huge file",
            "simulate @/big.toml --out @/out",
            2,
            &["big.toml", "MiB"],
        )
        .setup(|d| {
            fs::File::create(d.join("big.toml"))
                .unwrap()
                .set_len(17 << 20)
                .unwrap()
        }),
        scenario(
            "integration failure (max_steps)",
            "duration = 2\nmax_steps = 3\n[inputs]\nT2 = 10\n",
            1,
            &["max_steps", "integration failed"],
        ),
        // --- command-line flags -----------------------------------------------------
        scenario(
            "--dt -1 is a negative number",
            "duration = 1\n",
            2,
            &["--dt", "-1"],
        )
        .args_append("--dt -1"),
        scenario("--dt 0", "duration = 1\n", 2, &["--dt"]).args_append("--dt 0"),
        scenario("--dt nan", "duration = 1\n", 2, &["--dt", "NaN"]).args_append("--dt nan"),
        scenario("--dt inf", "duration = 1\n", 2, &["--dt"]).args_append("--dt inf"),
        scenario(
            "--dt beyond the duration from the file",
            "duration = 1\n",
            2,
            &["--dt", "duration in"],
        )
        .args_append("--dt 5"),
        scenario("--duration -1", "duration = 1\n", 2, &["--duration", "-1"])
            .args_append("--duration -1"),
        scenario("--duration 0", "duration = 1\n", 2, &["--duration"]).args_append("--duration 0"),
        scenario(
            "--duration 1e300",
            "duration = 1\n",
            2,
            &["--duration", "rows"],
        )
        .args_append("--duration 1e300"),
        scenario("--dt 1e-300", "duration = 1\n", 2, &["--dt", "rows"]).args_append("--dt 1e-300"),
        scenario(
            "file interval longer than --duration",
            "duration = 1\noutput_interval = 0.5\n",
            2,
            &["`output_interval`", "--duration", "--dt"],
        )
        .args_append("--duration 0.1"),
        scenario(
            "default interval re-clamped to --duration",
            "duration = 1\n",
            0,
            &[],
        )
        .args_append("--duration 0.01"),
        case(
            "paper --duration 1e9",
            "paper --duration 1e9 --out @/out -q",
            2,
            &["--duration", "rows"],
        ),
        case(
            "paper --dt 1e-7",
            "paper --dt 1e-7 --out @/out -q",
            2,
            &["--dt", "rows"],
        ),
        case(
            "paper --dt -1",
            "paper --dt -1 --out @/out -q",
            2,
            &["--dt", "-1"],
        ),
        case(
            "paper --duration nan",
            "paper --duration nan --out @/out -q",
            2,
            &["--duration"],
        ),
        case(
            "paper --model unknown",
            "paper --model nothing --out @/out -q",
            2,
            &["nothing"],
        ),
        case(
            "paper --attitude unknown",
            "paper --attitude matrix --out @/out",
            2,
            &["--attitude", "matrix"],
        ),
        case(
            "simulate without a file",
            "simulate --out @/out",
            2,
            &["FILE"],
        ),
        case(
            "unknown flag",
            "simulate @/s.toml --speed 3",
            2,
            &["--speed"],
        ),
        case("unknown command", "fly", 2, &["fly"]),
        case(
            "eval of a missing file",
            "eval @/missing.json",
            2,
            &["missing.json"],
        ),
        // --- eval input -------------------------------------------------------------
        eval(
            "duplicate case key",
            r#"{"q": [0,0,0,0,0,0], "q": [1,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#,
            2,
            &["case 0", "duplicate key `q`"],
        ),
        eval(
            "duplicate parameter key",
            r#"[{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}, {"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"rho": -1, "rho": 1000}}]"#,
            2,
            &["case 1", "params.rho"],
        ),
        eval(
            "duplicate input key",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"T2": 1, "T2": 2}}"#,
            2,
            &["duplicate key `inputs.T2`"],
        ),
        eval(
            "non-finite output",
            r#"{"q": [0,0,0,0,0,0], "u": [1e200,0,0,0,0,0]}"#,
            2,
            &["case 0", "f[0]", "not a finite number"],
        ),
        eval(
            "non-finite number",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"T2": 1e999}}"#,
            2,
            &["inputs.T2", "non-finite"],
        ),
        eval(
            "indefinite M",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"m_px": 1e20, "m_rov": 1e-20}, "inputs": {"x_p": 0.02}}"#,
            2,
            &["case 0", "not positive definite", "x_p = 0.02"],
        ),
        eval(
            "negative added mass",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"k_add": -0.25}}"#,
            2,
            &["params.k_add", "non-negative"],
        ),
        eval(
            "derived from a given parameter",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"a": 1e-200}}"#,
            2,
            &["params.a", "m_rov"],
        ),
        eval("not JSON", "[1, 2", 2, &["<stdin>", "JSON"]),
        eval(
            "trailing garbage",
            &format!("{OK_CASE} x"),
            2,
            &["<stdin>", "trailing"],
        ),
        eval("empty input", "", 2, &["<stdin>", "expected a case object"]),
        eval("a number", "42", 2, &["<stdin>", "expected a case object"]),
        eval(
            "a list of numbers",
            "[1]",
            2,
            &["case 0", "expected an object"],
        ),
        eval(
            "unknown key",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "speed": 1}"#,
            2,
            &["case 0", "`speed`"],
        ),
        eval(
            "q of five",
            r#"{"q": [0,0,0,0,0], "u": [0,0,0,0,0,0]}"#,
            2,
            &["`q`", "expected 6"],
        ),
        eval(
            "text in u",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,"x"]}"#,
            2,
            &["`u[5]`"],
        ),
        eval(
            "params not an object",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": 5}"#,
            2,
            &["case 0", "expected an object"],
        ),
        eval(
            "deep nesting",
            &format!("{}{}", "[".repeat(10_000), "]".repeat(10_000)),
            2,
            &["<stdin>"],
        ),
        eval(
            "unknown model",
            r#"{"model": "maarco_wide", "q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#,
            2,
            &["`model`", "maarco_strip"],
        ),
        // --- output folders ---------------------------------------------------------
        case(
            "--out is a file",
            "simulate @/s.toml --out @/file",
            2,
            &["file", "not a directory"],
        )
        .file("s.toml", "duration = 0.1\n")
        .file("file", "mine"),
        case(
            "--out is a link",
            "simulate @/s.toml --out @/link",
            2,
            &["link", "symbolic link"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| {
            fs::create_dir(d.join("real")).unwrap();
            std::os::unix::fs::symlink(d.join("real"), d.join("link")).unwrap();
        }),
        case(
            "--out is a dangling link",
            "simulate @/s.toml --out @/link",
            2,
            &["link", "symbolic link"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| std::os::unix::fs::symlink(d.join("nowhere"), d.join("link")).unwrap()),
        case(
            "a CSV replaced by a link to a user file",
            "simulate @/s.toml --out @/out",
            2,
            &["s.csv", "symbolic link"],
        )
        .file("s.toml", "duration = 0.1\n")
        .file("thesis.csv", "my thesis data")
        .setup(|d| {
            ours(d, &["s.csv"]);
            std::os::unix::fs::symlink("../thesis.csv", d.join("out/s.csv")).unwrap();
        }),
        case(
            "a dangling link where the CSV goes",
            "simulate @/s.toml --out @/out",
            2,
            &["s.csv", "symbolic link"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| {
            ours(d, &[]);
            std::os::unix::fs::symlink("../created.csv", d.join("out/s.csv")).unwrap();
        }),
        case(
            "the marker is a link",
            "simulate @/s.toml --out @/out",
            2,
            &[".maarco-output", "symbolic link"],
        )
        .file("s.toml", "duration = 0.1\n")
        .file(
            "elsewhere",
            "# written by maarco; files it owns here:\ns.csv\n",
        )
        .setup(|d| {
            fs::create_dir(d.join("out")).unwrap();
            std::os::unix::fs::symlink("../elsewhere", d.join("out/.maarco-output")).unwrap();
        }),
        case(
            "a folder maarco did not create",
            "simulate @/s.toml --out @/out",
            2,
            &["out", "--force"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| {
            fs::create_dir(d.join("out")).unwrap();
            fs::write(d.join("out/notes.txt"), "mine").unwrap();
        }),
        case(
            "a user file under --force",
            "simulate @/s.toml --out @/out --force",
            2,
            &["s.csv", "not written by maarco"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| {
            fs::create_dir(d.join("out")).unwrap();
            fs::write(d.join("out/s.csv"), "mine").unwrap();
        }),
        case(
            "a directory where the CSV goes",
            "simulate @/s.toml --out @/out",
            2,
            &["s.csv", "directory"],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| {
            ours(d, &["s.csv"]);
            fs::create_dir(d.join("out/s.csv")).unwrap();
        }),
        case(
            "--out below a file",
            "simulate @/s.toml --out @/file/sub",
            2,
            &["file"],
        )
        .file("s.toml", "duration = 0.1\n")
        .file("file", "mine"),
        case(
            "a marker naming files outside",
            "simulate @/s.toml --out @/out -q",
            0,
            &[],
        )
        .file("s.toml", "duration = 0.1\n")
        .file("victim.csv", "keep me")
        .setup(|d| {
            fs::create_dir(d.join("out")).unwrap();
            fs::write(
                d.join("out/.maarco-output"),
                "# written by maarco; files it owns here:\n../victim.csv\n/etc/passwd\n",
            )
            .unwrap();
        })
        .out("out"),
        case(
            "an empty folder is used as new",
            "simulate @/s.toml --out @/out -q",
            0,
            &[],
        )
        .file("s.toml", "duration = 0.1\n")
        .setup(|d| fs::create_dir(d.join("out")).unwrap())
        .out("out"),
        // --- times a run cannot resolve: refused up front, the number readable (never
        // 320 digits) -------------------------------------------------------------------
        scenario(
            "a subnormal duration",
            "duration = 1e-320\n",
            2,
            &[
                "s.toml:1",
                "`duration`",
                "1e-320 s",
                "shorter than 2.2e-13 s",
            ],
        ),
        scenario(
            "--duration subnormal",
            "duration = 1\n",
            2,
            &["--duration", "1e-320 s"],
        )
        .args_append("--duration 1e-320"),
        scenario("--dt subnormal", "duration = 1\n", 2, &["--dt", "rows"])
            .args_append("--dt 1e-320"),
        scenario(
            "a knot at 5e-324",
            "duration = 1\n[inputs]\nT2 = { step = [[0, 0], [5e-324, 1]] }\n",
            2,
            &["s.toml:3", "inputs.T2.step[1]", "t = 5e-324 s", "2.2e-13 s"],
        ),
        scenario(
            "a lone knot at 5e-324 (next to the start)",
            "duration = 1\n[inputs]\nT2 = { table = [[5e-324, 1]] }\n",
            2,
            &["inputs.T2.table[0]", "the start of the run"],
        ),
        scenario(
            "knots one rounding step apart",
            "duration = 1\n[inputs]\nT2 = { step = [[0, 0], [0.5, 1], [0.5000000000000001, 2]] }\n",
            2,
            &[
                "inputs.T2.step[2]",
                "0.5000000000000001",
                "1.1e-16 s after inputs.T2.step[1]",
            ],
        ),
        scenario(
            "two inputs' knots one rounding step apart",
            "duration = 1\n[inputs]\nT2 = { step = [[0.5, 1]] }\nvF = [0, { table = [[0.5000000000000001, 0], [0.7, 1]] }, 0]\n",
            2,
            &[
                "s.toml:4",
                "inputs.vF[1].table[0]",
                "after inputs.T2.step[0]",
            ],
        ),
        scenario(
            "a knot one rounding step before the end",
            "duration = 1\n[inputs]\nT2 = { step = [[0.9999999999999999, 1]] }\n",
            2,
            &["inputs.T2.step[0]", "the end of the run"],
        ),
        case(
            "--at subnormal",
            "linearize @/s.toml --at 1e-320",
            2,
            &["--at 1e-320", "shorter than 2.2e-13 s", "give 0"],
        )
        .file("s.toml", "duration = 1\n"),
        case(
            "--at one rounding step after a knot",
            "linearize @/s.toml --at 0.5000000000000001",
            2,
            &["--at 0.5000000000000001", "inputs.T2.step[0]"],
        )
        .file(
            "s.toml",
            "duration = 1\n[inputs]\nT2 = { step = [[0.5, 1]] }\n",
        ),
        // --- eval takes a vector input whole or by component ----------------------------
        eval(
            "vF by component, as the output names it",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"vF_x": 0.1, "aF_z": 0.5}}"#,
            0,
            &[],
        ),
        eval(
            "vF whole and by component",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"vF": [0, 0, 0], "vF_y": 0.1}}"#,
            2,
            &["case 0", "inputs.vF and inputs.vF_y", "not both"],
        ),
        eval(
            "a component of a scalar input",
            r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"T2_x": 1}}"#,
            2,
            &["inputs.T2_x", "unknown input", "vF_x"],
        ),
        // --- the smaller inconsistencies ----------------------------------------------
        eval(
            "JSON with a byte-order mark (as TOML with one)",
            &format!("\u{feff}{OK_CASE}"),
            0,
            &[],
        ),
        scenario(
            "TOML with a byte-order mark",
            "\u{feff}duration = 0.1\n",
            0,
            &[],
        ),
        scenario(
            "max_steps = 1e6, as the documents write the default",
            "duration = 0.1\nmax_steps = 1e6\n",
            0,
            &[],
        ),
        scenario(
            "max_steps = 1e300",
            "duration = 0.1\nmax_steps = 1e300\n",
            2,
            &["`max_steps`", "2^53"],
        ),
        scenario(
            "max_steps as text",
            "duration = 0.1\nmax_steps = \"many\"\n",
            2,
            &["`max_steps`", "expected an integer, found string"],
        ),
        // --- a scenario that holds too much -------------------------------------------
        scenario(
            "a million knots (memory)",
            &format!(
                "duration = 1\n[inputs]\nT2 = {{ table = [{}] }}\n",
                (0..1_000_000)
                    .map(|i| format!("[{i},1]"))
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            2,
            &[
                "s.toml",
                "values (numbers",
                "more than the 600000",
                "200000 [time, value] knots",
            ],
        ),
    ];
    // Cases that may write into their output folder say so; the rest must leave the
    // whole sandbox as it was.
    for c in &mut v {
        if c.code != 0 && c.code != 1 && c.out == Some("out") {
            c.out = None;
        }
    }
    v
}

impl Case {
    fn args_append(mut self, extra: &str) -> Case {
        self.args
            .extend(extra.split_whitespace().map(str::to_string));
        self
    }
}
