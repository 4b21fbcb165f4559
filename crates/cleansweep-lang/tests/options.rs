//! Operator options: `[@sum(max_speed: 0.3) ...]` caps what an assemblage commands.

use cleansweep_lang::{compile, format};

#[test]
fn a_speed_cap_is_read_checked_kept_by_the_formatter_and_shown() {
    let c =
        compile("b = noise(persistence: 5)\nmain = [@sum(max_speed: 0.3) 1*b, vacuum_dirt()]\n");
    assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
    let g = c.graph.unwrap();
    assert_eq!(g.caps[g.root], Some(0.3));
    assert!(g.tree().contains("@sum(max_speed: 0.3)"), "{}", g.tree());
    assert!(g.to_dot().contains("max_speed 0.3"));
    let f = format("main = [@sum(max_speed:0.3)   noise(),vacuum_dirt()]\n").unwrap();
    assert_eq!(f, "main = [@sum(max_speed: 0.3) noise(), vacuum_dirt()]\n");
    assert_eq!(format(&f).unwrap(), f, "idempotent");
}

#[test]
fn a_wrong_option_is_reported_where_it_is() {
    let cases = [
        (
            "main = [@sum(max_sped: 0.3) noise(), vacuum_dirt()]\n",
            "E202",
            "max_sped",
            "did you mean `max_speed`?",
        ),
        (
            "main = [@sum(max_speed: 2) noise(), vacuum_dirt()]\n",
            "E205",
            "2",
            "0.3",
        ),
        (
            "main = [@sum(max_speed: fast) noise(), vacuum_dirt()]\n",
            "E204",
            "fast",
            "max_speed: 0.3",
        ),
        (
            "main = [@max(max_speed: 0.3, max_speed: 0.2) noise(), vacuum_dirt()]\n",
            "E203",
            "max_speed",
            "",
        ),
    ];
    for (src, code, at, hint) in cases {
        let d = &compile(src).diagnostics;
        assert_eq!(d.len(), 1, "{src}: {d:?}");
        assert_eq!(d[0].code, code, "{src}");
        let spans: Vec<&str> = d.iter().map(|x| &src[x.span.clone()]).collect();
        assert!(spans[0].contains(at), "{src}: {spans:?}");
        assert!(
            d[0].hint.as_deref().unwrap_or("").contains(hint),
            "{src}: {:?}",
            d[0].hint
        );
    }
    // an unclosed option list is a syntax error, and the rest of the file is still read
    let d = compile("main = [@sum(max_speed: 0.3 noise(), vacuum_dirt()]\nx = y\n").diagnostics;
    assert!(d.iter().any(|x| x.code == "E002"), "{d:?}");
}
