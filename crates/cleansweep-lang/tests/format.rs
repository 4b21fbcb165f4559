//! The formatter: canonical, idempotent, comments kept, meaning unchanged.

use cleansweep_lang::{compile, format};

const MESSY: &str = "# header comment\n\nb1=avoid_static_obstacle( find_obstacle(range:1),gain:0.65 )   # trailing\nb2 = noise( persistence : 75 )\n\n\n\n# before A\nA = [ @sum 1*b1 ,0.2 * b2,\n   vacuum_dirt() ]\nod=[null_motor(over_dirt(ahead:6))]\nF = [@fsa A, od] {   # the fsa\n  # a state\n  state s = A start\n  s -> s when not ( od and od ) # loop\n\n  s->s when od<=1\n}\n# the end\n";

#[test]
fn canonical_layout() {
    let out = format(MESSY).unwrap();
    assert_eq!(
        out,
        "# header comment\n\nb1 = avoid_static_obstacle(find_obstacle(range: 1), gain: 0.65)  # trailing\nb2 = noise(persistence: 75)\n\n# before A\nA = [@sum 1*b1, 0.2*b2, vacuum_dirt()]\nod = [null_motor(over_dirt(ahead: 6))]\nF = [@fsa A, od] {  # the fsa\n  # a state\n  state s = A start\n  s -> s when not (od and od)  # loop\n\n  s -> s when od <= 1\n}\n# the end\n"
    );
}

#[test]
fn idempotent_and_meaning_preserving() {
    let once = format(MESSY).unwrap();
    assert_eq!(format(&once).unwrap(), once);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../behaviors");
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "sweep") {
            continue;
        }
        let src = std::fs::read_to_string(&p).unwrap();
        let f1 = format(&src).unwrap();
        assert_eq!(format(&f1).unwrap(), f1, "{p:?} not idempotent");
        let (a, b) = (compile(&src), compile(&f1));
        assert!(
            a.diagnostics.is_empty() && b.diagnostics.is_empty(),
            "{p:?}"
        );
        assert_eq!(
            a.graph.unwrap().tree(),
            b.graph.unwrap().tree(),
            "{p:?}: formatting changed the meaning"
        );
        // every comment survives
        let comments = |s: &str| {
            s.lines()
                .filter_map(|l| l.find('#').map(|k| l[k..].trim().to_string()))
                .collect::<Vec<_>>()
        };
        assert_eq!(
            comments(&src),
            comments(&f1),
            "{p:?}: comments lost or reordered"
        );
    }
}

#[test]
fn syntax_errors_are_refused() {
    let e = format("b = noise(\n").unwrap_err();
    assert!(e.iter().any(|d| d.code == "E002"));
}

#[test]
fn overrides_by_path() {
    let src = "b1 = noise(persistence: 10)\nb2 = vacuum_dirt()\nA_f = [@sum 0.5*b1, b2]\n";
    let (c, unused) = cleansweep_lang::compile_with(
        src,
        &[
            ("b1.gain".into(), 2.0),
            ("A_f.b1.gain".into(), 0.25),
            ("A_f.b2.gain".into(), 3.0),
            ("b9.gain".into(), 1.0),
            ("b1.speed".into(), 1.0),
        ],
    );
    assert_eq!(unused, vec!["b9.gain".to_string(), "b1.speed".to_string()]);
    let tree = c.graph.unwrap().tree();
    assert!(
        tree.contains("0.25* b1 = noise(gain: 2, persistence: 10)"),
        "{tree}"
    );
    assert!(tree.contains("3* b2 = vacuum_dirt"), "{tree}");
    let (c, _) = cleansweep_lang::compile_with(src, &[("b1.persistence".into(), 0.5)]);
    assert!(c.diagnostics.iter().any(|d| d.code == "E205"));
    let paths = cleansweep_lang::override_paths(src);
    assert!(
        paths.contains(&"b1.persistence".to_string()) && paths.contains(&"A_f.b2.gain".to_string())
    );
}
