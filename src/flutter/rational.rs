//! The rational fits' analysis: the fit-range rule and the iteration of the exact points.

use super::*;

/// Multiple of the flutter reduced frequency that the default Padé fit range reaches.
pub const PADE_RANGE_KF: f64 = 5.0;

/// The default Padé fit range of an analysis: [`pade_range_rule`] with the flutter k of the
/// non-Padé method with automatic windows under the same settings.
pub fn default_pade_range(model: &Model, block: &AeroBlock, settings: &Settings) -> Window {
    pade_range_rule(model, block, &settings.sweep, range_lags(settings.method), auto_flutter_k(model, settings))
}

/// The flutter k of the non-Padé method with automatic windows under the same settings (None
/// without a flutter point).
pub fn auto_flutter_k(model: &Model, settings: &Settings) -> Option<f64> {
    let mut s = settings.clone();
    s.method = Method::NonPade;
    s.windows = Windows::Auto;
    analyze(model, &s).ok().and_then(|a| a.flutter_point().map(|f| f.k))
}

/// The Padé fit range rule `[k_0, k_hi]`: from the table's first k to the first tabular k at
/// or above [`PADE_RANGE_KF`] times the flutter k `kf` (without a flutter point, the largest
/// elastic natural frequency at the sweep's reference velocity, `omega_max b / V_top`),
/// widened upward until it holds at least `3 + n_L` tabular k (twice as many equations per
/// entry as unknowns).
pub fn pade_range_rule(model: &Model, block: &AeroBlock, sweep: &Sweep, nl: usize, kf: Option<f64>) -> Window {
    let kt = &block.k;
    let nk = kt.len();
    let khi = match kf {
        Some(k) => PADE_RANGE_KF * k,
        None => {
            let omega = model.natural_frequencies();
            let wmax = (0..model.n()).filter(|&i| model.modes[i].kind == ModeKind::Structural).map(|i| omega[i]).fold(0.0, f64::max);
            wmax * model.reference_length / sweep.reference_velocity()
        }
    };
    let b = kt.iter().position(|&k| k >= khi * (1.0 - 1e-12)).unwrap_or(nk - 1);
    (kt[0], kt[b.max((3 + nl).min(nk) - 1)])
}

/// The number of lag terms the fit-range rule counts for a method: n_L for Padé; for the
/// minimum-state fit the Padé n_L = 4 range (the range Padé is the reference on), so both share
/// one range; 2 otherwise.
pub fn range_lags(method: Method) -> usize {
    if method.is(&methods::PADE) {
        method.param()
    } else if method.is(&methods::MIN_STATE) {
        4
    } else {
        2
    }
}

/// The Padé or minimum-state system of the settings' method on a fit range, passing through
/// the exact points (none: plain weighted least squares).
pub fn rational_system(model: &Model, block: &AeroBlock, settings: &Settings, range: Window, exact: &[fit::ExactPoint]) -> Result<System> {
    let (m, n) = (settings.method, settings.method.param());
    if m.is(&methods::PADE) {
        Ok(System::Pade { fit: fit::pade_points(model, block, n, settings.lags.as_deref(), Some(range), exact)? })
    } else if m.is(&methods::MIN_STATE) {
        Ok(System::MinState { fit: fit::minstate::minstate_points(model, block, n, settings.lags.as_deref(), Some(range), exact)? })
    } else {
        Err(Error::Settings(format!("{} is not a rational fit", m.name())))
    }
}

/// The first exact point of a rational analysis: the automatic non-Padé flutter k `kf`, when
/// the settings ask for exact points and it lies inside the fit range.
pub fn exact_start(settings: &Settings, kf: Option<f64>, range: Window) -> Vec<f64> {
    match (settings.pade_exact, kf) {
        (true, Some(k)) if k >= range.0 && k <= range.1 => vec![k],
        _ => vec![],
    }
}

/// The exact point at `k` (None without one): [`exact_points`] for one reduced frequency (the
/// automatic windows' non-Padé fit).
pub fn exact_point(block: &AeroBlock, spline: Spline, k: Option<f64>) -> Option<fit::ExactPoint> {
    exact_points(block, spline, &[k?]).pop()
}

/// The exact points at reduced frequencies `ks`: the table there, interpolated as p-k
/// interpolates it (`spline`).
pub fn exact_points(block: &AeroBlock, spline: Spline, ks: &[f64]) -> Vec<fit::ExactPoint> {
    if ks.is_empty() {
        return vec![];
    }
    let interp = block.interpolant(spline);
    ks.iter().map(|&k| (k, interp.eval(k))).collect()
}

/// At most this many exact points in a rational fit (see [`rational_analysis`]).
pub const EXACT_POINTS: usize = 3;

/// At most this many fits and sweeps in a rational analysis.
pub const RATIONAL_PASSES: usize = 6;

/// A Padé or minimum-state analysis. The fit range is the settings' or the default rule's
/// ([`pade_range_rule`] with `kf`, the flutter k of the automatic non-Padé analysis). With
/// `settings.pade_exact` the fit passes through the table at the flutter k: at a flutter point
/// Re p = 0, so the state-space equation meets the table only at s = i k_F, and a fit exact
/// there gives the table's own flutter point whatever its error elsewhere. The exact points are
/// found by iteration: pass 1 is exact at `kf`; after each pass, the exact point within 10 % of
/// the pass's flutter k moves onto it (the same root, its k refined), and a flutter k farther
/// from every exact point (another root crossing where the fit is poor) takes the place of the
/// start if no pass has confirmed it, or else gets a point of its own, up to [`EXACT_POINTS`]
/// and never more equations than the fit's coefficients per entry (n_L = 1: two points); a pass
/// that fails leaves the last one that worked; the iteration stops when the flutter k is exact to a relative
/// 1e-6, or after [`RATIONAL_PASSES`] passes. The flutter point is thus the method's own, not
/// `kf`'s: `kf` only starts the iteration. The exact points are interpolated from the table as p-k does (the settings'
/// spline).
pub fn rational_analysis(model: &Model, block: &AeroBlock, st: &Structure, settings: &Settings, kf: Option<f64>) -> Result<Analysis> {
    let mut range = settings.pade_range.unwrap_or_else(|| pade_range_rule(model, block, &settings.sweep, range_lags(settings.method), kf));
    // the default range widened once to the method's own flutter k when that lies above it
    let mut widened = settings.pade_range.is_some();
    let w = full_windows(model, block);
    let mut exact = exact_start(settings, kf, range);
    // an exact point is two equations per entry: at most as many as the fit's coefficients
    // per entry (n_L = 1: two points, which then fix the fit by themselves)
    let unknowns = 3 + settings.method.param();
    let cap = EXACT_POINTS.min(unknowns / 2).max(1);
    // a point is confirmed once it sits at one of this method's own flutter k (the start, kf,
    // is the non-Padé method's)
    let mut confirmed = vec![false; exact.len()];
    let mut pass = 1;
    let mut last: Option<Analysis> = None;
    loop {
        let sys = rational_system(model, block, settings, range, &exact_points(block, settings.spline, &exact));
        // a later pass that fails (a fit or a sweep) leaves the last pass that worked
        let an = sys.and_then(|sys| run_sweep(model, block, st, &sys, settings, w.clone(), pass));
        let mut an = match (an, last.take()) {
            (Ok(a), _) => a,
            (Err(e), None) => return Err(e),
            (Err(_), Some(prev)) => return Ok(prev),
        };
        an.exact_k = exact.clone();
        // a flutter point above the default range is an extrapolation of the fit: the range
        // takes the rule at that k ([`pade_range_rule`]) and the pass runs again, once; an onset
        // the wider fit does not confirm goes, one it confirms stays
        if let (Some(f), false) = (an.flutter_point(), widened) {
            widened = true;
            let wider = (f.k > range.1 * (1.0 + 1e-9)).then(|| pade_range_rule(model, block, &settings.sweep, range_lags(settings.method), Some(f.k)).1);
            if let Some(top) = wider.filter(|&top| top > range.1) {
                range = (range.0, top);
                exact.retain(|&k| k >= range.0 && k <= range.1);
                last = Some(an);
                pass += 1;
                continue;
            }
        }
        let next = an.flutter_point().map(|f| f.k).filter(|&k| k >= range.0 && k <= range.1);
        let (Some(k), true) = (next, settings.pade_exact) else { return Ok(an) };
        if pass >= RATIONAL_PASSES {
            return Ok(an);
        }
        // the exact point nearest to the new flutter k moves onto it when it is within 10 %
        // (the same root, its k refined); a flutter k farther from every exact point is another
        // root's: it takes the place of a point no pass has confirmed (the start), or gets a
        // point of its own while there is room
        let near = (0..exact.len()).min_by(|&a, &b| (exact[a] - k).abs().partial_cmp(&(exact[b] - k).abs()).unwrap_or(std::cmp::Ordering::Equal));
        match near {
            Some(i) if (exact[i] - k).abs() <= 0.1 * k => {
                if (exact[i] - k).abs() <= 1e-6 * k {
                    return Ok(an);
                }
                exact[i] = k;
                confirmed[i] = true;
            }
            _ => match confirmed.iter().position(|c| !c) {
                Some(i) => {
                    exact[i] = k;
                    confirmed[i] = true;
                }
                None if exact.len() < cap => {
                    exact.push(k);
                    confirmed.push(true);
                }
                None => return Ok(an),
            },
        }
        last = Some(an);
        pass += 1;
    }
}
