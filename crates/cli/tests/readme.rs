//! Every `sslplan` command in the README's shell blocks runs as written, in README order,
//! in a fresh copy of the repository (no `out/`, nothing left from earlier runs); where a
//! block shows the output (`$ ` prompts), the output must match; files a command writes
//! (`--json`, `--trace`, `--figures`, `--heatmap`) must exist afterwards.
//!
//! `cargo run [cargo flags] -p sslplan -- ARGS` stands for the binary this test is built
//! with (a shell function named `cargo` runs it, so the line itself runs unchanged), and
//! `sslplan` is on the PATH. Not run, each with its reason in the output:
//! * lines that are not `sslplan` commands (`./scripts/test.sh`, `cargo bench`, scripts);
//! * [`SKIP`]: commands that run until stopped or take minutes;
//! * synopses with `[optional]` arguments;
//! * a block right after the marker line `<!-- readme-test: skip REASON -->`.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Commands not run: (text the command contains, why).
const SKIP: &[(&str, &str)] = &[
    (
        "evaluate --scenario random",
        "1000 runs: minutes in a test build (runs with --runs N are run)",
    ),
    (
        "sim serve",
        "a network peer that runs until stopped (crates/cli/tests/ssl_loopback.rs)",
    ),
    (
        "run --team",
        "the live loop runs until stopped (crates/cli/tests/ssl_loopback.rs)",
    ),
    ("bench traj", "a benchmark (crates/cli/tests/traj_bench.rs)"),
];

/// The skip marker line before a block.
const MARKER: &str = "<!-- readme-test: skip";

/// Longest time one command may take.
const TIMEOUT: Duration = Duration::from_secs(120);

/// One command of the README and, for `$ ` blocks, the output it shows.
#[derive(Debug)]
struct Example {
    line: usize,
    command: String,
    output: Option<Vec<String>>,
    skipped_block: Option<String>,
}

/// The text of `line` without a trailing `# comment` (a `#` after a space, outside quotes).
fn strip_comment(line: &str) -> &str {
    let (mut single, mut double) = (false, false);
    let mut prev = ' ';
    for (i, ch) in line.char_indices() {
        match ch {
            '\'' if !double => single = !single,
            '"' if !single => double = !double,
            '#' if !single && !double && prev.is_whitespace() => return line[..i].trim_end(),
            _ => {}
        }
        prev = ch;
    }
    line.trim_end()
}

/// Joins `\`-continued lines; returns (first line number, joined text) per logical line.
fn logical_lines(lines: &[(usize, &str)]) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    let mut open = false;
    for &(n, l) in lines {
        let cont = l.trim_end().ends_with('\\');
        let text = l.trim_end().trim_end_matches('\\').trim().to_string();
        if open {
            let last = out.last_mut().expect("an open line");
            last.1.push(' ');
            last.1.push_str(&text);
        } else {
            out.push((n, text));
        }
        open = cont;
    }
    out
}

/// The commands of the README's `sh`/`bash`/`console` blocks.
fn examples(readme: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let lines: Vec<&str> = readme.lines().collect();
    let mut i = 0;
    let mut marker: Option<String> = None;
    while i < lines.len() {
        let l = lines[i].trim();
        if let Some(rest) = l.strip_prefix(MARKER) {
            marker = Some(rest.trim_end_matches("-->").trim().to_string());
        }
        let shell = ["```sh", "```bash", "```console", "```shell"].contains(&l);
        if !shell {
            if l.starts_with("```") {
                marker = None;
            }
            i += 1;
            continue;
        }
        let start = i + 1;
        let mut end = start;
        while end < lines.len() && !lines[end].trim().starts_with("```") {
            end += 1;
        }
        let body: Vec<(usize, &str)> = (start..end).map(|k| (k + 1, lines[k])).collect();
        let prompts = body.iter().any(|(_, l)| l.starts_with("$ "));
        let skipped_block = marker.take();
        if prompts {
            // `$ command` (with continuations), then its output up to the next prompt.
            let mut k = 0;
            while k < body.len() {
                if !body[k].1.starts_with("$ ") {
                    k += 1;
                    continue;
                }
                let mut cmd = vec![(body[k].0, &body[k].1[2..])];
                while cmd
                    .last()
                    .is_some_and(|(_, l)| l.trim_end().ends_with('\\'))
                {
                    k += 1;
                    cmd.push(body[k]);
                }
                k += 1;
                let mut output = Vec::new();
                while k < body.len() && !body[k].1.starts_with("$ ") {
                    output.push(body[k].1.to_string());
                    k += 1;
                }
                while output.last().is_some_and(|l| l.trim().is_empty()) {
                    output.pop();
                }
                let (line, command) = logical_lines(&cmd).remove(0);
                out.push(Example {
                    line,
                    command,
                    output: Some(output),
                    skipped_block: skipped_block.clone(),
                });
            }
        } else {
            let code: Vec<(usize, &str)> = body
                .iter()
                .map(|&(n, l)| (n, strip_comment(l)))
                .filter(|(_, l)| !l.trim().is_empty())
                .collect();
            for (line, command) in logical_lines(&code) {
                out.push(Example {
                    line,
                    command,
                    output: None,
                    skipped_block: skipped_block.clone(),
                });
            }
        }
        i = end + 1;
    }
    out
}

/// Whether a command is ours: `sslplan ...` or `cargo run ... -p sslplan -- ...`, also at
/// the end of a pipe.
fn is_sslplan(command: &str) -> bool {
    command.split('|').any(|part| {
        let p = part.trim();
        p.starts_with("sslplan ") || (p.starts_with("cargo run") && p.contains("-p sslplan --"))
    })
}

/// Why a command is not run, if it is not.
fn skip_reason(e: &Example) -> Option<String> {
    if let Some(why) = &e.skipped_block {
        return Some(format!("marked: {why}"));
    }
    if !is_sslplan(&e.command) {
        return Some("not an sslplan command".into());
    }
    let after_sslplan = e
        .command
        .split("sslplan")
        .skip(1)
        .collect::<Vec<_>>()
        .join("sslplan");
    if after_sslplan.contains(" [") {
        return Some("a synopsis with [optional] arguments".into());
    }
    SKIP.iter()
        .find(|(pat, _)| e.command.contains(pat) && !e.command.contains("--runs"))
        .map(|(_, why)| why.to_string())
}

/// Copies the repository's files (not `target`, `.git` or other build output) to `to`.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        let skip = [
            ".git",
            "target",
            "node_modules",
            ".venv",
            "venv",
            "build",
            "out",
        ];
        if skip.iter().any(|s| name == *s) {
            continue;
        }
        let ty = entry.file_type().unwrap();
        let dest = to.join(&name);
        if ty.is_dir() {
            copy_tree(&entry.path(), &dest);
        } else if ty.is_file() {
            std::fs::copy(entry.path(), dest).unwrap();
        }
    }
}

/// The shell preamble: `cargo run ... -p sslplan -- ARGS` runs the test's binary.
fn preamble(bin: &Path) -> String {
    format!(
        r#"set -o pipefail
cargo() {{
  if [ "$1" != run ]; then echo "readme test: only 'cargo run' is known" >&2; return 97; fi
  shift; local pkg=""
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    case "$1" in -p|--package) pkg="$2"; shift 2;; *) shift;; esac
  done
  if [ "$pkg" != sslplan ]; then echo "readme test: package '$pkg' is not sslplan" >&2; return 98; fi
  shift
  "{bin}" "$@"
}}
"#,
        bin = bin.display()
    )
}

/// Output paths a command names.
fn written_paths(command: &str) -> Vec<String> {
    let words: Vec<&str> = command.split_whitespace().collect();
    words
        .windows(2)
        .filter(|w| ["--json", "--trace", "--figures", "--heatmap"].contains(&w[0]))
        .filter(|w| w[1] != "-" && !w[1].starts_with("--"))
        .map(|w| w[1].to_string())
        .collect()
}

/// Runs `command` in `dir` with bash; returns (success, stdout, stderr).
fn run(dir: &Path, path_dir: &Path, bin: &Path, command: &str) -> (bool, String, String) {
    let path = format!(
        "{}:{}",
        path_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut child = Command::new("bash")
        .arg("-c")
        .arg(format!("{}{command}", preamble(bin)))
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bash runs");
    // Read both pipes while the command runs, so a large output cannot block it.
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = so.read_to_string(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = se.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break Some(st);
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (stdout, mut stderr) = (t_out.join().unwrap(), t_err.join().unwrap());
    if status.is_none() {
        stderr.push_str(&format!("\n(killed after {TIMEOUT:?})"));
    }
    (status.is_some_and(|s| s.success()), stdout, stderr)
}

#[test]
fn every_quick_readme_command_runs_as_written_from_a_fresh_copy() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let all = examples(&readme);
    let fresh: PathBuf =
        std::env::temp_dir().join(format!("sslplan-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&fresh);
    let repo = fresh.join("repo");
    copy_tree(&root, &repo);
    let path_dir = fresh.join("bin");
    std::fs::create_dir_all(&path_dir).unwrap();
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_sslplan"));
    std::os::unix::fs::symlink(&bin, path_dir.join("sslplan")).unwrap();

    let (mut ran, mut failures) = (0, Vec::new());
    for e in &all {
        if let Some(why) = skip_reason(e) {
            eprintln!("README.md:{}: skipped ({why}): {}", e.line, e.command);
            continue;
        }
        eprintln!("README.md:{}: running: {}", e.line, e.command);
        let (ok, stdout, stderr) = run(&repo, &path_dir, &bin, &e.command);
        ran += 1;
        let place = format!("README.md:{}: {}", e.line, e.command);
        if !ok {
            failures.push(format!("{place}\nfailed:\n{stderr}"));
            continue;
        }
        if let Some(want) = &e.output {
            let got: Vec<&str> = stdout.lines().collect();
            if got != *want {
                failures.push(format!(
                    "{place}\noutput differs:\n--- README\n{}\n--- got\n{stdout}",
                    want.join("\n")
                ));
            }
        }
        for p in written_paths(&e.command) {
            if !repo.join(&p).exists() {
                failures.push(format!("{place}\ndid not write {p}"));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&fresh);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // The README's rate, evaluate and traj examples at least.
    assert!(ran >= 5, "only {ran} commands found to run");
}

#[test]
fn the_extractor_reads_blocks_prompts_continuations_comments_and_markers() {
    let text = "intro\n```sh\n# a comment\ncargo run -p sslplan -- rate \\\n    --json out/a.json  # why\n\
                ./scripts/test.sh\n```\n\n<!-- readme-test: skip needs a robot -->\n```sh\n\
                sslplan run --team blue\n```\n```sh\n$ printf '%s\\n' '# x' | sslplan traj\n\
                {\"a\":1}\n$ sslplan traj < /dev/null\n```\n```json\n{\"not\": \"shell\"}\n```\n";
    let ex = examples(text);
    let cmds: Vec<&str> = ex.iter().map(|e| e.command.as_str()).collect();
    assert_eq!(
        cmds,
        [
            "cargo run -p sslplan -- rate --json out/a.json",
            "./scripts/test.sh",
            "sslplan run --team blue",
            "printf '%s\\n' '# x' | sslplan traj",
            "sslplan traj < /dev/null",
        ]
    );
    assert_eq!(ex[0].line, 4);
    assert_eq!(written_paths(&ex[0].command), ["out/a.json"]);
    assert!(skip_reason(&ex[0]).is_none());
    assert_eq!(skip_reason(&ex[1]).unwrap(), "not an sslplan command");
    assert_eq!(skip_reason(&ex[2]).unwrap(), "marked: needs a robot");
    assert_eq!(
        ex[3].output.as_deref(),
        Some(&["{\"a\":1}".to_string()][..])
    );
    assert_eq!(ex[4].output.as_deref(), Some(&[][..]));
    let synopsis = Example {
        line: 1,
        command: "cargo run --release -p sslplan -- bench traj [--json]".into(),
        output: None,
        skipped_block: None,
    };
    assert!(skip_reason(&synopsis).unwrap().contains("synopsis"));
}
