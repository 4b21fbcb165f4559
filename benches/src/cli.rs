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
