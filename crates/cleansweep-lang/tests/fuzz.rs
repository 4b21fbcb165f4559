//! A short fuzzing run in every `make test` (the long one: `make fuzz`, a million inputs).

#[test]
fn twenty_thousand_inputs_without_a_failure() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut corpus = Vec::new();
    for d in [root.join("../../behaviors"), root.join("tests/diagnostics")] {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            corpus.push(std::fs::read_to_string(e.path()).unwrap());
        }
    }
    let r = cleansweep_lang::fuzz::run(20_000, 7, &corpus, |_| {});
    assert_eq!(r.inputs, 20_000);
    assert!(
        r.crashes.is_empty(),
        "{} failures, first: {:?}",
        r.crashes.len(),
        r.crashes.first()
    );
    assert!(r.hangs.is_empty());
    assert!(
        r.compiled > 50,
        "the generator should make some sound programs, made {}",
        r.compiled
    );
}
