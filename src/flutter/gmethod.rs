//! Chen's g-method (P. C. Chen, "Damping perturbation method for flutter solution: the
//! g-method", AIAA Journal 38(9), 2000; ZAERO's default): at a flight condition, the
//! aerodynamics about each harmonic k are expanded to first order in the damping,
//! Q(g + ik) = Q(ik) + g dQ/d(ik) = Q(ik) - i g dQ/dk, with p b / V = g + ik, so that at each
//! k the flutter equation is a quadratic eigenproblem in g,
//!
//! `(V/b)^2 M g^2 + [2ik (V/b)^2 M + (V/b) B + i q_D Q'(k)] g + [-(k V/b)^2 M + ik (V/b) B + K - q_D Q(ik)] = 0`.
//!
//! A root of the flutter equation is a k where one of its eigenvalues g is real: the sweep in
//! k (the table's k, each interval cut in [`G_STEPS`]) pairs each eigenvalue with its nearest at
//! the next k, and with its nearest in p (g shifted by -i dk), and every sign change of Im g is
//! refined by Brent's method on Im g of the one eigenvalue Newton's method follows (on the same
//! quadratic in p, [`GSystem::p_quadratic`]; of the full eigenproblem's nearest eigenvalue where
//! Newton strays); the root is p = (g + ik) V / b. At g = 0 the expansion is exact, so its
//! neutral roots (the flutter points) are the k-method's and p-k's; away from it the damping is
//! first-order accurate in g (Chen's comparisons with p-k: the same flutter points, damping close
//! to p-k's near g = 0 and more consistent than p-k's away from it). dQ/dk comes from the table's interpolant by a
//! central difference.
//!
//! Along a sweep the full sweep in k runs at its first point (and where a continuation fails or
//! two roots land on one): at the next points each root is continued from the last point's by
//! Newton's method and the secant method on Im g(k) = 0, and the roots that entered the table's
//! range of k since then (k = omega b / V crosses its ends as the speed moves) are sought by
//! sweeps of its end intervals, until the signed count of crossings of Im g through zero that
//! two eigenproblems at the table's ends give ([`GSystem::crossing_count`]) is made up.

use super::*;

/// Steps per interval of the table's k in the g-method's reduced-frequency sweep.
pub const G_STEPS: usize = 8;

/// Secant steps of a continued root before Brent's method takes over on the bracket of its
/// iterates (on a smooth Im g(k) the secant converges in four or five).
pub const SECANT_STEPS: usize = 8;

/// The g-method on the interpolated table.
#[derive(Clone)]
pub struct GSystem {
    /// Interpolant of the table.
    pub interp: std::sync::Arc<Interpolant>,
    /// The k of the sweep (positive, increasing).
    pub ks: Vec<f64>,
}

impl GSystem {
    /// On a block's table: the sweep over its positive k, each interval cut in [`G_STEPS`].
    pub fn new(block: &AeroBlock, spline: Spline) -> Result<GSystem> {
        let kt: Vec<f64> = block.k.iter().copied().filter(|&k| k > 0.0).collect();
        if kt.len() < 2 {
            return Err(Error::Settings("the g-method sweeps the table's positive k: it needs at least two".into()));
        }
        let mut ks = vec![kt[0]];
        for w in kt.windows(2) {
            for s in 1..=G_STEPS {
                ks.push(w[0] + (w[1] - w[0]) * s as f64 / G_STEPS as f64);
            }
        }
        Ok(GSystem { interp: block.interpolant(spline), ks })
    }

    /// Q(k) and dQ/dk (n x n) at k.
    fn aero(&self, st: &Structure, k: f64) -> (DMatrix<C64>, DMatrix<C64>) {
        let n = st.m.nrows();
        let q = square(&self.interp.eval(k), n);
        let h = 1e-5 * k.max(self.ks[0]);
        let dq = (square(&self.interp.eval(k + h), n) - square(&self.interp.eval((k - h).max(0.0)), n)) / C64::new(k + h - (k - h).max(0.0), 0.0);
        (q, dq)
    }

    /// The quadratic in g at k.
    fn quadratic(&self, st: &Structure, c: &Condition, k: f64) -> Quadratic {
        let s = c.velocity / st.reference_length;
        let qd = c.dynamic_pressure();
        let (q, dq) = self.aero(st, k);
        let (m, b) = (cplx(&st.m), cplx(&st.b));
        let i = C64::new(0.0, 1.0);
        Quadratic {
            m: &m * C64::new(s * s, 0.0),
            b: &m * (i * 2.0 * k * s * s) + &b * C64::new(s, 0.0) + &dq * (i * qd),
            k: &m * C64::new(-k * k * s * s, 0.0) + &b * (i * k * s) + st.k_complex() - q * C64::new(qd, 0.0),
        }
    }

    /// The same quadratic in p = (g + ik) V / b: `M p^2 + (B + i q_D b / V Q'(k)) p + K - q_D (Q(k) -
    /// k Q'(k))` (the quadratic in g over (V/b)^2), whose eigenvalues Newton's method follows: its
    /// tolerance is relative to the eigenvalue's size, and |p| >= k V / b at a root where g, the
    /// damping, vanishes at a flutter point.
    fn p_quadratic(&self, st: &Structure, c: &Condition, k: f64) -> Quadratic {
        let s = c.velocity / st.reference_length;
        let qd = c.dynamic_pressure();
        let (q, dq) = self.aero(st, k);
        Quadratic { m: cplx(&st.m), b: cplx(&st.b) + &dq * C64::new(0.0, qd / s), k: st.k_complex() - (q - &dq * C64::new(k, 0.0)) * C64::new(qd, 0.0) }
    }

    /// The eigenvalue g at k that Newton's method finds (on [`GSystem::p_quadratic`]) from the
    /// guess g0, with its eigenvector (v: the start and the normalization).
    fn newton_g(&self, st: &Structure, c: &Condition, k: f64, g0: C64, v: &DVector<C64>) -> Option<(C64, DVector<C64>)> {
        let s = c.velocity / st.reference_length;
        let i = C64::new(0.0, 1.0);
        crate::numeric::newton_root(&self.p_quadratic(st, c, k), (g0 + i * k) * s, v).map(|(p, x)| (p / s - i * k, x))
    }

    /// The eigenvalues g at k that can be a physical root's (|Re g| V / b within a hundred
    /// times the frequency scale).
    fn gs(&self, st: &Structure, c: &Condition, k: f64) -> Result<Vec<C64>> {
        let bound = 100.0 * st.omega_scale * st.reference_length / c.velocity;
        Ok(self.quadratic(st, c, k).eigenvalues()?.into_iter().filter(|g| g.re.is_finite() && g.im.is_finite() && g.re.abs() <= bound && g.im.abs() <= bound).collect())
    }
}

impl FlutterSystem for GSystem {
    /// The root continued from `from` (a root at a nearby condition, or a prediction: see
    /// [`GSystem::continue_root`]), without its direction.
    fn continued(&self, st: &Structure, c: &Condition, from: &Root) -> Option<Root> {
        self.continue_root(st, c, from).map(|(r, _)| r)
    }

    fn open_roots(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>) -> Result<Vec<Root>> {
        // (the registry keeps the g-method open loop: `Structure::for_settings` refuses the
        // closed loop)
        debug_assert!(st.control.is_none(), "the g-method runs open loop");
        // along a sweep: each root of the last point continued, and the roots that entered the
        // table's k range since then sought from its ends (see `complete`); the whole sweep in
        // k at the first point, and when a continuation fails or lands on another root
        if let Some(h) = hint.filter(|h| !h.is_empty()) {
            if let Some(mut r) = h.iter().map(|r| self.continue_root(st, c, r)).collect::<Option<Vec<(Root, i64)>>>() {
                r.sort_by(|a, b| a.0.p.im.total_cmp(&b.0.p.im));
                let distinct = r.windows(2).all(|w| (w[1].0.p - w[0].0.p).norm() > 1e-6 * (1.0 + w[1].0.p.norm()));
                if distinct {
                    if let Some(out) = self.complete(st, c, r)? {
                        return Ok(out);
                    }
                }
            }
        }
        self.sweep_roots(st, c)
    }

    fn state_form(&self) -> bool {
        false
    }
}

/// A crossing of Im g through zero at k with the sign of its direction: +1 where Im g falls
/// through zero as k rises, -1 where it rises.
type Crossing = (Root, i64);

impl GSystem {
    /// A root continued from `from` (a root at a nearby condition): the k where the eigenvalue
    /// g that Newton's method follows from it is real, by the secant method on Im g(k), inside
    /// the table's k, with the direction of its crossing (+1 where Im g falls with k: the sign of
    /// the last secant over a step of at least 1e-5 k, far above the noise of Im g); None when
    /// it does not settle there. Where the secant has not converged in [`SECANT_STEPS`] steps (Im g
    /// noisier than its tolerance: an interpolant whose dQ/dk is rough at that scale, as the
    /// NASTRAN-95 spline's central difference is), Brent's method closes the last bracket of the
    /// iterates to the full sweep's tolerance and test.
    fn continue_root(&self, st: &Structure, c: &Condition, from: &Root) -> Option<Crossing> {
        let s = c.velocity / st.reference_length;
        let (k0, k1) = (self.ks[0], self.ks[self.ks.len() - 1]);
        let mut k = (from.p.im / s).clamp(k0, k1);
        let g = C64::new(from.p.re / s, 0.0);
        let x = from.x.clone();
        let at = |k: f64, g: C64, x: &DVector<C64>| self.newton_g(st, c, k, g, x);
        let (mut ga, xa) = at(k, g, &x)?;
        let mut kb = (k * (1.0 + 1e-3)).min(k1);
        if kb == k {
            kb = k * (1.0 - 1e-3);
        }
        // (each step starts from the last p, which moves with the aerodynamics alone)
        let (mut gb, mut xb) = at(kb, ga - C64::new(0.0, kb - k), &xa)?;
        // the last iterates with Im g above and below zero
        let (mut above, mut below): (Option<(f64, f64)>, Option<(f64, f64)>) = (None, None);
        // the direction: the sign of the last secant's slope over a step of at least 1e-5 k (the
        // first is 1e-3 k), far above the noise of Im g
        let mut dir = 0;
        for (kk, gg) in [(k, ga), (kb, gb)] {
            if gg.im > 0.0 {
                above = Some((kk, gg.im));
            } else {
                below = Some((kk, gg.im));
            }
        }
        for step in 0..30 {
            if (gb.im - ga.im).abs() < 1e-300 {
                return None;
            }
            let slope = (gb.im - ga.im) / (kb - k);
            if (kb - k).abs() >= 1e-5 * kb || dir == 0 {
                dir = if slope < 0.0 { 1 } else { -1 };
            }
            let kn = kb - gb.im / slope;
            if !(kn >= k0 * (1.0 - 1e-9) && kn <= k1 * (1.0 + 1e-9)) {
                return None;
            }
            (k, ga) = (kb, gb);
            let (gn, xn) = at(kn, gb - C64::new(0.0, kn - kb), &xb)?;
            kb = kn;
            gb = gn;
            xb = xn;
            if gb.im.abs() <= 1e-10 * (gb.norm() + kb) && (kb - k).abs() <= 1e-10 * kb {
                return Some((Root { p: C64::new(gb.re * s, kb * s), x: xb }, dir));
            }
            if gb.im > 0.0 {
                above = Some((kb, gb.im));
            } else {
                below = Some((kb, gb.im));
            }
            if let (true, Some((ka, fa)), Some((kz, fz))) = (step + 1 >= SECANT_STEPS, above, below) {
                // Brent's method on the bracket, Newton's method from the last iterate
                let (g0, x0) = (gb, xb.clone());
                let im = |kt: f64| at(kt, g0 - C64::new(0.0, kt - kb), &x0).map(|(g, _)| g.im).ok_or_else(|| Error::Numeric("g-method: Newton's method did not converge".into()));
                let kt = brent(im, ka, kz, fa, fz, 1e-10).ok()?;
                let (g, x) = at(kt, g0 - C64::new(0.0, kt - kb), &x0)?;
                return (g.im.abs() <= 1e-6 * (g.norm() + kt)).then_some((Root { p: C64::new(g.re * s, kt * s), x }, dir));
            }
        }
        None
    }

    /// The signed number of crossings of Im g through zero over the table's k: over every
    /// eigenvalue branch g(k), the falling crossings less the rising ones. Each branch contributes
    /// [Im g > 0 at the first k] - [Im g > 0 at the last], so the sum is the number of eigenvalues
    /// (of those [`GSystem::gs`] keeps) above the real axis at the first k less that at the last:
    /// two eigenproblems, whatever the pairing of the eigenvalues in between.
    fn crossing_count(&self, st: &Structure, c: &Condition) -> Result<i64> {
        let above = |k: f64| -> Result<i64> { Ok(self.gs(st, c, k)?.iter().filter(|g| g.im > 0.0).count() as i64) };
        Ok(above(self.ks[0])? - above(self.ks[self.ks.len() - 1])?)
    }

    /// The roots continued from the last point (sorted by frequency, distinct), completed: when
    /// their signed count (see [`GSystem::crossing_count`]) falls short of the crossings over the
    /// table's k, the missing roots entered its range since the last point (through its ends,
    /// as the speed moves a root's k = omega b / V across them), and the sweep in k runs one table
    /// interval at a time from the ends inwards, alternately from the top and the bottom, until
    /// the count is made up; the roots it finds that are not continued ones join them. A pair of
    /// roots born together inside the range (a fold of Im g, one falling and one rising crossing)
    /// leaves the count as it was and is found only by a full sweep (which may not run again). None, for the full sweep,
    /// when the continued roots count more than the crossings (one left the range unseen);
    /// when the partial sweeps reach across the whole range without making up the count, their
    /// roots alone (the full sweep's, interval by interval).
    fn complete(&self, st: &Structure, c: &Condition, mut roots: Vec<Crossing>) -> Result<Option<Vec<Root>>> {
        let want = self.crossing_count(st, c)?;
        let mut have: i64 = roots.iter().map(|r| r.1).sum();
        if have > want {
            return Ok(None);
        }
        let same = |a: &Root, b: &Root| (a.p - b.p).norm() <= 1e-6 * (1.0 + a.p.norm());
        let (mut lo, mut hi) = (0, self.ks.len() - 1);
        let mut swept: Vec<Crossing> = vec![];
        let mut from_top = true;
        while have < want && lo < hi {
            let (a, b) = if from_top { (hi.saturating_sub(G_STEPS).max(lo), hi) } else { (lo, (lo + G_STEPS).min(hi)) };
            let mut found = self.sweep_range(st, c, a, b, &swept)?;
            for f in &found {
                if !roots.iter().any(|r| same(&r.0, &f.0)) {
                    have += f.1;
                    roots.push(f.clone());
                }
            }
            swept.append(&mut found);
            if from_top {
                hi = a;
            } else {
                lo = b;
            }
            from_top = !from_top;
        }
        let mut out: Vec<Root> = if have == want { roots.into_iter().map(|r| r.0).collect() } else { swept.into_iter().map(|r| r.0).collect() };
        out.sort_by(|a, b| a.p.im.total_cmp(&b.p.im));
        Ok(Some(out))
    }

    /// Every root at a condition: the sweep over the table's k ([`GSystem::sweep_range`] over all
    /// of it).
    fn sweep_roots(&self, st: &Structure, c: &Condition) -> Result<Vec<Root>> {
        let mut roots: Vec<Root> = self.sweep_range(st, c, 0, self.ks.len() - 1, &[])?.into_iter().map(|r| r.0).collect();
        roots.sort_by(|a, b| a.p.im.total_cmp(&b.p.im));
        Ok(roots)
    }

    /// The crossings of the sweep over `ks[a..=b]` (those not in `known`, a root found twice,
    /// from both sides of a pairing or in two sweeps of neighbouring ranges, once): each sign
    /// change of Im g of an eigenvalue paired with its nearest at the next k (in g, and in p),
    /// with the sign of its direction, refined by
    /// Brent's method on Im g of the eigenvalue Newton's method follows from the interval's
    /// first end (see [`GSystem::refine`]), or, where it strays, on Im g of the eigenvalue of
    /// the full eigenproblem nearest the line between the pair.
    fn sweep_range(&self, st: &Structure, c: &Condition, a: usize, b: usize, known: &[Crossing]) -> Result<Vec<Crossing>> {
        let s = c.velocity / st.reference_length;
        let mut roots: Vec<Crossing> = vec![];
        let mut prev = self.gs(st, c, self.ks[a])?;
        for w in self.ks[a..=b].windows(2) {
            let (ka, kb) = (w[0], w[1]);
            let next = self.gs(st, c, kb)?;
            // each eigenvalue paired with its nearest at the next k, and with the nearest to it
            // shifted by -i (kb - ka) (the nearest in p = (g + ik) V / b, which moves with the
            // aerodynamics alone: where the eigenvalues lie closer together than the step in k,
            // the nearest in g is another's)
            let nearest = |t: C64| next.iter().copied().min_by(|x, y| (*x - t).norm().total_cmp(&(*y - t).norm()));
            for &ga in &prev {
                let Some(g1) = nearest(ga) else { continue };
                let g2 = nearest(ga - C64::new(0.0, kb - ka)).filter(|&g| g != g1);
                for gb in std::iter::once(g1).chain(g2) {
                    if (ga.im > 0.0) == (gb.im > 0.0) || ga.im == 0.0 {
                        continue;
                    }
                    let (k, g, x) = match self.refine(st, c, (ka, ga), (kb, gb)) {
                        Some(r) => r,
                        None => {
                            // Im g of the eigenvalue nearest the line between the pair, refined in k
                            let near = |k: f64| -> Result<C64> {
                                let t = (k - ka) / (kb - ka);
                                let guess = ga + (gb - ga) * t;
                                self.gs(st, c, k)?
                                    .into_iter()
                                    .min_by(|x, y| (*x - guess).norm().total_cmp(&(*y - guess).norm()))
                                    .ok_or_else(|| Error::Numeric(format!("g-method: no eigenvalue at k = {k}")))
                            };
                            let k = brent(|k| Ok(near(k)?.im), ka, kb, ga.im, gb.im, 1e-10)?;
                            let g = near(k)?;
                            // (a sign change between two eigenvalues the pairing confused is no
                            // crossing: Im g must vanish there)
                            if g.im.abs() > 1e-6 * (g.norm() + k) {
                                continue;
                            }
                            (k, g, self.quadratic(st, c, k).eigenvector(C64::new(g.re, 0.0)))
                        }
                    };
                    let p = C64::new(g.re * s, k * s);
                    if roots.iter().chain(known).any(|r| (r.0.p - p).norm() <= 1e-8 * (1.0 + p.norm())) {
                        continue;
                    }
                    roots.push((Root { p, x }, if ga.im > 0.0 { 1 } else { -1 }));
                }
            }
            prev = next;
        }
        Ok(roots)
    }

    /// The crossing of Im g through zero between (ka, ga) and (kb, gb), eigenvalues paired across
    /// a step of the sweep: Brent's method on Im g(k) of the eigenvalue Newton's method finds from
    /// the line between the pair (with the eigenvector at ka for its start and normalization),
    /// to the full sweep's tolerance; the k, g and eigenvector. None when Newton's method strays
    /// (an eigenvalue farther from the line than the pair lie apart, or none) or Im g does not
    /// vanish at the end (a sign change between two eigenvalues the pairing confused).
    fn refine(&self, st: &Structure, c: &Condition, (ka, ga): (f64, C64), (kb, gb): (f64, C64)) -> Option<(f64, C64, DVector<C64>)> {
        let v = self.quadratic(st, c, ka).eigenvector(ga);
        let reach = (gb - ga).norm();
        let at = |k: f64| -> Option<(C64, DVector<C64>)> {
            let guess = ga + (gb - ga) * ((k - ka) / (kb - ka));
            self.newton_g(st, c, k, guess, &v).filter(|(g, _)| (*g - guess).norm() <= reach)
        };
        let k = brent(|k| at(k).map(|(g, _)| g.im).ok_or_else(|| Error::Numeric("g-method: Newton's method strayed".into())), ka, kb, ga.im, gb.im, 1e-10).ok()?;
        let (g, x) = at(k)?;
        (g.im.abs() <= 1e-6 * (g.norm() + k)).then_some((k, g, x))
    }
}
