//! Every diagnostic's rendered text, snapshot-tested: one fixture per code under tests/diagnostics/,
//! named after the code it must produce. A new message, or a changed one, shows up as a snapshot diff
//! (`INSTA_UPDATE=always cargo test -p cleansweep-lang` rewrites them; review the diff before committing).

use cleansweep_lang::diagnostics::CODES;
use cleansweep_lang::{compile, render_all};
use std::path::Path;

fn fixtures() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/diagnostics");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "sweep"))
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn every_fixture_produces_its_code_and_a_stable_report() {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (name, src) in fixtures() {
            let code = &name[..4];
            let c = compile(&src);
            assert!(c.graph.is_none(), "{name}: compiled despite errors");
            assert!(
                c.diagnostics.iter().any(|d| d.code == code),
                "{name}: no {code} among {:?}",
                c.diagnostics.iter().map(|d| d.code).collect::<Vec<_>>()
            );
            let path = format!("tests/diagnostics/{name}.sweep");
            insta::assert_snapshot!(name.clone(), render_all(&c.diagnostics, &path, &src));
        }
    });
}

#[test]
fn every_code_has_a_fixture() {
    let names: Vec<String> = fixtures().into_iter().map(|(n, _)| n).collect();
    for (code, _) in CODES {
        assert!(
            names.iter().any(|n| n.starts_with(code)),
            "no fixture for {code}"
        );
    }
}

#[test]
fn all_errors_of_a_file_are_reported_at_once() {
    let src = "fo = find_obstacle(rnge: 4)\nb2 = noise(persistence: 2.5\nb3 = move_to_goal(detect_drt())\nA = [@summ b3]\nB = [@sum fo]\n";
    let c = compile(src);
    let codes: Vec<&str> = c.diagnostics.iter().map(|d| d.code).collect();
    assert_eq!(codes, vec!["E202", "E002", "E201", "E206"]);
}

#[test]
fn the_issue_example_parses_and_checks() {
    let src = include_str!("examples/issue3_example.sweep");
    let c = compile(src);
    assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
    assert_eq!(c.root.as_deref(), Some("A_vt"));
    let g = c.graph.unwrap();
    assert_eq!(g.top_states(), vec!["forage", "acquire", "vacuum"]);
}

/// Files nested far past the bound (as a generator or a fuzzer might write them) get one E003 or
/// E104 each, not a stack overflow: every form of nesting the grammar has, 100,000 deep, read on a
/// test thread's small stack.
#[test]
fn nesting_past_the_bound_is_refused_without_overflowing_the_stack() {
    let head = "fo = find_obstacle(range: 1)\nb = avoid_static_obstacle(fo, gain: 0.5, sphere: 1, safety: 0)\nn = null_motor(detect_dirt())\n";
    let fsa = |cond: &str| {
        format!("{head}A = [@sum b]\nB = [@sum b]\nF = [@fsa A, B, n] {{\n  state a = A start\n  state b = B\n  a -> b when {cond}\n  b -> a when n\n}}\n")
    };
    let n = 100_000;
    let cases = [
        (
            "unclosed brackets",
            format!("{head}x = [@sum {}\n", "[".repeat(n)),
            "E003",
        ),
        (
            "closed brackets",
            format!("{head}x = {}b{}\n", "[@sum ".repeat(n), "]".repeat(n)),
            "E003",
        ),
        (
            "calls",
            format!("{head}x = [{}b{}]\n", "probe(".repeat(n), ")".repeat(n)),
            "E003",
        ),
        ("nots", fsa(&format!("{}n", "not ".repeat(n))), "E003"),
        ("ands", fsa(&format!("n{}", " and n".repeat(n))), "E003"),
        ("ors", fsa(&format!("n{}", " or n".repeat(n))), "E003"),
        (
            "parentheses",
            fsa(&format!("{}n{}", "(".repeat(n), ")".repeat(n))),
            "E003",
        ),
        (
            "names",
            format!(
                "{head}A0 = [@sum b]\n{}",
                (1..n)
                    .map(|k| format!("A{k} = [A{}]\n", k - 1))
                    .collect::<String>()
            ),
            "E104",
        ),
        (
            "names used before their statements",
            format!(
                "{head}{}A{} = [@sum b]\n",
                (1..n)
                    .map(|k| format!("A{} = [A{k}]\n", k - 1))
                    .collect::<String>(),
                n - 1
            ),
            "E104",
        ),
    ];
    for (what, src, code) in cases {
        let c = compile(&src);
        assert!(c.graph.is_none(), "{what}: compiled");
        let codes: Vec<&str> = c.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(
            codes.iter().filter(|&&k| k == code).count(),
            1,
            "{what}: {codes:?}"
        );
        assert!(
            !codes.contains(&"E002"),
            "{what}: the rest of the nesting was read as statements: {codes:?}"
        );
    }
    // at the bound itself, a file still compiles: 250 named levels of trivial assemblages
    let src = format!(
        "{head}A0 = [@sum b]\n{}",
        (1..250)
            .map(|k| format!("A{k} = [A{}]\n", k - 1))
            .collect::<String>()
    );
    let c = compile(&src);
    assert!(c.graph.is_some(), "{:?}", c.diagnostics);
}

/// A line of an FSA's body that does not parse may have been the state, start or transition that is
/// missing: only its syntax error is reported, not E402 or E405 beside it, while the mistakes of the
/// lines that did parse still are.
#[test]
fn a_broken_line_of_an_fsa_body_gives_its_syntax_error_alone() {
    let head = "fo = find_obstacle(range: 1)\nb = avoid_static_obstacle(fo, gain: 0.5, sphere: 1, safety: 0)\nn = null_motor(detect_dirt())\nA = [@sum b]\nB = [@sum b]\n";
    let codes = |body: &str| -> Vec<&'static str> {
        let c = compile(&format!("{head}F = [@fsa A, B, n] {{\n{body}}}\n"));
        assert!(c.graph.is_none());
        c.diagnostics.iter().map(|d| d.code).collect()
    };
    // the start state's line is broken: no "no start state"
    assert_eq!(
        codes("  state a = A start (\n  state b = B\n  a -> b when n\n"),
        ["E002"]
    );
    // the only transition into `b` is broken: no "unreachable", but the unknown name of the other is told
    assert_eq!(
        codes("  state a = A start\n  state b = B\n  a -> b when n and\n  b -> a when nn\n"),
        ["E002", "E101"]
    );
    // whole, the same body's missing transition is E405
    assert_eq!(
        codes("  state a = A start\n  state b = B\n  b -> a when n\n"),
        ["E405"]
    );
}
