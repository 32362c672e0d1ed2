//! The window rules of the non-Padé methods: full, the seed's, and the automatic rule that
//! follows the flutter root, with its iteration.

use super::*;

/// Full-table windows.
pub fn full_windows(model: &Model, block: &AeroBlock) -> Vec<Window> {
    let w = (block.k[0], block.k[block.k.len() - 1]);
    vec![w; model.n()]
}

/// The seed's window rule at a reference velocity: the window of elastic row i spans the
/// natural frequencies of the two elastic modes below and the two above it (five modes,
/// shifted inward near the ends of the frequency list; all elastic modes when there are fewer
/// than five), converted to k = omega b / V_ref and snapped outward to tabular k. A window
/// with fewer than 3 tabular k grows by one tabular k at a time, upward first. Rigid rows take
/// the window of the lowest elastic mode.
pub fn seed_windows(model: &Model, block: &AeroBlock, vref: f64) -> Vec<Window> {
    let n = model.n();
    let omega = model.natural_frequencies();
    let mut elastic: Vec<usize> = (0..n).filter(|&i| model.modes[i].kind == ModeKind::Structural && omega[i] > 0.0).collect();
    elastic.sort_by(|&a, &b| omega[a].partial_cmp(&omega[b]).unwrap_or(std::cmp::Ordering::Equal));
    let kt = &block.k;
    let nk = kt.len();
    let full = (kt[0], kt[nk - 1]);
    if elastic.is_empty() || !(vref > 0.0) {
        return vec![full; n];
    }
    let e = elastic.len();
    let win_for = |pos: usize| -> Window {
        let span = 5.min(e);
        let lo = pos.saturating_sub(2).min(e - span);
        let hi = lo + span - 1;
        let klo = omega[elastic[lo]] * model.reference_length / vref;
        let khi = omega[elastic[hi]] * model.reference_length / vref;
        let mut a = kt.iter().rposition(|&k| k <= klo * (1.0 + 1e-12)).unwrap_or(0);
        let mut b = kt.iter().position(|&k| k >= khi * (1.0 - 1e-12)).unwrap_or(nk - 1);
        let mut up = true;
        while b - a + 1 < 3 {
            if (up && b + 1 < nk) || a == 0 {
                b += 1;
            } else {
                a -= 1;
            }
            up = !up;
        }
        (kt[a], kt[b])
    };
    let mut out = vec![full; n];
    for (pos, &i) in elastic.iter().enumerate() {
        out[i] = win_for(pos);
    }
    let lowest = win_for(0);
    for i in 0..n {
        if model.modes[i].kind == ModeKind::Rigid || !(omega[i] > 0.0) {
            out[i] = lowest;
        }
    }
    out
}

/// The first pass of the automatic windows sweeps every this many sweep points (see
/// [`auto_analysis`]).
pub const FIRST_PASS_STRIDE: usize = 3;

/// At most this many passes of the root-following window rule.
pub const AUTO_PASSES: usize = 12;

/// The root-following window rule, iterated to the flutter point ([`Windows::Auto`]).
///
/// At the flutter point every row's equation is evaluated at the flutter root, `s = i k_F`,
/// and nowhere else: the flutter point is exact when every row's fit is exact at k_F. So the
/// rule puts every row's window tightly around the flutter root's k.
///
/// Pass 1 fits the seed's windows ([`seed_windows`]) at the top of a velocity sweep (the
/// sweep's velocity for a dynamic-pressure sweep) and sweeps. Every later pass takes its
/// windows from the roots of the previous pass ([`root_windows`]): at the previous pass's
/// flutter point, every row gets the tight window around the flutter root's k; with no flutter
/// point, the same around a root already unstable at the start, else around the root nearest
/// to flutter anywhere in the sweep ([`most_critical_root`]: the largest g), else each row the
/// tight window around the k of its own root (the root it takes the largest share in) at the
/// end of the sweep. After a pass with a flutter point every row's fit also passes through the
/// table at its k (the exact point, [`auto_exact_k`]), iterated with the windows. Passes stop
/// when the windows and the exact point stop changing, at most [`AUTO_PASSES`]; the result is
/// the last pass.
pub(crate) fn auto_analysis(model: &Model, block: &AeroBlock, st: &Structure, settings: &Settings) -> Result<Analysis> {
    let an = auto_passes(model, block, st, settings, &[])?;
    if an.flutter_point().is_some() {
        return Ok(an);
    }
    // no flutter point, and the passes settled on a root already unstable at the sweep's start
    // (its flutter lies below the range): the windows tight there judge that root, but a
    // flutter point inside the range (another root's onset) lies where their fit extrapolates.
    // The passes run again without the start's root; a flutter point inside its own windows is
    // the result, and the start's roots, matched by their first root, stay flagged.
    let starts = unstable_at_start(&an, st, &an.windows);
    if starts.is_empty() {
        return Ok(an);
    }
    // (the rows that dominate those roots: their onsets outside their windows are that root's
    // instability seen through a fit tight elsewhere)
    let exclude: Vec<usize> = starts.iter().map(|&b| dominant_mode(st, &an.branches[b].roots[0].x)).collect();
    let Ok(mut other) = auto_passes(model, block, st, settings, &exclude) else { return Ok(an) };
    if !self_consistent(&other) {
        return Ok(an);
    }
    let mut flagged = Vec::new();
    for &b in &starts {
        let p = an.branches[b].roots[0].p;
        let near = other.branches.iter().enumerate().filter(|(_, br)| br.start == 0 && !br.roots.is_empty()).min_by(|x, y| (x.1.roots[0].p - p).norm().partial_cmp(&(y.1.roots[0].p - p).norm()).unwrap_or(std::cmp::Ordering::Equal));
        if let Some((i, _)) = near {
            if !flagged.contains(&i) {
                flagged.push(i);
            }
        }
    }
    let k0: Vec<String> = starts.iter().map(|&b| format!("{:.4}", an.branches[b].roots[0].p.im * st.reference_length / an.sweep.condition(an.sweep.from).velocity)).collect();
    other.notes.push(format!(
        "automatic windows: {} root(s) already unstable at the sweep's start, judged by a pass with every window tight at their k there (k = {}); the flutter point and the other roots come from the passes tight at the flutter k, where the fit of those roots at the start extrapolates",
        starts.len(),
        k0.join(", ")
    ));
    other.unstable_start = Some(flagged);
    Ok(other)
}

/// The passes of [`auto_analysis`]. With rows in `exclude` (those of roots already unstable at
/// the start, judged by earlier passes) such a root does not place the windows, and onsets on
/// those rows outside their windows are left out (named in the notes).
///
/// A pass after one whose flutter point lies inside its own fit is local: the windows and the
/// exact point move to that flutter root's k, which moves the flutter point but not, as a rule,
/// the root that flutters, so the pass follows that root alone from the sweep interval where it
/// crossed ([`local_onset`]: a few Newton solves and Brent's refinement instead of the whole
/// sweep). Only the pass whose windows and exact point settle is swept in full, and its flutter
/// point is the result only when it is the local passes' (the lowest onset of every root is then
/// the one they followed); otherwise the passes go on from that sweep, all of them full.
fn auto_passes(model: &Model, block: &AeroBlock, st: &Structure, settings: &Settings, exclude: &[usize]) -> Result<Analysis> {
    let ignore_start = !exclude.is_empty();
    let sw = &settings.sweep;
    let mut w = seed_windows(model, block, sw.reference_velocity());
    let mut sys = build_system(model, block, settings, &w)?;
    // each full pass continues the roots of the last (the windows move as in a drag)
    let mut engine = Engine::new();
    // the first pass only places the next pass's windows: on a grid of every FIRST_PASS_STRIDE-th
    // sweep point when that gives a flutter point inside its fit (which the local passes then
    // follow), else on the whole grid
    let coarse = (sw.points > 2 * FIRST_PASS_STRIDE).then(|| {
        let mut c = settings.clone();
        c.sweep.points = (sw.points - 1).div_ceil(FIRST_PASS_STRIDE) + 1;
        c
    });
    let first = match &coarse {
        Some(c) => {
            let mut a = run_sweep_with(&mut Engine::new(), model, block, st, &sys, c, w.clone(), 1)?;
            strip_refuted(&mut a, &[], exclude);
            let start = if ignore_start { None } else { unstable_root_at_start(&a, st, block) };
            (self_consistent(&a) && start.is_none()).then_some(a)
        }
        None => None,
    };
    let mut an = match first {
        Some(a) => a,
        None => {
            let mut a = run_sweep_with(&mut engine, model, block, st, &sys, settings, w.clone(), 1)?;
            strip_refuted(&mut a, &[], exclude);
            a
        }
    };
    // the exact point of the last pass (None: plain least squares)
    let mut exact: Option<f64> = None;
    // the last exact point with the flutter k it gave
    let mut last_exact: Option<(f64, f64)> = None;
    // an exact point was refused: no more of them in this analysis
    let mut exact_refused = false;
    // a bisection on the sweep for a root found unstable where its fit holds: (eigenvector,
    // stable end, unstable end)
    let mut search: Option<(DVector<C64>, f64, f64)> = None;
    // the passes before the last (for a choice among them when the passes do not settle), each
    // with the exact point it was fitted with
    let mut earlier: Vec<(Analysis, Option<f64>)> = Vec::new();
    let mut settled = false;
    // onsets a pass tight at their k did not confirm: (row, k)
    let mut refuted: Vec<(usize, f64)> = Vec::new();
    // the sweep interval of the last pass's flutter point with the flutter root at its ends
    // (local passes follow it); `an` is a local pass (its flutter point alone, no branches)
    let mut bracket = onset_bracket(&an);
    let mut local = false;
    // local passes are allowed until a full sweep refutes them
    let mut local_ok = true;
    let mut pass = 1;
    while pass < AUTO_PASSES {
        pass += 1;
        let start = if ignore_start { None } else { unstable_root_at_start(&an, st, block) };
        let (cond, fp) = match (an.flutter_point(), start) {
            (Some(f), _) => (Condition { velocity: f.velocity, density: f.density }, Some(f.p)),
            (None, Some(p)) => (sw.condition(sw.from), Some(p)),
            (None, None) => match critical_search(&an, st, block, &w, &mut search) {
                Some((s, p)) => (sw.condition(s), Some(p)),
                None => (sw.condition(sw.to), None),
            },
        };
        let next = root_windows(model, block, st, &sys, &cond, fp, &w)?;
        // the next exact point: the flutter k of this pass (kept when it is already exact to
        // AUTO_EXACT_TOL), from the second exact pass on by the secant of the last two
        // (k_e -> k_F is a contraction: its slope is 0.03 to 0.08 on BAH)
        let kf = auto_exact_k(block, settings, &an).filter(|_| !exact_refused);
        let next_exact = kf.map(|k| match (exact, last_exact) {
            (Some(e), _) if (e - k).abs() <= AUTO_EXACT_TOL * k => e,
            (Some(e), Some((e0, k0))) if e != e0 => {
                let c = (k - k0) / (e - e0);
                let s = e + (k - e) / (1.0 - c);
                // (inside the table, as k is)
                if c.abs() < 0.5 && s > block.k[0] && s < block.k[block.k.len() - 1] { s } else { k }
            }
            _ => k,
        });
        if next == w && next_exact == exact {
            if !local {
                settled = true;
                break;
            }
            // the local passes settled: the same windows swept in full, whose flutter point is
            // the result when it is theirs
            let mut full = run_sweep_with(&mut engine, model, block, st, &sys, settings, w.clone(), pass - 1)?;
            strip_refuted(&mut full, &refuted, exclude);
            let same = match (full.flutter_point(), an.flutter_point()) {
                (Some(a), Some(b)) => (a.velocity - b.velocity).abs() <= 1e-7 * b.velocity && (a.k - b.k).abs() <= 1e-7 * b.k,
                _ => false,
            };
            bracket = onset_bracket(&full);
            an = full;
            local = false;
            if same {
                settled = true;
                break;
            }
            // another root's onset lies lower: the passes go on from this sweep, in full
            local_ok = false;
            pass -= 1;
            continue;
        }
        if let (Some(e), Some(k)) = (exact, kf) {
            last_exact = Some((e, k));
        }
        let mut next_exact = next_exact;
        let mut nsys = nonpade_exact_system(model, block, settings, &next, next_exact);
        // a local pass after a flutter point inside its own fit
        let followed = match (&nsys, &bracket) {
            (Ok(sy), Some(br)) if local_ok && self_consistent(&an) => local_onset(st, sy, &settings.sweep, &an.params, br)?,
            _ => None,
        };
        if let Some((f, br)) = followed {
            let mut nan = local_analysis(&an, f, next.clone(), next_exact, pass);
            strip_refuted(&mut nan, &refuted, exclude);
            if nan.flutter_point().is_some() {
                w = next;
                sys = nsys?;
                earlier.push((std::mem::replace(&mut an, nan), exact));
                exact = next_exact;
                bracket = Some(br);
                local = true;
                continue;
            }
        }
        let mut nan = match &nsys {
            Ok(sy) if next_exact.is_some() => run_sweep_with(&mut engine, model, block, st, sy, settings, next.clone(), pass).ok(),
            Ok(sy) => Some(run_sweep_with(&mut engine, model, block, st, sy, settings, next.clone(), pass)?),
            Err(_) => None,
        };
        // an exact point the fit or the sweep cannot take, or whose pass has no flutter point
        // (the last pass's crossing was the extrapolation of a fit tight elsewhere): this pass
        // is plain, and so are the passes after it
        if next_exact.is_some() && nan.as_ref().is_none_or(|a| a.flutter_point().is_none()) {
            next_exact = None;
            exact_refused = true;
            last_exact = None;
            nsys = build_system(model, block, settings, &next);
            nan = Some(run_sweep_with(&mut engine, model, block, st, nsys.as_ref().map_err(Clone::clone)?, settings, next.clone(), pass)?);
        }
        let (nsys, mut nan) = (nsys?, nan.ok_or_else(|| Error::Numeric("an automatic-window pass did not run".into()))?);
        // the last pass's flutter point lay outside its own windows, and this pass's windows,
        // tight at its k, have no onset of that row near it: refuted (an extrapolation of a fit
        // tight elsewhere), and left out of every later pass
        if let Some(f) = an.flutter_point().filter(|f| !inside_fit(&an, f)) {
            let near = |g: &FlutterPoint| g.kind == CrossingKind::Onset && g.mode == f.mode && (g.k - f.k).abs() <= 0.1 * f.k;
            if next.get(f.mode).is_some_and(|&(lo, hi)| f.k >= lo && f.k <= hi) && !nan.flutter.iter().any(near) {
                refuted.push((f.mode, f.k));
            }
        }
        strip_refuted(&mut nan, &refuted, exclude);
        w = next;
        sys = nsys;
        bracket = onset_bracket(&nan);
        local = false;
        earlier.push((std::mem::replace(&mut an, nan), exact));
        exact = next_exact;
    }
    // (a local pass is swept in full before it is returned)
    let full_of = |a: Analysis, e: Option<f64>, engine: &mut Engine| -> Result<Analysis> {
        if !a.branches.is_empty() || a.params.is_empty() {
            return Ok(a);
        }
        let sy = nonpade_exact_system(model, block, settings, &a.windows, e)?;
        let mut full = run_sweep_with(engine, model, block, st, &sy, settings, a.windows.clone(), a.window_passes)?;
        strip_refuted(&mut full, &refuted, exclude);
        Ok(full)
    };
    if settled || self_consistent(&an) {
        return full_of(an, exact, &mut engine);
    }
    // the passes did not settle (they cycle, each pass's windows moving to a flutter point
    // that the next pass's fit, tight there, does not confirm) and the last pass's flutter point
    // lies outside its own windows: the latest pass whose flutter point lies inside its
    // windows, else the latest pass without a flutter point (a crossing every tight fit around
    // it removed is the extrapolation of a fit tight elsewhere)
    let last = earlier.len() + 1;
    let pick = earlier.iter().rposition(|(a, _)| self_consistent(a)).or_else(|| earlier.iter().rposition(|(a, _)| a.flutter_point().is_none()));
    let Some(i) = pick else { return full_of(an, exact, &mut engine) };
    let (chosen, e) = earlier.swap_remove(i);
    let mut chosen = full_of(chosen, e, &mut engine)?;
    chosen.notes.push(format!(
        "automatic windows: the passes did not settle in {AUTO_PASSES} and the last one's flutter point lies outside its windows; the result is pass {} of {last}, {}",
        i + 1,
        if chosen.flutter_point().is_some() { "whose flutter point lies inside its windows" } else { "which has no flutter point (every other pass's lay outside its own windows)" }
    ));
    Ok(chosen)
}

/// Where a pass's flutter point crossed: the sweep interval `[params[j], params[j + 1]]` of its
/// branch and the branch's roots at both ends.
#[derive(Debug, Clone)]
pub(crate) struct Bracket {
    j: usize,
    a: Root,
    b: Root,
}

/// The [`Bracket`] of a full pass's flutter point (None without one).
fn onset_bracket(an: &Analysis) -> Option<Bracket> {
    let f = an.flutter_point()?;
    let br = an.branches.get(f.branch)?;
    let s = match an.sweep.kind {
        SweepKind::Velocity => f.velocity,
        SweepKind::DynamicPressure => f.dynamic_pressure,
    };
    (0..br.roots.len().saturating_sub(1)).find_map(|j| {
        let (sa, sb) = (an.params[br.start + j], an.params[br.start + j + 1]);
        let onset = crossing_kind(damping(br.roots[j].p), damping(br.roots[j + 1].p)) == Some(CrossingKind::Onset);
        (onset && s >= sa && s <= sb).then(|| Bracket { j: br.start + j, a: br.roots[j].clone(), b: br.roots[j + 1].clone() })
    })
}

/// The onset of the root of `br` under another system: the roots at the bracket's ends are
/// continued to that system (Newton's method from the old ones), the interval moves along the
/// sweep grid until it holds the onset, which is refined as a full pass refines it
/// ([`refine_crossing`]). None when the root becomes real, rigid-body dominated or leaves the
/// sweep before it crosses: a full pass decides then.
fn local_onset(st: &Structure, sys: &System, sweep: &Sweep, params: &[f64], br: &Bracket) -> Result<Option<(FlutterPoint, Bracket)>> {
    let at = |j: usize, pred: C64, r: &Root| matched_root(st, sys, sweep, params[j], pred, r);
    let (mut j, mut a, mut b) = (br.j, at(br.j, br.a.p, &br.a)?, at(br.j + 1, br.b.p, &br.b)?);
    if mac(&a.x, &br.a.x) < 0.9 || mac(&b.x, &br.b.x) < 0.9 {
        return Ok(None);
    }
    for _ in 0..params.len() {
        if real_root(a.p, st.omega_scale) || real_root(b.p, st.omega_scale) {
            return Ok(None);
        }
        let (ga, gb) = (damping(a.p), damping(b.p));
        match crossing_kind(ga, gb) {
            Some(CrossingKind::Onset) => {
                let f = refine_crossing(st, sys, sweep, (params[j], &a), (params[j + 1], &b), CrossingKind::Onset, 0)?;
                if f.rigid_dominated {
                    return Ok(None);
                }
                return Ok(Some((f, Bracket { j, a, b })));
            }
            _ if ga >= 0.0 => {
                // unstable at the interval's start: the onset lies lower
                if j == 0 {
                    return Ok(None);
                }
                let na = at(j - 1, a.p * 2.0 - b.p, &a)?;
                (j, b, a) = (j - 1, a, na);
            }
            _ => {
                // stable at both ends (or not loaded): the onset lies higher
                if j + 2 >= params.len() {
                    return Ok(None);
                }
                let nb = at(j + 2, b.p * 2.0 - a.p, &b)?;
                (j, a, b) = (j + 1, b, nb);
            }
        }
    }
    Ok(None)
}

/// A local pass as an analysis: the last pass's sweep settings with this pass's windows, exact
/// point and flutter point, and no roots (only its flutter point is known).
fn local_analysis(prev: &Analysis, f: FlutterPoint, windows: Vec<Window>, exact: Option<f64>, pass: usize) -> Analysis {
    Analysis {
        structural_damping: prev.structural_damping.clone(),
        hump_margin: prev.hump_margin,
        method: prev.method,
        mach: prev.mach,
        mach_between: prev.mach_between,
        k_table: prev.k_table.clone(),
        order: prev.order,
        windows,
        sweep: prev.sweep.clone(),
        params: prev.params.clone(),
        branches: vec![],
        branch_params: vec![],
        flutter: vec![f],
        divergence: vec![],
        root_divergence: vec![],
        window_passes: pass,
        closed_loop: prev.closed_loop,
        pade_range: None,
        exact_k: exact.into_iter().collect(),
        spline: prev.spline,
        fit_info: None,
        notes: vec![],
        unstable_start: None,
        set_aside: vec![],
    }
}

/// A pass whose flutter point lies inside the window of the row that dominates its root (or at
/// its exact point): the fit that found it holds there.
fn self_consistent(an: &Analysis) -> bool {
    an.flutter_point().is_some_and(|f| inside_fit(an, f))
}

/// Leave out of a pass the onsets outside their windows that an earlier pass refuted (same row,
/// k within 10 %) or that lie on a row of `exclude`, each named in the notes.
fn strip_refuted(an: &mut Analysis, refuted: &[(usize, f64)], exclude: &[usize]) {
    let was_refuted = |f: &FlutterPoint| refuted.iter().any(|&(m, k)| m == f.mode && (f.k - k).abs() <= 0.1 * k);
    let gone = |f: &FlutterPoint, an: &Analysis| f.kind == CrossingKind::Onset && !inside_fit(an, f) && (was_refuted(f) || exclude.contains(&f.mode));
    let (keep, drop): (Vec<FlutterPoint>, Vec<FlutterPoint>) = std::mem::take(&mut an.flutter).into_iter().partition(|f| !gone(f, an));
    an.flutter = keep;
    for f in drop {
        let why = if was_refuted(&f) { "a pass with every window tight at its k had none there" } else { "its root is already unstable at the sweep's start" };
        an.notes.push(format!("automatic windows: the onset at velocity {:.6} (root {}, mode {}, k = {:.4}) lies outside its row's window and {why}: an extrapolation of this fit, not reported", f.velocity, f.branch + 1, f.mode + 1, f.k));
    }
}

/// The exact point of the automatic windows converges when the flutter k it gives is within
/// this relative distance of it.
pub const AUTO_EXACT_TOL: f64 = 1e-4;

/// The exact point the automatic windows' next pass passes through: the flutter k of `an`,
/// when the settings ask for exact points (`pade_exact`, the same switch as the rational
/// fits'), the method is the complex non-Padé parabola and the k lies inside the table.
pub(crate) fn auto_exact_k(block: &AeroBlock, settings: &Settings, an: &Analysis) -> Option<f64> {
    let f = an.flutter_point()?;
    let (k0, k1) = (block.k[0], block.k[block.k.len() - 1]);
    (settings.pade_exact && settings.method == Method::NonPade && f.k > k0 && f.k < k1).then_some(f.k)
}

/// The non-Padé system over `windows`, every row also passing through the table at `exact`
/// (interpolated as p-k interpolates it) when given.
pub(crate) fn nonpade_exact_system(model: &Model, block: &AeroBlock, settings: &Settings, windows: &[Window], exact: Option<f64>) -> Result<System> {
    let Some(k) = exact else { return build_system(model, block, settings, windows) };
    Ok(System::NonPade { fit: fit::nonpade_exact(model, block, &nonpade_options(settings, windows), exact_point(block, settings.spline, Some(k)))? })
}

/// Without a flutter point: the root nearest to flutter anywhere in the sweep, the largest g
/// among the oscillatory roots not dominated by a rigid-body row whose k lies inside the
/// table, with its sweep value. A fit tight at one place (the seed's windows at the top of the
/// sweep, say) can miss a flutter point elsewhere in the sweep; the next pass puts every window
/// at this root's k, where a crossing, if there is one, is then resolved.
pub(crate) fn most_critical_root(an: &Analysis, st: &Structure, block: &AeroBlock) -> Option<(f64, C64)> {
    let (k0, k1) = (block.k[0], block.k[block.k.len() - 1]);
    let mut best: Option<(f64, f64, C64)> = None;
    for (b, br) in an.branches.iter().enumerate() {
        for (j, r) in br.roots.iter().enumerate() {
            if real_root(r.p, st.omega_scale) || st.rigid_dominated(&r.x) {
                continue;
            }
            let s = an.param_of(b, j);
            let k = r.p.im * st.reference_length / an.sweep.condition(s).velocity;
            if !(k >= k0 && k <= k1) {
                continue;
            }
            let g = damping(r.p);
            if g.is_finite() && best.is_none_or(|(bg, _, _)| g > bg) {
                best = Some((g, s, r.p));
            }
        }
    }
    best.map(|(_, s, p)| (s, p))
}

/// The root whose k the next pass's windows center on when a pass has no flutter point and
/// no root unstable at the start. A root is resolved where its k lies inside the window of the
/// row that dominates it (there its g is the fit's, not an extrapolation's). If a resolved
/// oscillatory structural root is unstable (g > 0) at some sweep value s, its flutter lies
/// below s: a bisection on the sweep starts between the sweep's start (stable end) and s, and
/// each pass centers the windows on the same root (eigenvector correlation) at the bracket's
/// middle, which the next pass then judges, resolved, stable or unstable. Otherwise the root
/// with the largest g anywhere inside the table ([`most_critical_root`]).
pub(crate) fn critical_search(an: &Analysis, st: &Structure, block: &AeroBlock, windows: &[Window], search: &mut Option<(DVector<C64>, f64, f64)>) -> Option<(f64, C64)> {
    let kof = |r: &Root, s: f64| r.p.im * st.reference_length / an.sweep.condition(s).velocity;
    let resolved = |r: &Root, s: f64| {
        let w = windows[dominant_row(&st.m, &r.x)];
        let k = kof(r, s);
        k >= w.0 * (1.0 - 1e-9) && k <= w.1 * (1.0 + 1e-9)
    };
    let candidate = |r: &Root| !real_root(r.p, st.omega_scale) && !st.rigid_dominated(&r.x);
    // the root at the sweep point nearest s that correlates best with x
    let at = |s: f64, x: &DVector<C64>| -> Option<(f64, Root)> {
        let j = (0..an.params.len()).min_by(|&a, &b| (an.params[a] - s).abs().partial_cmp(&(an.params[b] - s).abs()).unwrap_or(std::cmp::Ordering::Equal))?;
        an.branches
            .iter()
            .filter(|br| br.start <= j && j < br.start + br.roots.len())
            .map(|br| &br.roots[j - br.start])
            .filter(|r| candidate(r))
            .max_by(|a, b| mac(&a.x, x).partial_cmp(&mac(&b.x, x)).unwrap_or(std::cmp::Ordering::Equal))
            .map(|r| (an.params[j], r.clone()))
    };
    if let Some((x, lo, hi)) = search.take() {
        let mid = 0.5 * (lo + hi);
        let (sm, r) = at(mid, &x)?;
        let (lo, hi) = if resolved(&r, sm) && damping(r.p) > 0.0 { (lo, sm) } else { (sm, hi) };
        let next = 0.5 * (lo + hi);
        let (sn, rn) = at(next, &r.x)?;
        *search = Some((rn.x.clone(), lo, hi));
        return Some((sn, rn.p));
    }
    // the most unstable resolved root
    let mut worst: Option<(f64, f64, Root)> = None;
    for (b, br) in an.branches.iter().enumerate() {
        for (j, r) in br.roots.iter().enumerate() {
            let sv = an.param_of(b, j);
            if candidate(r) && resolved(r, sv) && damping(r.p) > 0.0 && worst.as_ref().is_none_or(|(g, _, _)| damping(r.p) > *g) {
                worst = Some((damping(r.p), sv, r.clone()));
            }
        }
    }
    if let Some((_, sv, r)) = worst {
        let (lo, hi) = (an.sweep.from, sv);
        let (sn, rn) = at(0.5 * (lo + hi), &r.x)?;
        *search = Some((rn.x.clone(), lo, hi));
        return Some((sn, rn.p));
    }
    most_critical_root(an, st, block)
}

/// Oscillatory branches whose first root, at the start of the sweep, already has g >
/// [`UNLOADED_G`] (loaded by the air) at a reduced frequency inside `ranges[row]` for the row
/// that dominates it: their flutter lies below the sweep's range, which no crossing can show.
/// A root outside its row's range is an extrapolation of the fit and is not judged, nor
/// rigid-body roots, nor the k-method's branches, which run over k.
pub fn unstable_at_start(an: &Analysis, st: &Structure, ranges: &[Window]) -> Vec<usize> {
    let v0 = an.sweep.condition(an.sweep.from).velocity;
    let inside = |r: &Root| {
        let k = r.p.im * st.reference_length / v0;
        ranges.get(dominant_mode(st, &r.x)).is_some_and(|w| k >= w.0 * (1.0 - 1e-9) && k <= w.1 * (1.0 + 1e-9))
    };
    if !an.branch_params.is_empty() {
        return vec![];
    }
    an.branches
        .iter()
        .enumerate()
        .filter(|(_, br)| br.start == 0 && br.roots.first().is_some_and(|r| !real_root(r.p, st.omega_scale) && inside(r) && damping(r.p) > UNLOADED_G && !st.rigid_dominated(&r.x)))
        .map(|(b, _)| b)
        .collect()
}

/// The most unstable of the roots already unstable at the start of the sweep, with k inside
/// the table ([`unstable_at_start`]): the critical root of a sweep that starts above its
/// flutter point.
pub(crate) fn unstable_root_at_start(an: &Analysis, st: &Structure, block: &AeroBlock) -> Option<C64> {
    let table = vec![(block.k[0], block.k[block.k.len() - 1]); st.m.nrows()];
    unstable_at_start(an, st, &table)
        .into_iter()
        .map(|b| an.branches[b].roots[0].p)
        .max_by(|a, b| damping(*a).partial_cmp(&damping(*b)).unwrap_or(std::cmp::Ordering::Equal))
}

/// The windows that follow the roots of a system at one flight condition, `k = Im p b / V`
/// snapped to the table by [`tight_window`]. With `flutter` (the critical root at this
/// condition: the flutter root, or the most unstable root at the start of a sweep that starts
/// above its flutter point) every row gets the tight window around that root's k. Without it, each
/// row gets the tight window around the k of the root in which it takes the largest share
/// (`|x_i|^2 M_ii / sum_j |x_j|^2 M_jj`); real roots count as k = 0, roots beyond the table's last
/// k (actuator and law roots of a closed loop) are left out, and a row with no root keeps
/// `previous`.
pub fn root_windows(model: &Model, block: &AeroBlock, st: &Structure, sys: &System, cond: &Condition, flutter: Option<C64>, previous: &[Window]) -> Result<Vec<Window>> {
    let n = model.n();
    let kt = &block.k;
    let kof = |p: C64| p.im.max(0.0) * st.reference_length / cond.velocity;
    if let Some(pf) = flutter {
        return Ok(vec![tight_window(kt, kof(pf), kof(pf)); n]);
    }
    let roots = sys.roots(st, cond, None)?;
    let ktop = kt[kt.len() - 1];
    let mut own: Vec<Option<(f64, f64)>> = vec![None; n];
    for r in &roots {
        let k = kof(r.p);
        if !(k <= ktop) {
            continue;
        }
        let w: Vec<f64> = (0..n).map(|i| r.x[i].norm_sqr() * st.m[(i, i)].abs()).collect();
        let total: f64 = w.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            continue;
        }
        for i in 0..n {
            if own[i].is_none_or(|(s, _)| w[i] / total > s) {
                own[i] = Some((w[i] / total, k));
            }
        }
    }
    Ok((0..n).map(|i| own[i].map_or(previous[i], |(_, k)| tight_window(kt, k, k))).collect())
}

/// The smallest window of tabular k that contains `[lo, hi]` (clamped to the table) and holds
/// at least 3 tabular k: the span is snapped outward, then grown one tabular k at a time on the
/// side whose next tabular k is nearer to the span.
pub fn tight_window(kt: &[f64], lo: f64, hi: f64) -> Window {
    let nk = kt.len();
    let lo = lo.max(kt[0]);
    let hi = hi.min(kt[nk - 1]).max(lo);
    let mut a = kt.iter().rposition(|&k| k <= lo * (1.0 + 1e-12)).unwrap_or(0);
    let mut b = kt.iter().position(|&k| k >= hi * (1.0 - 1e-12)).unwrap_or(nk - 1).max(a);
    while b - a + 1 < 3.min(nk) {
        let down = if a > 0 { lo - kt[a - 1] } else { f64::INFINITY };
        let up = if b + 1 < nk { kt[b + 1] - hi } else { f64::INFINITY };
        if down < up {
            a -= 1;
        } else {
            b += 1;
        }
    }
    (kt[a], kt[b])
}
