//! Mutated world files through reading, building, running and recording: no panics, and every refusal
//! says what is wrong (`cleansweep_sim::fuzz`; `make fuzz` runs 100,000 of them).

#[test]
fn mutated_world_files_are_refused_or_run_and_never_panic() {
    let r = cleansweep_sim::fuzz::run(300, 11, 40, |_| {});
    assert_eq!(r.inputs, 300);
    let failures: Vec<String> = r
        .failures
        .iter()
        .map(|(why, input)| format!("{why}\n--- input ---\n{input}"))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // the mutations reach every stage: some inputs are refused when read, some run to the end
    assert!(r.refused_reading > 0 && r.ran > 0, "{r:?}");
    assert_eq!(
        r.refused_reading + r.refused_building + r.refused_running + r.ran,
        300
    );
}
