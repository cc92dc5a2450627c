//! Pass target rating (design paper, section 3) of a list of targets or a field grid into
//! caller-provided buffers.

use sslplan_passing::grid::Grid;
use sslplan_passing::{
    Opponent, PassMode, Rater, Rating, RatingParams, Score, Situation, MAX_OPPONENTS,
};
use sslplan_world::{Division, Field};

use crate::geom::sslplan_vec2;
use crate::status::SSLPLAN_ERROR_SIZE;
use crate::status::{fail, guard, invalid, read, slice, sslplan_status, write, Failure, Out};

/// Division A field (12 x 9 m).
pub const SSLPLAN_DIVISION_A: u32 = 0;
/// Division B field (9 x 6 m).
pub const SSLPLAN_DIVISION_B: u32 = 1;

/// `p_pass` from the free corridor width (the design paper's).
pub const SSLPLAN_PASS_MODE_CORRIDOR: u32 = 0;
/// `p_pass` from the time margin of the ball over the fastest opponent.
pub const SSLPLAN_PASS_MODE_REACH_TIME: u32 = 1;

/// Score codes for `sslplan_rate_grid`: `p_angle` (equation 9).
pub const SSLPLAN_SCORE_P_ANGLE: u32 = 0;
/// `p_dist` over pass plus shot length (equation 10).
pub const SSLPLAN_SCORE_P_DIST_GOAL: u32 = 1;
/// `p_dist` over the pass length (equation 10).
pub const SSLPLAN_SCORE_P_DIST_PASS: u32 = 2;
/// `p_pass`, the chance that the pass is not intercepted.
pub const SSLPLAN_SCORE_P_PASS: u32 = 3;
/// `p_goal`, the score chance of a shot from the target.
pub const SSLPLAN_SCORE_P_GOAL: u32 = 4;
/// The redirect goal score `s_rgoal` (equation 12).
pub const SSLPLAN_SCORE_S_RGOAL: u32 = 5;
/// The pass score `s_pass` (equation 13).
pub const SSLPLAN_SCORE_S_PASS: u32 = 6;

// The score codes are the positions in `Score::ALL`.
const _: () = assert!(Score::ALL.len() == SSLPLAN_SCORE_S_PASS as usize + 1);

/// The tunable parameters of the rating (SI units; degrees where the name says so). Fill
/// with `sslplan_rating_params_default`, then change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct sslplan_rating_params {
    /// Redirect angle up to which `p_angle` is 1 (deg), in [0, 180].
    pub alpha_min_deg: f64,
    /// Largest acceptable redirect angle (deg), in [alpha_min_deg, 180].
    pub alpha_max_deg: f64,
    /// `d_max` of `p_dist` for the redirect goal score: pass plus shot length (m), > 0.
    pub d_max_goal: f64,
    /// `d_max` of `p_dist` for the pass score: pass length (m), > 0.
    pub d_max_pass: f64,
    /// Corridor width at which `p_pass` starts to rise above 0 (m).
    pub w_min: f64,
    /// Corridor width at which `p_pass` reaches 1 (m), >= w_min.
    pub w_max: f64,
    /// Opponents closer than this to the pass origin are ignored by `p_pass` (m), >= 0.
    pub ignore_radius: f64,
    /// Free goal angle at which `p_goal` reaches 1 (rad), in (0, pi).
    pub goal_angle_full: f64,
    /// Lower bound of `p_goal` inside `s_rgoal`, in [0, 1].
    pub goal_floor: f64,
    /// Lower bound of `p_pass` inside `s_rgoal`, in [0, 1].
    pub pass_floor: f64,
    /// Reach-time mode: ball speed wanted at the target (m/s), >= 0.
    pub receive_speed: f64,
    /// Reach-time mode: opponent acceleration (m/s^2), > 0.
    pub opponent_acc: f64,
    /// Reach-time mode: time margin where `p_pass` starts to rise above 0 (s).
    pub margin_min: f64,
    /// Reach-time mode: time margin where `p_pass` reaches 1 (s), >= margin_min.
    pub margin_max: f64,
    /// `SSLPLAN_PASS_MODE_CORRIDOR` or `SSLPLAN_PASS_MODE_REACH_TIME`.
    pub pass_mode: u32,
    /// Reach-time mode: points sampled along the ball path per target, in 1..=1000.
    pub path_samples: u32,
}

impl From<RatingParams> for sslplan_rating_params {
    fn from(p: RatingParams) -> Self {
        sslplan_rating_params {
            alpha_min_deg: p.alpha_min_deg,
            alpha_max_deg: p.alpha_max_deg,
            d_max_goal: p.d_max_goal,
            d_max_pass: p.d_max_pass,
            w_min: p.w_min,
            w_max: p.w_max,
            ignore_radius: p.ignore_radius,
            goal_angle_full: p.goal_angle_full,
            goal_floor: p.goal_floor,
            pass_floor: p.pass_floor,
            receive_speed: p.receive_speed,
            opponent_acc: p.opponent_acc,
            margin_min: p.margin_min,
            margin_max: p.margin_max,
            pass_mode: match p.pass_mode {
                PassMode::Corridor => SSLPLAN_PASS_MODE_CORRIDOR,
                PassMode::ReachTime => SSLPLAN_PASS_MODE_REACH_TIME,
            },
            path_samples: p.path_samples,
        }
    }
}

impl sslplan_rating_params {
    /// The Rust parameters (checked later, with the situation).
    fn to_rust(self) -> Result<RatingParams, Failure> {
        let pass_mode = match self.pass_mode {
            SSLPLAN_PASS_MODE_CORRIDOR => PassMode::Corridor,
            SSLPLAN_PASS_MODE_REACH_TIME => PassMode::ReachTime,
            other => return Err(invalid(format_args!("params.pass_mode {other} is unknown"))),
        };
        Ok(RatingParams {
            alpha_min_deg: self.alpha_min_deg,
            alpha_max_deg: self.alpha_max_deg,
            d_max_goal: self.d_max_goal,
            d_max_pass: self.d_max_pass,
            w_min: self.w_min,
            w_max: self.w_max,
            ignore_radius: self.ignore_radius,
            goal_angle_full: self.goal_angle_full,
            goal_floor: self.goal_floor,
            pass_floor: self.pass_floor,
            pass_mode,
            receive_speed: self.receive_speed,
            opponent_acc: self.opponent_acc,
            margin_min: self.margin_min,
            margin_max: self.margin_max,
            path_samples: self.path_samples,
        })
    }
}

/// An opponent robot: position (m) and velocity (m/s; only the reach-time mode uses it).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_opponent {
    /// Position (m).
    pub pos: sslplan_vec2,
    /// Velocity (m/s).
    pub vel: sslplan_vec2,
}

/// A situation to rate; we attack the opponent goal at positive x. The opponents array
/// stays the caller's; it is read during the call only.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct sslplan_pass_situation {
    /// `SSLPLAN_DIVISION_A` or `SSLPLAN_DIVISION_B`.
    pub division: u32,
    /// The pass origin, normally the ball (m), inside the field boundary.
    pub origin: sslplan_vec2,
    /// `num_opponents` opponents (may be NULL when 0), inside the field boundary, at most
    /// 20 m/s.
    pub opponents: *const sslplan_opponent,
    /// Number of opponents, at most 32.
    pub num_opponents: usize,
    /// The rating parameters.
    pub params: sslplan_rating_params,
}

/// Every probability and score of one pass target, each in [0, 1].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_rating {
    /// `p_angle` (equation 9).
    pub p_angle: f64,
    /// `p_dist` of the redirect goal score (equation 10).
    pub p_dist_goal: f64,
    /// `p_dist` of the pass score (equation 10).
    pub p_dist_pass: f64,
    /// `p_pass`, the chance that the pass is not intercepted.
    pub p_pass: f64,
    /// `p_goal`, the score chance of a shot from the target.
    pub p_goal: f64,
    /// The redirect goal score `s_rgoal` (equation 12).
    pub s_rgoal: f64,
    /// The pass score `s_pass` (equation 13).
    pub s_pass: f64,
}

impl From<Rating> for sslplan_rating {
    fn from(r: Rating) -> Self {
        sslplan_rating {
            p_angle: r.p_angle,
            p_dist_goal: r.p_dist_goal,
            p_dist_pass: r.p_dist_pass,
            p_pass: r.p_pass,
            p_goal: r.p_goal,
            s_rgoal: r.s_rgoal,
            s_pass: r.s_pass,
        }
    }
}

/// The grid of cells a heatmap is rated on: `nx * ny` square cells covering the playing
/// area, cell `(ix, iy)` at index `iy * nx + ix` with its center at
/// `first_center + (ix, iy) * cell` (m).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct sslplan_pass_grid {
    /// Cell size (m).
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Center of cell (0, 0) (m).
    pub first_center: sslplan_vec2,
}

/// The division of a code.
pub(crate) fn division(code: u32) -> Result<Division, Failure> {
    match code {
        SSLPLAN_DIVISION_A => Ok(Division::DivisionA),
        SSLPLAN_DIVISION_B => Ok(Division::DivisionB),
        other => Err(invalid(format_args!("division {other} is unknown"))),
    }
}

/// The validated rater of a C situation (the same checks as `sslplan rate`).
///
/// # Safety
/// `s` is NULL or valid; its opponents array as it says.
unsafe fn rater(s: *const sslplan_pass_situation) -> Result<(Rater, Division), Failure> {
    let s = unsafe { read(s, "situation") }?;
    if s.num_opponents > MAX_OPPONENTS {
        return Err(fail(
            SSLPLAN_ERROR_SIZE,
            format_args!("{} opponents, at most {MAX_OPPONENTS}", s.num_opponents),
        ));
    }
    let opponents = unsafe { slice(s.opponents, s.num_opponents, "situation->opponents") }?;
    let division = division(s.division)?;
    let situation = Situation {
        field: division,
        origin: s.origin.into(),
        ours: Vec::new(),
        opponents: opponents
            .iter()
            .map(|o| Opponent {
                pos: o.pos.into(),
                vel: o.vel.into(),
            })
            .collect(),
        params: s.params.to_rust()?,
    };
    Ok((Rater::new(&situation)?, division))
}

/// Fills `*out` with the default rating parameters (those of `sslplan rate`).
///
/// Errors: `out` NULL. Thread safety: any thread.
///
/// # Safety
/// `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_rating_params_default(
    out: *mut sslplan_rating_params,
) -> sslplan_status {
    guard("sslplan_rating_params_default", || unsafe {
        write(out, "out", RatingParams::default().into())
    })
}

/// Rates the `n` pass targets `targets[i]` (m) of `*situation` into `out[i]`; `out_len`
/// is the capacity of `out` and must be at least `n`. A target outside the field is rated
/// like any other point.
///
/// Errors: a NULL pointer (`targets`, `out` may be NULL when `n` is 0);
/// `SSLPLAN_ERROR_SIZE` when `out_len < n` or more than 32 opponents;
/// `SSLPLAN_ERROR_INVALID_ARGUMENT` for a bad situation (NaN, a position outside the field
/// boundary, an opponent faster than 20 m/s, a parameter out of range, an unknown code) or
/// a non-finite target. Allocates while preparing the situation (once per call).
/// Thread safety: any thread; the inputs are only read.
///
/// # Safety
/// The pointers are NULL or valid for `n` (`out_len` for `out`) elements.
#[no_mangle]
pub unsafe extern "C" fn sslplan_rate_targets(
    situation: *const sslplan_pass_situation,
    targets: *const sslplan_vec2,
    n: usize,
    out: *mut sslplan_rating,
    out_len: usize,
) -> sslplan_status {
    guard("sslplan_rate_targets", || {
        let targets = unsafe { slice(targets, n, "targets") }?;
        let mut out = unsafe { Out::new(out, out_len, "out") }?;
        if out.len() < n {
            return Err(fail(
                SSLPLAN_ERROR_SIZE,
                format_args!("out holds {out_len} ratings, {n} targets need {n}"),
            ));
        }
        if let Some(i) = targets
            .iter()
            .position(|t| !(t.x.is_finite() && t.y.is_finite()))
        {
            return Err(invalid(format_args!("targets[{i}] is not finite")));
        }
        let (rater, _) = unsafe { rater(situation) }?;
        for (i, t) in targets.iter().enumerate() {
            out.write(i, rater.rate((*t).into()).into());
        }
        Ok(())
    })
}

/// Fills `*out` with the grid of `cell`-metre cells (0.01 to 3 m) over the playing area
/// of `division`, the layout of `sslplan_rate_grid`'s output.
///
/// Errors: `out` NULL; an unknown division or a bad cell size. Thread safety: any thread.
///
/// # Safety
/// `out` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_pass_grid_new(
    division: u32,
    cell: f64,
    out: *mut sslplan_pass_grid,
) -> sslplan_status {
    guard("sslplan_pass_grid_new", || {
        let g = Grid::over(&Field::of(self::division(division)?), cell)?;
        let grid = sslplan_pass_grid {
            cell: g.cell,
            nx: g.nx,
            ny: g.ny,
            first_center: g.first_center.into(),
        };
        unsafe { write(out, "out", grid) }
    })
}

/// Rates every cell center of the grid of `cell`-metre cells over the situation's field
/// (see `sslplan_pass_grid_new`) and writes the score `score` (an `SSLPLAN_SCORE_*`
/// code) of cell `iy * nx + ix` to `out[iy * nx + ix]`; `out_len` must be `nx * ny`.
/// Runs on the calling thread (a few ms for the 5 cm grid of Division A, release build).
///
/// Errors: as `sslplan_rate_targets`, plus `SSLPLAN_ERROR_SIZE` when `out_len` is not
/// `nx * ny` and `SSLPLAN_ERROR_INVALID_ARGUMENT` for a bad cell or score code.
/// Thread safety: any thread; the inputs are only read.
///
/// # Safety
/// `situation` is NULL or valid; `out` is NULL or valid for `out_len` writes.
#[no_mangle]
pub unsafe extern "C" fn sslplan_rate_grid(
    situation: *const sslplan_pass_situation,
    cell: f64,
    score: u32,
    out: *mut f64,
    out_len: usize,
) -> sslplan_status {
    guard("sslplan_rate_grid", || {
        let Some(&score) = Score::ALL.get(score as usize) else {
            return Err(invalid(format_args!("score {score} is unknown")));
        };
        let mut out = unsafe { Out::new(out, out_len, "out") }?;
        let (rater, division) = unsafe { rater(situation) }?;
        let grid = Grid::over(&Field::of(division), cell)?;
        if out.len() != grid.len() {
            return Err(fail(
                SSLPLAN_ERROR_SIZE,
                format_args!(
                    "out holds {out_len} values, the grid has {} x {} = {} cells",
                    grid.nx,
                    grid.ny,
                    grid.len()
                ),
            ));
        }
        for i in 0..grid.len() {
            out.write(i, score.of(&rater.rate(grid.center_of(i))));
        }
        Ok(())
    })
}
