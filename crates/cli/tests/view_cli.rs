//! `sslplan view` on bad input: a clear error naming the problem, exit status 1, no server.

use std::process::Command;

fn view(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sslplan"))
        .arg("view")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_traces_and_options_are_clear_errors() {
    let d = std::env::temp_dir().join(format!("sslplan-view-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let empty = d.join("empty.jsonl");
    std::fs::write(&empty, "\n").unwrap();
    let bad = d.join("bad.jsonl");
    std::fs::write(
        &bad,
        "{\"run\":0,\"t\":0,\"robots\":[],\"ball\":null}\n{\"run\":0,\"t\":\"x\"}\n",
    )
    .unwrap();
    let missing = d.join("missing.jsonl");
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    for (args, want) in [
        (vec![s(&missing)], "cannot open trace"),
        (vec![s(&empty)], "has no lines"),
        (vec![s(&bad)], "trace line 2"),
        (
            vec![s(&empty), "--field".into(), "division-c".into()],
            "--field must be",
        ),
        (
            vec![s(&empty), "--listen".into(), "not-an-address".into()],
            "invalid value",
        ),
    ] {
        let args: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
        let (code, err) = view(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
