//! Random mutations of valid robot files never make the loader panic: `from_str` returns `Ok` or an `Err`
//! whose message is non-empty (and, when it names a line, a line of the text).
//!
//! Sources: every `robots/*.urdf` plus an inline rig. Mutations (one to three per case): delete an attribute,
//! swap two attribute values, replace a (preferably numeric) value by a random string or number (including
//! `""`, `-1`, `NaN`, `1e400`), truncate the text at a random byte, insert random bytes, delete a random
//! element. `catch_unwind` is only a backstop that turns a panic into a readable failure with the input.

use proptest::prelude::*;
use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::LazyLock;

const RIG: &str = r#"<?xml version="1.0"?>
<robot name="rig" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="8.2667e-4" ixy="0" ixz="0" iyy="8.2667e-4" iyz="0" izz="1.44e-3"/>
    </inertial>
  </link>
  <joint name="motor" type="continuous">
    <parent link="base"/>
    <child link="hub"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.01" friction="0.02"/>
    <flex:actuator type="dc_motor" torque_constant="0.0302" resistance="0.299" inductance="8.2e-5"
                   rotor_inertia="1.42e-5" gear_ratio="50" viscous_friction="0.01" coulomb_friction="0.05"/>
    <flex:angle_sensor name="pot"/>
    <flex:tachometer name="tacho" gain="1.5"/>
  </joint>
  <joint name="clamp" type="fixed">
    <parent link="hub"/>
    <child link="beam"/>
    <origin xyz="0.05 0 0" rpy="0.2617993877991494 0 0"/>
  </joint>
  <link name="beam">
    <flex:beam length="1.2" modes="2" modes_w="2" modes_v="2" basis="clamped-free">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.040"/>
      <flex:damping w="0.01 0.02" v="0.005"/>
    </flex:beam>
    <flex:strain_gauge name="sg_w1" station="0.159" face="+y" gauge_factor="2.1"/>
    <flex:strain_gauge name="sg_v1" station="0.596" face="-z" offset="0.02"/>
  </link>
  <joint name="tip_mount" type="revolute">
    <parent link="beam"/>
    <child link="payload"/>
    <origin xyz="1.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="2"/>
    <flex:actuator type="torque"/>
  </joint>
  <link name="payload">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>
  <link name="second_beam">
    <flex:beam length="0.5" modes_w="1" modes_v="0">
      <flex:material youngs_modulus="2e11" density="7800"/>
      <flex:section area="1e-4" i_y="8e-10" i_z="8e-10" torsion="1.6e-9"/>
    </flex:beam>
  </link>
  <joint name="side" type="prismatic">
    <parent link="payload"/>
    <child link="second_beam"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" effort="1" velocity="1"/>
  </joint>
</robot>
"#;

/// The valid sources: the inline rig and every robot file.
static SOURCES: LazyLock<Vec<(String, String)>> = LazyLock::new(|| {
    let mut v = vec![("inline rig".to_string(), RIG.to_string())];
    let dir = testkit::robots::robots_dir();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("robots/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    for p in files {
        let text = std::fs::read_to_string(&p).unwrap();
        v.push((p.file_name().unwrap().to_string_lossy().into_owned(), text));
    }
    for (name, text) in &v {
        if let Err(e) = chain::from_str(text) {
            panic!("source {name} must be valid: {e}");
        }
    }
    v
});

/// One attribute: its whole `name="value"` range and the value's range (without quotes).
struct Attr {
    whole: Range<usize>,
    value: Range<usize>,
}

/// Attributes and elements of `text`: exact (roxmltree) when it parses, else a lexical scan for `="…"`.
fn attributes(text: &str) -> Vec<Attr> {
    if let Ok(doc) = roxmltree::Document::parse(text) {
        return doc
            .descendants()
            .flat_map(|n| {
                n.attributes()
                    .map(|a| Attr {
                        whole: a.range(),
                        value: a.range_value(),
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
    }
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(eq) = text[i..].find("=\"").map(|k| k + i) {
        let vstart = eq + 2;
        let Some(vend) = text[vstart..].find('"').map(|k| k + vstart) else {
            break;
        };
        let mut nstart = eq;
        while nstart > 0
            && (b[nstart - 1].is_ascii_alphanumeric() || b"_:-".contains(&b[nstart - 1]))
        {
            nstart -= 1;
        }
        if nstart < eq {
            out.push(Attr {
                whole: nstart..vend + 1,
                value: vstart..vend,
            });
        }
        i = vend + 1;
    }
    out
}

fn elements(text: &str) -> Vec<Range<usize>> {
    match roxmltree::Document::parse(text) {
        Ok(doc) => doc
            .descendants()
            .filter(|n| n.is_element())
            .map(|n| n.range())
            .collect(),
        // Unparsable: "elements" are the `<…>` tags.
        Err(_) => {
            let mut out = Vec::new();
            let mut i = 0;
            while let Some(s) = text[i..].find('<').map(|k| k + i) {
                let Some(e) = text[s..].find('>').map(|k| k + s) else {
                    break;
                };
                out.push(s..e + 1);
                i = e + 1;
            }
            out
        }
    }
}

fn is_numeric(v: &str) -> bool {
    let mut toks = v.split_whitespace().peekable();
    toks.peek().is_some() && toks.all(|t| t.parse::<f64>().is_ok())
}

/// A position in `0..len` from a random number (`len` > 0).
fn pick(raw: usize, len: usize) -> usize {
    raw % len
}

fn floor_boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteAttribute(usize),
    SwapValues(usize, usize),
    ReplaceValue(usize, String),
    Truncate(usize),
    InsertBytes(usize, Vec<u8>),
    DeleteElement(usize),
}

fn replacement() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "",
            "-1",
            "NaN",
            "1e400",
            "-1e400",
            "inf",
            "-inf",
            "infinity",
            "0",
            "-0",
            "1e-400",
            "1e308",
            "100",
            "101",
            "18446744073709551616",
            "0 0",
            "1 2 3 4",
            "+y",
            "abc",
            " ",
            "dc_motor",
            "fixed",
            "planar",
            "clamped-tip-mass",
            "base",
            "beam",
            "hub",
            "urn:flexrobot:urdf:2",
        ])
        .prop_map(str::to_string),
        any::<f64>().prop_map(|x| x.to_string()),
        (-1e3..1e3f64).prop_map(|x| format!("{x:e}")),
        any::<u32>().prop_map(|x| x.to_string()),
        "[ -~]{0,16}",
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => any::<usize>().prop_map(Mutation::DeleteAttribute),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapValues(a, b)),
        4 => (any::<usize>(), replacement()).prop_map(|(a, s)| Mutation::ReplaceValue(a, s)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        2 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(a, b)| Mutation::InsertBytes(a, b)),
        2 => any::<usize>().prop_map(Mutation::DeleteElement),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut t = text.to_string();
    match m {
        Mutation::DeleteAttribute(i) => {
            let attrs = attributes(text);
            if !attrs.is_empty() {
                let a = &attrs[pick(*i, attrs.len())];
                // Also drop one preceding space so the tag stays tidy.
                let start = if a.whole.start > 0 && text.as_bytes()[a.whole.start - 1] == b' ' {
                    a.whole.start - 1
                } else {
                    a.whole.start
                };
                t.replace_range(start..a.whole.end, "");
            }
        }
        Mutation::SwapValues(i, j) => {
            let attrs = attributes(text);
            if attrs.len() >= 2 {
                let (a, b) = (&attrs[pick(*i, attrs.len())], &attrs[pick(*j, attrs.len())]);
                let (first, second) = if a.value.start <= b.value.start {
                    (a, b)
                } else {
                    (b, a)
                };
                if first.value.end <= second.value.start {
                    let (v1, v2) = (&text[first.value.clone()], &text[second.value.clone()]);
                    t = format!(
                        "{}{}{}{}{}",
                        &text[..first.value.start],
                        v2,
                        &text[first.value.end..second.value.start],
                        v1,
                        &text[second.value.end..]
                    );
                }
            }
        }
        Mutation::ReplaceValue(i, s) => {
            let attrs = attributes(text);
            let numeric: Vec<&Attr> = attrs
                .iter()
                .filter(|a| is_numeric(&text[a.value.clone()]))
                .collect();
            let pool: Vec<&Attr> = if numeric.is_empty() {
                attrs.iter().collect()
            } else {
                numeric
            };
            if !pool.is_empty() {
                let a = pool[pick(*i, pool.len())];
                t.replace_range(a.value.clone(), s);
            }
        }
        Mutation::Truncate(i) => {
            let at = floor_boundary(text, pick(*i, text.len() + 1));
            t.truncate(at);
        }
        Mutation::InsertBytes(i, bytes) => {
            let at = floor_boundary(text, pick(*i, text.len() + 1));
            t.insert_str(at, &String::from_utf8_lossy(bytes));
        }
        Mutation::DeleteElement(i) => {
            let els = elements(text);
            // Never the root element (that case is covered by truncation and by load_errors_document.rs).
            if els.len() > 1 {
                let r = &els[1 + pick(*i, els.len() - 1)];
                t.replace_range(r.clone(), "");
            }
        }
    }
    t
}

/// The property: `from_str` returns, and an error has a message (whose `line N`, if any, is in the text).
fn check(text: &str) -> Result<(), TestCaseError> {
    // Only the outcome and the message matter here (and a String keeps the closure's Err small).
    let result = catch_unwind(AssertUnwindSafe(|| {
        chain::from_str(text).map_err(|e| (e.to_string(), format!("{e:?}")))
    }));
    let Ok(result) = result else {
        return Err(TestCaseError::fail(format!(
            "from_str panicked on:\n{text}"
        )));
    };
    if let Err((msg, debug)) = result {
        prop_assert!(!msg.trim().is_empty(), "empty message for {debug}");
        if let Some(rest) = msg.strip_prefix("line ") {
            let n: u32 = rest
                .split(|c: char| !c.is_ascii_digit())
                .next()
                .and_then(|d| d.parse().ok())
                .unwrap_or(0);
            let lines = text.lines().count().max(1) as u32;
            prop_assert!(
                n >= 1 && n <= lines + 1,
                "line {n} outside the text ({lines} lines): {msg}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutations_never_panic(
        source in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..=3),
    ) {
        let sources = &*SOURCES;
        let (_, original) = &sources[pick(source, sources.len())];
        let mut text = original.clone();
        for m in &mutations {
            text = apply(&text, m);
        }
        check(&text)?;
    }
}

/// Each mutation on its own does something (the generator is not vacuous), and the unmutated sources load.
#[test]
fn mutations_change_the_text() {
    let text = RIG;
    let (i, j) = (0, 5);
    for m in [
        Mutation::DeleteAttribute(i),
        Mutation::SwapValues(i, j),
        Mutation::ReplaceValue(i, "NaN".into()),
        Mutation::Truncate(j),
        Mutation::InsertBytes(j, vec![0xff, b'<']),
        Mutation::DeleteElement(i),
    ] {
        let t = apply(text, &m);
        assert_ne!(t, text, "{m:?} did nothing");
        check(&t).unwrap();
    }
    assert!(
        SOURCES.len() >= 6,
        "the inline rig and the five robot files"
    );
}
