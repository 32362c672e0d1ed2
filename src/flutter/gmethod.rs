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
//! the next k, and every sign change of Im g is refined by Brent's method; the root is
//! p = (g + ik) V / b. At g = 0 the expansion is exact, so its neutral roots (the flutter points)
//! are the k-method's and p-k's; away from it the damping is first-order accurate in g (Chen's
//! comparisons with p-k: the same flutter points, damping close to p-k's near g = 0 and
//! more consistent than p-k's away from it). dQ/dk comes from the table's interpolant by a
//! central difference.

use super::*;

/// Steps per interval of the table's k in the g-method's reduced-frequency sweep.
pub const G_STEPS: usize = 8;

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

    /// The quadratic in g at k.
    fn quadratic(&self, st: &Structure, c: &Condition, k: f64) -> Quadratic {
        let n = st.m.nrows();
        let s = c.velocity / st.reference_length;
        let qd = c.dynamic_pressure();
        let q = square(&self.interp.eval(k), n);
        let h = 1e-5 * k.max(self.ks[0]);
        let dq = (square(&self.interp.eval(k + h), n) - square(&self.interp.eval((k - h).max(0.0)), n)) / C64::new(k + h - (k - h).max(0.0), 0.0);
        let (m, b) = (cplx(&st.m), cplx(&st.b));
        let i = C64::new(0.0, 1.0);
        Quadratic {
            m: &m * C64::new(s * s, 0.0),
            b: &m * (i * 2.0 * k * s * s) + &b * C64::new(s, 0.0) + &dq * (i * qd),
            k: &m * C64::new(-k * k * s * s, 0.0) + &b * (i * k * s) + st.k_complex() - q * C64::new(qd, 0.0),
        }
    }

    /// The eigenvalues g at k that can be a physical root's (|Re g| V / b within a hundred
    /// times the frequency scale).
    fn gs(&self, st: &Structure, c: &Condition, k: f64) -> Result<Vec<C64>> {
        let bound = 100.0 * st.omega_scale * st.reference_length / c.velocity;
        Ok(self.quadratic(st, c, k).eigenvalues()?.into_iter().filter(|g| g.re.is_finite() && g.im.is_finite() && g.re.abs() <= bound && g.im.abs() <= bound).collect())
    }
}

impl FlutterSystem for GSystem {
    fn open_roots(&self, st: &Structure, c: &Condition, hint: Option<&[Root]>) -> Result<Vec<Root>> {
        if st.control.is_some() {
            return Err(Error::Settings("the g-method runs open loop here: the closed loop is p-k's, the k-method's or a state-space method's".into()));
        }
        // along a sweep: each root of the last point continued; the sweep in k when one fails,
        // or when the last point had fewer roots than the rows whose in-vacuo k lies inside the
        // table (a root entering the table's k range as the speed rises)
        let kmax = self.ks[self.ks.len() - 1];
        let inside = (0..st.m.nrows()).filter(|&i| !st.zero_frequency(i) && st.omega[i] * st.reference_length / c.velocity <= kmax).count();
        if let Some(h) = hint.filter(|h| !h.is_empty() && h.len() >= inside) {
            if let Some(r) = h.iter().map(|r| self.continue_root(st, c, r)).collect::<Option<Vec<Root>>>() {
                let mut r = r;
                r.sort_by(|a, b| a.p.im.total_cmp(&b.p.im));
                let distinct = r.windows(2).all(|w| (w[1].p - w[0].p).norm() > 1e-6 * (1.0 + w[1].p.norm()));
                if distinct {
                    return Ok(r);
                }
            }
        }
        self.sweep_roots(st, c)
    }

    fn state_form(&self) -> bool {
        false
    }
}

impl GSystem {
    /// A root continued from `from` (a root at a nearby condition): the k where the eigenvalue
    /// g that Newton's method follows from it is real, by the secant method on Im g(k), inside
    /// the table's k; None when it does not settle there.
    fn continue_root(&self, st: &Structure, c: &Condition, from: &Root) -> Option<Root> {
        let s = c.velocity / st.reference_length;
        let (k0, k1) = (self.ks[0], self.ks[self.ks.len() - 1]);
        let mut k = (from.p.im / s).clamp(k0, k1);
        let g = C64::new(from.p.re / s, 0.0);
        let x = from.x.clone();
        let at = |k: f64, g: C64, x: &DVector<C64>| crate::numeric::newton_root(&self.quadratic(st, c, k), g, x);
        let (mut ga, xa) = at(k, g, &x)?;
        let mut kb = (k * (1.0 + 1e-3)).min(k1);
        if kb == k {
            kb = k * (1.0 - 1e-3);
        }
        let (mut gb, mut xb) = at(kb, ga, &xa)?;
        for _ in 0..30 {
            if (gb.im - ga.im).abs() < 1e-300 {
                return None;
            }
            let kn = kb - gb.im * (kb - k) / (gb.im - ga.im);
            if !(kn >= k0 * (1.0 - 1e-9) && kn <= k1 * (1.0 + 1e-9)) {
                return None;
            }
            (k, ga) = (kb, gb);
            let (gn, xn) = at(kn, gb, &xb)?;
            kb = kn;
            gb = gn;
            xb = xn;
            if gb.im.abs() <= 1e-10 * (gb.norm() + kb) && (kb - k).abs() <= 1e-10 * kb {
                return Some(Root { p: C64::new(gb.re * s, kb * s), x: xb });
            }
        }
        None
    }

    /// Every root at a condition: the sweep over the table's k, each sign change of Im g of an
    /// eigenvalue (paired with its nearest at the next k) refined by Brent's method.
    fn sweep_roots(&self, st: &Structure, c: &Condition) -> Result<Vec<Root>> {
        let s = c.velocity / st.reference_length;
        let mut roots: Vec<Root> = vec![];
        let mut prev = self.gs(st, c, self.ks[0])?;
        for w in self.ks.windows(2) {
            let (ka, kb) = (w[0], w[1]);
            let next = self.gs(st, c, kb)?;
            // each eigenvalue paired with its nearest at the next k
            for &ga in &prev {
                let Some(&gb) = next.iter().min_by(|x, y| (**x - ga).norm().total_cmp(&(**y - ga).norm())) else { continue };
                if (ga.im > 0.0) == (gb.im > 0.0) || ga.im == 0.0 {
                    continue;
                }
                // Im g of the eigenvalue nearest the line between the pair, refined in k
                let near = |k: f64| -> Result<C64> {
                    let t = (k - ka) / (kb - ka);
                    let guess = ga + (gb - ga) * t;
                    self.gs(st, c, k)?.into_iter().min_by(|x, y| (*x - guess).norm().total_cmp(&(*y - guess).norm())).ok_or_else(|| Error::Numeric(format!("g-method: no eigenvalue at k = {k}")))
                };
                let k = brent(|k| Ok(near(k)?.im), ka, kb, ga.im, gb.im, 1e-10)?;
                let g = near(k)?;
                // (a sign change between two eigenvalues the pairing confused is no crossing:
                // Im g must vanish there)
                if g.im.abs() > 1e-6 * (g.norm() + k) {
                    continue;
                }
                let p = C64::new(g.re * s, k * s);
                // (a root found twice, from both sides of a pairing, once)
                if roots.iter().any(|r| (r.p - p).norm() <= 1e-8 * (1.0 + p.norm())) {
                    continue;
                }
                let x = self.quadratic(st, c, k).eigenvector(C64::new(g.re, 0.0));
                roots.push(Root { p, x });
            }
            prev = next;
        }
        roots.sort_by(|a, b| a.p.im.total_cmp(&b.p.im));
        Ok(roots)
    }
}
