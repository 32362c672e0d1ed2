//! The structure from the deck: the bulk-data cards of a beam-and-mass model (GRID, coordinate
//! systems, CBAR/CBEAM, CONM2, scalar springs and masses, RBAR, RBE2, SPC) to its normal modes.
//!
//! Data flows one way: [`cards`] reads each card into its own type and checks it,
//! [`coords`] resolves coordinate systems and grid locations in basic, [`elements`] gives each
//! element's matrices, [`rigid`] eliminates the rigid elements and the constraints exactly, and
//! [`modes`] solves the generalized symmetric eigenproblem (through [`crate::eigen::symmetric`]
//! up to [`DENSE_MAX`] unknowns, [`crate::eigen::lanczos`] beyond, up to [`MAX_DOF`]).
//! [`Structure`] is the assembled model; [`deck_modes`] goes from a deck's files to its
//! [`Modes`].
//!
//! Every error names the card, its id and its file and line (`deck.bdf:12: CBAR 101: PID 7
//! is not a PBAR of the deck`).

pub mod cards;
pub mod coords;
pub mod elements;
pub mod modes;
pub mod rigid;

pub use modes::{Modes, Route};

use crate::error::{Error, Result};
use crate::nastran::{self, Card};
use cards::{Deck, Eig, ScalarValue, Src};
use nalgebra::{DMatrix, Matrix3};
use std::collections::{HashMap, HashSet};

/// Most unknowns of the reduced eigenproblem (after the rigid elements and constraints). The
/// shift-invert Lanczos route beyond [`DENSE_MAX`] is bounded by memory and time: the factor's
/// envelope ([`crate::eigen::sparse::MAX_PROFILE`] entries) is about the bandwidth per row
/// after the reverse Cuthill-McKee ordering (a beam's 2, a square grillage's its width in
/// unknowns), and the Lanczos basis ([`crate::eigen::lanczos::MAX_BASIS_ENTRIES`]) grows with
/// the modes asked. Measured: a free grillage of 100 x 100 grids (60,000 unknowns), 20 modes,
/// an envelope of 12 million entries (97 MB), 19 s (one core, under load); 50 x 50 (15,000),
/// 1.5 s; a cantilever of 800 bars (4800), 0.06 s.
pub const MAX_DOF: usize = 60_000;

/// Most unknowns of the dense eigensolver, and the size above which [`modes::Route::Auto`]
/// takes shift-invert Lanczos. The dense solve is every mode by three dense symmetric
/// eigensolves (of M, of its massless block, of the reduced problem): 5 s at 1350 unknowns
/// with lumped mass, 17 s at 1536 with coupled mass (under load).
pub const DENSE_MAX: usize = 2000;

/// Most grids of a structural model.
pub const MAX_GRIDS: usize = 20_000;

/// The case-control requests the modes depend on: `SPC = n` and `METHOD = n` (the first of
/// each, with the main deck's line).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaseControl {
    /// The SPC set and its line.
    pub spc: Option<(i64, usize)>,
    /// The EIGR/EIGRL set and its line.
    pub method: Option<(i64, usize)>,
    /// The TABDMP1 of SDAMP(ING) and its line.
    pub sdamp: Option<(i64, usize)>,
}

impl CaseControl {
    /// Read the case control of a deck's main file (the lines before BEGIN BULK; none when the
    /// file has no BEGIN BULK). A request whose value is not an integer is an error at its line.
    pub fn parse(file: &str, text: &str) -> Result<CaseControl> {
        let mut cc = CaseControl::default();
        if !text.lines().any(|l| l.trim_start().to_uppercase().starts_with("BEGIN BULK")) {
            return Ok(cc);
        }
        for (i, l) in text.lines().enumerate() {
            let u = l.split('$').next().unwrap_or("").trim().to_uppercase();
            if u.starts_with("BEGIN BULK") {
                break;
            }
            let Some((key, value)) = u.split_once('=') else { continue };
            let key = key.split('(').next().unwrap_or("").trim();
            // (case control commands are read by their first four letters)
            let slot = match key {
                "SPC" => &mut cc.spc,
                "METHOD" => &mut cc.method,
                k if k.len() >= 4 && "SDAMPING".starts_with(k) => &mut cc.sdamp,
                _ => continue,
            };
            let v = value.trim();
            let id = v.parse::<i64>().map_err(|_| Error::Nastran { file: file.to_string(), line: Some(i + 1), message: format!("{key} = {v:?}: expected a set id (an integer)") })?;
            if slot.is_none() {
                *slot = Some((id, i + 1));
            }
        }
        Ok(cc)
    }
}

/// The assembled structure: grids, stiffness and mass in the grids' global systems, the
/// elimination of rigid elements and constraints, and the EIGR/EIGRL the modes follow.
#[derive(Debug, Clone)]
pub struct Structure {
    /// Grid ids in increasing order (the order of the components: 6 per grid).
    pub grids: Vec<i64>,
    /// Grid locations in the basic system.
    pub positions: Vec<[f64; 3]>,
    /// The directions of each grid's components 1-3 (and 4-6) in basic (its CD system at the
    /// grid, as columns).
    pub directions: Vec<Matrix3<f64>>,
    /// The GRID card of each grid.
    pub grid_cards: Vec<Src>,
    /// Stiffness triplets (row, column, value) over the components in global systems.
    pub k: Vec<(usize, usize, f64)>,
    /// Mass triplets (times WTMASS).
    pub m: Vec<(usize, usize, f64)>,
    /// The rigid elements and constraints eliminated.
    pub elimination: rigid::Elimination,
    /// The EIGR or EIGRL selected (METHOD, or the deck's only one).
    pub method: Option<Eig>,
    /// Grids referenced by no element, mass or rigid element, only to give a direction (G0) or
    /// a coordinate system (CORD1R/C/S).
    pub geometric_only: HashSet<i64>,
    /// Cards the model does not use, with their count.
    pub unused: Vec<(String, usize)>,
    /// The deck's coordinate systems resolved in basic, by id (0 is basic): for the lattice and
    /// the splines, which place their boxes and axes in them.
    pub frames: HashMap<i64, coords::Frame>,
}

fn add_block<const N: usize>(t: &mut Vec<(usize, usize, f64)>, dofs: &[usize; N], m: &nalgebra::SMatrix<f64, N, N>) {
    for i in 0..N {
        for j in 0..N {
            if m[(i, j)] != 0.0 {
                t.push((dofs[i], dofs[j], m[(i, j)]));
            }
        }
    }
}

impl Structure {
    /// Read a deck (the main file `main` with its INCLUDE files in `files`, as
    /// [`nastran::read_bulk`] takes them) and assemble it, with the case control of the main file.
    pub fn from_deck(main: &str, files: &HashMap<String, String>) -> Result<Structure> {
        let cards = nastran::read_bulk(main, files)?;
        let text = files.get(main).cloned().or_else(|| {
            let base = main.rsplit(['/', '\\']).next().unwrap_or(main);
            files.iter().find(|(k, _)| k.rsplit(['/', '\\']).next() == Some(base)).map(|(_, v)| v.clone())
        });
        let cc = CaseControl::parse(main, text.as_deref().unwrap_or(""))?;
        Structure::from_cards(&cards, &cc, main)
    }

    /// Assemble a structure from its cards and case control (`main`: the file the case
    /// control's lines are in).
    pub fn from_cards(cards: &[Card], cc: &CaseControl, main: &str) -> Result<Structure> {
        let deck = Deck::parse(cards)?;
        if deck.grids.is_empty() {
            return Err(Error::Nastran { file: main.to_string(), line: None, message: "no GRID card: the deck has no structure".into() });
        }
        if deck.grids.len() > MAX_GRIDS {
            return Err(Error::Nastran { file: main.to_string(), line: None, message: format!("{} grids, over the limit of {MAX_GRIDS}", deck.grids.len()) });
        }
        let geo = coords::resolve(&deck)?;
        let mut grids: Vec<i64> = deck.grids.keys().copied().collect();
        grids.sort_unstable();
        let index: HashMap<i64, usize> = grids.iter().enumerate().map(|(i, g)| (*g, i)).collect();
        let grid_of = |src: &Src, g: i64, what: &str| -> Result<usize> { index.get(&g).copied().ok_or_else(|| src.err(format!("{what} {g} is not a grid of the deck"))) };
        let mut k = Vec::new();
        let mut m = Vec::new();
        let mut used: HashSet<i64> = HashSet::new();
        let mut geometric: HashSet<i64> = HashSet::new();
        for c in deck.cords.values() {
            if let cards::CordDef::Grids(g) = &c.def {
                geometric.extend(g.iter().copied());
            }
        }
        for b in &deck.bars {
            let ia = grid_of(&b.src, b.ga, "GA")?;
            let ib = grid_of(&b.src, b.gb, "GB")?;
            if let cards::Orient::Grid(g0) = b.orient {
                grid_of(&b.src, g0, "G0")?;
                geometric.insert(g0);
            }
            let want = if b.src.card == "CBAR" { "PBAR" } else { "PBEAM" };
            let p = deck.bar_props.get(&b.pid).filter(|p| p.src.card == want).ok_or_else(|| match deck.bar_props.get(&b.pid) {
                Some(p) => b.src.err(format!("PID {} is a {}; a {} takes a {want}", b.pid, p.src.card, b.src.card)),
                None => b.src.err(format!("PID {} is not a {want} of the deck", b.pid)),
            })?;
            let mat = deck.mats.get(&p.mid).ok_or_else(|| p.src.err(format!("MID {} is not a MAT1 of the deck", p.mid)))?;
            let bm = elements::bar(b, p, mat, &geo, deck.coupmass, deck.wtmass)?;
            let dofs: [usize; 12] = std::array::from_fn(|i| if i < 6 { ia * 6 + i } else { ib * 6 + i - 6 });
            add_block(&mut k, &dofs, &bm.k);
            add_block(&mut m, &dofs, &bm.m);
            used.extend([b.ga, b.gb]);
        }
        for c in &deck.conm2 {
            let ig = grid_of(&c.src, c.g, "G")?;
            let mm = elements::conm2(c, &geo, deck.wtmass)?;
            add_block(&mut m, &std::array::from_fn(|i| ig * 6 + i), &mm);
            used.insert(c.g);
        }
        for s in &deck.scalars {
            let value = match s.value {
                ScalarValue::Value(v) => v,
                ScalarValue::Prop(pid) => {
                    let want = if s.mass { "PMASS" } else { "PELAS" };
                    match deck.scalar_props.get(&pid) {
                        Some(p) if p.mass == s.mass => p.value,
                        _ => return Err(s.src.err(format!("PID {pid} is not a {want} of the deck"))),
                    }
                }
            };
            let ends: Vec<(usize, f64)> = s
                .ends
                .iter()
                .zip([1.0, -1.0])
                .filter_map(|(e, sign)| e.map(|e| (e, sign)))
                .map(|((g, c), sign)| grid_of(&s.src, g, "G").map(|i| (i * 6 + c, sign)))
                .collect::<Result<_>>()?;
            let t = if s.mass { &mut m } else { &mut k };
            let scale = if s.mass { deck.wtmass } else { 1.0 };
            for &(a, sa) in &ends {
                for &(b, sb) in &ends {
                    t.push((a, b, value * sa * sb * scale));
                }
            }
            used.extend(s.ends.iter().flatten().map(|e| e.0));
        }
        for r in &deck.rbars {
            used.extend(r.g);
        }
        for r in &deck.rbe2s {
            used.insert(r.gn);
            used.extend(r.gm.iter().copied());
        }
        // constraints: GRID PS, then the SPC set of the case control (else every SPC card)
        let mut spc: HashMap<usize, Src> = HashMap::new();
        for (i, g) in grids.iter().enumerate() {
            let gc = &deck.grids[g];
            for c in cards::comps_list(gc.ps) {
                spc.insert(i * 6 + c, gc.src.clone());
            }
        }
        let sets: Option<HashSet<i64>> = match cc.spc {
            None => None,
            Some((sid, line)) => {
                let mut out = HashSet::new();
                let mut todo = vec![sid];
                while let Some(s) = todo.pop() {
                    if !out.insert(s) {
                        continue;
                    }
                    if let Some(a) = deck.spcadds.get(&s) {
                        todo.extend(a.sets.iter().copied());
                    }
                }
                if !deck.spcs.iter().any(|c| out.contains(&c.src.id)) && !deck.spcadds.contains_key(&sid) {
                    return Err(Error::Nastran { file: main.to_string(), line: Some(line), message: format!("SPC = {sid}: no SPC, SPC1 or SPCADD card of set {sid} in the bulk data") });
                }
                Some(out)
            }
        };
        for c in deck.spcs.iter().filter(|c| sets.as_ref().is_none_or(|s| s.contains(&c.src.id))) {
            for &(g, comps) in &c.entries {
                let i = grid_of(&c.src, g, "grid")?;
                for comp in cards::comps_list(comps) {
                    spc.entry(i * 6 + comp).or_insert_with(|| c.src.clone());
                }
            }
            if let Some((a, b, comps)) = c.thru {
                for (i, _) in grids.iter().enumerate().filter(|(_, g)| (a..=b).contains(*g)) {
                    for comp in cards::comps_list(comps) {
                        spc.entry(i * 6 + comp).or_insert_with(|| c.src.clone());
                    }
                }
            }
        }
        let elimination = rigid::eliminate(&deck, &geo, &grids, &index, &spc)?;
        let method = match cc.method {
            Some((sid, line)) => Some(deck.eigs.get(&sid).cloned().ok_or_else(|| Error::Nastran { file: main.to_string(), line: Some(line), message: format!("METHOD = {sid}: no EIGR or EIGRL card {sid} in the bulk data") })?),
            None if deck.eigs.len() <= 1 => deck.eigs.values().next().cloned(),
            None => {
                let mut ids: Vec<i64> = deck.eigs.keys().copied().collect();
                ids.sort_unstable();
                let e = &deck.eigs[&ids[0]];
                return Err(e.src.err(format!("the deck has several EIGR/EIGRL cards ({}) and its case control no METHOD = n to choose one", ids.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", "))));
            }
        };
        // a grid nothing connects: no mass and no stiffness
        for g in &grids {
            if !used.contains(g) && !geometric.contains(g) && !cards::comps_list(63).iter().all(|c| spc.contains_key(&(index[g] * 6 + c))) {
                return Err(deck.grids[g].src.err("no element, mass or rigid element connects this grid: it has no mass and no stiffness"));
            }
        }
        let geometric_only = geometric.difference(&used).copied().collect();
        Ok(Structure {
            positions: grids.iter().map(|g| geo.location[g].into()).collect(),
            directions: grids.iter().map(|g| geo.directions[g]).collect(),
            grid_cards: grids.iter().map(|g| deck.grids[g].src.clone()).collect(),
            grids,
            k,
            m,
            elimination,
            method,
            geometric_only,
            unused: deck.unused,
            frames: geo.frames,
        })
    }

    /// The number of components (6 per grid).
    pub fn n(&self) -> usize {
        self.grids.len() * 6
    }

    fn dense(&self, t: &[(usize, usize, f64)], basic: bool) -> DMatrix<f64> {
        let n = self.n();
        let mut a = DMatrix::zeros(n, n);
        for &(i, j, v) in t {
            a[(i, j)] += v;
        }
        if basic {
            // global -> basic: u_b = T u_g per grid, A_b = T A T^T
            let mut tr = DMatrix::zeros(n, n);
            for (g, d) in self.directions.iter().enumerate() {
                for b in 0..2 {
                    tr.view_mut((g * 6 + b * 3, g * 6 + b * 3), (3, 3)).copy_from(d);
                }
            }
            a = &tr * a * tr.transpose();
        }
        a
    }

    /// The assembled stiffness over every component (6 per grid, dependent and constrained ones
    /// too) in the basic system, before the rigid elements and constraints.
    pub fn stiffness_basic(&self) -> DMatrix<f64> {
        self.dense(&self.k, true)
    }

    /// The assembled mass (times WTMASS) over every component in the basic system.
    pub fn mass_basic(&self) -> DMatrix<f64> {
        self.dense(&self.m, true)
    }

    /// The normal modes (see [`modes::solve`]).
    pub fn modes(&self) -> Result<Modes> {
        modes::solve(self)
    }
}

/// The modes of a deck: [`Structure::from_deck`], then [`Structure::modes`].
pub fn deck_modes(main: &str, files: &HashMap<String, String>) -> Result<Modes> {
    Structure::from_deck(main, files)?.modes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fem_case_control_requests() {
        let text = "SOL 103\nCEND\nSPCFORCES = ALL\nSPC = 101 $ root\nMETHOD(STRUCTURE) = 7\nSUBCASE 1\n  SPC = 5\nBEGIN BULK\nSPC = 9\n";
        let cc = CaseControl::parse("d.bdf", text).unwrap();
        assert_eq!(cc, CaseControl { spc: Some((101, 4)), method: Some((7, 5)), sdamp: None });
        assert_eq!(CaseControl::parse("d.bdf", "GRID,1\n").unwrap(), CaseControl::default());
        let e = CaseControl::parse("d.bdf", "METHOD = A\nBEGIN BULK\n").unwrap_err().to_string();
        assert!(e.starts_with("d.bdf:1: METHOD"), "{e}");
    }

    #[test]
    fn fem_mat1_rules_and_field_messages() {
        let card = |f: &[&str]| Card { name: "MAT1".into(), fields: f.iter().map(|s| s.to_string()).collect(), file: "d.bdf".into(), line: 3 };
        let d = Deck::parse(&[card(&["1", "70.e9", "", "0.3"])]).unwrap();
        assert!((d.mats[&1].g - 70e9 / 2.6).abs() < 1e-3);
        let d = Deck::parse(&[card(&["1", "", "10.", "0.25"])]).unwrap();
        assert_eq!(d.mats[&1].e, 25.0);
        let e = Deck::parse(&[card(&["1", "0.", "", "0.3"])]).unwrap_err().to_string();
        assert_eq!(e, "d.bdf:3: MAT1 1: field 3 (E) = 0 must be > 0");
        let e = Deck::parse(&[card(&["1", "70.e9", "", "0.3", "x"])]).unwrap_err().to_string();
        assert_eq!(e, "d.bdf:3: MAT1 1: field 6 (RHO) \"x\" is not a finite number (within 1e100)");
    }
}
