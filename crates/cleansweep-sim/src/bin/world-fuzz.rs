//! `world-fuzz [--iterations N] [--seed S] [--ticks T]`: fuzz world files through reading, building,
//! running and recording (`cleansweep_sim::fuzz`). Exit 0 when no input panicked or broke a property; 1
//! otherwise (failing inputs are written to `target/fuzz-failures/`); 2 for a bad argument.

use std::path::PathBuf;
use std::time::Instant;

const USAGE: &str = "usage: world-fuzz [--iterations N] [--seed S] [--ticks T]";

fn usage(msg: &str) -> ! {
    eprintln!("world-fuzz: error: {msg}\n{USAGE}");
    std::process::exit(2);
}

fn main() {
    let (mut iterations, mut seed, mut ticks) = (20_000u64, 1u64, 60u64);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut number = |name: &str| -> u64 {
            args.next()
                .unwrap_or_else(|| usage(&format!("{name} needs a value")))
                .parse()
                .unwrap_or_else(|_| usage(&format!("{name} must be a whole number")))
        };
        match a.as_str() {
            "--iterations" => iterations = number("--iterations"),
            "--seed" => seed = number("--seed"),
            "--ticks" => ticks = number("--ticks").clamp(1, 100_000),
            "-h" | "--help" => {
                println!("world-fuzz: fuzz cleansweep's world files (the bundled worlds, mutated), each read, built, run with `household` and recorded\n\n{USAGE}\n  --iterations N   inputs to try (default 20000)\n  --seed S         the mutator's seed (default 1)\n  --ticks T        time units each input runs (default 60)");
                return;
            }
            other => usage(&format!("unknown argument `{other}`")),
        }
    }
    let t0 = Instant::now();
    let r = cleansweep_sim::fuzz::run(iterations, seed, ticks, |i| {
        if i % 5_000 == 0 {
            eprintln!(
                "  {i} inputs, {:.0}/s",
                i as f64 / t0.elapsed().as_secs_f64()
            );
        }
    });
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{} inputs in {secs:.1} s: {} refused when read, {} when built, {} when set up; {} ran {ticks} time units and were recorded; slowest input {:.1} ms",
        r.inputs, r.refused_reading, r.refused_building, r.refused_running, r.ran,
        r.slowest.as_secs_f64() * 1e3
    );
    if r.failures.is_empty() {
        println!("no panics, no broken properties");
        return;
    }
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/fuzz-failures");
    let _ = std::fs::create_dir_all(&out);
    for (k, (why, input)) in r.failures.iter().enumerate() {
        let p = out.join(format!("world-{k}.toml"));
        let _ = std::fs::write(&p, input);
        println!("FAILURE {k}: {why} ({})", p.display());
    }
    std::process::exit(1);
}
