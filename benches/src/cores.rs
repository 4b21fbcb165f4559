//! `cargo run --release -p cleansweep-bench --bin cores -- [--threads N]`
//!
//! What N threads (default 2) give on this machine, apart from the simulation: the ceiling on what a run
//! shared out over them can gain (docs/log/scale.md, "The session of 2026-12-24's evening").
//!
//! - Three kinds of work, each timed on one thread and on N, 2N jobs of the same size either way: eight
//!   independent integer chains (bound by how many instructions a core issues), one dependent chain of
//!   floating-point divisions (bound by their latency), and a chase of random reads through a 64 MiB
//!   table (bound by the memory's latency). Two real cores run each kind N times as fast; two hardware
//!   threads of one core share its issue slots, and the first kind gains little.
//! - The wait of a parallel region: 128 us of work in 64 pieces after a stretch of work on one thread (as
//!   a tick's parallel phases come after its serial ones), started from outside the pool and from one of
//!   its threads ([`cleansweep_sim::Sim::on_threads`]).

// (the helpers for stepping runs are not used here)
#[allow(dead_code)]
mod cli;
use cli::say;

use rayon::prelude::*;
use std::hint::black_box;
use std::time::Instant;

#[derive(clap::Parser)]
#[command(name = "cores")]
struct Args {
    /// The threads to compare with one.
    #[arg(long, default_value_t = 2, value_parser = cli::at_least_one::<usize>)]
    threads: usize,
}

/// Eight independent integer chains: as many instructions in flight as a core can issue.
fn issue_bound(job: u64) -> u64 {
    let mut a: [u64; 8] = std::array::from_fn(|k| job + k as u64);
    for _ in 0..25_000_000u64 {
        for x in a.iter_mut() {
            *x = x.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(7) ^ 1;
        }
    }
    a.iter().fold(0, |s, x| s ^ x)
}

/// One chain of dependent floating-point divisions: each waits for the one before.
fn latency_bound(job: u64) -> u64 {
    let mut x = 0.5 + job as f64 * 1e-3;
    for _ in 0..10_000_000u64 {
        x = x * 1.000_000_1 + 1e-9 / (x + 1.0);
    }
    x.to_bits()
}

/// The table the memory-bound work chases through (64 MiB: far beyond the caches).
fn table() -> Vec<u64> {
    (0..8u64 << 20)
        .map(|i| i.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .collect()
}

/// A chase of random reads: each read's address comes from the one before.
fn memory_bound(t: &[u64], job: u64) -> u64 {
    let n = t.len();
    let (mut i, mut s) = (job as usize % n, 0u64);
    for _ in 0..4_000_000 {
        let v = t[i];
        s = s.wrapping_add(v);
        i = (v as usize ^ s as usize) % n;
    }
    s
}

/// Busy on the calling thread for `us` microseconds (a serial stretch of a tick).
fn spin(us: u128) {
    let t = Instant::now();
    while t.elapsed().as_micros() < us {
        std::hint::spin_loop();
    }
}

/// The 128 us of a parallel region, in 64 pieces.
fn region(pool: &rayon::ThreadPool) {
    pool.install(|| {
        (0..64)
            .into_par_iter()
            .with_min_len(1)
            .for_each(|_| spin(2))
    });
}

fn main() {
    let args = <Args as clap::Parser>::parse();
    let n = args.threads;
    let pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
    };
    let (one, many) = (pool(1), pool(n));
    let t = table();
    let jobs = 2 * n as u64;
    let time = |p: &rayon::ThreadPool, f: &(dyn Fn(u64) -> u64 + Sync)| {
        let t0 = Instant::now();
        black_box(p.install(|| (0..jobs).into_par_iter().map(f).reduce(|| 0, |a, b| a ^ b)));
        t0.elapsed().as_secs_f64()
    };
    say!("{jobs} jobs of each kind, on 1 thread and on {n}");
    say!("  work                       1 thread   {n} threads   speed-up");
    let kinds: [(&str, &(dyn Fn(u64) -> u64 + Sync)); 3] = [
        ("issue-bound (integer)", &issue_bound),
        ("latency-bound (division)", &latency_bound),
        ("memory-bound (64 MiB)", &|job| memory_bound(&t, job)),
    ];
    for (name, f) in kinds {
        let (a, b) = (time(&one, f), time(&many, f));
        say!("  {name:<25} {a:>8.3} s  {b:>8.3} s  {:>8.2}x", a / b);
    }
    say!("a parallel region of 128 us of work after a serial stretch, mean of 300 (us)");
    say!("  serial stretch    from outside the pool   from one of its threads");
    for gap in [0u128, 50, 200, 1000] {
        let outside: f64 = (0..300)
            .map(|_| {
                spin(gap);
                let t0 = Instant::now();
                region(&many);
                t0.elapsed().as_secs_f64()
            })
            .sum();
        let inside: f64 = many.install(|| {
            (0..300)
                .map(|_| {
                    spin(gap);
                    let t0 = Instant::now();
                    region(&many);
                    t0.elapsed().as_secs_f64()
                })
                .sum()
        });
        say!(
            "  {gap:>6} us        {:>10.0}              {:>10.0}",
            outside / 300.0 * 1e6,
            inside / 300.0 * 1e6
        );
    }
}
