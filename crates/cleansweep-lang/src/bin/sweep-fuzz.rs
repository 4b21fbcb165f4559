//! `sweep-fuzz [--iterations N] [--seed S] [--corpus DIR]...`: fuzz the behavior language's front end.
//! Exit 0 when no input panicked, hung or broke a property; 1 otherwise (failing inputs are written to
//! `target/fuzz-failures/`).

use std::path::PathBuf;
use std::time::Instant;

fn usage(msg: &str) -> ! {
    eprintln!(
        "sweep-fuzz: error: {msg}\nusage: sweep-fuzz [--iterations N] [--seed S] [--corpus DIR]..."
    );
    std::process::exit(2);
}

fn main() {
    let mut iterations = 1_000_000u64;
    let mut seed = 1u64;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("../../behaviors"), root.join("tests/diagnostics")];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = |name: &str| {
            args.next()
                .unwrap_or_else(|| usage(&format!("{name} needs a value")))
        };
        match a.as_str() {
            "--iterations" => {
                iterations = val("--iterations")
                    .parse()
                    .unwrap_or_else(|_| usage("--iterations must be a whole number"))
            }
            "--seed" => {
                seed = val("--seed")
                    .parse()
                    .unwrap_or_else(|_| usage("--seed must be a whole number"))
            }
            "--corpus" => dirs.push(PathBuf::from(val("--corpus"))),
            "-h" | "--help" => {
                println!("sweep-fuzz: fuzz the cleansweep behavior language (generated and mutated inputs)\n\n  --iterations N   inputs to try (default 1000000)\n  --seed S         the generator's seed (default 1)\n  --corpus DIR     another folder of .sweep files to mutate");
                return;
            }
            other => usage(&format!("unknown argument `{other}`")),
        }
    }
    let mut corpus = Vec::new();
    for d in &dirs {
        if let Ok(rd) = std::fs::read_dir(d) {
            for e in rd.flatten() {
                if e.path().extension().is_some_and(|x| x == "sweep") {
                    if let Ok(s) = std::fs::read_to_string(e.path()) {
                        corpus.push(s);
                    }
                }
            }
        }
    }
    let t0 = Instant::now();
    let r = cleansweep_lang::fuzz::run(iterations, seed, &corpus, |i| {
        if i % 100_000 == 0 && i > 0 {
            eprintln!(
                "  {i} inputs, {:.0}/s",
                i as f64 / t0.elapsed().as_secs_f64()
            );
        }
    });
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{} inputs in {secs:.1} s ({:.0}/s), {} compiled cleanly, corpus of {} files, slowest input {:.1} ms",
        r.inputs,
        r.inputs as f64 / secs,
        r.compiled,
        corpus.len(),
        r.slowest.as_secs_f64() * 1e3
    );
    if r.crashes.is_empty() && r.hangs.is_empty() {
        println!("no panics, no hangs, no broken properties");
        return;
    }
    let out = root.join("../../target/fuzz-failures");
    let _ = std::fs::create_dir_all(&out);
    for (k, (why, input)) in r.crashes.iter().enumerate() {
        let p = out.join(format!("failure-{k}.sweep"));
        let _ = std::fs::write(&p, input);
        println!("FAILURE {k}: {why} ({})", p.display());
    }
    for (k, input) in r.hangs.iter().enumerate() {
        let p = out.join(format!("hang-{k}.sweep"));
        let _ = std::fs::write(&p, input);
        println!("HANG {k}: {}", p.display());
    }
    std::process::exit(1);
}
