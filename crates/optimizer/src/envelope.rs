//! The worst case of a function over the continuous flight envelope
//! `[δlo, δhi] × [llo, lhi]`.
//!
//! A grid is evaluated (in parallel when it is large), every local minimum
//! of the grid is refined — Brent along the edge it lies on, Nelder–Mead
//! inside — and, where a dense check is wanted, the result is confirmed on
//! a grid ten times denser along each axis, refining again from anything
//! lower found there. Nothing assumes that the worst case sits at a
//! corner. This is sampling: it finds where a margin is worst and an
//! upper bound of its minimum; the proofs of [`crate::proof`] bound it
//! from below.

use std::cell::Cell;

use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use crate::problem::Envelope;

/// Grids with at least this many points are evaluated with rayon.
const PARALLEL_POINTS: usize = 4096;
/// How many of the grid's local minima are refined, lowest first.
pub(crate) const REFINED_MINIMA: usize = 4;
/// Relative position tolerance of the refinements: at a smooth minimum the
/// value is then right to ~1e-16, and a minimum at an end of the range is
/// the grid point itself.
const POSITION_TOLERANCE: f64 = 1e-8;

/// Where a minimum at the end of a segment is probed from, relative to the
/// segment: a rise over this distance keeps the end.
const END_PROBE: f64 = 1e-6;
/// How much denser the confirming grid is along each axis.
pub const CONFIRM_FACTOR: usize = 10;

/// Points of an envelope grid along each axis (both at least 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridSize {
    /// Along the drag-to-weight ratio.
    pub drag_to_weight: usize,
    /// Along the cable length.
    pub cable_length: usize,
}

impl GridSize {
    /// The grid with `factor` times as many intervals along each axis.
    pub fn denser(self, factor: usize) -> GridSize {
        GridSize {
            drag_to_weight: (self.drag_to_weight - 1) * factor + 1,
            cable_length: (self.cable_length - 1) * factor + 1,
        }
    }

    /// Number of grid points.
    pub fn points(self) -> usize {
        self.drag_to_weight * self.cable_length
    }
}

impl Default for GridSize {
    fn default() -> Self {
        GridSize {
            drag_to_weight: 21,
            cable_length: 11,
        }
    }
}

/// Where in the envelope a function takes a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopePoint {
    /// The value there.
    pub value: f64,
    /// δ = D/W.
    pub drag_to_weight: f64,
    /// Cable length `l`.
    pub cable_length: f64,
}

/// The lowest value found and how many evaluations it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// The lowest point found.
    pub point: EnvelopePoint,
    /// Function evaluations spent.
    pub evaluations: u64,
}

/// A function on the envelope, evaluated one line of constant δ at a time,
/// so that whatever depends only on δ is worked out once per line.
pub trait EnvelopeFn: Sync {
    /// The function along δ = `drag_to_weight`, of the cable length.
    fn along(&self, drag_to_weight: f64) -> impl Fn(f64) -> f64;
}

/// Any function of δ and the cable length.
impl<F: Fn(f64, f64) -> f64 + Sync> EnvelopeFn for F {
    fn along(&self, drag_to_weight: f64) -> impl Fn(f64) -> f64 {
        move |l| self(drag_to_weight, l)
    }
}

/// The searched function, counting its evaluations.
struct Counted<'a, F> {
    f: &'a F,
    evaluations: Cell<u64>,
}

impl<'a, F: EnvelopeFn> Counted<'a, F> {
    fn new(f: &'a F) -> Self {
        Counted {
            f,
            evaluations: Cell::new(0),
        }
    }

    fn at(&self, drag_to_weight: f64, cable_length: f64) -> EnvelopePoint {
        self.evaluations.set(self.evaluations.get() + 1);
        EnvelopePoint {
            value: self.f.along(drag_to_weight)(cable_length),
            drag_to_weight,
            cable_length,
        }
    }
}

/// A rectangle of the envelope, `[δ0, δ1] × [l0, l1]`.
#[derive(Debug, Clone, Copy)]
struct Rect {
    delta: (f64, f64),
    cable: (f64, f64),
}

impl Rect {
    fn clamp(&self, delta: f64, cable: f64) -> (f64, f64) {
        (
            delta.clamp(self.delta.0, self.delta.1),
            cable.clamp(self.cable.0, self.cable.1),
        )
    }
}

/// The function along a line of the envelope, for Brent.
struct AlongLine<'a, 'b, F> {
    counted: &'b Counted<'a, F>,
    /// `Some(δ)`: the line δ = const, parametrised by l; `None`: by δ at `cable`.
    fixed_delta: Option<f64>,
    cable: f64,
}

impl<F: EnvelopeFn> CostFunction for AlongLine<'_, '_, F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, t: &f64) -> Result<f64, argmin::core::Error> {
        let p = match self.fixed_delta {
            Some(delta) => self.counted.at(delta, *t),
            None => self.counted.at(*t, self.cable),
        };
        Ok(finite_for_search(p.value))
    }
}

/// The function inside a rectangle, for Nelder–Mead (clamped to it).
struct InRect<'a, 'b, F> {
    counted: &'b Counted<'a, F>,
    rect: Rect,
}

impl<F: EnvelopeFn> CostFunction for InRect<'_, '_, F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let (d, l) = self.rect.clamp(x[0], x[1]);
        Ok(finite_for_search(self.counted.at(d, l).value))
    }
}

/// The searches compare values; a lone `−∞` would stall them, and such a
/// point is kept by the grid scan anyway.
fn finite_for_search(v: f64) -> f64 {
    if v.is_nan() {
        f64::MAX
    } else {
        v.clamp(-f64::MAX, f64::MAX)
    }
}

fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| {
        if i + 1 == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    })
}

fn lower(a: EnvelopePoint, b: EnvelopePoint) -> EnvelopePoint {
    if b.value < a.value || a.value.is_nan() {
        b
    } else {
        a
    }
}

/// The smallest value of `f` over the continuous envelope: grid, then the
/// grid's local minima refined.
pub fn minimize<F: EnvelopeFn>(envelope: &Envelope, grid: GridSize, f: &F) -> Minimum {
    minimize_refining(envelope, grid, REFINED_MINIMA, f)
}

/// [`minimize`], refining only the `refined` lowest local minima of the
/// grid.
pub fn minimize_refining<F: EnvelopeFn>(
    envelope: &Envelope,
    grid: GridSize,
    refined: usize,
    f: &F,
) -> Minimum {
    let counted = Counted::new(f);
    let best = search(&counted, envelope, grid, f64::INFINITY, refined);
    Minimum {
        point: best,
        evaluations: counted.evaluations.get(),
    }
}

/// The smallest value of `f` on the two cable limits `l = llo` and
/// `l = lhi`: `points` values of δ on each, then Brent's method along the
/// limit holding the lowest, between that point's neighbours. For a
/// function monotone in the cable length on every line of constant δ (the
/// Hurwitz margin, whose conditions are affine in `1/l`), this is its
/// minimum over the whole envelope.
pub fn minimize_on_cable_limits<F: EnvelopeFn>(
    envelope: &Envelope,
    points: usize,
    f: &F,
) -> Minimum {
    let counted = Counted::new(f);
    let n = points.max(2);
    let d = &envelope.drag_to_weight;
    let deltas: Vec<f64> = linspace(d.lo, d.hi, n).collect();
    let limits = [envelope.cable_length.lo, envelope.cable_length.hi];
    let mut best: Option<(usize, EnvelopePoint)> = None;
    for (i, &delta) in deltas.iter().enumerate() {
        let along = counted.f.along(delta);
        for &l in &limits {
            let v = along(l);
            let value = if v.is_nan() { f64::NEG_INFINITY } else { v };
            if best.is_none_or(|(_, b)| value < b.value) {
                best = Some((
                    i,
                    EnvelopePoint {
                        value,
                        drag_to_weight: delta,
                        cable_length: l,
                    },
                ));
            }
        }
    }
    counted
        .evaluations
        .set(counted.evaluations.get() + 2 * n as u64);
    let (i, mut point) = best.expect("at least two points");
    if point.value > f64::NEG_INFINITY {
        let bracket = (deltas[i.saturating_sub(1)], deltas[(i + 1).min(n - 1)]);
        let line = AlongLine {
            counted: &counted,
            fixed_delta: None,
            cable: point.cable_length,
        };
        if let Some(delta) = brent_min(line, bracket, point.drag_to_weight) {
            point = lower(point, counted.at(delta, point.cable_length));
        }
    }
    Minimum {
        point,
        evaluations: counted.evaluations.get(),
    }
}

/// [`minimize`], then confirmed on a grid [`CONFIRM_FACTOR`] times denser
/// along each axis; anything lower found there is refined in turn.
pub fn minimize_dense<F: EnvelopeFn>(envelope: &Envelope, grid: GridSize, f: &F) -> Minimum {
    let counted = Counted::new(f);
    let coarse = search(&counted, envelope, grid, f64::INFINITY, REFINED_MINIMA);
    // Only dense-grid minima below the coarse answer can change it.
    let dense = search(
        &counted,
        envelope,
        grid.denser(CONFIRM_FACTOR),
        coarse.value,
        REFINED_MINIMA,
    );
    Minimum {
        point: lower(coarse, dense),
        evaluations: counted.evaluations.get(),
    }
}

thread_local! {
    static GRID: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Grid scan plus refinement of the `refined` lowest local minima that lie
/// below `below` (pass `∞` to consider every one). Returns the lowest point
/// seen.
fn search<F: EnvelopeFn>(
    counted: &Counted<F>,
    envelope: &Envelope,
    grid: GridSize,
    below: f64,
    refined: usize,
) -> EnvelopePoint {
    let (deltas, cables) = grid_points(envelope, grid);
    let (n, m) = (deltas.len(), cables.len());
    // Row-major: values[i * m + j] is at (deltas[i], cables[j]).
    // The grid's buffer is reused from the last search on this thread: a
    // dense grid is 160 kB, and fresh pages cost more than filling them.
    // Every element is written below, so stale contents need no clearing;
    // the buffer only grows, since coarse and dense grids alternate.
    let mut buffer = GRID.with(|g| std::mem::take(&mut *g.borrow_mut()));
    if buffer.len() < n * m {
        buffer.resize(n * m, 0.0);
    }
    let values = &mut buffer[..n * m];
    let fill_row = |(i, row): (usize, &mut [f64])| {
        let along = counted.f.along(deltas[i]);
        for (v, &l) in row.iter_mut().zip(&cables) {
            let x = along(l);
            // A margin that cannot be computed is never safe.
            *v = if x.is_nan() { f64::NEG_INFINITY } else { x };
        }
    };
    if n * m >= PARALLEL_POINTS {
        values.par_chunks_mut(m).enumerate().for_each(fill_row);
    } else {
        values.chunks_mut(m).enumerate().for_each(fill_row);
    }
    counted
        .evaluations
        .set(counted.evaluations.get() + (n * m) as u64);

    let best = refine_minima(counted, values, &deltas, &cables, below, refined);
    GRID.with(|g| *g.borrow_mut() = buffer);
    best
}

/// The least of the grid `values` (row-major, `values[i * m + j]` at
/// `(deltas[i], cables[j])`), its `refined` lowest local minima below
/// `below` refined within their neighbouring cells.
fn refine_minima<F: EnvelopeFn>(
    counted: &Counted<F>,
    values: &[f64],
    deltas: &[f64],
    cables: &[f64],
    below: f64,
    refined: usize,
) -> EnvelopePoint {
    let (n, m) = (deltas.len(), cables.len());
    let point = |k: usize| EnvelopePoint {
        value: values[k],
        drag_to_weight: deltas[k / m],
        cable_length: cables[k % m],
    };
    let lowest = values
        .iter()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |(b, vb), (k, &v)| if v < vb { (k, v) } else { (b, vb) },
        )
        .0;
    let mut best = point(lowest);
    // The lowest local minima below the bound, kept sorted; on the dense
    // grid few points pass the first test, so the scan stays cheap.
    let refined = refined.max(1);
    let mut minima: Vec<usize> = Vec::with_capacity(refined + 1);
    for (k, &v) in values.iter().enumerate().filter(|&(_, &v)| v < below) {
        if minima.len() == refined && v >= values[minima[refined - 1]] {
            continue;
        }
        let (i, j) = (k / m, k % m);
        let is_local_min = (i.saturating_sub(1)..=(i + 1).min(n - 1))
            .all(|a| (j.saturating_sub(1)..=(j + 1).min(m - 1)).all(|b| v <= values[a * m + b]));
        if is_local_min {
            let at = minima.partition_point(|&q| values[q] <= v);
            minima.insert(at, k);
            minima.truncate(refined);
        }
    }

    for &k in &minima {
        let at_grid = point(k);
        if at_grid.value == f64::NEG_INFINITY {
            break;
        }
        let (i, j) = (k / m, k % m);
        let rect = Rect {
            delta: (deltas[i.saturating_sub(1)], deltas[(i + 1).min(n - 1)]),
            cable: (cables[j.saturating_sub(1)], cables[(j + 1).min(m - 1)]),
        };
        best = lower(best, refine(counted, rect, at_grid, i, j, n, m));
    }
    best
}

/// The D/W and cable lengths of a grid over the envelope: `grid`'s counts
/// (at least 2 each) evenly spaced, both ends included exactly.
pub fn grid_points(envelope: &Envelope, grid: GridSize) -> (Vec<f64>, Vec<f64>) {
    let (n, m) = (grid.drag_to_weight.max(2), grid.cable_length.max(2));
    (
        linspace(envelope.drag_to_weight.lo, envelope.drag_to_weight.hi, n).collect(),
        linspace(envelope.cable_length.lo, envelope.cable_length.hi, m).collect(),
    )
}

/// The smallest value of `f` over the continuous envelope from a grid of
/// its values already computed: `values[i * m + j]` at the `i`-th D/W and
/// the `j`-th cable length of [`grid_points`] (a value that is NaN counts
/// as `−∞`), then its `refined` lowest local minima refined with `f`. For margins that share their costly part (the roots), so
/// that one pass over the grid serves them all.
pub fn minimize_from_grid<F: EnvelopeFn>(
    envelope: &Envelope,
    grid: GridSize,
    values: &[f64],
    refined: usize,
    f: &F,
) -> Minimum {
    let (deltas, cables) = grid_points(envelope, grid);
    assert_eq!(
        values.len(),
        deltas.len() * cables.len(),
        "one value per grid point"
    );
    let values: Vec<f64> = values
        .iter()
        .map(|&v| if v.is_nan() { f64::NEG_INFINITY } else { v })
        .collect();
    let counted = Counted::new(f);
    let point = refine_minima(&counted, &values, &deltas, &cables, f64::INFINITY, refined);
    Minimum {
        point,
        evaluations: counted.evaluations.get(),
    }
}

/// Refines a grid minimum at index `(i, j)` within the cells around it:
/// Brent along each envelope edge it lies on, then Nelder–Mead from the
/// best point so far.
fn refine<F: EnvelopeFn>(
    counted: &Counted<F>,
    rect: Rect,
    start: EnvelopePoint,
    i: usize,
    j: usize,
    n: usize,
    m: usize,
) -> EnvelopePoint {
    let mut best = start;
    let edge_deltas = [(i == 0, rect.delta.0), (i == n - 1, rect.delta.1)];
    for (on_edge, delta) in edge_deltas {
        if on_edge {
            let line = AlongLine {
                counted,
                fixed_delta: Some(delta),
                cable: 0.0,
            };
            if let Some(l) = brent_min(line, rect.cable, start.cable_length) {
                best = lower(best, counted.at(delta, l));
            }
        }
    }
    let edge_cables = [(j == 0, rect.cable.0), (j == m - 1, rect.cable.1)];
    for (on_edge, cable) in edge_cables {
        if on_edge {
            let line = AlongLine {
                counted,
                fixed_delta: None,
                cable,
            };
            if let Some(d) = brent_min(line, rect.delta, start.drag_to_weight) {
                best = lower(best, counted.at(d, cable));
            }
        }
    }
    let interior = i > 0 && i < n - 1 || j > 0 && j < m - 1;
    if interior {
        best = lower(best, nelder_mead(counted, rect, best));
    }
    best
}

/// Brent's method along `line` over `[lo, hi]`, started from the grid
/// point `at`. When `at` is an end of the segment and the function rises
/// from it, the end is taken as the minimum without a search: a sampled
/// worst case sits on an envelope corner more often than not, and Brent's
/// method creeps up on a minimum at an end of its bracket by golden
/// sections.
fn brent_min<F: EnvelopeFn>(line: AlongLine<F>, (lo, hi): (f64, f64), at: f64) -> Option<f64> {
    if hi <= lo {
        return None;
    }
    if at == lo || at == hi {
        let step = END_PROBE * (hi - lo);
        let inward = if at == lo { at + step } else { at - step };
        let (end, next) = (line.cost(&at).ok()?, line.cost(&inward).ok()?);
        if next >= end {
            return Some(at);
        }
    }
    let scale = lo.abs().max(hi.abs());
    let solver =
        BrentOpt::new(lo, hi).set_tolerance(POSITION_TOLERANCE, POSITION_TOLERANCE * scale);
    let result = Executor::new(line, solver)
        .configure(|state| state.max_iters(100))
        .run()
        .ok()?;
    // A search over a line where the function is infinite throughout can
    // end anywhere, NaN included; only a point of the line is an answer.
    result
        .state
        .best_param
        .filter(|t| t.is_finite() && lo <= *t && *t <= hi)
}

fn nelder_mead<F: EnvelopeFn>(
    counted: &Counted<F>,
    rect: Rect,
    from: EnvelopePoint,
) -> EnvelopePoint {
    let (x0, y0) = (from.drag_to_weight, from.cable_length);
    let dx = 0.25 * (rect.delta.1 - rect.delta.0);
    let dy = 0.25 * (rect.cable.1 - rect.cable.0);
    // Step into the rectangle so that the simplex is not flat against an edge.
    let sx = if x0 + dx <= rect.delta.1 { dx } else { -dx };
    let sy = if y0 + dy <= rect.cable.1 { dy } else { -dy };
    let simplex = vec![vec![x0, y0], vec![x0 + sx, y0], vec![x0, y0 + sy]];
    let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-15 * (1.0 + from.value.abs()))
    else {
        return from;
    };
    let problem = InRect { counted, rect };
    match Executor::new(problem, solver)
        .configure(|state| state.max_iters(200))
        .run()
    {
        Ok(result) => match result.state.best_param {
            Some(x) if x.iter().all(|c| c.is_finite()) => {
                let (d, l) = rect.clamp(x[0], x[1]);
                counted.at(d, l)
            }
            Some(_) => from,
            None => from,
        },
        Err(_) => from,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Range;
    fn envelope() -> Envelope {
        Envelope {
            drag_to_weight: Range { lo: 0.03, hi: 0.1 },
            cable_length: Range {
                lo: 60.0,
                hi: 150.0,
            },
        }
    }

    #[test]
    fn finds_an_interior_minimum_between_grid_points() {
        // A bowl centred off every grid line, well inside the envelope.
        let (d0, l0) = (0.061_234_5, 97.654_321);
        let f = |delta: f64, l: f64| {
            let d = (delta - d0) / 0.07;
            let c = (l - l0) / 90.0;
            -1.0 + d * d + 2.0 * c * c + d * c
        };
        let found = minimize(&envelope(), GridSize::default(), &f);
        assert!((found.point.value + 1.0).abs() < 1e-12, "{:?}", found.point);
        assert!((found.point.drag_to_weight - d0).abs() < 1e-6 * 0.07);
        assert!((found.point.cable_length - l0).abs() < 1e-6 * 90.0);
    }

    #[test]
    fn finds_a_minimum_along_an_edge() {
        // Decreasing towards the short-cable edge, lowest at an interior D/W.
        let d0 = 0.047_77;
        let f = |delta: f64, l: f64| {
            let d = delta - d0;
            1e4 * d * d + l / 150.0
        };
        let found = minimize(&envelope(), GridSize::default(), &f);
        assert_eq!(found.point.cable_length, 60.0);
        assert!((found.point.drag_to_weight - d0).abs() < 1e-8);
        assert!((found.point.value - 0.4).abs() < 1e-12);
    }

    #[test]
    fn the_dense_grid_catches_a_dip_the_coarse_grid_misses() {
        // A narrow well midway between coarse grid lines (about three of
        // its widths from the nearest), on a gentle slope whose coarse
        // minimum is the short-cable edge.
        let (d0, l0) = (0.05625, 100.5);
        let f = |delta: f64, l: f64| {
            let r2 = ((delta - d0) / 0.0006).powi(2) + ((l - l0) / 2.5).powi(2);
            1.0 - (-r2).exp() + 0.01 * (l - 60.0) / 90.0
        };
        let grid = GridSize::default();
        let coarse = minimize(&envelope(), grid, &f);
        assert!(
            coarse.point.value > 0.99,
            "the coarse grid should miss it: {:?}",
            coarse.point
        );
        let certified = minimize_dense(&envelope(), grid, &f);
        assert!(certified.point.value < 0.005, "{:?}", certified.point);
        assert!((certified.point.drag_to_weight - d0).abs() < 1e-5);
        assert!(certified.evaluations >= grid.denser(CONFIRM_FACTOR).points() as u64);
    }

    #[test]
    fn minus_infinity_is_a_worst_case_not_a_crash() {
        let f = |delta: f64, l: f64| {
            if delta > 0.09 && l < 70.0 {
                f64::NEG_INFINITY
            } else {
                1.0
            }
        };
        let found = minimize_dense(&envelope(), GridSize::default(), &f);
        assert_eq!(found.point.value, f64::NEG_INFINITY);
        assert!(found.point.drag_to_weight > 0.09 && found.point.cable_length < 70.0);
    }
}
