//! The k-method (V-g): harmonic motion p = i omega with an artificial structural damping g,
//! `[K (1 + i g) + i omega B - omega^2 (M + rho b^2 Q(k) / (2 k^2))] x = 0`.
//! At each k of a fine logarithmic grid over the table, `mu = omega^2 / (1 + i g)` are the
//! eigenvalues of `A(k)^-1 K` with `A = M + rho b^2 Q(k) / (2 k^2) - i B / omega` (B handled by
//! fixed-point iteration on omega). Roots are tracked over decreasing k (increasing V), and
//! each zero of g is refined with Brent's method on k. The flutter point is exact at g = 0.
//! A dynamic-pressure sweep (fixed V) refines the density at which the lowest onset velocity
//! equals V.

use super::*;

/// Number of k in the tracking grid.
pub const K_GRID: usize = 240;

struct KSolver<'a> {
    st: &'a Structure,
    interp: std::sync::Arc<Interpolant>,
    density: f64,
}

impl<'a> KSolver<'a> {
    /// Roots at k as pseudo-eigenvalues p = omega (g/2 + i), so that damping(p) = g.
    fn roots(&self, k: f64) -> Result<Vec<Root>> {
        let st = self.st;
        let n = st.m.nrows();
        let full = self.interp.eval(k);
        let q = square(&full, n);
        let base = cplx(&st.m) + q * C64::new(0.5 * self.density * st.reference_length * st.reference_length / (k * k), 0.0);
        let kc = st.k_complex();
        let solve = |a: &DMatrix<C64>| -> Result<Vec<(C64, DVector<C64>)>> {
            let lu = a.clone().lu();
            let ak = lu.solve(&kc).ok_or_else(|| Error::Numeric(format!("k-method: singular aero-inertia matrix at k = {k}")))?;
            let sch = schur::decompose(ak)?;
            let vecs = sch.eigenvectors();
            Ok(sch.eigenvalues().into_iter().enumerate().map(|(i, mu)| (mu, vecs.column(i).into_owned())).collect())
        };
        let to_root = |mu: C64, x: DVector<C64>| -> Option<Root> {
            if mu.norm() < 1e-12 * st.omega_scale * st.omega_scale {
                return None;
            }
            let lam = C64::new(1.0, 0.0) / mu;
            if !(lam.re > 0.0) {
                return None;
            }
            let w = 1.0 / lam.re.sqrt();
            let g = lam.im / lam.re;
            Some(Root { p: C64::new(0.5 * g * w, w), x })
        };
        let first = solve(&base)?;
        // omega enters through B (i B / omega) and the loop h(i omega): iterate it per root
        let iterate_omega = st.b.iter().any(|&x| x != 0.0) || st.control.is_some();
        // the loop at p = i omega: rho b^2 / (2 k^2) Q_c(k) h(i omega) shape^T
        let loop_term = |w: f64| -> DMatrix<C64> {
            match &st.control {
                None => DMatrix::zeros(n, n),
                Some(ctl) => {
                    let f = ctl.h(C64::new(0.0, w)) * (0.5 * self.density * st.reference_length * st.reference_length / (k * k));
                    ctl.loop_matrix(&full.column(ctl.surface).into_owned(), f)
                }
            }
        };
        let mut out = Vec::new();
        for (mu, x) in first {
            let mut r = match to_root(mu, x) {
                Some(r) => r,
                None => continue,
            };
            if iterate_omega {
                for _ in 0..30 {
                    let a = &base - cplx(&st.b) * C64::new(0.0, 1.0 / r.p.im) + loop_term(r.p.im);
                    let cand = solve(&a)?;
                    let best = cand
                        .into_iter()
                        .filter_map(|(m, x)| to_root(m, x))
                        .min_by(|a, b| (a.p - r.p).norm().partial_cmp(&(b.p - r.p).norm()).unwrap_or(std::cmp::Ordering::Equal));
                    match best {
                        Some(b) => {
                            let done = (b.p - r.p).norm() <= 1e-12 * r.p.norm();
                            r = b;
                            if done {
                                break;
                            }
                        }
                        None => break,
                    }
                }
            }
            out.push(r);
        }
        Ok(out)
    }
}

struct KSweep {
    grid: Vec<f64>,
    branches: Vec<Branch>,
    flutter: Vec<(f64, Root, CrossingKind, usize)>,
}

fn ksweep(ks: &KSolver, block: &AeroBlock) -> Result<KSweep> {
    let kt = &block.k;
    let k_lo = kt.iter().cloned().find(|&k| k > 0.0).unwrap_or(1e-3);
    let k_hi = kt[kt.len() - 1];
    // decreasing k = increasing V
    let grid: Vec<f64> = (0..K_GRID).map(|i| k_hi * (k_lo / k_hi).powf(i as f64 / (K_GRID - 1) as f64)).collect();
    let mut pts = Vec::with_capacity(grid.len());
    for &k in &grid {
        pts.push(ks.roots(k)?);
    }
    let branches = track(&pts, ks.st.omega_scale);
    let mut flutter = Vec::new();
    for (bi, br) in branches.iter().enumerate() {
        for j in 0..br.roots.len().saturating_sub(1) {
            let (ra, rb) = (&br.roots[j], &br.roots[j + 1]);
            let (ka, kb) = (grid[br.start + j], grid[br.start + j + 1]);
            let (ga, gb) = (damping(ra.p), damping(rb.p));
            let kind = match crossing_kind(ga, gb) {
                Some(k) => k,
                None => continue,
            };
            let pick = |k: f64| -> Result<Root> {
                let reference = if (k - ka).abs() < (kb - k).abs() { ra } else { rb };
                let pred = ra.p + (rb.p - ra.p) * ((k - ka) / (kb - ka));
                ks.roots(k)?
                    .into_iter()
                    .map(|r| (match_score(reference, pred, &r, ks.st.omega_scale), r))
                    .max_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal))
                    .map(|x| x.1)
                    .ok_or_else(|| Error::Numeric(format!("k-method: no root at k = {k}")))
            };
            let k = brent(|k| Ok(damping(pick(k)?.p)), ka, kb, ga, gb, REFINE_TOL)?;
            flutter.push((k, pick(k)?, kind, bi));
        }
    }
    Ok(KSweep { grid, branches, flutter })
}

fn point(st: &Structure, density: f64, k: f64, r: &Root, kind: CrossingKind, branch: usize) -> FlutterPoint {
    let w = r.p.im;
    let v = w * st.reference_length / k;
    FlutterPoint { velocity: v, density, dynamic_pressure: 0.5 * density * v * v, frequency: w, k, mode: dominant_mode(st, &r.x), kind, branch, p: C64::new(0.0, w), rigid_dominated: st.rigid_dominated(&r.x), shape: mode_shape(st, &r.x) }
}

/// Run the k-method for a sweep.
pub fn analyze(model: &Model, block: &AeroBlock, settings: &Settings) -> Result<Analysis> {
    let st = Structure::for_settings(model, settings)?;
    let sweep = &settings.sweep;
    let interp = block.interpolant(settings.spline);
    let n = model.n();
    let windows = full_windows(model, block);
    let params = sweep.values();
    let divergence = static_divergence(model, &st, &interp, sweep, &params)?;
    // the crossings, and in a velocity sweep the branches with each root's k
    let (branches, branch_params, flutter) = match sweep.kind {
        SweepKind::Velocity => {
            let ks = KSolver { st: &st, interp, density: sweep.density };
            let res = ksweep(&ks, block)?;
            let mut flutter: Vec<FlutterPoint> = res
                .flutter
                .iter()
                .map(|(k, r, kind, b)| point(&st, sweep.density, *k, r, *kind, *b))
                .filter(|f| f.velocity >= sweep.from * (1.0 - 1e-12) && f.velocity <= sweep.to * (1.0 + 1e-12))
                .collect();
            flutter.sort_by(|a, b| a.velocity.partial_cmp(&b.velocity).unwrap_or(std::cmp::Ordering::Equal));
            let branch_params = res
                .branches
                .iter()
                .map(|br| br.roots.iter().enumerate().map(|(j, r)| r.p.im * st.reference_length / res.grid[br.start + j]).collect())
                .collect();
            (res.branches, branch_params, flutter)
        }
        SweepKind::DynamicPressure => {
            let v = sweep.velocity;
            let lowest = |rho: f64| -> Result<Option<FlutterPoint>> {
                let ks = KSolver { st: &st, interp: interp.clone(), density: rho };
                let res = ksweep(&ks, block)?;
                Ok(res
                    .flutter
                    .iter()
                    .filter(|f| f.2 == CrossingKind::Onset)
                    .map(|(k, r, kind, b)| point(&st, rho, *k, r, *kind, *b))
                    .min_by(|a, b| a.velocity.partial_cmp(&b.velocity).unwrap_or(std::cmp::Ordering::Equal)))
            };
            let mut flutter = Vec::new();
            let h = |fp: &Option<FlutterPoint>| fp.as_ref().map(|f| f.velocity - v);
            let mut prev: Option<(f64, f64)> = None;
            for &q in params.iter().filter(|&&q| q > 0.0) {
                let rho = 2.0 * q / (v * v);
                let hv = h(&lowest(rho)?);
                if let (Some((qa, ha)), Some(hb)) = (prev, hv) {
                    if ha > 0.0 && hb <= 0.0 {
                        let qs = brent(|q| Ok(h(&lowest(2.0 * q / (v * v))?).unwrap_or(1.0)), qa, q, ha, hb, REFINE_TOL)?;
                        if let Some(f) = lowest(2.0 * qs / (v * v))? {
                            flutter.push(FlutterPoint { velocity: v, density: f.density, dynamic_pressure: qs, k: f.frequency * st.reference_length / v, ..f });
                        }
                        break;
                    }
                }
                prev = hv.map(|x| (q, x));
            }
            (vec![], vec![], flutter)
        }
    };
    Ok(Analysis {
        structural_damping: settings.structural_damping.clone(),
        hump_margin: settings.hump_margin,
        closed_loop: st.control.is_some(),
        method: Method::K,
        spline: settings.spline,
        mach: block.mach,
        mach_between: block.between,
        k_table: block.k.clone(),
        order: n,
        windows,
        sweep: sweep.clone(),
        params,
        branches,
        branch_params,
        flutter,
        divergence,
        root_divergence: vec![],
        notes: vec![],
        window_passes: 1,
        pade_range: None,
        exact_k: vec![],
        fit_info: None,
        unstable_start: None,
        set_aside: vec![],
    })
}
