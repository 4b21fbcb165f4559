//! `trace.csv` read back (SIMULATION.md: `t,agent,x,y,heading,state,vacuum`, one row per agent per time
//! unit), for the figure, the viewer and `verify`: the columns of [`TraceColumns`], with errors that name
//! the file and the line. The floats read back to the bits the engine wrote (shortest round-trip text).

use crate::parquet_trace::TraceColumns;
use crate::recorder::TRACE_HEADER;
use std::io::BufReader;
use std::path::Path;

/// Read `trace.csv` at `path`, `state` as indices into `state_names` (`known` first, in their order, then
/// any other names in the order they appear).
pub fn read(path: &Path, known: &[String]) -> Result<TraceColumns, String> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => format!(
            "{shown}: missing (is {} a run directory?)",
            path.parent().unwrap_or(Path::new(".")).display()
        ),
        _ => format!("{shown}: {e}"),
    })?;
    let mut rows = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(BufReader::with_capacity(1 << 20, file));
    let mut out = TraceColumns {
        state_names: known.to_vec(),
        ..TraceColumns::default()
    };
    let mut row = csv::ByteRecord::new();
    let mut first = true;
    // the latest state's name and index: a robot stays in a state for many rows
    let mut last: Option<(Vec<u8>, u16)> = None;
    loop {
        match rows.read_byte_record(&mut row) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e.position().map_or(0, |p| p.line());
                return Err(format!("{shown}:{line}: {e}"));
            }
        }
        let line = row.position().map_or(0, |p| p.line());
        // the csv crate passes over blank lines, which a trace never has (its fields hold no line
        // breaks): a record that took the reader two lines or more on had blank lines before it, the
        // first at the line the record's reading began on. (Blank lines after the last row lose nothing
        // and are let be.)
        if rows.position().line() >= line + 2 {
            return Err(format!(
                "{shown}:{line}: expected 7 fields, got 0 (a blank line)"
            ));
        }
        if first {
            first = false;
            let got = joined(&row);
            if got != TRACE_HEADER {
                return Err(format!(
                    "{shown}:1: expected the header {TRACE_HEADER}, got '{got}'"
                ));
            }
            continue;
        }
        if row.len() != 7 {
            return Err(format!(
                "{shown}:{line}: expected 7 fields, got {} (truncated file?)",
                row.len()
            ));
        }
        let malformed = || format!("{shown}:{line}: malformed row '{}'", joined(&row));
        let t = number::<u32>(&row[0]).ok_or_else(malformed)?;
        let agent = number::<u32>(&row[1]).ok_or_else(malformed)?;
        let x = number::<f64>(&row[2]).ok_or_else(malformed)?;
        let y = number::<f64>(&row[3]).ok_or_else(malformed)?;
        let heading = number::<f64>(&row[4]).ok_or_else(malformed)?;
        let vacuum = match &row[6] {
            b"0" => false,
            b"1" => true,
            _ => return Err(malformed()),
        };
        let state = match &last {
            Some((name, k)) if name.as_slice() == &row[5] => *k,
            _ => {
                let name = std::str::from_utf8(&row[5]).map_err(|_| malformed())?;
                let k = match out.state_names.iter().position(|n| n == name) {
                    Some(k) => k,
                    None => {
                        out.state_names.push(name.to_string());
                        out.state_names.len() - 1
                    }
                };
                let k = u16::try_from(k)
                    .map_err(|_| format!("{shown}:{line}: more than 65,536 state names"))?;
                last = Some((row[5].to_vec(), k));
                k
            }
        };
        out.t.push(t);
        out.agent.push(agent);
        out.x.push(x);
        out.y.push(y);
        out.heading.push(heading);
        out.state.push(state);
        out.vacuum.push(vacuum);
    }
    if first {
        return Err(format!(
            "{shown}:1: expected the header {TRACE_HEADER}, got ''"
        ));
    }
    Ok(out)
}

/// A field as a number (`None`: not UTF-8, or not that number).
fn number<T: std::str::FromStr>(field: &[u8]) -> Option<T> {
    std::str::from_utf8(field).ok()?.parse().ok()
}

/// A record's fields joined by commas, as the file has them (for messages).
fn joined(row: &csv::ByteRecord) -> String {
    let fields: Vec<String> = row
        .iter()
        .map(|f| String::from_utf8_lossy(f).into_owned())
        .collect();
    fields.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(text: &str) -> (std::path::PathBuf, tempfile::TempDir) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.csv");
        std::fs::write(&path, text).unwrap();
        (path, dir)
    }

    #[test]
    fn a_runs_trace_csv_reads_back_bit_for_bit() {
        use crate::{record, run, RunConfig};
        let mut cfg = RunConfig::paper(4);
        cfg.agents = 2;
        cfg.max_steps = 500;
        let r = run(&cfg).unwrap();
        let dir = tempfile::tempdir().unwrap();
        record::run_to_dir(&cfg, dir.path(), record::TraceFile::Csv).unwrap();
        let back = read(&dir.path().join("trace.csv"), &r.state_names).unwrap();
        assert_eq!(back.state_names, r.state_names);
        assert_eq!(back.t.len(), r.trace.len());
        for (k, row) in r.trace.iter().enumerate() {
            assert_eq!((back.t[k], back.agent[k]), (row.t, row.agent));
            assert_eq!(
                (
                    back.x[k].to_bits(),
                    back.y[k].to_bits(),
                    back.heading[k].to_bits()
                ),
                (row.x.to_bits(), row.y.to_bits(), row.heading.to_bits())
            );
            assert_eq!((back.state[k], back.vacuum[k]), (row.state, row.vacuum));
        }
    }

    #[test]
    fn a_trace_reads_back_its_columns_and_states() {
        let (p, _d) = file(
            "t,agent,x,y,heading,state,vacuum\n0,0,1.5,2.25,0.1,forage,0\n0,1,3,4,-0.5,acquire,0\n1,0,1.6,2.3,0.2,vacuum,1\n",
        );
        let c = read(&p, &["vacuum".to_string()]).unwrap();
        assert_eq!(c.t, [0, 0, 1]);
        assert_eq!(c.agent, [0, 1, 0]);
        assert_eq!(c.x, [1.5, 3.0, 1.6]);
        assert_eq!(c.heading, [0.1, -0.5, 0.2]);
        assert_eq!(c.state_names, ["vacuum", "forage", "acquire"]);
        assert_eq!(c.state, [1, 2, 0]);
        assert_eq!(c.vacuum, [false, false, true]);
    }

    #[test]
    fn bad_traces_are_told_where() {
        let head = "t,agent,x,y,heading,state,vacuum\n";
        let cases = [
            (
                "t,agent,x\n".to_string(),
                ":1: expected the header t,agent,x,y,heading,state,vacuum, got 't,agent,x'",
            ),
            (String::new(), ":1: expected the header"),
            (
                format!("{head}0,0,1,2,0,forage,0\n1,0,1,2"),
                ":3: expected 7 fields, got 4 (truncated file?)",
            ),
            (
                format!("{head}0,0,1,2,0,forage,0\n1,0,1,2,x,forage,0\n"),
                ":3: malformed row '1,0,1,2,x,forage,0'",
            ),
            (format!("{head}-1,0,1,2,0,forage,0\n"), ":2: malformed row"),
            (format!("{head}0,0,1,2,0,forage,2\n"), ":2: malformed row"),
            (
                format!("{head}0,0,1,2,0,forage,0\n\n1,0,1,2,0,forage,0\n"),
                ":3: expected 7 fields, got 0 (a blank line)",
            ),
            (
                format!("\n{head}0,0,1,2,0,forage,0\n"),
                ":1: expected 7 fields, got 0 (a blank line)",
            ),
            (
                format!("{head}0,0,1,2,0,forage,0\n\n\n1,0,1,2,0,forage,0\n"),
                ":3: expected 7 fields, got 0 (a blank line)",
            ),
        ];
        for (text, want) in cases {
            let (p, _d) = file(&text);
            let e = read(&p, &[]).unwrap_err();
            assert!(
                e.starts_with(&p.display().to_string()) && e.contains(want),
                "{e:?} wants {want:?}"
            );
        }
        // blank lines at the end lose nothing
        let (p, _d) = file(&format!("{head}0,0,1,2,0,forage,0\n\n\n"));
        assert_eq!(read(&p, &[]).unwrap().t, [0]);
        let e = read(Path::new("/nowhere/at/all/trace.csv"), &[]).unwrap_err();
        assert!(
            e.ends_with("trace.csv: missing (is /nowhere/at/all a run directory?)"),
            "{e}"
        );
    }
}
