//! Branch and bound over boxes of the envelope: a test encloses the
//! conditions on a box; a box whose conditions are all proven is done; a
//! condition below zero at a point refutes; otherwise the box is reduced
//! to a face where every open condition is monotone, or halved.

use stability::Interval;

/// A box of the envelope in `(δ, u)`, `u = L/l`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cell {
    pub delta: Interval,
    pub u: Interval,
}

impl Cell {
    /// The centre.
    pub fn centre(&self) -> (f64, f64) {
        (self.delta.mid(), self.u.mid())
    }

    fn point(delta: f64, u: f64) -> Cell {
        Cell {
            delta: Interval::point(delta),
            u: Interval::point(u),
        }
    }
}

/// Most conditions a test may report on one box.
pub(crate) const MAX_CONDITIONS: usize = 8;

/// A test's enclosures on one box: for each condition, an enclosure of its
/// range (proven when its lower end is `> 0`, or `≥ 0` when not strict)
/// and of its gradient in `(δ, u)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Enclosure {
    pub len: usize,
    pub ranges: [Interval; MAX_CONDITIONS],
    pub gradients: [[Interval; 2]; MAX_CONDITIONS],
    /// Bit `j` set when condition `j` must be positive, not just `≥ 0`.
    pub strict: u32,
}

impl Enclosure {
    pub fn new(strict: u32) -> Self {
        Enclosure {
            len: 0,
            ranges: [Interval::point(0.0); MAX_CONDITIONS],
            gradients: [[Interval::point(0.0); 2]; MAX_CONDITIONS],
            strict,
        }
    }

    pub fn push(&mut self, range: Interval, gradient: [Interval; 2]) {
        self.ranges[self.len] = range;
        self.gradients[self.len] = gradient;
        self.len += 1;
    }

    fn proven(&self, j: usize) -> bool {
        if self.strict & (1 << j) != 0 {
            self.ranges[j].lo > 0.0
        } else {
            self.ranges[j].lo >= 0.0
        }
    }
}

/// What a test says at one point, in interval arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PointVerdict {
    /// Every condition holds there for certain.
    Holds,
    /// Some condition fails there for certain.
    Fails,
    /// Rounding cannot tell.
    Unknown,
}

/// Conditions that a proof establishes over the envelope.
pub(crate) trait BoxTest {
    /// Enclosures on a box; `None` when the test cannot enclose the box at
    /// all (e.g. a root enclosure failed), which only makes it split.
    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure>;
    /// The verdict at one point.
    fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict;
    /// The variable (0 for δ, 1 for u) to split the box last enclosed
    /// across where its enclosure failed, or where its open conditions do
    /// not say, when the test knows better than the box's shape.
    fn split_across(&self) -> Option<usize> {
        None
    }
}

/// How a search ended.
pub(crate) enum Verdict {
    Proven,
    Refuted(Cell),
    Undecided(Cell),
}

/// Splits stop below this width relative to the envelope's: a condition
/// still undecided there sits within rounding of zero.
const MIN_RELATIVE_WIDTH: f64 = 1e-13;

/// The search's state.
pub(crate) struct Search<'t, T: BoxTest> {
    pub test: &'t mut T,
    /// The whole envelope, for relative widths.
    pub whole: Cell,
    pub boxes: u64,
    pub budget: u64,
}

impl<T: BoxTest> Search<'_, T> {
    /// Proves the test's conditions on `cell`.
    pub fn prove(&mut self, cell: Cell) -> Verdict {
        if self.boxes >= self.budget {
            return Verdict::Undecided(cell);
        }
        self.boxes += 1;
        let enclosure = self.test.enclose(&cell);
        let open: Vec<usize> = match &enclosure {
            Some(e) => (0..e.len).filter(|&j| !e.proven(j)).collect(),
            None => Vec::new(),
        };
        if enclosure.is_some() && open.is_empty() {
            return Verdict::Proven;
        }
        let (cd, cu) = cell.centre();
        match self.test.at_point(cd, cu) {
            PointVerdict::Fails => return Verdict::Refuted(Cell::point(cd, cu)),
            PointVerdict::Holds | PointVerdict::Unknown => {}
        }
        // Where every open condition falls the same way in a variable, the
        // minimum of each lies on one face: prove them there.
        if let Some(e) = &enclosure
            && let Some(face) = self.monotone_face(&cell, e, &open)
        {
            return self.prove(face);
        }
        let relative = |w: f64, whole: f64| if whole > 0.0 { w / whole } else { 0.0 };
        let splittable = |x: Interval| {
            let m = x.mid();
            x.lo < m && m < x.hi
        };
        let rd = if splittable(cell.delta) {
            relative(cell.delta.width(), self.whole.delta.width())
        } else {
            0.0
        };
        let ru = if splittable(cell.u) {
            relative(cell.u.width(), self.whole.u.width())
        } else {
            0.0
        };
        if rd.max(ru) < MIN_RELATIVE_WIDTH {
            return Verdict::Undecided(cell);
        }
        // Where the box was enclosed, the open conditions say which way
        // to split; where it could not be, the test may.
        let hint = match &enclosure {
            Some(e) => most_variation(&cell, e, &open).or_else(|| self.test.split_across()),
            None => self.test.split_across(),
        };
        let across_delta = match hint {
            Some(0) if rd >= MIN_RELATIVE_WIDTH => true,
            Some(1) if ru >= MIN_RELATIVE_WIDTH => false,
            _ => rd >= ru,
        };
        let halves = if across_delta {
            let m = cell.delta.mid();
            [
                Cell {
                    delta: Interval::new(cell.delta.lo, m),
                    ..cell
                },
                Cell {
                    delta: Interval::new(m, cell.delta.hi),
                    ..cell
                },
            ]
        } else {
            let m = cell.u.mid();
            [
                Cell {
                    u: Interval::new(cell.u.lo, m),
                    ..cell
                },
                Cell {
                    u: Interval::new(m, cell.u.hi),
                    ..cell
                },
            ]
        };
        for half in halves {
            match self.prove(half) {
                Verdict::Proven => {}
                other => return other,
            }
        }
        Verdict::Proven
    }

    /// The face of `cell` holding the minimum of every open condition, when
    /// all of them are monotone in the same direction in some variable of
    /// positive width; `None` otherwise.
    fn monotone_face(&self, cell: &Cell, e: &Enclosure, open: &[usize]) -> Option<Cell> {
        let mut face = *cell;
        let mut reduced = false;
        for k in 0..2 {
            let range = if k == 0 { cell.delta } else { cell.u };
            if range.width() == 0.0 {
                continue;
            }
            let rising = open.iter().all(|&j| e.gradients[j][k].lo > 0.0);
            let falling = open.iter().all(|&j| e.gradients[j][k].hi < 0.0);
            let end = if rising {
                range.lo
            } else if falling {
                range.hi
            } else {
                continue;
            };
            if k == 0 {
                face.delta = Interval::point(end);
            } else {
                face.u = Interval::point(end);
            }
            reduced = true;
        }
        reduced.then_some(face)
    }
}

/// The variable (0 for δ, 1 for u) along which some open condition varies
/// most across `cell`, to first order, relative to its enclosure's width:
/// halving across it narrows that enclosure most. `None` where either
/// variable has no width.
fn most_variation(cell: &Cell, e: &Enclosure, open: &[usize]) -> Option<usize> {
    let widths = [cell.delta.width(), cell.u.width()];
    if widths.contains(&0.0) {
        return None;
    }
    let variation = |k: usize| {
        open.iter()
            .map(|&j| {
                let spread = e.ranges[j].width();
                let along = e.gradients[j][k].mag() * widths[k];
                if spread > 0.0 { along / spread } else { 0.0 }
            })
            .fold(0.0_f64, f64::max)
    };
    let (delta, u) = (variation(0), variation(1));
    (delta.is_finite() && u.is_finite() && delta + u > 0.0).then_some(if delta >= u {
        0
    } else {
        1
    })
}
