//! The stream's format: every message the server sends to the page, and every control the
//! page sends back, as JSON. This module is the one definition of it; the page reads the
//! same keys (`static/view.js`).
//!
//! Units are SI (m, s, rad, m/s); the field center is the origin, x along the length. The
//! numbers are rounded to what a person can see (positions to 1 mm, velocities to 1 cm/s,
//! trajectory points to 1 cm) so that a frame of 32 robots with their plans stays small.

use serde::{Deserialize, Serialize};
use sslplan_passing::Score;
pub use sslplan_sim::trace::{TraceObstacle, TraceObstacleKind, TraceShape};
use sslplan_world::{Field, Team};

/// The version of this format, sent in [`Hello`].
pub const FORMAT_VERSION: u32 = 2;

/// A message from the server to the page. JSON objects tagged by `"type"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Message {
    /// The first message on a connection.
    Hello(Hello),
    /// The field geometry; sent after [`Message::Hello`] and whenever it changes.
    Field(Field),
    /// One picture of the world.
    Frame(Frame),
    /// Pass ratings of the current frame on a coarse grid (when the layer is on).
    Heatmap(Heatmap),
}

/// What the page is connected to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// [`FORMAT_VERSION`].
    pub version: u32,
    /// Where frames come from: `"replay"` (a trace file), `"evaluate"`, `"run"`, `"sim"`.
    pub source: String,
    /// A replay's timeline; `None` for live sources.
    pub timeline: Option<Timeline>,
}

/// The frames a replay can show, for the scrub bar.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// Number of frames (trace lines); [`Frame::index`] runs from 0 to `frames - 1`.
    pub frames: usize,
    /// Every run: its number and its first frame index.
    pub runs: Vec<(usize, usize)>,
}

/// One picture of the world at a time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Position in a replay's timeline; for live sources a counter.
    pub index: usize,
    /// Run number (evaluations and traces; 0 otherwise).
    pub run: usize,
    /// Time (s): simulated time of the run, or time since the start of a live source.
    pub t: f64,
    /// Every robot seen.
    pub robots: Vec<RobotFrame>,
    /// Ball position (m), if there is a ball.
    pub ball: Option<[f64; 2]>,
    /// Contacts and bot crashes since the previous frame sent.
    pub events: Vec<EventFrame>,
    /// The replay is playing (`false`: paused); live sources always play.
    pub playing: bool,
    /// Replay speed (1 = real time).
    pub speed: f64,
    /// Our team's obstacles at the frame's time, as its planners saw them (the team
    /// model's circles and zones); empty where the source has none (the simulator's ground
    /// truth, traces before version 3). Format version 2.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<TraceObstacle>,
}

/// A robot in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotFrame {
    /// Team colour.
    pub team: Team,
    /// Robot id.
    pub id: u32,
    /// Position (m).
    pub pos: [f64; 2],
    /// Orientation (rad, counter-clockwise from +x).
    pub o: f64,
    /// Velocity (m/s).
    pub vel: [f64; 2],
    /// What its planner decided in this frame, for planner-controlled robots.
    pub plan: Option<PlanFrame>,
}

impl RobotFrame {
    /// A robot at `pos` (m) with `orientation` (rad) and `vel` (m/s), rounded to the frame
    /// format's precision (1 mm, 0.01 rad, 0.01 m/s), the one rule every source follows.
    pub fn rounded(
        (team, id): (Team, u32),
        pos: glam::DVec2,
        orientation: f64,
        vel: glam::DVec2,
        plan: Option<PlanFrame>,
    ) -> RobotFrame {
        RobotFrame {
            team,
            id,
            pos: point(pos, 3),
            o: round_to(orientation, 2),
            vel: point(vel, 2),
            plan,
        }
    }
}

/// A robot's plan in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanFrame {
    /// Destination (m).
    pub dest: [f64; 2],
    /// Intermediate destination (m); `None` for a direct trajectory.
    pub idest: Option<[f64; 2]>,
    /// The chosen trajectory as a polyline: flat `[t0, x0, y0, t1, x1, y1, ...]` with times
    /// (s, from now) and positions (m); straight stretches are merged, so the page
    /// interpolates time along a segment.
    pub traj: Vec<f64>,
    /// Safety verdict: `"free"`, `"reduce_speed"` or `"emergency_brake"`.
    pub safety: sslplan_sim::trace::Verdict,
    /// Planning time of the call (ms).
    pub ms: f64,
}

/// A contact between two robots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventFrame {
    /// `true` for a bot crash, `false` for a contact.
    pub crash: bool,
    /// Where (m).
    pub pos: [f64; 2],
    /// The two robots as (team, id).
    pub robots: [(Team, u32); 2],
}

/// Pass ratings of one frame on a grid over the playing area.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Heatmap {
    /// The frame rated ([`Frame::index`]).
    pub index: usize,
    /// Which score.
    pub score: Score,
    /// Cell size (m).
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Center of cell (0, 0) (m).
    pub origin: [f64; 2],
    /// Scores in `[0, 1]`, rounded to 0.01, cell `(ix, iy)` at `iy * nx + ix`.
    pub values: Vec<f64>,
    /// The best target `T_best` (equation 8), if any (m).
    pub best: Option<[f64; 2]>,
}

/// A control from the page. JSON objects tagged by `"cmd"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "cmd", rename_all = "snake_case")]
pub enum Control {
    /// Play a replay.
    Play,
    /// Pause a replay.
    Pause,
    /// Step a paused replay by this many frames (negative: back).
    Step {
        /// Frames.
        n: i64,
    },
    /// Replay speed (0.05 to 20; 1 = real time).
    Speed {
        /// Factor.
        x: f64,
    },
    /// Jump to a frame of a replay.
    Seek {
        /// [`Frame::index`].
        index: usize,
    },
    /// Pass rating layer: which score, `None` for off.
    Heatmap {
        /// `"s_rgoal"`, `"s_pass"` or null.
        score: Option<Score>,
    },
    /// Live evaluation: real time (`true`) or as fast as computed.
    Realtime {
        /// On or off.
        on: bool,
    },
}

/// Rounds `v` to `digits` decimals (3: 1 mm for metres); a non-finite value becomes 0 so
/// that the page never sees NaN (JSON has none).
pub fn round_to(v: f64, digits: i32) -> f64 {
    let scale = 10f64.powi(digits);
    let r = (v * scale).round() / scale;
    if r.is_finite() {
        r
    } else {
        0.0
    }
}

/// [`round_to`] for a point, as the `[x, y]` pair the format uses.
pub fn point(v: glam::DVec2, digits: i32) -> [f64; 2] {
    [round_to(v.x, digits), round_to(v.y, digits)]
}

impl Message {
    /// The message as one line of JSON.
    pub fn to_json(&self) -> String {
        // The types hold only numbers, strings, options and arrays, and every number is
        // finite (see `round_to`), so serializing cannot fail; the fallback is unreachable.
        serde_json::to_string(self).unwrap_or_else(|_| String::from("{}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use serde_json::Value;

    fn robot(team: Team, id: u32, x: f64, y: f64, planned: bool) -> RobotFrame {
        RobotFrame {
            team,
            id,
            pos: [x, y],
            o: 0.5,
            vel: [0.1, -0.2],
            plan: planned.then(|| PlanFrame {
                dest: [1.0, 2.0],
                idest: Some([0.5, 0.5]),
                traj: vec![0.0, x, y, 1.5, 1.0, 2.0],
                safety: sslplan_sim::trace::Verdict::ReduceSpeed,
                ms: 0.123,
            }),
        }
    }

    /// The keys `static/view.js` reads, checked on the JSON text (not through serde).
    #[test]
    fn frame_json_has_the_keys_the_page_reads() {
        let f = Frame {
            index: 3,
            run: 1,
            t: 0.25,
            robots: vec![robot(Team::Blue, 4, 1.0, -1.0, true)],
            ball: Some([0.0, 0.1]),
            events: vec![EventFrame {
                crash: true,
                pos: [0.2, 0.3],
                robots: [(Team::Blue, 4), (Team::Yellow, 2)],
            }],
            playing: false,
            speed: 2.0,
            obstacles: vec![TraceObstacle {
                kind: TraceObstacleKind::DefenseArea,
                shape: TraceShape::Rect([-6.0, -1.8, -4.2, 1.8, 0.2]),
            }],
        };
        let v: Value = serde_json::from_str(&Message::Frame(f).to_json()).unwrap();
        assert_eq!(v["type"], "frame");
        assert_eq!(v["index"], 3);
        let r = &v["robots"][0];
        assert_eq!(r["team"], "blue");
        assert_eq!(r["pos"][1], -1.0);
        assert_eq!(r["plan"]["safety"], "reduce_speed");
        assert_eq!(r["plan"]["traj"].as_array().unwrap().len(), 6);
        assert_eq!(r["plan"]["idest"][0], 0.5);
        assert_eq!(v["events"][0]["robots"][1][0], "yellow");
        assert_eq!(v["ball"][1], 0.1);
        assert_eq!(v["obstacles"][0]["kind"], "defense_area");
        assert_eq!(v["obstacles"][0]["shape"]["rect"][4], 0.2);
        let h: Value =
            serde_json::from_str(&Message::Field(sslplan_world::Field::DIVISION_B).to_json())
                .unwrap();
        assert_eq!(h["type"], "field");
        assert_eq!(h["length"], 9.0);
        assert_eq!(h["boundary_width"], 0.3);
    }

    #[test]
    fn controls_parse_from_what_the_page_sends() {
        let p = |s: &str| serde_json::from_str::<Control>(s);
        assert_eq!(p(r#"{"cmd":"play"}"#).unwrap(), Control::Play);
        assert_eq!(
            p(r#"{"cmd":"step","n":-1}"#).unwrap(),
            Control::Step { n: -1 }
        );
        assert_eq!(
            p(r#"{"cmd":"speed","x":0.6}"#).unwrap(),
            Control::Speed { x: 0.6 }
        );
        assert_eq!(
            p(r#"{"cmd":"seek","index":120}"#).unwrap(),
            Control::Seek { index: 120 }
        );
        assert_eq!(
            p(r#"{"cmd":"heatmap","score":"s_rgoal"}"#).unwrap(),
            Control::Heatmap {
                score: Some(Score::SRgoal)
            }
        );
        assert_eq!(
            p(r#"{"cmd":"heatmap","score":null}"#).unwrap(),
            Control::Heatmap { score: None }
        );
        assert_eq!(
            p(r#"{"cmd":"realtime","on":true}"#).unwrap(),
            Control::Realtime { on: true }
        );
        for bad in [
            r#"{"cmd":"rm"}"#,
            r#"{"cmd":"seek","index":-1}"#,
            "[]",
            "{",
            "",
        ] {
            assert!(p(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn non_finite_numbers_become_zero() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308] {
            assert!(round_to(v, 3).is_finite());
        }
        assert_eq!(round_to(f64::NAN, 3), 0.0);
    }

    proptest! {
        /// Rounding moves a value by at most half a unit, and its JSON has at most that
        /// many decimals.
        #[test]
        fn rounding_is_within_half_a_unit(v in -20.0f64..20.0, digits in 0i32..5) {
            let r = round_to(v, digits);
            prop_assert!((r - v).abs() <= 0.5 * 10f64.powi(-digits) + 1e-12);
            let text = serde_json::to_string(&r).unwrap();
            let decimals = text.split('.').nth(1).map_or(0, |d| d.len());
            prop_assert!(decimals <= digits.max(1) as usize, "{}", text);
        }

        /// Every message reads back as written.
        #[test]
        fn frames_round_trip(
            robots in prop::collection::vec((any::<bool>(), 0u32..16, -6.0f64..6.0, -4.5f64..4.5, any::<bool>()), 0..32),
            t in 0.0f64..100.0,
            obstacles in prop::collection::vec((-6.0f64..6.0, -4.5f64..4.5, 0.0f64..1.0), 0..40),
        ) {
            let f = Frame {
                index: 7,
                run: 2,
                t: round_to(t, 4),
                robots: robots
                    .iter()
                    .map(|&(b, id, x, y, p)| {
                        let team = if b { Team::Blue } else { Team::Yellow };
                        robot(team, id, round_to(x, 3), round_to(y, 3), p)
                    })
                    .collect(),
                ball: None,
                events: vec![],
                playing: true,
                speed: 1.0,
                obstacles: obstacles
                    .iter()
                    .map(|&(x, y, r)| TraceObstacle {
                        kind: TraceObstacleKind::Opponent,
                        shape: TraceShape::Circle([round_to(x, 3), round_to(y, 3), round_to(r, 3)]),
                    })
                    .collect(),
            };
            let m = Message::Frame(f);
            let back: Message = serde_json::from_str(&m.to_json()).unwrap();
            prop_assert_eq!(back, m);
        }
    }
}
