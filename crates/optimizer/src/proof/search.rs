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

/// A box of a search tree kept in preorder: a leaf (`leaves == 1`), proven
/// without a split, or one that was halved, followed by its two halves'
/// subtrees (`2 · leaves − 1` nodes with it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Node {
    pub cell: Cell,
    pub leaves: u32,
}

/// A recorded box with at least this many leaves below it is tested
/// before its halves are: a design that needs coarser boxes than the
/// recorded one is proven there, and the test costs one box against the
/// many it may save. Smaller subtrees are entered without a test, until
/// one such test proves its box: the design is then coarser than the
/// recorded one, and from there on every recorded box with two leaves or
/// more is tested first (a front whose later designs are easier than the
/// first paid up to half as many boxes again without this).
const PROBED_LEAVES: u32 = 8;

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
    /// When kept, the boxes the search examined, as a tree in preorder:
    /// the boxes proven without a split are its leaves, and they tile the
    /// cells the search was started on.
    pub tree: Option<Vec<Node>>,
    /// Leaves of `tree` so far.
    pub leaves: u32,
    /// Recorded boxes with at least this many leaves are tested first
    /// ([`PROBED_LEAVES`], then 2).
    pub probed_leaves: u32,
    /// Whether the search is inside a face of a box (whose proof stands
    /// for the box's, and whose pieces tile nothing).
    pub on_face: bool,
}

impl<'t, T: BoxTest> Search<'t, T> {
    /// A search of `whole` within `budget` boxes, keeping its tree or not.
    pub fn new(test: &'t mut T, whole: Cell, budget: u64, keep_tree: bool) -> Self {
        Search {
            test,
            whole,
            boxes: 0,
            budget,
            tree: keep_tree.then(Vec::new),
            leaves: 0,
            probed_leaves: PROBED_LEAVES,
            on_face: false,
        }
    }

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
            return self.proven(cell);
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
            let on_face = std::mem::replace(&mut self.on_face, true);
            let verdict = self.prove(face);
            self.on_face = on_face;
            return match verdict {
                Verdict::Proven => self.proven(cell),
                other => other,
            };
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
        let node = self.open(cell);
        for half in halves {
            match self.prove(half) {
                Verdict::Proven => {}
                other => return other,
            }
        }
        self.close(node);
        Verdict::Proven
    }

    /// Proves the test on the cell at `recorded[*next]`, the root of a
    /// subtree kept by an earlier search: its large boxes are tested, the
    /// rest entered without a test, and each leaf searched afresh (so it is
    /// halved if it is too wide for this test). Moves `next` past the
    /// subtree.
    pub fn prove_along(&mut self, recorded: &[Node], next: &mut usize) -> Verdict {
        let Node { cell, leaves } = recorded[*next];
        if leaves <= 1 {
            *next += 1;
            return self.prove(cell);
        }
        if leaves >= self.probed_leaves {
            if self.boxes >= self.budget {
                return Verdict::Undecided(cell);
            }
            self.boxes += 1;
            let proven = self
                .test
                .enclose(&cell)
                .is_some_and(|e| (0..e.len).all(|j| e.proven(j)));
            if proven {
                self.probed_leaves = 2;
                *next += 2 * leaves as usize - 1;
                return self.proven(cell);
            }
            let (cd, cu) = cell.centre();
            if self.test.at_point(cd, cu) == PointVerdict::Fails {
                return Verdict::Refuted(Cell::point(cd, cu));
            }
        }
        *next += 1;
        let node = self.open(cell);
        for _ in 0..2 {
            match self.prove_along(recorded, next) {
                Verdict::Proven => {}
                other => return other,
            }
        }
        self.close(node);
        Verdict::Proven
    }

    /// A halved box's node in the tree, its leaves counted by [`Self::close`].
    fn open(&mut self, cell: Cell) -> Option<(usize, u32)> {
        if self.on_face {
            return None;
        }
        let tree = self.tree.as_mut()?;
        tree.push(Node { cell, leaves: 0 });
        Some((tree.len() - 1, self.leaves))
    }

    fn close(&mut self, node: Option<(usize, u32)>) {
        if let (Some((at, before)), Some(tree)) = (node, &mut self.tree) {
            tree[at].leaves = self.leaves - before;
        }
    }

    /// `cell` proven without a split: a leaf, unless it is part of a face.
    fn proven(&mut self, cell: Cell) -> Verdict {
        if !self.on_face
            && let Some(tree) = &mut self.tree
        {
            tree.push(Node { cell, leaves: 1 });
            self.leaves += 1;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `(δ − a)² + (u − b)² + c > 0` on `[0, 1]²`, expanded so that its
    /// natural enclosure overestimates: it holds for `c > 0`, with boxes
    /// finer near `(a, b)` the smaller `c` is.
    struct Bowl {
        c: f64,
    }

    const A: f64 = 0.3;
    const B: f64 = 0.6;

    impl BoxTest for Bowl {
        fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
            let mut e = Enclosure::new(1);
            let k = Interval::point;
            let value = cell.delta.square() - cell.delta * k(2.0 * A) + cell.u.square()
                - cell.u * k(2.0 * B)
                + k(A * A + B * B + self.c);
            // A gradient that never shows a monotone face: the search
            // halves, and only halves.
            let unknown = Interval::new(-1.0, 1.0);
            e.push(value, [unknown, unknown]);
            Some(e)
        }

        fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict {
            let value = (delta - A).powi(2) + (u - B).powi(2) + self.c;
            if value > 1e-12 {
                PointVerdict::Holds
            } else if value < -1e-12 {
                PointVerdict::Fails
            } else {
                PointVerdict::Unknown
            }
        }
    }

    fn whole() -> Cell {
        Cell {
            delta: Interval::new(0.0, 1.0),
            u: Interval::new(0.0, 1.0),
        }
    }

    /// The search's verdict, boxes and kept tree, along `recorded` (or from
    /// scratch).
    fn search(c: f64, recorded: Option<&[Node]>) -> (Verdict, u64, Option<Vec<Node>>) {
        let mut test = Bowl { c };
        let mut search = Search::new(&mut test, whole(), 100_000, true);
        let root = [Node {
            cell: whole(),
            leaves: 1,
        }];
        let verdict = search.prove_along(recorded.unwrap_or(&root), &mut 0);
        (verdict, search.boxes, search.tree)
    }

    /// Checks that `tree` is a preorder tree of halvings whose leaves tile
    /// the unit square; returns its leaves.
    fn leaves_of(tree: &[Node]) -> Vec<Cell> {
        fn walk(tree: &[Node], next: &mut usize, leaves: &mut Vec<Cell>) -> Cell {
            let node = tree[*next];
            *next += 1;
            if node.leaves == 1 {
                leaves.push(node.cell);
                return node.cell;
            }
            let before = leaves.len();
            let (a, b) = (walk(tree, next, leaves), walk(tree, next, leaves));
            assert_eq!(node.leaves as usize, leaves.len() - before, "{node:?}");
            // The halves are the box, split across one variable.
            let hull = Cell {
                delta: a.delta.hull(b.delta),
                u: a.u.hull(b.u),
            };
            assert_eq!(hull, node.cell);
            node.cell
        }
        let (mut next, mut leaves) = (0, Vec::new());
        assert_eq!(walk(tree, &mut next, &mut leaves), whole());
        assert_eq!(next, tree.len(), "nodes after the root's subtree");
        let area: f64 = leaves.iter().map(|c| c.delta.width() * c.u.width()).sum();
        assert!((area - 1.0).abs() < 1e-12, "leaves cover {area}");
        leaves
    }

    #[test]
    fn a_kept_tree_is_a_tiling_of_the_box_searched() {
        let (verdict, boxes, tree) = search(0.01, None);
        assert!(matches!(verdict, Verdict::Proven));
        let tree = tree.expect("a proven search keeps its tree");
        let leaves = leaves_of(&tree);
        assert!(leaves.len() > 8, "the test needs a fine tiling");
        // A box proven on a face takes more than one: one node.
        assert!(
            tree.len() as u64 <= boxes,
            "{} nodes, {boxes} boxes",
            tree.len()
        );
        // Every leaf is proven by a search of its own that never halves it.
        for leaf in &leaves {
            let mut test = Bowl { c: 0.01 };
            let mut alone = Search::new(&mut test, whole(), 100_000, true);
            assert!(matches!(alone.prove(*leaf), Verdict::Proven));
            assert_eq!(alone.tree.unwrap().len(), 1, "{leaf:?} was halved");
        }
    }

    #[test]
    fn a_search_along_a_kept_tree_costs_less_and_keeps_a_tiling() {
        let (_, scratch, tree) = search(0.01, None);
        let tree = tree.unwrap();
        let (verdict, along, again) = search(0.01, Some(&tree));
        assert!(matches!(verdict, Verdict::Proven));
        assert!(
            along < scratch,
            "{along} boxes along the tree, {scratch} from scratch"
        );
        assert!(along >= leaves_of(&tree).len() as u64);
        leaves_of(&again.unwrap());
    }

    #[test]
    fn a_search_along_a_tree_too_fine_for_it_proves_a_large_box() {
        let (_, _, tree) = search(0.01, None);
        // Provable on the whole square (the enclosure's excess is below 2):
        // the root, with its many leaves, is tested first.
        let (verdict, boxes, again) = search(2.0, Some(&tree.unwrap()));
        assert!(matches!(verdict, Verdict::Proven));
        assert_eq!(boxes, 1);
        assert_eq!(leaves_of(&again.unwrap()), vec![whole()]);
    }

    #[test]
    fn a_search_along_a_tree_finer_than_it_needs_tests_its_small_boxes() {
        let (_, _, tree) = search(0.001, None);
        let tree = tree.unwrap();
        let recorded = leaves_of(&tree).len() as u64;
        let (_, scratch, _) = search(0.05, None);
        let (verdict, along, _) = search(0.05, Some(&tree));
        assert!(matches!(verdict, Verdict::Proven));
        // Once a large recorded box is proven whole, the smaller ones are
        // tested too: the search pays for neither every recorded leaf nor
        // (as when only large boxes are tested, about 1.6 × here) much
        // more than a search from scratch.
        assert!(
            along < recorded && 4 * along <= 5 * scratch,
            "{along} boxes along a tree of {recorded} leaves, {scratch} from scratch"
        );
    }

    #[test]
    fn a_search_along_a_tree_still_refutes_what_fails() {
        let (_, _, tree) = search(0.01, None);
        let tree = tree.unwrap();
        // Fails near (a, b) only, inside leaves the tree kept whole.
        let (verdict, _, _) = search(-1e-3, Some(&tree));
        let Verdict::Refuted(at) = verdict else {
            panic!("not refuted");
        };
        let (delta, u) = at.centre();
        assert!(
            (delta - A).powi(2) + (u - B).powi(2) - 1e-3 < 0.0,
            "refuted at ({delta}, {u})"
        );
    }
}
