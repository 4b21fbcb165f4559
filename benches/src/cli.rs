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
