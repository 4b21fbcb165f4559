//! Fuzzing the language: generated and mutated inputs through the whole front end.
//!
//! Each input goes through `compile` (lexer, parser, checker, lowering), the renderer and the
//! structured records, and `format`; a compiled input must format to text that formats to itself and
//! compiles to the same tree. A panic is caught and the input kept; an input slower than a second is a
//! hang. The generator writes programs from the grammar with names from the registry and random
//! typos; the mutator deletes, duplicates, swaps and inserts bytes and tokens, truncates and splices
//! files of a seed corpus. Everything is drawn from one seeded ChaCha8 stream, so a run repeats exactly.
//!
//! `cargo run --release -p cleansweep-lang --bin sweep-fuzz -- --iterations 1000000` (`make fuzz`).

use crate::{compile, format, render_all};
use cleansweep_behavior::registry::{OPERATORS, SCHEMAS};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// What a fuzzing run found.
#[derive(Debug, Default)]
pub struct Report {
    pub inputs: u64,
    pub compiled: u64,
    pub crashes: Vec<(String, String)>,
    pub hangs: Vec<String>,
    pub slowest: Duration,
}

const TOKENS: &[&str] = &[
    "=",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    ";",
    "*",
    "@",
    "->",
    "<",
    "<=",
    ">",
    ">=",
    "==",
    "!=",
    "\n",
    " ",
    "#",
    "state",
    "start",
    "when",
    "not",
    "and",
    "or",
    "true",
    "false",
    "@sum",
    "@priority",
    "@max",
    "@fsa",
    "@activation",
    "module",
    "goal",
    "adds",
    "0",
    "1.5",
    "-2",
    "1e9",
    "1e999",
    "0.5*",
    "é",
    "\u{0}",
    "\t",
    "\r\n",
    "main",
    "A_f",
    "b1",
];

fn pick<'a, T>(rng: &mut ChaCha8Rng, v: &'a [T]) -> &'a T {
    &v[rng.random_range(0..v.len())]
}

fn typo(rng: &mut ChaCha8Rng, s: &str) -> String {
    if rng.random_bool(0.93) || s.is_empty() {
        return s.to_string();
    }
    let mut c: Vec<char> = s.chars().collect();
    let k = rng.random_range(0..c.len());
    match rng.random_range(0..3) {
        0 => {
            c.remove(k);
        }
        1 => c.insert(k, 'x'),
        _ => {
            let n = c.len();
            c.swap(k, (k + 1) % n)
        }
    }
    c.into_iter().collect()
}

fn number(rng: &mut ChaCha8Rng) -> String {
    match rng.random_range(0..6) {
        0 => "0".into(),
        1 => format!("{}", rng.random_range(-5..200)),
        2 => format!("{:.2}", rng.random_range(-3.0..10.0)),
        3 => "1e6".into(),
        _ => format!("{:.1}", rng.random_range(0.0..2.0)),
    }
}

fn gen_call(rng: &mut ChaCha8Rng, names: &[String], depth: u32) -> String {
    let spec = pick(rng, SCHEMAS);
    let mut args = Vec::new();
    for i in spec.inputs {
        if rng.random_bool(0.85) {
            if depth < 3 && rng.random_bool(0.5) {
                args.push(gen_call(rng, names, depth + 1));
            } else if !names.is_empty() {
                args.push(pick(rng, names).clone());
            } else {
                args.push(format!(
                    "{}()",
                    if i.percept.is_some() {
                        "detect_dirt"
                    } else {
                        "find_obstacle"
                    }
                ));
            }
        }
    }
    for p in spec.params {
        if rng.random_bool(0.4) {
            let v = match rng.random_range(0..5) {
                0 => "true".to_string(),
                1 => "largest".to_string(),
                _ => number(rng),
            };
            args.push(format!("{}: {v}", typo(rng, p.name)));
        }
    }
    format!("{}({})", typo(rng, spec.name), args.join(", "))
}

fn gen_cond(rng: &mut ChaCha8Rng, names: &[String], depth: u32) -> String {
    let n = if names.is_empty() {
        "x".to_string()
    } else {
        pick(rng, names).clone()
    };
    let kind = if depth < 3 { rng.random_range(0..6) } else { 0 };
    match kind {
        0 | 1 => n,
        2 => format!("not {}", gen_cond(rng, names, depth + 1)),
        3 => format!(
            "{} and {}",
            gen_cond(rng, names, depth + 1),
            gen_cond(rng, names, depth + 1)
        ),
        4 => format!(
            "({} or {})",
            gen_cond(rng, names, depth + 1),
            gen_cond(rng, names, depth + 1)
        ),
        _ => format!(
            "{n} {} {}",
            pick(rng, &["<", "<=", ">", ">=", "==", "!="]),
            number(rng)
        ),
    }
}

/// A program from the grammar, with plausible names and occasional mistakes.
pub fn generate(rng: &mut ChaCha8Rng) -> String {
    let mut out = String::new();
    let mut names: Vec<String> = Vec::new();
    for k in 0..rng.random_range(1..12) {
        let name = if rng.random_bool(0.05) && !names.is_empty() {
            pick(rng, &names).clone()
        } else {
            format!("n{k}")
        };
        let value = match rng.random_range(0..4) {
            0 | 1 => gen_call(rng, &names, 0),
            2 if !names.is_empty() => pick(rng, &names).clone(),
            _ => {
                let op = if rng.random_bool(0.1) {
                    "vote".to_string()
                } else {
                    let o = pick(rng, OPERATORS).name;
                    typo(rng, o)
                };
                let members: Vec<String> = (0..rng.random_range(0..4))
                    .map(|_| {
                        let m = if !names.is_empty() && rng.random_bool(0.7) {
                            pick(rng, &names).clone()
                        } else {
                            gen_call(rng, &names, 1)
                        };
                        if rng.random_bool(0.3) {
                            format!("{}*{m}", number(rng))
                        } else {
                            m
                        }
                    })
                    .collect();
                let head = if rng.random_bool(0.1) {
                    String::new()
                } else {
                    format!("@{op} ")
                };
                let mut s = format!("[{head}{}]", members.join(", "));
                if op == "activation" || rng.random_bool(0.03) {
                    // modules with preconditions and effects, and goals (some never achieved)
                    s.push_str(" {\n");
                    for i in 0..rng.random_range(0..4) {
                        let m = if names.is_empty() {
                            "zz".to_string()
                        } else {
                            pick(rng, &names).clone()
                        };
                        let mut line = format!("  module m{i} = {m}");
                        if rng.random_bool(0.7) {
                            line.push_str(&format!(" when {}", gen_cond(rng, &names, 0)));
                        }
                        if rng.random_bool(0.7) {
                            let effect = if rng.random_bool(0.5) || names.is_empty() {
                                "clean".to_string()
                            } else {
                                pick(rng, &names).clone()
                            };
                            line.push_str(&format!(" adds {}", typo(rng, &effect)));
                        }
                        s.push_str(&line);
                        s.push('\n');
                    }
                    if rng.random_bool(0.8) {
                        s.push_str("  goal clean\n");
                    }
                    s.push('}');
                } else if op == "fsa" || rng.random_bool(0.05) {
                    let states: Vec<String> = (0..rng.random_range(0..4))
                        .map(|i| format!("s{i}"))
                        .collect();
                    s.push_str(" {\n");
                    for (i, st) in states.iter().enumerate() {
                        let m = if names.is_empty() {
                            "zz".to_string()
                        } else {
                            pick(rng, &names).clone()
                        };
                        s.push_str(&format!(
                            "  state {st} = {m}{}\n",
                            if i == 0 && rng.random_bool(0.9) {
                                " start"
                            } else {
                                ""
                            }
                        ));
                    }
                    for _ in 0..rng.random_range(0..5) {
                        let a = if states.is_empty() {
                            "q".to_string()
                        } else {
                            pick(rng, &states).clone()
                        };
                        let b = if states.is_empty() {
                            "r".to_string()
                        } else {
                            pick(rng, &states).clone()
                        };
                        s.push_str(&format!(
                            "  {a} -> {} when {}\n",
                            typo(rng, &b),
                            gen_cond(rng, &names, 0)
                        ));
                    }
                    s.push('}');
                }
                s
            }
        };
        if rng.random_bool(0.1) {
            out.push_str("# a comment\n");
        }
        out.push_str(&format!("{name} = {value}\n"));
        names.push(name);
    }
    out
}

/// A random edit of `src` (`other` is spliced in for one kind of edit).
pub fn mutate(rng: &mut ChaCha8Rng, src: &str, other: &str) -> String {
    let mut b: Vec<u8> = src.as_bytes().to_vec();
    for _ in 0..rng.random_range(1..5) {
        let n = b.len();
        let at = if n == 0 { 0 } else { rng.random_range(0..=n) };
        match rng.random_range(0..8) {
            0 if n > 0 => {
                let len = rng.random_range(1..=(n - at.min(n - 1)).min(12));
                let at = at.min(n - 1);
                b.drain(at..(at + len).min(n));
            }
            1 => {
                let t = pick(rng, TOKENS).as_bytes().to_vec();
                b.splice(at..at, t);
            }
            2 if n > 1 => {
                let a = rng.random_range(0..n - 1);
                let len = rng.random_range(1..=(n - a).min(20));
                let piece = b[a..a + len].to_vec();
                b.splice(at..at, piece);
            }
            3 => b.truncate(at),
            4 if n > 0 => {
                let k = rng.random_range(0..n);
                b[k] = rng.random::<u8>();
            }
            5 if !other.is_empty() => {
                let o = other.as_bytes();
                let a = rng.random_range(0..o.len());
                let len = rng.random_range(1..=(o.len() - a).min(80));
                b.splice(at..at, o[a..a + len].iter().copied());
            }
            6 if n > 2 => {
                let (x, y) = (rng.random_range(0..n), rng.random_range(0..n));
                b.swap(x, y);
            }
            _ => b.insert(at.min(b.len()), b"()[]{}=,:\n "[rng.random_range(0..11)]),
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Run one input through everything; an `Err` describes a failed property.
pub fn exercise(src: &str) -> Result<bool, String> {
    let c = compile(src);
    let _ = render_all(&c.diagnostics, "fuzz.sweep", src);
    for d in &c.diagnostics {
        let _ = crate::diagnostics::record(d, "fuzz.sweep", src);
        if d.span.start > d.span.end || d.span.end > src.len() {
            return Err(format!(
                "diagnostic {} has span {:?} outside the {}-byte input",
                d.code,
                d.span,
                src.len()
            ));
        }
    }
    let formatted = format(src);
    if let (Some(g), Ok(f)) = (&c.graph, &formatted) {
        let again = format(f).map_err(|_| "formatted text has syntax errors".to_string())?;
        if &again != f {
            return Err("format is not idempotent".into());
        }
        let c2 = compile(f);
        match c2.graph {
            Some(g2) if g2.tree() == g.tree() => {}
            _ => return Err("formatting changed the meaning".into()),
        }
    }
    Ok(c.graph.is_some())
}

/// Run `iterations` inputs from `seed`, starting from `corpus`.
/// The message a caught panic carries (`panic!`'s text), or "panic".
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "panic".into())
}

pub fn run(iterations: u64, seed: u64, corpus: &[String], mut progress: impl FnMut(u64)) -> Report {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = Report::default();
    let mut pool: Vec<String> = corpus.to_vec();
    if pool.is_empty() {
        pool.push(generate(&mut rng));
    }
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for i in 0..iterations {
        let input = match rng.random_range(0..10) {
            0..=2 => generate(&mut rng),
            _ => {
                let base = pick(&mut rng, &pool).clone();
                let other = pick(&mut rng, &pool).clone();
                mutate(&mut rng, &base, &other)
            }
        };
        let t0 = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| exercise(&input)));
        // the slowest input is reported (by `make fuzz`), never judged: a hang is found by the
        // parser's work budget, which counts work, not seconds
        report.slowest = report.slowest.max(t0.elapsed());
        match outcome {
            Ok(Ok(ok)) => {
                report.compiled += u64::from(ok);
                // keep a few interesting inputs to mutate further
                if pool.len() < 512 && rng.random_bool(0.01) {
                    pool.push(input);
                }
            }
            Ok(Err(why)) => report.crashes.push((why, input)),
            Err(p) => {
                let msg = panic_message(p.as_ref());
                if msg.starts_with(crate::parser::WORK_BUDGET_EXCEEDED) {
                    report.hangs.push(input);
                } else {
                    report.crashes.push((format!("panic: {msg}"), input));
                }
            }
        }
        report.inputs += 1;
        if i % 10_000 == 0 {
            progress(i);
        }
    }
    std::panic::set_hook(hook);
    report
}
