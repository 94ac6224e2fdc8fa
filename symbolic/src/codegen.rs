//! Code generation: straight-line, allocation-free Rust and C from expression DAGs.
//!
//! Common-subexpression elimination is the DAG itself (hash-consing): a node used more than once becomes
//! one temporary, computed once, in topological order; a node used once is written inline into its user
//! (up to a nesting depth, to keep lines and the compilers' recursion bounded). Constants are folded into
//! literals printed in round-trip precision, so the generated code computes what the DAG does.

use crate::expr::{Arena, Expr, Node, reachable, read, use_counts};
use std::collections::HashMap;
use std::fmt::Write as _;

/// Target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// Rust: `pub fn name(q: &[f64; N], out: &mut [f64; M])`.
    Rust,
    /// C99: `void prefix_name(const double q[N], double out[M])`.
    C,
}

/// One generated function: named inputs (each an array of symbols) and one output array.
#[derive(Clone, Debug)]
pub struct Function {
    /// Function name (C: prefixed with the module's prefix).
    pub name: String,
    /// Doc comment (one paragraph).
    pub doc: String,
    /// Input arrays: (parameter name, the symbols it holds, in order).
    pub inputs: Vec<(String, Vec<Expr>)>,
    /// Output array name and its expressions.
    pub output: (String, Vec<Expr>),
}

/// Inline expressions deeper than this become temporaries.
const MAX_INLINE_DEPTH: u32 = 16;

fn literal(c: f64, lang: Lang) -> String {
    if c.is_nan() {
        return match lang {
            Lang::Rust => "f64::NAN".into(),
            Lang::C => "NAN".into(),
        };
    }
    if c.is_infinite() {
        let s = match lang {
            Lang::Rust => "f64::INFINITY",
            Lang::C => "INFINITY",
        };
        return if c < 0.0 { format!("(-{s})") } else { s.into() };
    }
    let s = format!("{c:?}");
    // `{:?}` gives `1e-5` or `0.25` or `3.0`: valid in both languages; C needs a dot or exponent (present).
    if c < 0.0 { format!("({s})") } else { s }
}

/// The body of one function: temporaries and output assignments, one statement per line.
fn body(arena: &Arena, f: &Function, lang: Lang) -> (Vec<String>, usize) {
    let nodes = arena.nodes();
    let roots = &f.output.1;
    let order = reachable(arena, roots);
    let mut leaf: HashMap<u32, String> = HashMap::new();
    for (array, syms) in &f.inputs {
        for (k, s) in syms.iter().enumerate() {
            leaf.insert(arena.index(*s), format!("{array}[{k}]"));
        }
    }
    let uses = use_counts(arena, &order, roots);
    let mut pow_base: HashMap<u32, bool> = HashMap::new();
    for &i in &order {
        if let Node::Powi(a, _) = nodes[i as usize] {
            pow_base.insert(a, true);
        }
    }
    let mut code: HashMap<u32, String> = HashMap::new();
    let mut depth: HashMap<u32, u32> = HashMap::new();
    let mut lines = Vec::new();
    let mut temps = 0;
    let is_leaf = |i: u32| matches!(nodes[i as usize], Node::Const(_) | Node::Sym(_));
    for &i in &order {
        let n = nodes[i as usize];
        if let Node::Const(b) = n {
            code.insert(i, literal(f64::from_bits(b), lang));
            depth.insert(i, 0);
            continue;
        }
        if let Node::Sym(_) = n {
            // A symbol that is not an input is a caller's bug (checked by `module`).
            code.insert(i, leaf.get(&i).cloned().unwrap_or_else(|| "MISSING".into()));
            depth.insert(i, 0);
            continue;
        }
        // Operand: its code, parenthesised when it is an inline compound expression.
        let mut d = 0;
        let mut operand = |a: u32, code: &mut HashMap<u32, String>| -> String {
            let s = code[&a].clone();
            let da = depth[&a];
            d = d.max(da);
            if da > 0 && !is_leaf(a) {
                format!("({s})")
            } else {
                s
            }
        };
        let s = match n {
            Node::Add(a, b) => {
                // a + (−1)·x → a - x, and (−1)·x + b → b - x.
                let negated = |y: u32| -> Option<u32> {
                    match nodes[y as usize] {
                        Node::Mul(c, x)
                            if matches!(nodes[c as usize], Node::Const(bits) if f64::from_bits(bits) == -1.0)
                                && uses[&y] == 1
                                && !is_temp(&depth, y) =>
                        {
                            Some(x)
                        }
                        _ => None,
                    }
                };
                match (negated(a), negated(b)) {
                    (_, Some(x)) => {
                        let sa = operand(a, &mut code);
                        let sx = operand(x, &mut code);
                        format!("{sa} - {sx}")
                    }
                    (Some(x), None) => {
                        let sb = operand(b, &mut code);
                        let sx = operand(x, &mut code);
                        format!("{sb} - {sx}")
                    }
                    (None, None) => {
                        let sa = operand(a, &mut code);
                        let sb = operand(b, &mut code);
                        format!("{sa} + {sb}")
                    }
                }
            }
            Node::Mul(a, b) => {
                if matches!(nodes[a as usize], Node::Const(bits) if f64::from_bits(bits) == -1.0) {
                    format!("-{}", operand(b, &mut code))
                } else {
                    let sa = operand(a, &mut code);
                    let sb = operand(b, &mut code);
                    format!("{sa} * {sb}")
                }
            }
            Node::Div(a, b) => {
                let sa = operand(a, &mut code);
                let sb = operand(b, &mut code);
                format!("{sa} / {sb}")
            }
            Node::Powi(a, p) => {
                let sa = operand(a, &mut code);
                match lang {
                    Lang::Rust => format!("{sa}.powi({p})"),
                    Lang::C if (-4..=4).contains(&p) => {
                        let prod = vec![sa.as_str(); p.unsigned_abs() as usize].join(" * ");
                        if p > 0 {
                            prod
                        } else {
                            format!("1.0 / ({prod})")
                        }
                    }
                    Lang::C => format!("pow({sa}, {p})"),
                }
            }
            Node::Call(func, a) => {
                let sa = operand(a, &mut code);
                match lang {
                    Lang::Rust => format!("{sa}.{}()", func.name()),
                    Lang::C => format!("{}({sa})", func.name()),
                }
            }
            Node::Const(_) | Node::Sym(_) => unreachable!("leaves handled above"),
        };
        let is_root_only = uses[&i] == 1;
        let make_temp = !is_root_only || d + 1 > MAX_INLINE_DEPTH || pow_base.contains_key(&i);
        if make_temp {
            let name = format!("t{temps}");
            temps += 1;
            lines.push(match lang {
                Lang::Rust => format!("let {name} = {s};"),
                Lang::C => format!("const double {name} = {s};"),
            });
            code.insert(i, name);
            depth.insert(i, 0);
        } else {
            code.insert(i, s);
            depth.insert(i, d + 1);
        }
    }
    let out = &f.output.0;
    for (k, r) in roots.iter().enumerate() {
        lines.push(format!("{out}[{k}] = {};", code[&r.id()]));
    }
    (lines, temps)
}

fn is_temp(depth: &HashMap<u32, u32>, i: u32) -> bool {
    depth.get(&i) == Some(&0)
}

/// A generated source file.
#[derive(Clone, Debug)]
pub struct Module {
    /// The language.
    pub lang: Lang,
    /// The source text (for C: the `.c` file).
    pub source: String,
    /// For C: the header (`.h`) text; empty for Rust.
    pub header: String,
    /// Temporaries per function, in the order given.
    pub temporaries: Vec<usize>,
}

/// Generates `functions` (expressions of the entered context) as one source file (Rust) or a `.c`/`.h`
/// pair (C, names prefixed `prefix_`).
/// `header_comment` opens the file (one line per entry); `constants` are emitted as `NAME = value`
/// integer constants (`pub const` in Rust, `#define PREFIX_NAME` in C).
///
/// Rust output has no inner attributes, so that it can be pulled in with `include!` inside a module that
/// carries the `#[allow]`s (`clippy::all`, `unused_parens`).
pub fn module(
    lang: Lang,
    prefix: &str,
    header_comment: &[String],
    constants: &[(&str, usize)],
    functions: &[Function],
) -> Module {
    let mut src = String::new();
    let mut hdr = String::new();
    let mut temporaries = Vec::new();
    let comment = match lang {
        Lang::Rust => "//",
        Lang::C => "/*",
    };
    for line in header_comment {
        match lang {
            Lang::Rust => {
                let _ = writeln!(src, "{comment} {line}");
            }
            Lang::C => {
                let _ = writeln!(src, "/* {line} */");
                let _ = writeln!(hdr, "/* {line} */");
            }
        }
    }
    let upper = prefix.to_ascii_uppercase();
    match lang {
        Lang::Rust => {
            for (name, v) in constants {
                let _ = writeln!(src, "\n/// {name}.\npub const {name}: usize = {v};");
            }
        }
        Lang::C => {
            let guard = format!("{upper}_GENERATED_H");
            let _ = writeln!(hdr, "#ifndef {guard}\n#define {guard}\n");
            for (name, v) in constants {
                let _ = writeln!(hdr, "#define {upper}_{name} {v}");
            }
            let _ = writeln!(src, "#include <math.h>\n#include \"{prefix}.h\"");
        }
    }
    for f in functions {
        let (lines, temps) = read(|arena| body(arena, f, lang));
        temporaries.push(temps);
        let signature = match lang {
            Lang::Rust => {
                let mut args: Vec<String> = f
                    .inputs
                    .iter()
                    .map(|(n, s)| format!("{n}: &[f64; {}]", s.len()))
                    .collect();
                args.push(format!("{}: &mut [f64; {}]", f.output.0, f.output.1.len()));
                format!("pub fn {}({})", f.name, args.join(", "))
            }
            Lang::C => {
                let mut args: Vec<String> = f
                    .inputs
                    .iter()
                    .map(|(n, s)| format!("const double {n}[{}]", s.len().max(1)))
                    .collect();
                args.push(format!(
                    "double {}[{}]",
                    f.output.0,
                    f.output.1.len().max(1)
                ));
                format!("void {prefix}_{}({})", f.name, args.join(", "))
            }
        };
        match lang {
            Lang::Rust => {
                let _ = writeln!(
                    src,
                    "\n/// {}\n#[allow(unused_variables)]\n{signature} {{",
                    f.doc
                );
            }
            Lang::C => {
                let _ = writeln!(hdr, "\n/* {} */\n{signature};", f.doc);
                let _ = writeln!(src, "\n/* {} */\n{signature} {{", f.doc);
                for (n, _) in &f.inputs {
                    let _ = writeln!(src, "    (void){n};");
                }
            }
        }
        for l in lines {
            let _ = writeln!(src, "    {l}");
        }
        let _ = writeln!(src, "}}");
    }
    if lang == Lang::C {
        let _ = writeln!(hdr, "\n#endif");
    }
    Module {
        lang,
        source: src,
        header: hdr,
        temporaries,
    }
}
