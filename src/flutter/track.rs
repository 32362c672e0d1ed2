//! Following roots along a sweep: eigenvector correlation (MAC), branches and damping
//! crossings.

use super::*;

/// A root whose |Im p| is at most this fraction of the frequency scale (the largest in-vacuo
/// frequency) is real: g = 2 Re p / Im p would be round-off over zero, so it has no damping
/// ratio and never a flutter crossing.
pub const REAL_ROOT: f64 = 1e-6;

/// The root is real ([`REAL_ROOT`] of `omega_scale`).
pub fn real_root(p: C64, omega_scale: f64) -> bool {
    p.im.abs() <= REAL_ROOT * omega_scale
}

/// Modal assurance criterion of two complex vectors.
pub fn mac(a: &DVector<C64>, b: &DVector<C64>) -> f64 {
    // (the three sums in one pass: the tracking correlates every near pair of roots at every
    // sweep point)
    let (mut d, mut na, mut nb) = (C64::new(0.0, 0.0), 0.0, 0.0);
    for (x, y) in a.iter().zip(b.iter()) {
        d += x.conj() * y;
        na += x.norm_sqr();
        nb += y.norm_sqr();
    }
    let na = na * nb;
    if na > 0.0 && a.len() == b.len() { d.norm_sqr() / na } else { 0.0 }
}

/// One tracked root along the sweep (contiguous sweep indices from `start`).
#[derive(Debug, Clone)]
pub struct Branch {
    /// Index of the first sweep point.
    pub start: usize,
    /// Roots at consecutive sweep points.
    pub roots: Vec<Root>,
}

/// The distance of a new root from the prediction `pred` of a branch whose last root is
/// `prev`, relative to the root's size and the frequency scale (the score's second term).
fn match_distance(prev: &Root, pred: C64, new: &Root, scale: f64) -> f64 {
    crate::numeric::cabs(new.p - pred) / (0.1 * crate::numeric::cabs(prev.p) + 0.02 * scale)
}

pub(crate) fn match_score(prev: &Root, pred: C64, new: &Root, scale: f64) -> f64 {
    mac(&prev.x, &new.x) - 0.25 * match_distance(prev, pred, new, scale).min(8.0)
}

/// [`match_score`], or None when the distance alone puts the score at or below -1 (MAC <= 1),
/// where [`track`] never pairs; the eigenvectors are then not correlated.
fn match_score_near(prev: &Root, pred: C64, new: &Root, scale: f64) -> Option<f64> {
    let d = match_distance(prev, pred, new, scale);
    if d >= 8.0 {
        return None;
    }
    Some(mac(&prev.x, &new.x) - 0.25 * d)
}

/// A branch's prediction at the next point: linear over its last two roots.
fn prediction(b: &Branch) -> C64 {
    let last = &b.roots[b.roots.len() - 1];
    if b.roots.len() >= 2 { last.p * 2.0 - b.roots[b.roots.len() - 2].p } else { last.p }
}

/// Track roots through the sweep by greedy assignment on eigenvector correlation and
/// eigenvalue proximity (to a linear prediction).
pub fn track(points: &[Vec<Root>], scale: f64) -> Vec<Branch> {
    track_owned(points.to_vec(), scale)
}

/// [`track`] taking the roots by value (they move into the branches, nothing is copied).
///
/// At each point the roots are paired greedily: every pair of an active branch and a root
/// within reach is scored (`match_score`: eigenvector correlation less a quarter of the normalized distance), the pairs are taken best first, and the roots left
/// start branches. The sweep engine lists the roots in one order along the sweep, so the pairs
/// are usually "each branch with the root at its last root's place": when each of those scores
/// above every score any other pair sharing its branch or its root could reach (a MAC is at most
/// 1, so a pair at distance d scores at most 1 - d / 4), the greedy choice is those pairs, and
/// the other eigenvector correlations are not computed. The branches are the same either way.
pub fn track_owned(points: Vec<Vec<Root>>, scale: f64) -> Vec<Branch> {
    let mut branches: Vec<Branch> = Vec::new();
    let mut active: Vec<usize> = Vec::new();
    // for each active branch, the place of its last root in the previous point's list
    let mut at: Vec<usize> = Vec::new();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (s, roots) in points.into_iter().enumerate() {
        if s == 0 {
            let mut slots: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
            let mut idx: Vec<usize> = (0..slots.len()).collect();
            let im = |i: usize| slots[i].as_ref().map_or(0.0, |r| r.p.im);
            idx.sort_by(|&a, &b| im(a).partial_cmp(&im(b)).unwrap_or(std::cmp::Ordering::Equal));
            for i in idx {
                if let Some(r) = slots[i].take() {
                    branches.push(Branch { start: 0, roots: vec![r] });
                    active.push(branches.len() - 1);
                    at.push(i);
                }
            }
            continue;
        }
        pairs.clear();
        if !in_place(&branches, &active, &at, &roots, scale, &mut pairs) {
            pairs.clear();
            for (ai, &b) in active.iter().enumerate() {
                let br = &branches[b];
                let Some(last) = br.roots.last() else { continue };
                let pred = prediction(br);
                for (j, r) in roots.iter().enumerate() {
                    if let Some(score) = match_score_near(last, pred, r, scale) {
                        pairs.push((score, ai, j));
                    }
                }
            }
        }
        pairs.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
        let mut used_a = vec![false; active.len()];
        let mut slots: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
        let mut next_active = Vec::new();
        let mut next_at = Vec::new();
        for &(score, ai, j) in pairs.iter() {
            if used_a[ai] || slots[j].is_none() || score <= -1.0 {
                continue;
            }
            used_a[ai] = true;
            if let Some(r) = slots[j].take() {
                branches[active[ai]].roots.push(r);
            }
            next_active.push(active[ai]);
            next_at.push(j);
        }
        for (j, r) in slots.into_iter().enumerate() {
            if let Some(r) = r {
                branches.push(Branch { start: s, roots: vec![r] });
                next_active.push(branches.len() - 1);
                next_at.push(j);
            }
        }
        active = next_active;
        at = next_at;
    }
    branches
}

/// The pairs "each active branch with the root at its last root's place" with their scores,
/// when the greedy pairing is sure to choose exactly them (see [`track_owned`]); false (and
/// `pairs` is to be ignored) otherwise.
fn in_place(branches: &[Branch], active: &[usize], at: &[usize], roots: &[Root], scale: f64, pairs: &mut Vec<(f64, usize, usize)>) -> bool {
    // (a MAC computed in floating point can pass 1 by a few units in the last place)
    const MAC_MAX: f64 = 1.0 + 1e-9;
    if active.len() > roots.len() {
        return false;
    }
    // the branch whose last root sat at each place (each place at most once)
    let mut owner = vec![usize::MAX; roots.len()];
    for (ai, &j) in at.iter().enumerate() {
        if j >= roots.len() || owner[j] != usize::MAX {
            return false;
        }
        owner[j] = ai;
    }
    let preds: Vec<C64> = active.iter().map(|&b| prediction(&branches[b])).collect();
    let lasts: Vec<&Root> = active.iter().map(|&b| &branches[b].roots[branches[b].roots.len() - 1]).collect();
    let mut own = Vec::with_capacity(active.len());
    for (ai, &j) in at.iter().enumerate() {
        match match_score_near(lasts[ai], preds[ai], &roots[j], scale) {
            Some(sc) if sc > -1.0 => own.push(sc),
            _ => return false,
        }
    }
    for ai in 0..active.len() {
        for j in 0..roots.len() {
            if j == at[ai] {
                continue;
            }
            let d = match_distance(lasts[ai], preds[ai], &roots[j], scale);
            if d >= 8.0 {
                continue;
            }
            let bound = MAC_MAX - 0.25 * d;
            // the pair (ai, j) against ai's own pair, and against the pair that owns root j
            if bound >= own[ai] || (owner[j] != usize::MAX && bound >= own[owner[j]]) {
                return false;
            }
        }
    }
    pairs.extend(at.iter().enumerate().map(|(ai, &j)| (own[ai], ai, j)));
    #[cfg(test)]
    tests::TAKEN.with(|t| t.set(t.get() + 1));
    true
}

/// Kind of a damping crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossingKind {
    /// g from negative to positive.
    Onset,
    /// g from positive to negative (end of a hump).
    Recovery,
}

/// The kind of damping crossing between two consecutive values of g on one root, if any;
/// roots the air does not load (|g| < [`UNLOADED_G`] at both ends) never cross.
pub fn crossing_kind(ga: f64, gb: f64) -> Option<CrossingKind> {
    if ga.abs() < UNLOADED_G && gb.abs() < UNLOADED_G {
        None
    } else if ga < 0.0 && gb >= 0.0 {
        Some(CrossingKind::Onset)
    } else if ga >= 0.0 && gb < 0.0 {
        Some(CrossingKind::Recovery)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        /// Points the shortcut paired.
        pub(super) static TAKEN: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// The greedy pairing with every pair scored (the tracking without its shortcut).
    fn track_greedy(points: Vec<Vec<Root>>, scale: f64) -> Vec<Branch> {
        let mut branches: Vec<Branch> = Vec::new();
        let mut active: Vec<usize> = Vec::new();
        for (s, roots) in points.into_iter().enumerate() {
            if s == 0 {
                let mut idx: Vec<usize> = (0..roots.len()).collect();
                idx.sort_by(|&a, &b| roots[a].p.im.partial_cmp(&roots[b].p.im).unwrap());
                for i in idx {
                    branches.push(Branch { start: 0, roots: vec![roots[i].clone()] });
                    active.push(branches.len() - 1);
                }
                continue;
            }
            let mut pairs = vec![];
            for (ai, &b) in active.iter().enumerate() {
                let br = &branches[b];
                let last = br.roots.last().unwrap();
                let pred = if br.roots.len() >= 2 { last.p * 2.0 - br.roots[br.roots.len() - 2].p } else { last.p };
                for (j, r) in roots.iter().enumerate() {
                    if let Some(score) = match_score_near(last, pred, r, scale) {
                        pairs.push((score, ai, j));
                    }
                }
            }
            pairs.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
            let mut used_a = vec![false; active.len()];
            let mut slots: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
            let mut next_active = Vec::new();
            for &(score, ai, j) in &pairs {
                if used_a[ai] || slots[j].is_none() || score <= -1.0 {
                    continue;
                }
                used_a[ai] = true;
                branches[active[ai]].roots.push(slots[j].take().unwrap());
                next_active.push(active[ai]);
            }
            for r in slots.into_iter().flatten() {
                branches.push(Branch { start: s, roots: vec![r] });
                next_active.push(branches.len() - 1);
            }
            active = next_active;
        }
        branches
    }

    fn rnd(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The shortcut gives the branches of the plain greedy pairing, root for root, on random
    /// sweeps: smooth paths, paths that cross and veer, lists reordered, roots that appear and
    /// vanish, eigenvectors that rotate into each other.
    #[test]
    fn the_shortcut_pairs_as_the_greedy_pairing() {
        let mut seed = 0x2545F4914F6CDD1Du64;
        let (n, scale) = (6, 10.0);
        for case in 0..400 {
            let m = 2 + (rnd(&mut seed) * 8.0) as usize;
            let base: Vec<(C64, C64)> = (0..m).map(|_| (C64::new(-rnd(&mut seed), 10.0 * rnd(&mut seed)), C64::new(rnd(&mut seed) - 0.5, 2.0 * rnd(&mut seed) - 1.0))).collect();
            let vecs: Vec<DVector<C64>> = (0..m).map(|_| DVector::from_fn(n, |_, _| C64::new(rnd(&mut seed) - 0.5, rnd(&mut seed) - 0.5))).collect();
            let mix = rnd(&mut seed) * if case % 3 == 0 { 1.0 } else { 0.05 };
            let mut points = vec![];
            for s in 0..30 {
                let t = s as f64 / 29.0;
                let mut pts: Vec<Root> = (0..m)
                    .map(|i| {
                        let x = &vecs[i] * C64::new(1.0 - mix * t, 0.0) + &vecs[(i + 1) % m] * C64::new(mix * t, 0.0);
                        Root { p: base[i].0 + base[i].1 * (3.0 * t), x: &x / C64::new(x.norm(), 0.0) }
                    })
                    .collect();
                if case % 4 == 1 && s % 7 == 3 {
                    pts.reverse();
                }
                if case % 5 == 2 && s > 10 && s < 20 {
                    pts.pop();
                }
                points.push(pts);
            }
            let a = track_greedy(points.clone(), scale);
            let b = track_owned(points, scale);
            assert_eq!(a.len(), b.len(), "case {case}");
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.start, y.start, "case {case}");
                assert_eq!(x.roots.iter().map(|r| r.p).collect::<Vec<_>>(), y.roots.iter().map(|r| r.p).collect::<Vec<_>>(), "case {case}");
            }
        }
        // (most points of most cases go through the shortcut, some do not)
        let taken = TAKEN.with(|t| t.get());
        assert!(taken > 400 * 29 / 2 && taken < 400 * 29, "the shortcut paired {taken} of {} points", 400 * 29);
    }
}
