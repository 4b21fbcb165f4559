//! The benchmark binaries' reports on stdout.

use std::process::{Command, Stdio};

/// A reader that has gone (`| head`) ends a benchmark quietly, status 0, with no panic on stderr.
#[test]
fn a_closed_stdout_ends_a_benchmark_quietly() {
    let runs: [(&str, &[&str]); 2] = [
        (env!("CARGO_BIN_EXE_throughput"), &["--seeds", "1"]),
        (
            env!("CARGO_BIN_EXE_scale"),
            &[
                "--size",
                "64",
                "--agents",
                "2",
                "--steps",
                "20",
                "--threads",
                "1",
            ],
        ),
    ];
    for (bin, args) in runs {
        let mut child = Command::new(bin)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the benchmark starts");
        // close the reading end before the report's first line: every write to stdout then fails
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("the benchmark ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{bin}: {:?}, stderr: {stderr}",
            out.status
        );
        assert!(!stderr.contains("panicked"), "{bin}: {stderr}");
    }
}

/// A report that can be written is written whole.
#[test]
fn a_read_report_is_whole() {
    let out = Command::new(env!("CARGO_BIN_EXE_throughput"))
        .args(["--seeds", "1"])
        .output()
        .expect("the benchmark runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("runs "), "{text}");
    assert!(text.contains("median time_to_clean"), "{text}");
}
