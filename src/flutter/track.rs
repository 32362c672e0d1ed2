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
    let d = a.dotc(b).norm_sqr();
    let na = a.norm_squared() * b.norm_squared();
    if na > 0.0 { d / na } else { 0.0 }
}

/// One tracked root along the sweep (contiguous sweep indices from `start`).
#[derive(Debug, Clone)]
pub struct Branch {
    /// Index of the first sweep point.
    pub start: usize,
    /// Roots at consecutive sweep points.
    pub roots: Vec<Root>,
}

pub(crate) fn match_score(prev: &Root, pred: C64, new: &Root, scale: f64) -> f64 {
    let d = crate::numeric::cabs(new.p - pred) / (0.1 * crate::numeric::cabs(prev.p) + 0.02 * scale);
    mac(&prev.x, &new.x) - 0.25 * d.min(8.0)
}

/// [`match_score`], or None when the distance alone puts the score at or below -1 (MAC <= 1),
/// where [`track`] never pairs; the eigenvectors are then not correlated.
fn match_score_near(prev: &Root, pred: C64, new: &Root, scale: f64) -> Option<f64> {
    let d = crate::numeric::cabs(new.p - pred) / (0.1 * crate::numeric::cabs(prev.p) + 0.02 * scale);
    if d >= 8.0 {
        return None;
    }
    Some(mac(&prev.x, &new.x) - 0.25 * d)
}

/// Track roots through the sweep by greedy assignment on eigenvector correlation and
/// eigenvalue proximity (to a linear prediction).
pub fn track(points: &[Vec<Root>], scale: f64) -> Vec<Branch> {
    track_owned(points.to_vec(), scale)
}

/// [`track`] taking the roots by value (they move into the branches, nothing is copied).
pub fn track_owned(points: Vec<Vec<Root>>, scale: f64) -> Vec<Branch> {
    let mut branches: Vec<Branch> = Vec::new();
    let mut active: Vec<usize> = Vec::new();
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
                }
            }
            continue;
        }
        pairs.clear();
        for (ai, &b) in active.iter().enumerate() {
            let br = &branches[b];
            let Some(last) = br.roots.last() else { continue };
            let pred = if br.roots.len() >= 2 { last.p * 2.0 - br.roots[br.roots.len() - 2].p } else { last.p };
            for (j, r) in roots.iter().enumerate() {
                if let Some(score) = match_score_near(last, pred, r, scale) {
                    pairs.push((score, ai, j));
                }
            }
        }
        pairs.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
        let mut used_a = vec![false; active.len()];
        let mut slots: Vec<Option<Root>> = roots.into_iter().map(Some).collect();
        let mut next_active = Vec::new();
        for &(score, ai, j) in pairs.iter() {
            if used_a[ai] || slots[j].is_none() || score <= -1.0 {
                continue;
            }
            used_a[ai] = true;
            if let Some(r) = slots[j].take() {
                branches[active[ai]].roots.push(r);
            }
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
