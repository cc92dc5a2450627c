//! The coarse clearance grid of the global path (ours): over the area the field border
//! allows, each cell holds the distance from its center to the nearest standing obstacle
//! that counts for the robot (m, capped at [`CLEARANCE_CAP`]); a cell closer than
//! [`BLOCKED_CLEARANCE`] is blocked. Moving obstacles are left to the local search.
//!
//! The grid is a function of the area and of the standing obstacles' shapes only, so it is
//! kept while both are the same bit for bit ([`Grid::build`]): a rebuild would give the
//! same cells. Its [`Grid::generation`] changes whenever the cells do.

use crate::obstacle::{ObstacleEntry, ObstacleSet, Shape};
use crate::obstacle_samples::counts_for;
use crate::PlanRequest;
use glam::DVec2;
use sslplan_world::Rect;

/// Side of a cell (m): a 0.31 m channel for the robot's center (0.5 m between bodies)
/// keeps at least two free cells.
pub(crate) const CELL: f64 = 0.1;
/// Clearance values are capped here (m): beyond it the path cost no longer cares.
pub(crate) const CLEARANCE_CAP: f32 = 0.3;
/// A cell whose center is closer than this to an obstacle is blocked (m).
pub(crate) const BLOCKED_CLEARANCE: f32 = 0.02;
/// Most cells of a grid; a larger area gets larger cells.
pub(crate) const MAX_CELLS: usize = 20_000;
/// Around start and destination without a field border, the grid reaches this far (m).
const UNBOUNDED_MARGIN: f64 = 3.0;
/// An obstacle whose center moves more than this within [`REST_TIME`] is moving (m).
const AT_REST: f64 = 0.05;
/// See [`AT_REST`] (s).
const REST_TIME: f64 = 1.0;

/// The grid: cell `(ix, iy)` has index `iy * nx + ix` and center
/// `origin + (ix + 0.5, iy + 0.5) * cell`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Grid {
    pub(crate) origin: DVec2,
    pub(crate) cell: f64,
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    /// Clearance per cell (m).
    pub(crate) clearance: Vec<f32>,
    /// Counts the builds that changed the cells (0: never built).
    pub(crate) generation: u64,
    /// The border and area the cells were built for (`None`: never built).
    built_area: Option<(Option<Rect>, Rect)>,
    /// The standing shapes the cells were built from.
    built_from: Vec<Shape>,
    /// Clearance of the border alone per cell, for `base_area`.
    base: Vec<f32>,
    base_area: Option<(Rect, Rect)>,
}

/// The center of a shape that has one (circles, rectangles, capsules' midpoints).
fn shape_center(s: Shape) -> Option<DVec2> {
    match s {
        Shape::Circle { center, .. } => Some(center),
        Shape::Rect { rect, .. } => Some(rect.center()),
        Shape::Capsule { a, b, .. } => Some(0.5 * (a + b)),
        Shape::Empty | Shape::Outside { .. } => None,
    }
}

/// Whether an entry goes into the grid: it counts for the robot, it is not the border
/// (the grid's extent) nor the ball (skills drive to it), and it stands still.
fn in_grid(req: &PlanRequest, e: &ObstacleEntry) -> bool {
    if matches!(e, ObstacleEntry::FieldBorder(_) | ObstacleEntry::Ball(_)) || !counts_for(req, e) {
        return false;
    }
    if e.is_static() {
        return true;
    }
    match (
        shape_center(e.shape_at(0.0)),
        shape_center(e.shape_at(REST_TIME)),
    ) {
        (Some(a), Some(b)) => (a - b).length() < AT_REST,
        _ => false,
    }
}

/// Writes into `out` the shapes (now) of the standing obstacles that count for the robot,
/// in the obstacle set's order. Allocates only when there are more than ever before.
pub(crate) fn collect_standing(req: &PlanRequest, obstacles: &ObstacleSet, out: &mut Vec<Shape>) {
    out.clear();
    out.extend(
        obstacles
            .entries()
            .iter()
            .filter(|e| in_grid(req, e))
            .map(|e| e.shape_at(0.0)),
    );
}

/// Whether `p` (m) lies inside one of the `standing` shapes ([`collect_standing`]; exact,
/// not on the grid's cells: a gap the coarse grid closes may still be passable).
pub(crate) fn inside_standing(standing: &[Shape], p: DVec2) -> bool {
    standing.iter().any(|s| s.signed_distance(p) < 0.0)
}

impl Grid {
    /// A grid of the given cells (generation 1), for tests of the search.
    #[cfg(test)]
    pub(crate) fn from_cells(cell: f64, nx: usize, clearance: Vec<f32>) -> Grid {
        Grid {
            cell,
            nx,
            ny: clearance.len() / nx,
            clearance,
            generation: 1,
            ..Grid::default()
        }
    }

    /// Room for `n` cells.
    pub(crate) fn reserve(&mut self, n: usize, shapes: usize) {
        for v in [&mut self.clearance, &mut self.base] {
            v.reserve(n.saturating_sub(v.len()));
        }
        self.built_from
            .reserve(shapes.saturating_sub(self.built_from.len()));
    }

    /// The cell containing `p`, clamped into the grid.
    pub(crate) fn cell_of(&self, p: DVec2) -> usize {
        let q = (p - self.origin) / self.cell;
        let ix = (q.x.floor().max(0.0) as usize).min(self.nx - 1);
        let iy = (q.y.floor().max(0.0) as usize).min(self.ny - 1);
        iy * self.nx + ix
    }

    /// The center of cell `i` (m).
    pub(crate) fn center(&self, i: usize) -> DVec2 {
        let (ix, iy) = (i % self.nx, i / self.nx);
        self.origin + DVec2::new(ix as f64 + 0.5, iy as f64 + 0.5) * self.cell
    }

    /// Clearance at `p` (m): that of its cell.
    pub(crate) fn clearance_at(&self, p: DVec2) -> f32 {
        self.clearance[self.cell_of(p)]
    }

    /// Builds the grid of the `standing` shapes over the allowed area `border` (or, without
    /// one, around `start` and `dest`). Keeps the cells when the area and the shapes are
    /// those of the last build, bit for bit. Allocates only when the grid grows.
    pub(crate) fn build(
        &mut self,
        standing: &[Shape],
        border: Option<Rect>,
        start: DVec2,
        dest: DVec2,
    ) {
        let area = border.unwrap_or_else(|| {
            let lo = start.min(dest) - DVec2::splat(UNBOUNDED_MARGIN);
            let hi = start.max(dest) + DVec2::splat(UNBOUNDED_MARGIN);
            Rect { min: lo, max: hi }
        });
        if self.built_area == Some((border, area)) && self.built_from == standing {
            return;
        }
        self.layout(area);
        self.fill_border(border, area);
        for s in standing {
            self.add(*s);
        }
        self.built_area = Some((border, area));
        self.built_from.clear();
        self.built_from.extend_from_slice(standing);
        self.generation += 1;
    }

    /// Sets the cell size, origin and counts for `area`.
    fn layout(&mut self, area: Rect) {
        let size = (area.max - area.min).max(DVec2::splat(CELL));
        let mut cell = CELL;
        while (size.x / cell).ceil() * (size.y / cell).ceil() > MAX_CELLS as f64 {
            cell *= 1.5;
        }
        self.cell = cell;
        self.origin = area.min;
        self.nx = ((size.x / cell).ceil() as usize).max(1);
        self.ny = ((size.y / cell).ceil() as usize).max(1);
    }

    /// Sets every cell to its clearance from the border alone (the cap without one), from
    /// the copy kept for the same border and area.
    fn fill_border(&mut self, border: Option<Rect>, area: Rect) {
        let n = self.nx * self.ny;
        self.clearance.clear();
        let Some(b) = border else {
            self.clearance.resize(n, CLEARANCE_CAP);
            return;
        };
        if self.base_area != Some((b, area)) || self.base.len() != n {
            self.base.clear();
            for i in 0..n {
                let d = (-b.signed_distance(self.center(i))) as f32;
                self.base.push(d.min(CLEARANCE_CAP));
            }
            self.base_area = Some((b, area));
        }
        self.clearance.extend_from_slice(&self.base);
    }

    /// Lowers the clearance of the cells near `shape` to their distance from it.
    fn add(&mut self, shape: Shape) {
        let Some(bb) = shape.bounding_box() else {
            return;
        };
        let bb = bb.grown(CLEARANCE_CAP as f64 + self.cell);
        let lo = ((bb.min - self.origin) / self.cell).floor();
        let hi = ((bb.max - self.origin) / self.cell).ceil();
        if !(lo.is_finite() && hi.is_finite()) {
            return;
        }
        let x0 = lo.x.max(0.0) as usize;
        let y0 = lo.y.max(0.0) as usize;
        let x1 = (hi.x.max(0.0) as usize).min(self.nx);
        let y1 = (hi.y.max(0.0) as usize).min(self.ny);
        for iy in y0..y1 {
            for ix in x0..x1 {
                let i = iy * self.nx + ix;
                let d = shape.signed_distance(self.center(i)) as f32;
                if d < self.clearance[i] {
                    self.clearance[i] = d;
                }
            }
        }
    }
}
