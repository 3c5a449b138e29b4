//! The test of a damping requirement through enclosures of the roots
//! themselves.
//!
//! On a box of the envelope the quartic's coefficients are enclosed in
//! intervals (with their gradients). Each root of the quartic at the box's
//! centre is then enclosed by Krawczyk's test ([`stability::complex_interval`])
//! in a rectangle that holds exactly one root of every quartic of the box;
//! rectangles that are pairwise disjoint, one per root (a complex root's
//! conjugate is its mirror image), account for all four. A root's damping
//! ratio `−Re λ/|λ|` is then enclosed over the box by the mean-value form:
//! its value at the centre (from a tight enclosure of the centre's root)
//! plus its gradient over the box, from `dλ/dx = −(∂p/∂x)(λ)/p'(λ)`
//! evaluated on the rectangle. Roots are well conditioned where the
//! coefficients' expanded conditions (resultants, Hurwitz determinants of
//! rotated polynomials) are not: a lightly damped quartic makes those tiny
//! differences of large terms, but moves its roots smoothly.
//!
//! Every polynomial is evaluated on a rectangle through its expansion about
//! the root's approximation ([`Expansion`]), the mean-value form in
//! `(δ, u)` applied term by term, so that the near cancellation of the
//! terms of `p'` at a lightly damped root does not widen the result. Where
//! a root moves across a box by a fair part of its distance from the
//! others no enclosure is tried, and such a box is split across the
//! variable that moves the roots most in those terms.
//!
//! Where two complex pairs come close, the one that moves least across a
//! box may be enclosed over it when the other cannot: the other pair is
//! then the roots of the quadratic that Vieta's formulas give from the
//! enclosed root and the coefficients, and its conditions (complex or real
//! roots alike) are enclosed instead of its roots
//! ([`BoxQuartic::push_partner_pair`]).
//!
//! Where roots come together (a pair turning real, a real root meeting
//! such a pair, two pairs meeting) no rectangle isolates one of them; two
//! or three are then held in one disc ([`Cluster`], by Pellet's test) whose
//! points' damping ratios have a closed-form lower bound, the other roots
//! in rectangles as before.

use stability::Complex;
use stability::complex_interval::{ComplexInterval, Expansion, enclose_root_with};
use stability::{Dual, Interval};

use super::QuarticSource;
use super::search::{BoxTest, Cell, Enclosure, PointVerdict};

/// The damping ratio's excess over `zeta` on a rectangle of roots.
fn excess(root: &ComplexInterval, zeta: f64) -> Interval {
    let modulus = root.modulus();
    -root.re / modulus - Interval::point(zeta)
}

/// The damping ratio's gradient with respect to the root's real and
/// imaginary parts, over a rectangle: with `ζ = −x/r`, `∂ζ/∂x = −y²/r³`
/// and `∂ζ/∂y = x y/r³`.
fn slope(root: &ComplexInterval) -> (Interval, Interval) {
    let (x, y) = (root.re, root.im);
    let r2 = root.norm_squared();
    let r3 = r2 * r2.sqrt();
    (-(y.square()) / r3, x * y / r3)
}

/// All roots of a quartic, from its midpoint coefficients.
fn approximate_roots(coeffs: &[Interval]) -> Option<Vec<Complex<f64>>> {
    let mid: Vec<f64> = coeffs.iter().map(|c| c.mid()).collect();
    let roots = stability::try_roots(&mid).ok()?;
    Some(roots.into_iter().map(|r| r.value).collect())
}

/// One root of each conjugate pair (those with Im ≥ 0), and the real ones.
fn upper_half(roots: &[Complex<f64>]) -> Vec<Complex<f64>> {
    roots.iter().copied().filter(|z| z.im >= 0.0).collect()
}

/// One rectangle per root, pairwise disjoint with each other and with
/// every conjugate, or `None`. `expand(z)` expands the polynomials about
/// `z`; each root's rectangle comes with the expansion about its guess, and
/// holds `least(i, guess)` for the `i`-th guess.
fn enclose_all<X>(
    degree: usize,
    guesses: &[Complex<f64>],
    least: impl Fn(usize, Complex<f64>) -> ComplexInterval,
    expand: impl Fn(Complex<f64>) -> (Expansion, X),
) -> Option<Vec<(ComplexInterval, Expansion, X)>> {
    let mut boxes = Vec::with_capacity(guesses.len());
    let mut count = 0;
    for (i, &z) in guesses.iter().enumerate() {
        // A root within rounding of the real axis is taken as real: its
        // rectangle is symmetric about the axis, so its one root is real.
        let real = z.im.abs() <= 1e-9 * z.norm().max(f64::MIN_POSITIVE);
        let guess = if real { Complex::new(z.re, 0.0) } else { z };
        let (expansion, extra) = expand(guess);
        let b = enclose_root_with(&expansion, &least(i, guess))?;
        if !real && b.im.lo <= 0.0 {
            return None;
        }
        count += if real { 1 } else { 2 };
        boxes.push((b, expansion, extra));
    }
    if count != degree {
        return None;
    }
    let conjugate = |b: &ComplexInterval| ComplexInterval {
        re: b.re,
        im: -b.im,
    };
    for i in 0..boxes.len() {
        for j in 0..i {
            let (a, b) = (&boxes[i].0, &boxes[j].0);
            if !a.disjoint(b) || !a.disjoint(&conjugate(b)) {
                return None;
            }
        }
    }
    Some(boxes)
}

/// Roots held together in one disc. Where a complex pair turns into two
/// real roots (a double real root between), where a real root meets such
/// a pair (a triple root), or where two complex pairs meet, no rectangle
/// isolates one root, but a disc holds the cluster. A disc about the real
/// axis holds its cluster with the mirror images; a disc above it holds
/// complex roots, and its mirror image their conjugates.
#[derive(Debug, Clone, Copy)]
struct Cluster {
    centre: Complex<f64>,
    radius: f64,
    /// Roots in the disc.
    size: usize,
}

impl Cluster {
    /// Roots the disc and its mirror image hold between them.
    fn held(&self) -> usize {
        if self.centre.im == 0.0 {
            self.size
        } else {
            2 * self.size
        }
    }

    /// A rectangle holding the disc, its sides rounded outward.
    fn bounds(&self) -> ComplexInterval {
        let r = Interval::new(-self.radius, self.radius);
        ComplexInterval {
            re: Interval::point(self.centre.re) + r,
            im: Interval::point(self.centre.im) + r,
        }
    }

    /// The damping ratio's excess over `zeta` in the disc. Seen from the
    /// origin the disc spans the angles within `α = arcsin(r/|c|)` of its
    /// centre's, whose damping ratio is `cos θ`; every point's is at least
    /// `cos(θ + α) = cos θ √(1 − r²/|c|²) − sin θ · r/|c|` while that is
    /// positive (`θ + α < π/2`; beyond, the bound says nothing).
    fn excess(&self, zeta: f64) -> Interval {
        let unknown = Interval::new(-1.0, 1.0) - Interval::point(zeta);
        let c = ComplexInterval::point(self.centre);
        let modulus = c.modulus();
        let q = Interval::point(self.radius) / modulus;
        if q.hi.is_nan() || q.hi >= 1.0 {
            return unknown;
        }
        let cos = -c.re / modulus;
        let sin = c.im.square().sqrt() / modulus;
        let least = cos * (Interval::point(1.0) - q.square()).sqrt() - sin * q;
        if least.lo.is_nan() || least.lo <= 0.0 {
            return unknown;
        }
        let least = (least - Interval::point(zeta)).lo;
        let most = (Interval::point(1.0) - Interval::point(zeta)).hi;
        Interval::new(least, most.max(least))
    }
}

/// A cluster of the centre's roots that one disc may hold: the disc's
/// centre (on the real axis or above it), how many roots it holds, the
/// largest radius that keeps it clear of the other roots, and the roots
/// left to rectangles (one of each conjugate pair).
struct ClusterGuess {
    centre: Complex<f64>,
    size: usize,
    most: f64,
    singles: Vec<Complex<f64>>,
}

/// How close a cluster's roots must be, relative to their distance from
/// the others, to be tried in one disc.
const CLUSTER_SPREAD: f64 = 0.3;

/// The clusters of two or three roots close to each other compared with
/// their distance from the rest, tightest first; only those holding `with`
/// (or its conjugate) when it is given, and whose disc could show a damping
/// ratio of `zeta` (a disc holding them is no smaller than their reach).
fn cluster_guesses(
    roots: &[Complex<f64>],
    with: Option<Complex<f64>>,
    zeta: f64,
) -> Vec<ClusterGuess> {
    let n = roots.len();
    let pairs = (0..n).flat_map(|i| ((i + 1)..n).map(move |j| ([i, j, 0], 2)));
    let triples = (0..n)
        .flat_map(|i| ((i + 1)..n).flat_map(move |j| ((j + 1)..n).map(move |k| ([i, j, k], 3))));
    let mut found: Vec<(f64, ClusterGuess)> = Vec::new();
    for (indices, size) in pairs.chain(triples) {
        let members = &indices[..size];
        let holds = |k: &usize| with.is_none_or(|z| roots[*k] == z || roots[*k] == z.conj());
        if !members.iter().any(holds) {
            continue;
        }
        let mean = members
            .iter()
            .fold(Complex::new(0.0, 0.0), |sum, &k| sum + roots[k])
            / size as f64;
        let reach = |c: Complex<f64>| {
            members
                .iter()
                .map(|&k| (roots[k] - c).norm())
                .fold(0.0, f64::max)
        };
        // A cluster that reaches across the real axis is held with its
        // mirror image, about the axis; one below it, by its mirror; an odd
        // one only on the axis (it holds a real root).
        let about_axis = mean.im.abs() <= reach(mean);
        if !about_axis && (mean.im < 0.0 || size % 2 == 1) {
            continue;
        }
        let centre = if about_axis {
            Complex::new(mean.re, 0.0)
        } else {
            mean
        };
        if centre.re >= 0.0 {
            continue;
        }
        let spread = reach(centre);
        let others = (0..n).filter(|k| !members.contains(k)).map(|k| roots[k]);
        let distance = others
            .clone()
            .map(|w| (w - centre).norm())
            .fold(f64::INFINITY, f64::min);
        if spread.is_nan() || spread >= CLUSTER_SPREAD * distance {
            continue;
        }
        let mut others: Vec<Complex<f64>> = others.collect();
        // Above the axis, the roots nearest the mirror image are the
        // conjugates, which the mirror disc holds.
        if !about_axis {
            let mirror = centre.conj();
            others.sort_by(|a, b| (a - mirror).norm().total_cmp(&(b - mirror).norm()));
            others.drain(..size.min(others.len()));
        }
        // The rest as `enclose_all` takes them: a complex pair by its
        // upper root, a real root as it is.
        let singles = others
            .iter()
            .filter(|w| w.im >= 0.0)
            .map(|w| Complex::new(w.re, w.im.abs()))
            .collect();
        let most = (0.5 * distance).min(centre.norm());
        // A disc holding them is wider than their reach.
        let smallest = Cluster {
            centre,
            radius: spread,
            size,
        };
        if spread >= most || smallest.excess(zeta).lo < 0.0 {
            continue;
        }
        found.push((
            spread / distance,
            ClusterGuess {
                centre,
                size,
                most,
                singles,
            },
        ));
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found.into_iter().map(|(_, guess)| guess).collect()
}

/// The radius of a disc about the expansion's centre holding exactly `k`
/// roots of every polynomial of the family, at most `most`.
fn cluster_radius(expansion: &Expansion, k: usize, most: f64) -> Option<f64> {
    let terms = expansion.terms();
    if terms.len() <= k {
        return None;
    }
    let size = |j: usize| terms[j].modulus();
    let lead = size(k).lo;
    if lead.is_nan() || lead <= 0.0 {
        return None;
    }
    // The cluster's own reach, from the terms below the k-th (the roots
    // of `Σ_{j≤k} t_j h^j` are within the largest `(|t_j|/|t_k|)^(1/(k−j))`
    // twice over), is where the test can first succeed. (A floor much above
    // rounding would cost the damping bound that much where the cluster is
    // nearly a multiple root, as where two pairs meet.)
    let reach = (0..k)
        .map(|j| (size(j).hi / lead).powf(1.0 / (k - j) as f64))
        .fold(0.0, f64::max);
    let mut r = (2.0 * reach).max(1e-12 * most);
    while r < most {
        if expansion.holds_roots_within(k, r) {
            return Some(r);
        }
        r *= 1.5;
    }
    None
}

/// One cluster in a disc (with its mirror image) and the other roots in
/// rectangles, all disjoint, or `None`. `least` and `expand` are as for
/// [`enclose_all`], whose rectangles are the second part.
#[allow(clippy::type_complexity)]
fn enclose_with_cluster<X>(
    degree: usize,
    guess: &ClusterGuess,
    least: impl Fn(usize, Complex<f64>) -> ComplexInterval,
    expand: impl Fn(Complex<f64>) -> (Expansion, X),
) -> Option<(Cluster, Vec<(ComplexInterval, Expansion, X)>)> {
    let (about, _) = expand(guess.centre);
    let cluster = Cluster {
        centre: guess.centre,
        radius: cluster_radius(&about, guess.size, guess.most)?,
        size: guess.size,
    };
    let disc = cluster.bounds();
    let mirror = ComplexInterval {
        re: disc.re,
        im: -disc.im,
    };
    if cluster.held() > cluster.size && !disc.disjoint(&mirror) {
        return None;
    }
    let singles = enclose_all(
        degree.checked_sub(cluster.held())?,
        &guess.singles,
        least,
        expand,
    )?;
    // A single's rectangle clear of both discs' is clear of them, and so
    // is its mirror image.
    singles
        .iter()
        .all(|(b, ..)| b.disjoint(&disc) && b.disjoint(&mirror))
        .then_some((cluster, singles))
}

/// The largest first-order motion of a root across a box, relative to its
/// distance from the other roots and the mirror images, at which the
/// enclosure over the box is tried (none succeeded above 0.13 on the
/// shipped example).
const MOST_MOTION: f64 = 0.15;

/// Where no enclosure succeeded, a complex root's claim to direct the
/// split counts its own motion plus this fraction of how far the family's
/// slope at it varies across the box (relative): that variation, which
/// the other roots' motion drives, holds back Krawczyk's contraction for
/// this root too, and halving across the root's own motion does not
/// reduce it. A heuristic that decides only how boxes are split, never a
/// verdict. Over sixteen fronts 0.25 took the fewest boxes in all (0.1
/// cost a barely damped pitch mode 27 % more, 0.5 the shipped example's
/// damping front 30 %); against no such split at all it costs the
/// barely damped pitch fronts 2 to 4 % (fifth review).
const DEFLATE_SLOPE_WEIGHT: f64 = 0.25;

/// How many halvings of a box bring a first-order motion `[δ, u]` (as in
/// [`RootTest::motion`]) within [`MOST_MOTION`], each halving the larger
/// part.
fn halvings_to_enclose(motion: [f64; 2]) -> u32 {
    let mut m = motion;
    let mut count = 0;
    while m[0] + m[1] > MOST_MOTION && count < 64 {
        let k = if m[0] >= m[1] { 0 } else { 1 };
        m[k] /= 2.0;
        count += 1;
    }
    count
}

/// The least rectangle about a root's guess: a few thousand ulps wide.
fn tight(_: usize, z: Complex<f64>) -> ComplexInterval {
    ComplexInterval::around(z, 1e-12 * z.norm().max(1e-300))
}

pub(crate) struct RootTest<'a, S: QuarticSource> {
    pub source: &'a S,
    /// The least damping ratio.
    pub zeta: f64,
    /// The roots' first-order motion across the last box enclosed, by
    /// variable, each root's relative to its distance from the others.
    pub motion: Option<[f64; 2]>,
    /// The verdict at the centre of the last box enclosed, by its bits.
    pub centre_verdict: Option<((u64, u64), PointVerdict)>,
    /// The centre's root (Im ≥ 0) that moves most across the last box
    /// relative to its distance from the others, where all were enclosed
    /// at the centre: only a cluster holding it is tried over that box.
    pub hardest: Option<Complex<f64>>,
    /// The centre's roots (Im ≥ 0) of the last box enclosed, where all
    /// were enclosed at the centre: each one's rectangle there, its
    /// first-order motion across the box by variable relative to its
    /// distance from the others, and that motion with the variation of the
    /// slope at it added ([`DEFLATE_SLOPE_WEIGHT`]).
    pub centre_roots: Vec<(ComplexInterval, [f64; 2], [f64; 2])>,
}

/// The verdict on rectangles holding all of a quartic's roots, and on a
/// disc holding some of them.
fn verdict<'r>(
    roots: impl Iterator<Item = &'r ComplexInterval>,
    cluster: Option<&Cluster>,
    zeta: f64,
) -> PointVerdict {
    let mut verdict = PointVerdict::Holds;
    for root in roots {
        let e = excess(root, zeta);
        if e.hi < 0.0 {
            return PointVerdict::Fails;
        }
        if e.lo < 0.0 {
            verdict = PointVerdict::Unknown;
        }
    }
    // A disc's bound is a lower bound only: it never refutes.
    if let Some(cluster) = cluster
        && cluster.excess(zeta).lo < 0.0
    {
        verdict = PointVerdict::Unknown;
    }
    verdict
}

/// One rectangle per root over a box, with the polynomial family expanded
/// about the root's guess and the expansions of its gradient in `(δ, u)`.
type BoxRoots = Vec<(ComplexInterval, Expansion, [Expansion; 2])>;

/// The quartic over a box: at its centre, with its gradient over the box,
/// and each variable's offset from the centre.
struct BoxQuartic {
    centre: [Interval; 5],
    /// The coefficients over the box.
    over_box: [Interval; 5],
    gradients: [[Interval; 5]; 2],
    offsets: [Interval; 2],
}

impl BoxQuartic {
    /// The box's polynomials about `z` by the mean-value form in (δ, u),
    /// term by term: p(z + h; c) + Σ (∂p/∂x_k)(z + h) (x_k − c_k); and
    /// the ∂p/∂x_k themselves. All are first multiplied by Y = 1/p'(z; c)
    /// (the same roots): rotated before each is scaled by its interval
    /// offset, a term's rectangle follows the root's own motion, where
    /// rotating the sum's rectangle afterwards would mix the root's
    /// motion in frequency into its real part.
    fn expand(&self, z: Complex<f64>) -> (Expansion, [Expansion; 2]) {
        let at_centre = Expansion::of(&self.centre, z);
        let y = Complex::new(1.0, 0.0) / at_centre.slope_at_centre().mid();
        let y = if y.norm().is_finite() && y.norm() > 0.0 {
            y
        } else {
            Complex::new(1.0, 0.0)
        };
        let gradients = self
            .gradients
            .each_ref()
            .map(|g| Expansion::of(g, z).rotated(y));
        let mut e = at_centre.rotated(y);
        for (g, &offset) in gradients.iter().zip(&self.offsets) {
            e.add_scaled(g, offset);
        }
        (e, gradients)
    }

    /// The centre's polynomial about `z`.
    fn at_centre(&self, z: Complex<f64>) -> (Expansion, ()) {
        (Expansion::of(&self.centre, z), ())
    }

    /// Each root's damping excess over the box and its gradient: `over_box`
    /// are the rectangles over the box, `at_centre` the centre's, of the
    /// same roots in the same order.
    fn push_excesses(
        &self,
        e: &mut Enclosure,
        over_box: &BoxRoots,
        at_centre: impl IntoIterator<Item = ComplexInterval>,
        zeta: f64,
    ) {
        for ((root, family, gradients), point) in over_box.iter().zip(at_centre) {
            self.push_excess(e, *root, velocity(*root, family, gradients), point, zeta);
        }
    }

    /// One root's damping excess over the box, by the mean-value form from
    /// `point` (the centre's rectangle of the same root), with its gradient
    /// through the root's `velocity` over `root`.
    fn push_excess(
        &self,
        e: &mut Enclosure,
        root: ComplexInterval,
        velocity: [ComplexInterval; 2],
        point: ComplexInterval,
        zeta: f64,
    ) {
        let (dx, dy) = slope(&root);
        let gradient: [Interval; 2] =
            std::array::from_fn(|k| dx * velocity[k].re + dy * velocity[k].im);
        let natural = excess(&root, zeta);
        let mean_value =
            excess(&point, zeta) + gradient[0] * self.offsets[0] + gradient[1] * self.offsets[1];
        e.push(natural.intersect(mean_value).unwrap_or(natural), gradient);
    }
}

/// `dλ/dx_k = −(∂p/∂x_k)(λ)/p'(λ)` over the rectangle `root`, for each
/// variable, from the expansions of the box's polynomials and gradients.
fn velocity(
    root: ComplexInterval,
    family: &Expansion,
    gradients: &[Expansion; 2],
) -> [ComplexInterval; 2] {
    let inverse_slope = family.slope_over(root).recip();
    std::array::from_fn(|k| -(gradients[k].value_over(root) * inverse_slope))
}

impl BoxQuartic {
    /// The pair of roots left beside a complex root `W` (and `W̄`), over
    /// the box: by Vieta's formulas they are the roots of
    /// `λ² + bλ + c` with `b = a1/a0 + 2 Re W` and `c = a4/(a0 |W|²)`,
    /// which lie in the sector of `zeta` exactly when `b ≥ 0`, `c > 0` and
    /// `b − 2ζ√c ≥ 0` (a complex pair has `ζ = b/(2√c)`; a real one is
    /// negative, `ζ = 1`, as then `b ≥ 2√c > 0`). Pushes those three
    /// conditions, each by the mean-value form with its gradient through
    /// `dw`, `dW/dx` over `w` ([`velocity`]), the rectangle holding `W`
    /// over the box; `w_centre` holds the centre's `W`.
    fn push_partner_pair(
        &self,
        e: &mut Enclosure,
        w: ComplexInterval,
        dw: [ComplexInterval; 2],
        w_centre: ComplexInterval,
        zeta: f64,
    ) {
        let two = Interval::point(2.0);
        // a_j / a0 and its gradient over the box.
        let [a0, a1, .., a4] = self.over_box;
        let [c0, c1, .., c4] = self.centre;
        let ratio_gradient = |j: usize, aj: Interval| -> [Interval; 2] {
            std::array::from_fn(|k| {
                (self.gradients[k][j] * a0 - aj * self.gradients[k][0]) / a0.square()
            })
        };
        let (g1, g4) = (ratio_gradient(1, a1), ratio_gradient(4, a4));
        // b = a1/a0 + 2 Re W.
        let b_centre = c1 / c0 + two * w_centre.re;
        let b_box = a1 / a0 + two * w.re;
        let b_gradient: [Interval; 2] = std::array::from_fn(|k| g1[k] + two * dw[k].re);
        // c = a4/(a0 N), N = |W|².
        let (n_centre, n_box) = (w_centre.norm_squared(), w.norm_squared());
        let r_box = a4 / a0;
        let c_centre = c4 / c0 / n_centre;
        let c_box = r_box / n_box;
        let c_gradient: [Interval; 2] = std::array::from_fn(|k| {
            let dn = two * (w.re * dw[k].re + w.im * dw[k].im);
            (g4[k] * n_box - r_box * dn) / n_box.square()
        });
        // g = b − 2ζ√c, its gradient ∇b − ζ∇c/√c (only where c > 0).
        let z = Interval::point(zeta);
        let root_box = c_box.sqrt();
        let (g_centre, g_box, g_gradient) = if c_box.lo > 0.0 && c_centre.lo > 0.0 {
            (
                b_centre - two * z * c_centre.sqrt(),
                b_box - two * z * root_box,
                std::array::from_fn(|k| b_gradient[k] - z * c_gradient[k] / root_box),
            )
        } else {
            (Interval::ENTIRE, Interval::ENTIRE, [Interval::ENTIRE; 2])
        };
        for (centre, natural, gradient) in [
            (b_centre, b_box, b_gradient),
            (c_centre, c_box, c_gradient),
            (g_centre, g_box, g_gradient),
        ] {
            let mean_value = centre + gradient[0] * self.offsets[0] + gradient[1] * self.offsets[1];
            e.push(natural.intersect(mean_value).unwrap_or(natural), gradient);
        }
    }
}

impl<S: QuarticSource> RootTest<'_, S> {
    /// The box with one complex root `W` (and `W̄`) in a rectangle and the
    /// other pair through Vieta's formulas ([`BoxQuartic::push_partner_pair`]):
    /// where two pairs come close, the one that moves least across the box
    /// may still be enclosed over it when the other cannot. The roots are
    /// tried by their motion, least first.
    fn enclose_deflated(&self, quartic: &BoxQuartic) -> Option<Enclosure> {
        let mut candidates: Vec<&(ComplexInterval, [f64; 2], [f64; 2])> = self
            .centre_roots
            .iter()
            .filter(|(point, ..)| point.im.lo > 0.0)
            .collect();
        candidates.sort_by(|a, b| (a.1[0] + a.1[1]).total_cmp(&(b.1[0] + b.1[1])));
        for &&(point, motion, _) in &candidates {
            if motion[0] + motion[1] > MOST_MOTION {
                break;
            }
            let (family, gradients) = quartic.expand(point.mid());
            let Some(w) = enclose_root_with(&family, &point) else {
                continue;
            };
            if w.im.lo <= 0.0 {
                continue;
            }
            // Bit 2: c > 0 (b ≥ 0 suffices: with c > 0 and b − 2ζ√c ≥ 0
            // it makes b > 0 unless ζ = 0, where a pair on the imaginary
            // axis meets the requirement).
            let mut e = Enclosure::new(0b100);
            let dw = velocity(w, &family, &gradients);
            quartic.push_excess(&mut e, w, dw, point, self.zeta);
            quartic.push_partner_pair(&mut e, w, dw, point, self.zeta);
            return Some(e);
        }
        None
    }

    /// The box with every root in its own rectangle.
    fn enclose_singly(
        &mut self,
        cell: &Cell,
        quartic: &BoxQuartic,
        guesses: &[Complex<f64>],
    ) -> Option<Enclosure> {
        let degree = quartic.centre.len() - 1;
        let at_centre = enclose_all(degree, guesses, tight, |z| quartic.at_centre(z));
        // The search asks for the centre's verdict next when the box is
        // not proven.
        let centre_bits = {
            let (cd, cu) = cell.centre();
            (cd.to_bits(), cu.to_bits())
        };
        self.centre_verdict = Some((
            centre_bits,
            at_centre.as_ref().map_or(PointVerdict::Unknown, |roots| {
                verdict(roots.iter().map(|(root, ..)| root), None, self.zeta)
            }),
        ));
        let at_centre = at_centre?;
        // How far each variable moves each root across the box, to first
        // order, `|dλ/dx_k| · (half-width)`, relative to the root's distance
        // from the others and from the mirror images of all (its own
        // included): a root that moves across the box by a fair part of
        // that distance cannot be enclosed over it (Krawczyk's contraction
        // fails), and the box is split across the variable that moves
        // some root most in those terms. (A fast mode's large motion means
        // nothing beside a slow one's separation.)
        let horner = |c: &[Interval], z: Complex<f64>| {
            c.iter()
                .fold(Complex::new(0.0, 0.0), |acc, x| acc * z + x.mid())
        };
        // d/dλ of the same polynomial at z.
        let horner_slope = |c: &[Interval], z: Complex<f64>| {
            let n = c.len() - 1;
            c[..n]
                .iter()
                .enumerate()
                .fold(Complex::new(0.0, 0.0), |acc, (j, x)| {
                    acc * z + x.mid() * (n - j) as f64
                })
        };
        let mut motion = [0.0_f64; 2];
        let mut hardest = (0.0_f64, None);
        for (i, (&z, (_, expansion, ()))) in guesses.iter().zip(&at_centre).enumerate() {
            let separation = guesses
                .iter()
                .enumerate()
                .flat_map(|(j, w)| {
                    let other = (j != i).then(|| (z - w).norm());
                    other.into_iter().chain([(z - w.conj()).norm()])
                })
                .filter(|&d| d > 0.0)
                .fold(f64::INFINITY, f64::min);
            let slope = expansion.slope_at_centre().mid().norm();
            let mut own = 0.0;
            let mut own_motion = [0.0; 2];
            let mut with_slope = [0.0; 2];
            for ((((moved, gradient), offset), mine), held) in motion
                .iter_mut()
                .zip(&quartic.gradients)
                .zip(&quartic.offsets)
                .zip(&mut own_motion)
                .zip(&mut with_slope)
            {
                let d = horner(gradient, z).norm() / slope * offset.mag() / separation;
                *moved = moved.max(d);
                let varies = horner_slope(gradient, z).norm() / slope * offset.mag();
                *mine = d;
                *held = d + DEFLATE_SLOPE_WEIGHT * varies;
                own += d;
            }
            if own > hardest.0 {
                hardest = (own, Some(z));
            }
            self.centre_roots
                .push((at_centre[i].0, own_motion, with_slope));
        }
        self.motion = Some(motion);
        self.hardest = hardest.1;
        if motion[0] + motion[1] > MOST_MOTION {
            return None;
        }
        let guesses: Vec<Complex<f64>> = at_centre.iter().map(|(b, ..)| b.mid()).collect();
        // Each rectangle over the box holds the centre's rectangle of the
        // same index, so the one root of the centre's quartic that it holds
        // is that one, whose value the mean-value form starts from below.
        let over_box = enclose_all(
            degree,
            &guesses,
            |i, _| at_centre[i].0,
            |z| quartic.expand(z),
        )?;
        let mut e = Enclosure::new(0);
        quartic.push_excesses(
            &mut e,
            &over_box,
            at_centre.iter().map(|(b, ..)| *b),
            self.zeta,
        );
        Some(e)
    }

    /// The box with a cluster of roots in one disc (with its mirror image)
    /// and the others in rectangles; the disc's bound has no gradient.
    fn enclose_clustered(
        &mut self,
        cell: &Cell,
        quartic: &BoxQuartic,
        roots: &[Complex<f64>],
    ) -> Option<Enclosure> {
        let degree = quartic.centre.len() - 1;
        // A cluster enclosed whose disc cannot show ζ is kept only until
        // one that can is found: a tight pair may come after a wider triple
        // (fourth review).
        let mut fallback = None;
        for guess in cluster_guesses(roots, self.hardest, self.zeta) {
            let Some((cluster, at_centre)) =
                enclose_with_cluster(degree, &guess, tight, |z| quartic.at_centre(z))
            else {
                continue;
            };
            // The first cluster that decides the centre does (an undecided
            // one leaves the verdict unknown for a later one to decide).
            let at_centre_verdict = verdict(
                at_centre.iter().map(|(root, ..)| root),
                Some(&cluster),
                self.zeta,
            );
            let decided = |v: &Option<((u64, u64), PointVerdict)>| {
                v.is_some_and(|(_, v)| v != PointVerdict::Unknown)
            };
            if !decided(&self.centre_verdict) && at_centre_verdict != PointVerdict::Unknown {
                let (cd, cu) = cell.centre();
                self.centre_verdict = Some(((cd.to_bits(), cu.to_bits()), at_centre_verdict));
            }
            let singles = ClusterGuess {
                singles: at_centre.iter().map(|(b, ..)| b.mid()).collect(),
                ..guess
            };
            let Some((cluster, over_box)) = enclose_with_cluster(
                degree,
                &singles,
                |i, _| at_centre[i].0,
                |z| quartic.expand(z),
            ) else {
                continue;
            };
            let disc = cluster.excess(self.zeta);
            let mut e = Enclosure::new(0);
            quartic.push_excesses(
                &mut e,
                &over_box,
                at_centre.iter().map(|(b, ..)| *b),
                self.zeta,
            );
            e.push(disc, [Interval::ENTIRE; 2]);
            if disc.lo < 0.0 {
                fallback.get_or_insert(e);
                continue;
            }
            return Some(e);
        }
        fallback
    }
}

impl<S: QuarticSource> BoxTest for RootTest<'_, S> {
    fn split_across(&self) -> Option<usize> {
        let [delta, u] = self.motion?;
        Some(if delta >= u { 0 } else { 1 })
    }

    fn enclose(&mut self, cell: &Cell) -> Option<Enclosure> {
        self.motion = None;
        self.centre_verdict = None;
        self.hardest = None;
        self.centre_roots.clear();
        let (cd, cu) = cell.centre();
        let centre = self
            .source
            .quartic(Interval::point(cd), Interval::point(cu))
            .a;
        let over = self
            .source
            .quartic(cell.delta, Dual::<2>::variable(1, cell.u))
            .a;
        let quartic = BoxQuartic {
            centre,
            over_box: over.map(|c| c.value),
            gradients: std::array::from_fn(|k| over.map(|c| c.gradient[k])),
            offsets: [
                cell.delta - Interval::point(cd),
                cell.u - Interval::point(cu),
            ],
        };
        let roots = approximate_roots(&centre)?;
        if let Some(e) = self.enclose_singly(cell, &quartic, &upper_half(&roots)) {
            return Some(e);
        }
        if let Some(e) = self.enclose_deflated(&quartic) {
            return Some(e);
        }
        // Where the box must be split, halve it towards whichever looks
        // fewer halvings away: all roots enclosed singly, or the complex
        // root least held back (and through it its partner pair).
        if let Some(motion) = self.motion
            && let Some((_, _, least_moving)) = self
                .centre_roots
                .iter()
                .filter(|(point, ..)| point.im.lo > 0.0)
                .min_by(|a, b| (a.2[0] + a.2[1]).total_cmp(&(b.2[0] + b.2[1])))
            && halvings_to_enclose(*least_moving) < halvings_to_enclose(motion)
        {
            self.motion = Some(*least_moving);
        }
        self.enclose_clustered(cell, &quartic, &roots)
    }

    fn at_point(&mut self, delta: f64, u: f64) -> PointVerdict {
        if let Some((at, verdict)) = self.centre_verdict
            && at == (delta.to_bits(), u.to_bits())
        {
            return verdict;
        }
        let coeffs = self
            .source
            .quartic(Interval::point(delta), Interval::point(u))
            .a;
        let Some(roots) = approximate_roots(&coeffs) else {
            return PointVerdict::Unknown;
        };
        let expand = |z| (Expansion::of(&coeffs, z), ());
        let degree = coeffs.len() - 1;
        if let Some(singles) = enclose_all(degree, &upper_half(&roots), tight, expand) {
            return verdict(singles.iter().map(|(root, ..)| root), None, self.zeta);
        }
        // The first cluster that decides the point does.
        for guess in cluster_guesses(&roots, None, self.zeta) {
            if let Some((cluster, singles)) = enclose_with_cluster(degree, &guess, tight, expand) {
                let v = verdict(
                    singles.iter().map(|(root, ..)| root),
                    Some(&cluster),
                    self.zeta,
                );
                if v != PointVerdict::Unknown {
                    return v;
                }
            }
        }
        PointVerdict::Unknown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// Every point of a disc has at least the damping ratio the disc's
        /// bound claims for it: the bound is checked against the points of
        /// its boundary circle, where the least damping ratio lies.
        #[test]
        fn the_bound_on_a_disc_holds_at_its_points(
            re in -3.0..-0.01_f64,
            im in 0.0..3.0_f64,
            fraction in 0.0..1.0_f64,
            on_axis in proptest::bool::ANY,
        ) {
            let centre = Complex::new(re, if on_axis { 0.0 } else { im });
            let disc = Cluster { centre, radius: fraction * centre.norm(), size: 2 };
            let bound = disc.excess(0.0);
            for k in 0..720 {
                let angle = std::f64::consts::TAU * f64::from(k) / 720.0;
                let z = centre + Complex::from_polar(disc.radius, angle);
                let zeta = -z.re / z.norm();
                proptest::prop_assert!(zeta >= bound.lo - 1e-12, "{zeta} below {bound:?} at {z}");
            }
        }
    }

    /// `q1(λ; x) q2(λ; x)` with `q1 = λ² + β(x)λ + γ(x)` and
    /// `q2 = λ² + b(x)λ + c(x)`, each coefficient affine in `x` (`[value,
    /// ∂/∂x0, ∂/∂x1]`), over the box `x ∈ [−h, h]²`: its coefficients at
    /// the centre, over the box and their gradients, in interval arithmetic.
    fn product_family(q1: [[f64; 3]; 2], q2: [[f64; 3]; 2], h: f64) -> BoxQuartic {
        let coefficients = |x: [Dual<2>; 2]| {
            let affine = |c: [f64; 3]| {
                Dual::constant(Interval::point(c[0]))
                    + Dual::constant(Interval::point(c[1])) * x[0]
                    + Dual::constant(Interval::point(c[2])) * x[1]
            };
            let one = Dual::constant(Interval::point(1.0));
            let (beta, gamma, b, c) = (affine(q1[0]), affine(q1[1]), affine(q2[0]), affine(q2[1]));
            [
                one,
                beta + b,
                gamma + beta * b + c,
                beta * c + gamma * b,
                gamma * c,
            ]
        };
        let side = Interval::new(-h, h);
        let over = coefficients([Dual::variable(0, side), Dual::variable(1, side)]);
        let zero = Interval::point(0.0);
        let centre = coefficients([Dual::variable(0, zero), Dual::variable(1, zero)]);
        BoxQuartic {
            centre: centre.map(|c| c.value),
            over_box: over.map(|c| c.value),
            gradients: std::array::from_fn(|k| over.map(|c| c.gradient[k])),
            offsets: [side, side],
        }
    }

    proptest::proptest! {
        /// Where one complex pair of a product of two quadratics is
        /// enclosed over a box, the conditions on the other pair that
        /// Vieta's formulas give (`b ≥ 0`, `c > 0`, `b − 2ζ√c ≥ 0`) and the
        /// enclosed root's damping excess contain their true values, from
        /// the quadratics themselves, at every sampled point of the box,
        /// whether the other pair is complex or real.
        #[test]
        fn the_partner_pair_by_vietas_formulas_holds_its_true_conditions(
            q1 in (-0.5..0.5_f64, -0.5..0.5_f64, 0.01..1.0_f64, -0.5..0.5_f64, 1.0..4.0_f64),
            q2 in (0.01..3.0_f64, -0.5..0.5_f64, 0.1..4.0_f64, -0.5..0.5_f64, -0.5..0.5_f64),
            (h, zeta) in (1e-4..0.05_f64, 0.0..0.5_f64),
        ) {
            // q1 has a complex pair: γ > β²/4 across the box.
            let q1 = [[q1.2 * 0.5, q1.0, q1.1], [q1.4, q1.3, -q1.3]];
            let q2 = [[q2.0, q2.1, q2.4], [q2.2, q2.3, q2.1]];
            let quartic = product_family(q1, q2, h);
            let (beta, gamma) = (q1[0][0], q1[1][0]);
            let w0 = Complex::new(-beta / 2.0, (gamma - beta * beta / 4.0).sqrt());
            let point = stability::complex_interval::enclose_root(&quartic.centre, w0, 1e-12);
            proptest::prop_assume!(point.is_some());
            let point = point.unwrap();
            let (family, gradients) = quartic.expand(point.mid());
            let w = enclose_root_with(&family, &point);
            proptest::prop_assume!(w.is_some_and(|w| w.im.lo > 0.0));
            let w = w.unwrap();
            let mut e = Enclosure::new(0b100);
            let dw = velocity(w, &family, &gradients);
            quartic.push_excess(&mut e, w, dw, point, zeta);
            quartic.push_partner_pair(&mut e, w, dw, point, zeta);
            proptest::prop_assert_eq!(e.len, 4);
            let at = |c: [f64; 3], x: [f64; 2]| c[0] + c[1] * x[0] + c[2] * x[1];
            for i in 0..=4 {
                for j in 0..=4 {
                    let x = [h * (f64::from(i) / 2.0 - 1.0), h * (f64::from(j) / 2.0 - 1.0)];
                    let (beta, gamma) = (at(q1[0], x), at(q1[1], x));
                    let root = Complex::new(-beta / 2.0, (gamma - beta * beta / 4.0).sqrt());
                    let (b, c) = (at(q2[0], x), at(q2[1], x));
                    let truths = [
                        -root.re / root.norm() - zeta,
                        b,
                        c,
                        b - 2.0 * zeta * c.max(0.0).sqrt(),
                    ];
                    for (k, truth) in truths.into_iter().enumerate() {
                        let range = e.ranges[k];
                        let slack = 1e-12 * (1.0 + truth.abs());
                        proptest::prop_assert!(
                            range.lo - slack <= truth && truth <= range.hi + slack,
                            "condition {k}: {truth} outside {range:?} at {x:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_bound_on_a_disc_is_sharp_on_the_axis_and_says_nothing_past_the_imaginary_axis() {
        // About −1 with radius 0.6 the steepest point is at angle arcsin 0.6.
        let on_axis = Cluster {
            centre: Complex::new(-1.0, 0.0),
            radius: 0.6,
            size: 2,
        };
        let e = on_axis.excess(0.5);
        assert!((e.lo - (0.8 - 0.5)).abs() < 1e-12, "{e:?}");
        assert!(e.hi >= 0.5);
        // A disc that crosses the imaginary axis has no positive bound.
        let crossing = Cluster {
            centre: Complex::new(-0.2, 1.0),
            radius: 0.5,
            size: 2,
        };
        assert!(crossing.excess(0.0).lo <= -1.0);
    }

    #[test]
    fn clusters_are_found_where_a_pair_turns_real_where_it_meets_a_real_root_and_where_two_pairs_meet()
     {
        let turning = [
            Complex::new(-1.0, 1e-3),
            Complex::new(-1.0, -1e-3),
            Complex::new(-0.5, 2.0),
            Complex::new(-0.5, -2.0),
        ];
        let guesses = cluster_guesses(&turning, None, 0.5);
        assert_eq!(guesses[0].centre, Complex::new(-1.0, 0.0));
        assert_eq!(guesses[0].size, 2);
        assert_eq!(guesses[0].singles, vec![Complex::new(-0.5, 2.0)]);
        // A real root among them: the three together, tightest first, the
        // other real root left single.
        let triple = [
            Complex::new(-1.0, 1e-3),
            Complex::new(-1.0, -1e-3),
            Complex::new(-1.0005, 0.0),
            Complex::new(-3.0, 0.0),
        ];
        let guesses = cluster_guesses(&triple, None, 0.5);
        let three = guesses.iter().find(|g| g.size == 3).expect("a triple");
        assert!((three.centre - Complex::new(-1.0005 / 3.0 - 2.0 / 3.0, 0.0)).norm() < 1e-12);
        assert_eq!(three.singles, vec![Complex::new(-3.0, 0.0)]);
        let meeting = [
            Complex::new(-0.3, 1.0),
            Complex::new(-0.3, -1.0),
            Complex::new(-0.31, 1.01),
            Complex::new(-0.31, -1.01),
        ];
        let guesses = cluster_guesses(&meeting, None, 0.2);
        assert_eq!(
            guesses.len(),
            1,
            "only the pair above the axis, no odd cluster off it"
        );
        assert_eq!(guesses[0].size, 2);
        assert!((guesses[0].centre - Complex::new(-0.305, 1.005)).norm() < 1e-12);
        assert!(guesses[0].singles.is_empty());
        // Roots far apart make no pair, nor does a pair no disc short of
        // the origin could hold.
        let apart = [
            Complex::new(-0.2, 1.0),
            Complex::new(-0.2, -1.0),
            Complex::new(-1.0, 3.0),
            Complex::new(-1.0, -3.0),
        ];
        assert!(cluster_guesses(&apart, None, 0.0).is_empty());
    }
}
