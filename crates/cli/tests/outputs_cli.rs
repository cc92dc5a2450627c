//! Where output goes, through the built binary: output paths checked and created before any
//! work, a closed pipe ends the program quietly, a full disk is an error naming the output.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sslplan"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sslplan-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn attack() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/situations/attack.json")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn no_panic(o: &Output) {
    let e = stderr(o);
    assert!(!e.contains("panicked"), "{e}");
    assert_ne!(o.status.code(), Some(101), "{e}");
}

#[test]
fn missing_parent_directories_of_outputs_are_created() {
    let d = scratch("parents");
    let out = bin()
        .current_dir(&d)
        .args(["evaluate", "--quiet", "--scenario", "wall"])
        .args(["--json", "out/a/wall.json", "--trace", "out/b/trace.jsonl"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/a/wall.json")).unwrap()).unwrap();
    assert_eq!(v["scenario"], "wall");
    assert!(
        std::fs::metadata(d.join("out/b/trace.jsonl"))
            .unwrap()
            .len()
            > 0
    );

    let out = bin()
        .current_dir(&d)
        .args(["rate", "--situation"])
        .arg(attack())
        .args(["--grid", "0.5", "--json", "out/c/grid.json"])
        .args(["--heatmap", "out/d/heatmaps"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(d.join("out/c/grid.json").is_file());
    assert!(d.join("out/d/heatmaps/heatmap_s_rgoal.png").is_file());
}

/// A directory given as a file (or a file as a directory) is an error before any work: the
/// trace, which runs write as they go, stays empty, and no table is printed.
#[test]
fn wrong_kinds_of_output_paths_fail_before_any_work() {
    let d = scratch("kinds");
    let file = d.join("plain.txt");
    std::fs::write(&file, "x").unwrap();
    let trace = d.join("trace.jsonl");
    let cases: Vec<(Vec<&str>, PathBuf, &str)> = vec![
        (vec!["--json"], d.clone(), "is a directory"),
        (vec!["--figures"], file.clone(), "is a file"),
    ];
    for (flag, path, needle) in cases {
        let out = bin()
            .args(["evaluate", "--quiet", "--scenario", "wall", "--runs", "50"])
            .arg("--trace")
            .arg(&trace)
            .args(&flag)
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        let e = stderr(&out);
        assert!(e.contains(needle) && e.contains(flag[0]), "{e}");
        assert!(out.stdout.is_empty(), "a table was printed: work was done");
        let traced = std::fs::metadata(&trace).map(|m| m.len()).unwrap_or(0);
        assert_eq!(traced, 0, "runs were traced before the error");
    }
    let out = bin()
        .args(["rate", "--situation"])
        .arg(attack())
        .arg("--heatmap")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--heatmap"), "{}", stderr(&out));
    assert!(
        !stderr(&out).contains("best pass target"),
        "rated before the error"
    );
    let out = bin()
        .args(["rate", "--situation"])
        .arg(attack())
        .arg("--json")
        .arg(&d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("is a directory"), "{}", stderr(&out));
}

/// Runs the command with its standard output a pipe whose reader reads `keep` bytes and
/// then closes it; returns the output (stderr) and the bytes read.
fn closed_pipe(mut cmd: Command, input: Option<&str>, keep: usize) -> (Output, Vec<u8>) {
    let mut child = cmd
        .stdin(if input.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(text) = input {
        let mut stdin = child.stdin.take().unwrap();
        let text = text.to_string();
        std::thread::spawn(move || {
            let _ = stdin.write_all(text.as_bytes());
        });
    }
    let mut stdout = child.stdout.take().unwrap();
    let mut head = vec![0u8; keep];
    stdout.read_exact(&mut head).unwrap();
    drop(stdout);
    (child.wait_with_output().unwrap(), head)
}

fn assert_quiet_end(what: &str, out: &Output) {
    no_panic(out);
    let code = out.status.code();
    assert!(
        code == Some(141) || code == Some(0),
        "{what}: {code:?} {}",
        stderr(out)
    );
    assert!(!stderr(out).contains("error"), "{what}: {}", stderr(out));
}

#[test]
fn a_closed_pipe_ends_every_printing_subcommand_quietly() {
    // rate: the full grid's JSON (megabytes) into `head -c 10`
    let mut cmd = bin();
    cmd.args(["rate", "--situation"])
        .arg(attack())
        .args(["--json", "-"]);
    let (out, head) = closed_pipe(cmd, None, 10);
    assert_eq!(&head, b"{\"points\":");
    assert_quiet_end("rate", &out);

    // traj: many requests, the reader takes the first answer only
    let mut cmd = bin();
    cmd.arg("traj");
    let line = r#"{"s0":[0,0],"s1":[3,4],"vmax":2,"amax":1,"t":[0,1,2,3,4]}"#;
    let input = format!("{line}\n").repeat(20_000);
    let (out, _) = closed_pipe(cmd, Some(&input), 20);
    assert_quiet_end("traj", &out);

    // evaluate: the reader is gone before the table is printed
    let mut cmd = bin();
    cmd.args(["evaluate", "--quiet", "--scenario", "wall"]);
    let child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut child = child;
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_quiet_end("evaluate", &out);
    assert_eq!(out.status.code(), Some(141));
}

#[test]
fn a_full_disk_is_an_error_naming_the_output() {
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full on this system");
        return;
    }
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let out = bin()
        .args(["evaluate", "--quiet", "--scenario", "wall"])
        .stdout(full())
        .output()
        .unwrap();
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(
        e.contains("standard output") && e.contains("No space"),
        "{e}"
    );

    let out = bin()
        .args([
            "evaluate",
            "--quiet",
            "--scenario",
            "wall",
            "--trace",
            "/dev/full",
        ])
        .output()
        .unwrap();
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("/dev/full") && e.contains("No space"), "{e}");

    let out = bin()
        .args(["rate", "--situation"])
        .arg(attack())
        .args(["--grid", "0.5", "--json", "/dev/full"])
        .output()
        .unwrap();
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    let e = stderr(&out);
    assert!(e.contains("/dev/full") && e.contains("No space"), "{e}");

    let out = bin()
        .args(["rate", "--situation"])
        .arg(attack())
        .args(["--grid", "0.5", "--json", "-"])
        .stdout(full())
        .output()
        .unwrap();
    no_panic(&out);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("standard output"), "{}", stderr(&out));
}
