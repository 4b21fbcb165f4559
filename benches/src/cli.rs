//! What the benchmark binaries share on their command lines.

/// A count of at least one (clap's `value_parser`).
pub fn at_least_one<T: std::str::FromStr + PartialEq + Default>(s: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    match s.parse::<T>() {
        Ok(n) if n == T::default() => Err("give at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(e.to_string()),
    }
}

/// A line of the report on stdout, as `println!` writes it; but a reader that stops reading (`| head`)
/// ends the program quietly with status 0 instead of a panic, and any other failure to write is said on
/// stderr with status 1.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::write_line(format_args!($($arg)*))
    };
}
pub(crate) use say;

/// [`say`]'s writing.
pub fn write_line(line: std::fmt::Arguments) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let written = out
        .write_fmt(line)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    match written {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => {
            eprintln!("error: cannot write the report: {e}");
            std::process::exit(1)
        }
    }
}

/// The phases' wall time (`--phases`): each phase's seconds, microseconds a time unit and share, in the
/// order a time unit runs them. A phase with nothing to do shows what reading the clock costs.
pub fn say_phases(times: &cleansweep_sim::PhaseTimes) {
    let total = times.total();
    let ticks = times.ticks().max(1) as f64;
    say!(
        "phase ({} time units)    seconds  us/unit   share",
        times.ticks()
    );
    for phase in cleansweep_sim::Phase::ALL {
        let secs = times.secs(phase);
        say!(
            "  {:<22} {:>8.3} {:>8.3}  {:>5.1}%",
            phase.name(),
            secs,
            secs / ticks * 1e6,
            100.0 * secs / total.max(f64::MIN_POSITIVE)
        );
    }
}

/// Step `sim` to the end of its run, each phase's time added to `times` when given; the seconds the time
/// units took (the run built before, and finished after, are not in them).
pub fn step_to_the_end(
    sim: &mut cleansweep_sim::Sim,
    mut times: Option<&mut cleansweep_sim::PhaseTimes>,
) -> f64 {
    let t0 = std::time::Instant::now();
    sim.on_threads(|sim| while sim.tick_timed(times.as_deref_mut()) {});
    t0.elapsed().as_secs_f64()
}
