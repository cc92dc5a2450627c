//! `sslplan traj`: JSON lines in, JSON lines out (the language-neutral trajectory interface).
//!
//! One request per input line:
//! `{"kind":"2d","s0":[x,y],"v0":[vx,vy],"s1":[x,y],"vmax":v,"amax":a,"t":[t0,t1,...]}`
//! (`kind` is `"2d"` (default), `"1d"` or `"orientation"`; the latter two take numbers for
//! `s0`, `v0`, `s1`; `v0` defaults to 0 and `t` to no samples). One response per request:
//! `{"total_time":T,"alpha":a,"samples":[{"t":..,"pos":..,"vel":..,"acc":..},...]}`, or
//! `{"error":"..."}` for a malformed or invalid line. Blank lines are skipped.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sslplan_trajectory::{DVec2, Limits, Traj1d, Traj2d, TrajOrientation};
use std::io::{BufRead, BufReader, Write};

/// Arguments of `sslplan traj`.
#[derive(clap::Args)]
pub struct Args {}

#[derive(Deserialize, Default, Clone, Copy, PartialEq, Debug)]
enum Kind {
    #[default]
    #[serde(rename = "2d")]
    TwoD,
    #[serde(rename = "1d")]
    OneD,
    #[serde(rename = "orientation")]
    Orientation,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Request {
    #[serde(default)]
    kind: Kind,
    s0: Value,
    #[serde(default)]
    v0: Option<Value>,
    s1: Value,
    vmax: f64,
    amax: f64,
    #[serde(default)]
    t: Vec<f64>,
}

#[derive(Serialize)]
struct Sample<P> {
    t: f64,
    pos: P,
    vel: P,
    acc: P,
}

#[derive(Serialize)]
struct Response<P> {
    total_time: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha: Option<f64>,
    samples: Vec<Sample<P>>,
}

#[derive(Serialize)]
struct ErrorLine<'a> {
    error: &'a str,
}

fn number(name: &str, v: &Value) -> Result<f64, String> {
    v.as_f64()
        .ok_or_else(|| format!("{name} must be a number, got {v}"))
}

fn pair(name: &str, v: &Value) -> Result<DVec2, String> {
    match v.as_array().map(Vec::as_slice) {
        Some([x, y]) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => Ok(DVec2::new(x, y)),
            _ => Err(format!("{name} must be [x, y] with two numbers, got {v}")),
        },
        _ => Err(format!("{name} must be [x, y] with two numbers, got {v}")),
    }
}

/// Answers one request line with one JSON object (no newline).
pub fn answer(line: &str) -> String {
    match respond(line) {
        Ok(s) => s,
        Err(e) => serde_json::to_string(&ErrorLine { error: &e })
            .unwrap_or_else(|_| r#"{"error":"unprintable error"}"#.to_owned()),
    }
}

fn respond(line: &str) -> Result<String, String> {
    let req: Request = serde_json::from_str(line).map_err(|e| format!("invalid request: {e}"))?;
    let limits = Limits::new(req.vmax, req.amax).map_err(|e| e.to_string())?;
    let json = |r: Result<String, serde_json::Error>| r.map_err(|e| e.to_string());
    match req.kind {
        Kind::TwoD => {
            let s0 = pair("s0", &req.s0)?;
            let v0 = match &req.v0 {
                Some(v) => pair("v0", v)?,
                None => DVec2::ZERO,
            };
            let s1 = pair("s1", &req.s1)?;
            let traj = Traj2d::new(s0, v0, s1, limits).map_err(|e| e.to_string())?;
            let samples = req
                .t
                .iter()
                .map(|&t| {
                    let s = traj.state(t);
                    Sample {
                        t,
                        pos: s.pos.to_array(),
                        vel: s.vel.to_array(),
                        acc: s.acc.to_array(),
                    }
                })
                .collect();
            json(serde_json::to_string(&Response {
                total_time: traj.total_time(),
                alpha: Some(traj.alpha()),
                samples,
            }))
        }
        Kind::OneD | Kind::Orientation => {
            let s0 = number("s0", &req.s0)?;
            let v0 = match &req.v0 {
                Some(v) => number("v0", v)?,
                None => 0.0,
            };
            let s1 = number("s1", &req.s1)?;
            let (total_time, samples) = if req.kind == Kind::OneD {
                let traj = Traj1d::new(s0, v0, s1, limits).map_err(|e| e.to_string())?;
                (traj.total_time(), sample_1d(&req.t, |t| traj.state(t)))
            } else {
                let traj = TrajOrientation::new(s0, v0, s1, limits).map_err(|e| e.to_string())?;
                (traj.total_time(), sample_1d(&req.t, |t| traj.state(t)))
            };
            json(serde_json::to_string(&Response {
                total_time,
                alpha: None,
                samples,
            }))
        }
    }
}

fn sample_1d(ts: &[f64], state: impl Fn(f64) -> sslplan_trajectory::State1d) -> Vec<Sample<f64>> {
    ts.iter()
        .map(|&t| {
            let s = state(t);
            Sample {
                t,
                pos: s.pos,
                vel: s.vel,
                acc: s.acc,
            }
        })
        .collect()
}

pub fn run(_args: Args) -> Result<()> {
    let stdin = std::io::stdin();
    let mut input = BufReader::new(stdin.lock());
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut buf = Vec::new();
    loop {
        buf.clear();
        let n = input
            .read_until(b'\n', &mut buf)
            .context("reading standard input")?;
        if n == 0 {
            break;
        }
        let reply = match std::str::from_utf8(&buf) {
            Ok(line) if line.trim().is_empty() => None,
            Ok(line) => Some(answer(line.trim())),
            Err(e) => Some(
                serde_json::to_string(&ErrorLine {
                    error: &format!("invalid request: not UTF-8 ({e})"),
                })
                .context("printing")?,
            ),
        };
        if let Some(reply) = reply {
            writeln!(out, "{reply}").map_err(crate::output::stdout_error)?;
        }
        // Flush whenever no further input is waiting, so that a program talking to us
        // through pipes gets each answer without waiting for more requests.
        if input.buffer().is_empty() {
            out.flush().map_err(crate::output::stdout_error)?;
        }
    }
    out.flush().map_err(crate::output::stdout_error)?;
    Ok(())
}
