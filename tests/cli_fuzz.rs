//! The command line under fuzzing: generated argument vectors for every command never make the binary
//! panic, hang, write a non-finite number or leave a file behind after a failure.
//!
//! Each case runs the binary once, in its own temporary directory, with one of:
//! - a valid command on a shipped robot with hostile values (`NaN`, `inf`, `-inf`, negative, `0`, `1e300`,
//!   empty strings, lists of the wrong length, unknown joint and link names, output paths in missing
//!   directories or naming a directory);
//! - random flags drawn from the command's own flags, plus a few unknown ones;
//! - a shipped robot file with one to three mutated attribute values (the loader's mutation idea: a value
//!   replaced by a hostile string, an attribute deleted, the text truncated), written to the case directory.
//!
//! Asserted for every case (the contract of the command line: exit 0 on success, 1 on a run-time failure,
//! 2 on bad input):
//! - the exit code is 0, 1 or 2 (never 101, a panic, and never a signal);
//! - after exit 0, no text file in the case directory holds a non-finite number (`NaN`, `inf`);
//! - after a failed run, the case directory holds exactly what it held before (no output, no `.NAME.tmp-*`);
//! - the run ends within `TIME_BOUND`.
//!
//! The work per run is kept small (`--t-end` of at most 0.05 s where the generator does not pick a hostile
//! value, few samples, `-q`). `FLEXROBOT_FUZZ_CASES` sets the number of cases (default `DEFAULT_CASES`).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Cases run by default: well under a minute in the test profile.
const DEFAULT_CASES: u32 = 1000;
/// The draws' seed by default.
const DEFAULT_SEED: u64 = 0x00f1_e7b0;
/// A run that takes longer is killed and fails its case.
const TIME_BOUND: Duration = Duration::from_secs(20);

/// The robots the cases run on (small ones, so that each run stays cheap), with their joints, links and
/// number of coordinates (`flexrobot info`).
const ROBOTS: [(&str, &[&str], &[&str], usize); 3] = [
    (
        "paper_rig_roll15.urdf",
        &["motor", "clamp"],
        &["hub", "beam"],
        5,
    ),
    (
        "rotating_beam.urdf",
        &["hub_joint", "clamp"],
        &["hub", "beam"],
        9,
    ),
    (
        "two_link_arm.urdf",
        &["shoulder", "elbow", "link1_clamp"],
        &["link1", "link2", "payload"],
        10,
    ),
];

/// Hostile scalars, as the command line receives them.
const HOSTILE: [&str; 14] = [
    "NaN", "nan", "inf", "-inf", "infinity", "-1", "0", "-0", "1e300", "-1e300", "1e-300", "", "x",
    "1,2",
];

fn hostile() -> impl Strategy<Value = String> {
    proptest::sample::select(&HOSTILE[..]).prop_map(str::to_string)
}

/// A number: usually a plausible positive one, sometimes a hostile one.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (0.0f64..1.0).prop_map(|v| format!("{v}")),
        1 => hostile(),
    ]
}

/// A state entry: usually small, of either sign, sometimes hostile.
fn entry() -> impl Strategy<Value = String> {
    prop_oneof![
        10 => (-0.05f64..0.05).prop_map(|v| format!("{v}")),
        1 => hostile(),
    ]
}

/// A time bound on the work: a small positive `--t-end` or a hostile one.
fn t_end() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0.005f64..0.05).prop_map(|v| format!("{v}")),
        1 => proptest::sample::select(&["NaN", "inf", "-inf", "-1", "0", "", "1e-300", "x"][..])
            .prop_map(str::to_string),
    ]
}

/// A list of `n` state entries (sometimes a wrong count), comma- or space-separated.
fn list(n: usize) -> impl Strategy<Value = Vec<String>> {
    let count = prop_oneof![3 => Just(n), 1 => 0..n + 3];
    (
        count.prop_flat_map(|k| prop::collection::vec(entry(), k)),
        any::<bool>(),
    )
        .prop_map(|(v, comma)| {
            if comma && !v.is_empty() {
                vec![v.join(",")]
            } else {
                v
            }
        })
}

/// A joint or link name: one of the robot's, or an unknown or empty one.
fn name(known: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        8 => proptest::sample::select(known).prop_map(str::to_string),
        1 => proptest::sample::select(&["nope", "", "beam.w1", "MOTOR", "a=b"][..]).prop_map(str::to_string),
    ]
}

/// A `--columns` list: one to three names or globs of the CSV header, some matching nothing, or empty.
fn columns() -> impl Strategy<Value = String> {
    let pattern = proptest::sample::select(
        &[
            "t",
            "tip_w:*",
            "ee_*",
            "ee_?",
            "tau:*",
            "i:*",
            "q:*",
            "qd:*",
            "*",
            "beam.*",
            "tip_t:*",
            "nope",
            "",
            "tip_x:beam",
        ][..],
    );
    prop::collection::vec(pattern, 1..=3).prop_map(|v| v.join(","))
}

/// A motion profile with possibly hostile parameters.
fn profile() -> impl Strategy<Value = String> {
    let kind = proptest::sample::select(
        &[
            "const",
            "step",
            "cycloidal",
            "cycloidal",
            "quintic",
            "spinup",
            "sine",
            "csv",
            "",
        ][..],
    );
    // The right argument count (one for const and step, two for the others) most of the time.
    (kind, number(), number(), prop::bool::weighted(0.1)).prop_map(|(k, a, b, wrong)| {
        let two = matches!(k, "cycloidal" | "quintic" | "spinup") != wrong;
        match k {
            "csv" => "csv:missing/profile.csv".to_string(),
            _ if two => format!("{k}:{a},{b}"),
            _ => format!("{k}:{a}"),
        }
    })
}

/// An output path, relative to the case directory: a fresh file, a file in a missing directory, the case
/// directory itself (a directory where a file is expected), or empty.
fn out_path(ext: &'static str) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => Just(format!("out.{ext}")),
        1 => Just(format!("missing/dir/out.{ext}")),
        1 => Just(".".to_string()),
        1 => Just(String::new()),
        1 => Just(format!("out.{ext}/")),
    ]
}

/// One generated case: the arguments (paths relative to the case directory, `@ROBOT` for the robot) and,
/// for a mutated robot, the text to write as `robot.urdf`.
#[derive(Debug, Clone)]
struct Case {
    args: Vec<String>,
    robot_text: Option<String>,
}

/// A flag and its values, pushed in generated order.
type Flags = Vec<Vec<String>>;

fn flag(
    f: &'static str,
    values: impl Strategy<Value = Vec<String>>,
) -> impl Strategy<Value = Vec<String>> {
    values.prop_map(move |v| std::iter::once(f.to_string()).chain(v).collect())
}

fn one(s: impl Strategy<Value = String>) -> impl Strategy<Value = Vec<String>> {
    s.prop_map(|v| vec![v])
}

/// Optional flags: about two of them (each present with probability 2/n, at most 1/2), shuffled.
fn optional(flags: Vec<BoxedStrategy<Vec<String>>>) -> impl Strategy<Value = Flags> {
    let n = flags.len();
    let p = (2.0 / n.max(1) as f64).min(0.5);
    (flags, prop::collection::vec(prop::bool::weighted(p), n))
        .prop_map(|(f, keep)| {
            f.into_iter()
                .zip(keep)
                .filter(|(_, k)| *k)
                .map(|(f, _)| f)
                .collect::<Flags>()
        })
        .prop_shuffle()
}

/// Unknown or misplaced flags, rarely added to a command.
fn junk() -> impl Strategy<Value = Flags> {
    let count = prop_oneof![9 => Just(0usize), 1 => Just(1usize)];
    count.prop_flat_map(|k| {
        prop::collection::vec(
            prop_oneof![
                Just(vec!["--bogus".to_string()]),
                Just(vec!["--t-end".to_string()]),
                Just(vec!["--".to_string(), "extra".to_string()]),
                Just(vec!["-x".to_string()]),
                Just(vec!["--json=yes".to_string()]),
            ],
            k,
        )
    })
}

fn boxed(s: impl Strategy<Value = Vec<String>> + 'static) -> BoxedStrategy<Vec<String>> {
    s.boxed()
}

/// The flags of each command, for robot `r`.
fn command_flags(
    cmd: &'static str,
    joints: &'static [&'static str],
    links: &'static [&'static str],
    n: usize,
) -> BoxedStrategy<Flags> {
    let gravity = || {
        boxed(flag(
            "--gravity",
            one(
                proptest::sample::select(&["on", "off", "on", "off", "", "moon"][..])
                    .prop_map(str::to_string),
            ),
        ))
    };
    let drive = move |f: &'static str| {
        boxed(flag(
            f,
            one((name(joints), profile()).prop_map(|(j, p)| format!("{j}={p}"))),
        ))
    };
    let flags: Vec<BoxedStrategy<Vec<String>>> = match cmd {
        "info" => vec![boxed(Just(vec!["--json".to_string()]))],
        "check" => vec![],
        "dynamics" => vec![
            boxed(flag("--q", list(n))),
            boxed(flag("--qd", list(n))),
            boxed(flag("--qdd", list(n))),
            boxed(flag("--tau", list(n))),
            gravity(),
            boxed(Just(vec!["--json".to_string()])),
        ],
        "simulate" => vec![
            drive("--prescribe"),
            drive("--torque"),
            drive("--voltage"),
            gravity(),
            boxed(flag("--rtol", one(number()))),
            boxed(flag("--atol", one(number()))),
            boxed(flag(
                "--method",
                one(proptest::sample::select(
                    &[
                        "dop853",
                        "rodas",
                        "exponential",
                        "rosw",
                        "galpha",
                        "auto",
                        "euler",
                    ][..],
                )
                .prop_map(str::to_string)),
            )),
            boxed(flag(
                "--fixed-step",
                one(prop_oneof![Just("1e-3".to_string()), number()]),
            )),
            boxed(flag("--rho-inf", one(number()))),
            boxed(flag(
                "--dt-out",
                one(prop_oneof![Just("0.01".to_string()), number()]),
            )),
            boxed(flag("--q0", list(n))),
            boxed(flag("--qd0", list(n))),
            boxed(Just(vec!["--from-equilibrium".to_string()])),
            boxed(flag("--end-point", one(name(links)))),
            boxed(flag("--deflection-limit", one(number()))),
            boxed(flag("--out", one(out_path("csv")))),
            boxed(flag("--columns", one(columns()))),
            boxed(Just(vec!["--keep-partial".to_string()])),
            boxed(Just(vec!["--strict".to_string()])),
            boxed(flag(
                "--joint-dynamics",
                one(
                    proptest::sample::select(&["on", "off", "on", "off", "maybe"][..])
                        .prop_map(str::to_string),
                ),
            )),
            boxed(flag(
                "--plot",
                one(prop_oneof![
                    out_path("png"),
                    out_path("svg"),
                    out_path("txt")
                ]),
            )),
        ],
        "linearize" => vec![
            boxed(flag(
                "--at",
                one(prop_oneof![
                    Just("missing.json".to_string()),
                    Just(".".to_string()),
                    Just(String::new())
                ]),
            )),
            boxed(flag("--q", list(n))),
            boxed(flag("--qd", list(n))),
            boxed(flag("--tau", list(n))),
            boxed(flag(
                "--inputs",
                one(prop_oneof![
                    name(joints),
                    Just("a_base:w".to_string()),
                    Just("a_base:x".to_string())
                ]),
            )),
            boxed(flag(
                "--outputs",
                one(prop_oneof![
                    name(joints),
                    name(links),
                    Just("tip:beam".to_string())
                ]),
            )),
            boxed(flag("--prescribe", one(name(joints)))),
            boxed(flag("--dt", one(number()))),
            gravity(),
            boxed(Just(vec!["--json".to_string()])),
        ],
        "modes" => vec![
            boxed(flag(
                "--spin",
                one((name(joints), number()).prop_map(|(j, v)| format!("{j}={v}"))),
            )),
            boxed(flag("--free", one(name(joints)))),
            boxed(flag(
                "--eigen",
                one(
                    proptest::sample::select(&["auto", "symmetric", "general", "", "qr"][..])
                        .prop_map(str::to_string),
                ),
            )),
            gravity(),
            boxed(Just(vec!["--json".to_string()])),
            boxed(flag(
                "--plot",
                one(prop_oneof![out_path("png"), out_path("svg")]),
            )),
            boxed(flag("--out", one(out_path("csv")))),
        ],
        "sweep" | "size" => {
            let study = cmd == "sweep";
            let mut v = vec![
                boxed(flag(
                    "--prescribe",
                    one((name(joints), profile()).prop_map(|(j, p)| format!("{j}={p}"))),
                )),
                drive("--torque"),
                drive("--voltage"),
                boxed(flag("--residual-from", one(number()))),
                gravity(),
                boxed(flag("--rtol", one(number()))),
                boxed(flag(
                    "--end-point",
                    one(name(links).prop_map(|l| format!("tip:{l}"))),
                )),
                boxed(flag("--json-file", one(out_path("json")))),
                boxed(Just(vec!["--json".to_string()])),
            ];
            if study {
                v.extend([
                    boxed(flag(
                        "--grid",
                        one(proptest::sample::select(&["1", "2", "0", "-2"][..])
                            .prop_map(str::to_string)),
                    )),
                    boxed(Just(vec!["--monte-carlo".to_string()])),
                    boxed(flag(
                        "--seed",
                        one(proptest::sample::select(&["1", "0", "-1", "x"][..])
                            .prop_map(str::to_string)),
                    )),
                    boxed(flag("--out", one(out_path("csv")))),
                    boxed(flag(
                        "--plot",
                        one(prop_oneof![out_path("png"), out_path("svg")]),
                    )),
                    boxed(flag(
                        "--resume",
                        one(prop_oneof![
                            Just("missing.csv".to_string()),
                            Just(".".to_string())
                        ]),
                    )),
                ]);
            } else {
                v.extend([
                    boxed(flag("--link", one(name(links)))),
                    boxed(flag(
                        "--scale",
                        one(
                            proptest::sample::select(&["thickness", "width", "both", "0.5"][..])
                                .prop_map(str::to_string),
                        ),
                    )),
                    boxed(flag(
                        "--bounds",
                        one((number(), number()).prop_map(|(a, b)| format!("{a}:{b}"))),
                    )),
                    boxed(flag("--tolerance", one(number()))),
                ]);
            }
            v
        }
        "equations" => vec![
            boxed(Just(vec!["--latex".to_string()])),
            boxed(flag(
                "--keep",
                one(proptest::sample::select(&["m", "L", "E", "nope", ""][..])
                    .prop_map(str::to_string)),
            )),
            gravity(),
        ],
        "codegen" => vec![
            boxed(flag(
                "--keep",
                one(proptest::sample::select(&["m", "nope"][..]).prop_map(str::to_string)),
            )),
            gravity(),
        ],
        _ => unreachable!("{cmd} is not generated"),
    };
    // The flags a command requires (or, for modes, needs for its output files), each present with
    // probability 0.95 (0.5 for modes; a missing one tests the parser's message).
    let metric = || {
        one(proptest::sample::select(
            &[
                "peak_error",
                "peak_error",
                "residual_error",
                "peak_out_of_plane",
                "settling_time:0.01",
                "settling_time:NaN",
                "f1",
                "nope",
            ][..],
        )
        .prop_map(str::to_string))
    };
    // Plausible intervals for the shipped robots, one bound sometimes hostile.
    let param = (
        proptest::sample::select(
            &[
                ("zeta_L", "-0.1", "0.1"),
                ("zeta_A", "-0.1", "0.1"),
                ("payload", "0", "0.1"),
                ("width", "0.03", "0.04"),
                ("thickness", "0.0018", "0.0022"),
                ("length", "0.5", "1.2"),
                ("E", "6e10", "8e10"),
                ("density", "2600", "2800"),
                ("nope", "0", "1"),
            ][..],
        ),
        prop_oneof![8 => Just(None), 1 => hostile().prop_map(Some)],
        any::<bool>(),
    )
        .prop_map(|((p, a, b), bad, first)| match bad {
            Some(h) if first => format!("{p}={h}:{b}"),
            Some(h) => format!("{p}={a}:{h}"),
            None => format!("{p}={a}:{b}"),
        });
    let maneuver = (
        prop_oneof![8 => Just(joints[0].to_string()), 1 => name(joints)],
        prop_oneof![4 => Just("cycloidal:0.3,0.02".to_string()), 1 => profile()],
    )
        .prop_map(|(j, p)| format!("{j}={p}"));
    let required: Vec<BoxedStrategy<Vec<String>>> = match cmd {
        "modes" => vec![boxed(flag(
            "--sweep-spin",
            one((
                name(joints),
                prop_oneof![4 => Just("0".to_string()), 1 => hostile()],
                // Extreme ranges and steps often: they set the number of speeds.
                prop_oneof![
                    2 => (0.5f64..10.0).prop_map(|v| format!("{v}")),
                    1 => proptest::sample::select(&["1e300", "inf", "NaN", "-1", ""][..]).prop_map(str::to_string),
                ],
                prop_oneof![
                    2 => (1.0f64..5.0).prop_map(|v| format!("{v}")),
                    1 => proptest::sample::select(&["1e-300", "1e-9", "0", "-1", "NaN"][..]).prop_map(str::to_string),
                ],
            )
                .prop_map(|(j, a, b, s)| format!("{j}={a}:{b}:{s}"))),
        ))],
        "codegen" => vec![
            boxed(flag("--lang", one(proptest::sample::select(&["rust", "c", "rust", "c", "fortran"][..]).prop_map(str::to_string)))),
            boxed(flag(
                "--out",
                one(prop_oneof![
                    6 => Just("gen".to_string()),
                    1 => Just("missing/gen".to_string()),
                    1 => Just(".".to_string()),
                    1 => Just(String::new()),
                ]),
            )),
        ],
        "sweep" => vec![
            boxed(flag("--prescribe", one(maneuver.clone()))),
            boxed(flag("--t-end", one(t_end()))),
            boxed(flag("--metric", metric())),
            boxed(flag("--param", one(param))),
            boxed(flag(
                "--samples",
                one(proptest::sample::select(&["2", "2", "2", "1", "3", "0", "-1", "x"][..]).prop_map(str::to_string)),
            )),
        ],
        "size" => vec![
            boxed(flag("--prescribe", one(maneuver))),
            boxed(flag("--t-end", one(t_end()))),
            boxed(flag("--metric", metric())),
            boxed(flag("--require", one(prop_oneof![5 => Just("0.02".to_string()), 1 => hostile()]))),
        ],
        _ => vec![],
    };
    let n_required = required.len();
    let p_required = if cmd == "modes" { 0.5 } else { 0.95 };
    (
        required,
        prop::collection::vec(prop::bool::weighted(p_required), n_required),
        optional(flags),
        junk(),
    )
        .prop_map(move |(r, keep, f, j)| {
            let mut all: Flags = r
                .into_iter()
                .zip(keep)
                .filter(|(_, k)| *k)
                .map(|(r, _)| r)
                .collect();
            all.extend(f);
            all.extend(j);
            all
        })
        .boxed()
}

const COMMANDS: [&str; 10] = [
    "info",
    "check",
    "dynamics",
    "simulate",
    "linearize",
    "modes",
    "sweep",
    "size",
    "equations",
    "codegen",
];

/// The `--t-end` a simulating command gets when the generator left it out, so that each run stays cheap.
fn cheap(cmd: &str, args: &mut Vec<String>) {
    if cmd == "simulate" && !args.iter().any(|a| a == "--t-end") {
        args.extend(["--t-end".into(), "0.02".into()]);
    }
}

/// A shipped robot's text with one to three attribute values mutated (replaced by a hostile value or
/// deleted), or truncated.
fn mutated_robot() -> impl Strategy<Value = (usize, String)> {
    let edits = prop::collection::vec(
        (any::<prop::sample::Index>(), 0usize..HOSTILE.len() + 2),
        1..4,
    );
    (0..ROBOTS.len(), edits).prop_map(|(r, edits)| {
        let mut text = testkit::robots::robot_text(ROBOTS[r].0);
        for (at, what) in edits {
            let values = attribute_values(&text);
            if values.is_empty() {
                break;
            }
            let (start, end) = values[at.index(values.len())];
            let scaled = text[start..end]
                .parse::<f64>()
                .ok()
                .map(|v| v * if what % 2 == 0 { 10.0 } else { 0.1 });
            text = match what {
                // A numeric value scaled by 10 or 0.1 (half the time): a robot that usually still loads.
                _ if scaled.is_some() && at.index(2) == 0 => {
                    format!(
                        "{}{}{}",
                        &text[..start],
                        scaled.unwrap_or_default(),
                        &text[end..]
                    )
                }
                w if w < HOSTILE.len() => {
                    format!("{}{}{}", &text[..start], HOSTILE[w], &text[end..])
                }
                w if w == HOSTILE.len() => {
                    // Delete the whole attribute: back up over `name="` to the space before it.
                    let name_start = text[..start].rfind(' ').unwrap_or(start - 1);
                    format!("{}{}", &text[..name_start], &text[end + 1..])
                }
                _ => {
                    let mut cut = at.index(text.len());
                    while !text.is_char_boundary(cut) {
                        cut -= 1;
                    }
                    text[..cut].to_string()
                }
            };
        }
        (r, text)
    })
}

/// The byte ranges of every attribute value (`="..."`, quotes excluded).
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find("=\"") {
        let start = from + i + 2;
        let Some(len) = text[start..].find('"') else {
            break;
        };
        out.push((start, start + len));
        from = start + len + 1;
    }
    out
}

fn case() -> impl Strategy<Value = Case> {
    let command = (0..COMMANDS.len(), 0..ROBOTS.len()).prop_flat_map(|(c, r)| {
        let (robot, joints, links, n) = ROBOTS[r];
        let cmd = COMMANDS[c];
        command_flags(cmd, joints, links, n).prop_map(move |flags| {
            let mut args = vec!["-q".to_string(), cmd.to_string(), format!("@{robot}")];
            args.extend(flags.into_iter().flatten());
            cheap(cmd, &mut args);
            Case {
                args,
                robot_text: None,
            }
        })
    });
    let mutated = (
        mutated_robot(),
        proptest::sample::select(
            &[
                "check",
                "info",
                "dynamics",
                "simulate",
                "modes",
                "linearize",
                "equations",
            ][..],
        ),
    )
        .prop_map(|((_, text), cmd)| {
            let mut args = vec!["-q".to_string(), cmd.to_string(), "robot.urdf".to_string()];
            cheap(cmd, &mut args);
            Case {
                args,
                robot_text: Some(text),
            }
        });
    let odd_robot = (
        proptest::sample::select(&COMMANDS[..]),
        proptest::sample::select(&["missing.urdf", ".", "", "missing/dir/robot.urdf"][..]),
    )
        .prop_map(|(cmd, robot)| Case {
            args: vec!["-q".to_string(), cmd.to_string(), robot.to_string()],
            robot_text: None,
        });
    // The paper's study takes no robot; its work is bounded by --t-end.
    let paper = (
        prop_oneof![
            4 => Just(vec!["--out".to_string(), "fig".to_string()]),
            1 => one(proptest::sample::select(&["missing/fig", ".", ""][..]).prop_map(str::to_string))
                .prop_map(|v| std::iter::once("--out".to_string()).chain(v).collect()),
            1 => Just(vec![]),
        ],
        prop_oneof![4 => t_end(), 1 => Just("0.05".to_string())],
        junk(),
    )
        .prop_map(|(out, t, junk)| {
            let mut args = vec!["-q".to_string(), "paper".to_string()];
            args.extend(out);
            args.extend(["--t-end".to_string(), t]);
            args.extend(junk.into_iter().flatten());
            Case { args, robot_text: None }
        });
    prop_oneof![16 => command, 6 => mutated, 2 => odd_robot, 1 => paper]
}

/// Every file under `dir` with its contents.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                out.insert(p.clone(), Vec::new());
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap_or_default());
            }
        }
    }
    out
}

/// A token of a text file that spells a non-finite number.
fn non_finite_token(text: &str) -> Option<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+'))
        .find(|t| {
            let t = t.trim_start_matches(['-', '+']).to_ascii_lowercase();
            t == "nan" || t == "inf" || t == "infinity"
        })
}

fn run_case(
    case: &Case,
    root: &Path,
    n: usize,
    tally: &mut BTreeMap<(String, i32), usize>,
) -> Result<(), TestCaseError> {
    let dir = root.join(format!("case{n}"));
    std::fs::create_dir_all(&dir).map_err(|e| TestCaseError::fail(e.to_string()))?;
    if let Some(text) = &case.robot_text {
        std::fs::write(dir.join("robot.urdf"), text)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
    }
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| match a.strip_prefix('@') {
            Some(robot) => testkit::robots::robot_path(robot).display().to_string(),
            None => a.clone(),
        })
        .collect();
    let before = snapshot(&dir);
    let log = root.join(format!("case{n}.log"));
    let stderr = std::fs::File::create(&log).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(&args)
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let status = loop {
        if let Some(s) = child
            .try_wait()
            .map_err(|e| TestCaseError::fail(e.to_string()))?
        {
            break s;
        }
        if start.elapsed() > TIME_BOUND {
            let _ = child.kill();
            let _ = child.wait();
            return Err(TestCaseError::fail(format!(
                "{args:?}: still running after {TIME_BOUND:?}, killed"
            )));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let err = std::fs::read_to_string(&log).unwrap_or_default();
    let code = status.code();
    prop_assert!(
        matches!(code, Some(0..=2)),
        "{args:?}: exit {code:?} (a panic is 101, None a signal)\n{err}"
    );
    if std::env::var_os("FLEXROBOT_FUZZ_VERBOSE").is_some() {
        eprintln!(
            "{code:?} {args:?}\n    {}",
            err.lines().next().unwrap_or_default()
        );
    }
    *tally
        .entry((case.args[1].clone(), code.unwrap_or(-1)))
        .or_default() += 1;
    let after = snapshot(&dir);
    if code == Some(0) {
        for (path, bytes) in &after {
            if let Ok(text) = std::str::from_utf8(bytes)
                && before.get(path) != Some(bytes)
            {
                prop_assert!(
                    non_finite_token(text).is_none(),
                    "{args:?}: exit 0 but {} holds `{}`",
                    path.display(),
                    non_finite_token(text).unwrap_or_default()
                );
            }
        }
    } else {
        // `simulate --keep-partial` keeps a failed run's rows in FILE.partial, as documented.
        let keeps_partial = case.args.iter().any(|a| a == "--keep-partial");
        let left: Vec<_> = after
            .keys()
            .filter(|p| !before.contains_key(*p))
            .filter(|p| !(keeps_partial && p.extension().is_some_and(|e| e == "partial")))
            .collect();
        prop_assert!(
            left.is_empty(),
            "{args:?}: exit {code:?} left {left:?}\n{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&log);
    Ok(())
}

#[test]
fn generated_command_lines_exit_cleanly() {
    let cases = std::env::var("FLEXROBOT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let root = std::env::temp_dir().join(format!("flexrobot-cli-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&root).unwrap();
    // A fixed seed by default, so that a test run is repeatable; `FLEXROBOT_FUZZ_SEED` picks another
    // (a number) or fresh draws (`random`) for a campaign.
    let rng_seed = match std::env::var("FLEXROBOT_FUZZ_SEED").as_deref() {
        Ok("random") => RngSeed::Random,
        Ok(v) => RngSeed::Fixed(
            v.parse()
                .expect("FLEXROBOT_FUZZ_SEED is a number or `random`"),
        ),
        Err(_) => RngSeed::Fixed(DEFAULT_SEED),
    };
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        rng_seed,
        ..Config::default()
    });
    let counter = std::cell::Cell::new(0usize);
    let tally = std::cell::RefCell::new(BTreeMap::new());
    let result = runner.run(&case(), |c| {
        counter.set(counter.get() + 1);
        run_case(&c, &root, counter.get(), &mut tally.borrow_mut())
    });
    // What the cases reached, by command and exit code (shown with `--nocapture`).
    for ((cmd, code), n) in tally.borrow().iter() {
        eprintln!("{cmd:>10} exit {code}: {n}");
    }
    let _ = std::fs::remove_dir_all(&root);
    if let Err(e) = result {
        panic!("{e}");
    }
}
