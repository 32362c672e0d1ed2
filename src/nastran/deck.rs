//! The import of a deck alone (`import nastran --bdf` without `--op4`): the structure's modes
//! ([`crate::fem`]), the lattice ([`crate::aero`]), the boxes' motions through the splines and
//! Q(k) ([`crate::assemble`]), in steps ([`DeckImport`]) so that the page's worker can report
//! progress and stop between (Mach, k) pairs.

use super::*;

/// Import a deck alone (no OUTPUT4): the modes from its structure ([`crate::fem`]), Q(k) by the
/// doublet-lattice method on its CAERO1 panels and its splines ([`crate::assemble`]) at the
/// (Mach, k) pairs of its MKAERO cards (or `opts.mach_k`, which the cards' pairs refuse), b =
/// REFC / 2 of its AERO card. The description records the provenance: the deck, the boxes, the
/// kernel, the modes. [`DeckImport`] does the same in steps (the page's worker, with progress).
pub fn import_deck(bdf: &str, files: &HashMap<String, String>, opts: &ImportOptions) -> Result<Model> {
    Ok(import_deck_listing(bdf, files, opts)?.0)
}

/// [`import_deck`] with the deck's cards that nothing read, and their counts.
pub fn import_deck_listing(bdf: &str, files: &HashMap<String, String>, opts: &ImportOptions) -> Result<(Model, Vec<(String, usize)>)> {
    let mut job = DeckImport::new(bdf, files, opts)?;
    let unused = job.unused.clone();
    job.q = crate::assemble::generalized_forces_at(&job.lattice, &job.motions, &job.pairs, job.refc / 2.0, job.scheme)?.into_iter().map(Some).collect();
    Ok((job.finish()?, unused))
}

/// [`import_deck`] on one thread with the factored AICs kept in `cache` (a lab that makes the
/// same lattice again computes only the solves).
pub fn import_deck_cached(bdf: &str, files: &HashMap<String, String>, opts: &ImportOptions, cache: &mut crate::assemble::AicCache) -> Result<Model> {
    let mut job = DeckImport::new(bdf, files, opts)?;
    for i in 0..job.pairs() {
        job.step_cached(i, cache)?;
    }
    job.finish()
}

/// The modes a dynamic analysis of the deck keeps (MSC Nastran's PARAM LMODES, else PARAM LFREQ
/// and HFREQ in Hz; the command line's `--modes N` in place of them): `modes` cut to them, and
/// a phrase saying how, when some are left out. A `--modes` beyond the modes computed, or a
/// range that keeps none, is an error.
pub(super) fn modal_basis(cards: &[Card], asked: Option<usize>, modes: &mut crate::fem::modes::Modes, bdf: &str) -> Result<Option<String>> {
    let n = modes.frequencies_rad.len();
    let param = |key: &str| cards.iter().find(|c| c.name == "PARAM" && c.fields.first().is_some_and(|f| f.trim().eq_ignore_ascii_case(key)));
    let value = |key: &str| -> Result<Option<(f64, &Card)>> {
        match param(key) {
            None => Ok(None),
            Some(c) => {
                let v = c.fields.get(1).map(|s| s.trim()).unwrap_or("");
                parse_real(v).map(|x| Some((x, c))).ok_or_else(|| nerr(&c.file, c.line, format!("PARAM {key}: field 3 (V1) {v:?} is not a number")))
            }
        }
    };
    let hz: Vec<f64> = modes.frequencies_rad.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect();
    let (keep, how): (Vec<usize>, String) = if let Some(m) = asked {
        if m == 0 || m > n {
            return Err(Error::Settings(format!("--modes {m}: the deck {bdf} gives {n} modes (its EIGR/EIGRL); ask 1 to {n}")));
        }
        ((0..m).collect(), "--modes".into())
    } else if let Some((l, c)) = value("LMODES")?.filter(|(l, _)| *l != 0.0) {
        if l < 0.0 || l.fract() != 0.0 {
            return Err(nerr(&c.file, c.line, format!("PARAM LMODES = {l}: the number of modes must be a whole number >= 0")));
        }
        ((0..n.min(l as usize)).collect(), "PARAM LMODES".into())
    } else {
        let lo = value("LFREQ")?;
        let hi = value("HFREQ")?;
        if lo.is_none() && hi.is_none() {
            return Ok(None);
        }
        let (a, b) = (lo.map_or(0.0, |x| x.0), hi.map_or(f64::INFINITY, |x| x.0));
        let keep: Vec<usize> = (0..n).filter(|&i| hz[i] >= a - 1e-12 * a.abs() && hz[i] <= b * (1.0 + 1e-12)).collect();
        if keep.is_empty() {
            let c = lo.or(hi).map(|x| x.1).unwrap();
            return Err(nerr(&c.file, c.line, format!("PARAM LFREQ/HFREQ: no mode between {a} and {b} Hz (the modes run from {:.6e} to {:.6e} Hz)", hz[0], hz[n - 1])));
        }
        (keep, "PARAM LFREQ/HFREQ".into())
    };
    if keep.len() == n {
        return Ok(None);
    }
    let pick = |v: &Vec<f64>| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    modes.eigenvalues = pick(&modes.eigenvalues);
    modes.frequencies_rad = pick(&modes.frequencies_rad);
    modes.generalized_mass = pick(&modes.generalized_mass);
    modes.generalized_stiffness = pick(&modes.generalized_stiffness);
    modes.rigid = keep.iter().map(|&i| modes.rigid[i]).collect();
    modes.shapes = modes.shapes.select_columns(&keep);
    let first = keep[0] + 1;
    let last = keep[keep.len() - 1] + 1;
    Ok(Some(format!("modes {first} to {last} of the {n} computed, by {how}")))
}

/// Cards that change the modes or Q(k) and that the deck's import does not model: it stops at
/// the first, naming it (shell and solid elements are the structure's, `crate::fem`, refused
/// there).
pub const DECK_REFUSED: &[(&str, &str)] = &[
    ("CAERO2", "a slender body (CAERO2) takes part in the aerodynamics"),
    ("CAERO3", "a Mach box panel (CAERO3) takes part in the aerodynamics"),
    ("CAERO4", "a strip-theory panel (CAERO4) takes part in the aerodynamics"),
    ("CAERO5", "a piston-theory panel (CAERO5) takes part in the aerodynamics"),
    ("SPLINE3", "a SPLINE3 constrains box motions"),
    ("SPLINE6", "a SPLINE6 carries motions"),
    ("SPLINE7", "a SPLINE7 carries motions"),
];

/// The cards of a deck the import of the deck alone reads, beside the structure's
/// ([`crate::fem`]'s unused list leaves those out): the rest are listed once with their count.
pub(super) const DECK_AERO_CARDS: &[&str] = &["CAERO1", "PAERO1", "AEFACT", "AERO", "AEROS", "SPLINE1", "SPLINE2", "SPLINE4", "SPLINE5", "SET1", "SET2", "AELIST", "MKAERO1", "MKAERO2", "FLUTTER", "FLFACT"];

/// A deck's import in steps: [`DeckImport::new`] reads the deck, computes the modes, the lattice
/// and the boxes' motions; [`DeckImport::step`] computes Q at one (Mach, k) pair; then
/// [`DeckImport::finish`] makes the data set. Between steps a caller can report progress or stop.
pub struct DeckImport {
    bdf: String,
    opts: ImportOptions,
    geometry: crate::geometry::Geometry,
    lattice: crate::aero::Lattice,
    motions: crate::assemble::BoxMotions,
    modes: crate::fem::modes::Modes,
    pairs: Vec<(f64, f64)>,
    pair_card: Vec<(String, usize)>,
    refc: f64,
    rhoref: Option<f64>,
    sweep: Option<SweepSpec>,
    q: Vec<Option<DMatrix<C64>>>,
    unused: Vec<(String, usize)>,
    scheme: crate::aero::dlm::Scheme,
    /// The spline cards, counted by name ("2 SPLINE1, 1 SPLINE5").
    splines: String,
    /// How the modes kept were chosen, when not all of them are ("the lowest 6 of 10, by PARAM
    /// LMODES"), and whether --mach/--k replaced the MKAERO cards' pairs (their count).
    basis: Option<String>,
    replaced_pairs: Option<usize>,
    sweep_moved: Option<f64>,
    damping: Option<crate::damping::StructuralDamping>,
}

/// The lattice's scheme a deck asks: `NASTRAN QUARTICDLM = 1` among its NASTRAN statements
/// (before the executive control) asks the quartic one, else MSC Nastran's default, the parabolic.
pub(super) fn dlm_scheme(text: &str) -> crate::aero::dlm::Scheme {
    let quartic = text
        .lines()
        .take_while(|l| !l.trim_start().to_uppercase().starts_with("BEGIN BULK"))
        .filter(|l| l.trim_start().to_uppercase().starts_with("NASTRAN"))
        .any(|l| {
            let u: String = l.to_uppercase().chars().filter(|c| !c.is_whitespace()).collect();
            u.split(',').any(|s| s.trim_start_matches("NASTRAN") == "QUARTICDLM=1")
        });
    if quartic { crate::aero::dlm::Scheme::Quartic } else { crate::aero::dlm::Scheme::Parabolic }
}

impl DeckImport {
    /// Read the deck and prepare everything but Q(k): one clear error for a bad deck, before any
    /// pair is computed.
    pub fn new(bdf: &str, files: &HashMap<String, String>, opts: &ImportOptions) -> Result<DeckImport> {
        let Deck { cards, mut pairs, mut pair_card, refc: deck_refc, rhoref: deck_rhoref } = read_deck(bdf, files)?;
        let whole = |m: String| Error::Nastran { file: bdf.to_string(), line: None, message: m };
        for (given, at, card, option) in [(opts.refc, &deck_refc, "REFC", "--refc"), (opts.rhoref, &deck_rhoref, "RHOREF", "--rhoref")] {
            if let (Some(x), Some((_, (f, l)))) = (given, at) {
                return Err(nerr(f, *l, format!("AERO gives {card}, which {option} {x} would replace: leave {option} out, or edit the card")));
            }
        }
        // the deck's Q(k) is computed here, so --mach and --k may ask other pairs than its
        // MKAERO cards: they replace them (the description says so)
        let mut replaced_pairs = None;
        if let Some(mk) = &opts.mach_k {
            if !pairs.is_empty() {
                replaced_pairs = Some(pairs.len());
            }
            pairs = mk.clone();
            pair_card = vec![(bdf.to_string(), 0); pairs.len()];
        }
        if pairs.is_empty() {
            return Err(whole("no MKAERO1/MKAERO2 cards: give the Mach numbers and k at which to compute Q(k) (--mach, --k)".into()));
        }
        for (&(mach, _), (f, l)) in pairs.iter().zip(&pair_card) {
            crate::aero::check_mach(mach).map_err(|e| if *l > 0 { nerr(f, *l, format!("MKAERO: {e}")) } else { e })?;
        }
        let refc = deck_refc.map(|r| r.0).or(opts.refc).ok_or_else(|| whole("no AERO card with REFC: give the reference chord (--refc)".into()))?;
        let rhoref = deck_rhoref.map(|r| r.0).or(opts.rhoref);
        let text = lookup(files, bdf).map(|s| s.as_str()).unwrap_or("");
        // what would change the answer and is not modelled stops the import, at its card
        if let Some(c) = cards.iter().find(|c| DECK_REFUSED.iter().any(|(n, _)| *n == c.name)) {
            let why = DECK_REFUSED.iter().find(|(n, _)| *n == c.name).map_or("", |x| x.1);
            return Err(nerr(&c.file, c.line, format!("{} {}: {why}, which the deck's import does not model; give the modes and Q(k) by --op4", c.name, c.fields.first().map(|s| s.trim()).unwrap_or(""))));
        }
        let damping = structural_damping(&cards, bdf, text)?;
        let mut sweep = flutter_sweep(&cards, text, rhoref)?;
        // pairs asked in place of the MKAERO cards' may leave out the FLUTTER card's Mach: its
        // sweep then runs on the first block (the description says so)
        let mut sweep_moved = None;
        if let Some(sw) = sweep.as_mut() {
            if let Some(m) = sw.mach.filter(|m| replaced_pairs.is_some() && !pairs.iter().any(|p| (p.0 - m).abs() <= 1e-9)) {
                sw.mach = None;
                sweep_moved = Some(m);
            }
        }
        // the structure and its modes, from the cards already read (and its coordinate systems,
        // which the lattice and the splines use too)
        let structure = crate::fem::Structure::from_cards(&cards, &crate::fem::CaseControl::parse(bdf, text)?, bdf)?;
        let mut modes = structure.modes()?;
        let basis = modal_basis(&cards, opts.modes, &mut modes, bdf)?;
        let frames = &structure.frames;
        // the lattice and the boxes' motions
        let lattice = crate::aero::Lattice::from_cards_with(&cards, &|cid, p| {
            frames.get(&cid).map(|f| {
                let v = f.to_basic(p);
                [v.x, v.y, v.z]
            })
        })?;
        if lattice.boxes.is_empty() {
            return Err(whole("the deck has no CAERO1 panel: no lattice to compute Q(k) on (give the modes and Q(k) by --op4)".into()));
        }
        let motions = crate::assemble::box_motions(&cards, &lattice, frames, &modes)?;
        let geometry = crate::assemble::view_geometry(&cards, &lattice, frames, &modes, &motions)?;
        let q = vec![None; pairs.len()];
        // (the TABDMP1 that SDAMP selects is used; others are not)
        let unused = structure
            .unused
            .iter()
            .filter(|(n, _)| !DECK_AERO_CARDS.contains(&n.as_str()))
            .filter_map(|(n, c)| match (n.as_str(), &damping) {
                ("TABDMP1", Some(_)) if *c <= 1 => None,
                ("TABDMP1", Some(_)) => Some((n.clone(), c - 1)),
                _ => Some((n.clone(), *c)),
            })
            .collect();
        let scheme = dlm_scheme(text);
        let splines = crate::assemble::SPLINES
            .iter()
            .filter_map(|s| match cards.iter().filter(|c| c.name == *s).count() {
                0 => None,
                n => Some(format!("{n} {s}")),
            })
            .collect::<Vec<_>>()
            .join(", ");
        Ok(DeckImport { bdf: bdf.to_string(), opts: opts.clone(), geometry, lattice, motions, modes, pairs, pair_card, refc, rhoref, sweep, q, unused, scheme, splines, basis, replaced_pairs, sweep_moved, damping })
    }

    /// The number of (Mach, k) pairs, the steps.
    pub fn pairs(&self) -> usize {
        self.pairs.len()
    }

    /// The number of boxes of the lattice.
    pub fn boxes(&self) -> usize {
        self.lattice.boxes.len()
    }

    /// The number of modes.
    pub fn modes(&self) -> usize {
        self.modes.frequencies_rad.len()
    }

    /// The deck's cards that neither the structure nor the aerodynamics read, with their count
    /// (in the order they first appear).
    pub fn unused(&self) -> &[(String, usize)] {
        &self.unused
    }

    /// Compute Q at pair `i` (Mach, k).
    pub fn step(&mut self, i: usize) -> Result<(f64, f64)> {
        let &(mach, k) = self.pairs.get(i).ok_or_else(|| Error::Settings(format!("pair {i} of {} does not exist", self.pairs.len())))?;
        self.q[i] = Some(crate::assemble::generalized_forces_with(&self.lattice, &self.motions, mach, k, self.refc / 2.0, self.scheme)?);
        Ok((mach, k))
    }

    /// [`DeckImport::step`] with the factored AIC kept in `cache` (or taken from it).
    pub fn step_cached(&mut self, i: usize, cache: &mut crate::assemble::AicCache) -> Result<(f64, f64)> {
        let &(mach, k) = self.pairs.get(i).ok_or_else(|| Error::Settings(format!("pair {i} of {} does not exist", self.pairs.len())))?;
        self.q[i] = Some(crate::assemble::generalized_forces_cached(&self.lattice, &self.motions, mach, k, self.refc / 2.0, self.scheme, cache)?);
        Ok((mach, k))
    }

    /// [`DeckImport::step_cached`] at each of the pairs `which`, the AICs that `cache` does not
    /// hold computed together for each Mach number ([`crate::assemble::AicCache::prepare`]).
    pub fn steps_cached(&mut self, which: &[usize], cache: &mut crate::assemble::AicCache) -> Result<()> {
        if let Some(&i) = which.iter().find(|&&i| i >= self.pairs.len()) {
            return Err(Error::Settings(format!("pair {i} of {} does not exist", self.pairs.len())));
        }
        let mut machs: Vec<f64> = vec![];
        for &i in which {
            if !machs.iter().any(|m| m.to_bits() == self.pairs[i].0.to_bits()) {
                machs.push(self.pairs[i].0);
            }
        }
        for m in machs {
            let ks: Vec<f64> = which.iter().filter(|&&i| self.pairs[i].0.to_bits() == m.to_bits()).map(|&i| self.pairs[i].1).collect();
            cache.prepare(&self.lattice, m, &ks, self.refc / 2.0, self.scheme)?;
        }
        for &i in which {
            self.step_cached(i, cache)?;
        }
        Ok(())
    }

    /// Q at pair `i`, once computed.
    pub fn forces(&self, i: usize) -> Option<&DMatrix<C64>> {
        self.q.get(i).and_then(|q| q.as_ref())
    }

    /// Q at pair `i` computed elsewhere (another worker's [`DeckImport::step`] on the same
    /// deck): modes x modes, as [`DeckImport::forces`] gives it.
    pub fn set_forces(&mut self, i: usize, q: DMatrix<C64>) -> Result<()> {
        let n = self.modes();
        if i >= self.q.len() || q.shape() != (n, n) || q.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(Error::Settings(format!("Q for pair {i} of {}: expected {n} x {n} finite values", self.q.len())));
        }
        self.q[i] = Some(q);
        Ok(())
    }

    /// The data set, once every pair is computed.
    pub fn finish(self) -> Result<Model> {
        let bdf = self.bdf.as_str();
        let whole = |m: String| Error::Nastran { file: bdf.to_string(), line: None, message: m };
        let q_list: Vec<DMatrix<C64>> = self.q.into_iter().enumerate().map(|(i, q)| q.ok_or_else(|| whole(format!("Q at pair {} is not computed yet", i + 1)))).collect::<Result<_>>()?;
        let modes = &self.modes;
        let n = modes.frequencies_rad.len();
        let lattice = &self.lattice;
        let description = format!(
            "Computed from the Nastran deck {bdf} alone: {n} modes of its structure ({} grids), Q(k) by the doublet-lattice method ({}) on {} boxes of {} CAERO1 panel(s){}, splined by its {} card(s){}{}{}.",
            modes.grids.len(),
            match self.scheme {
                crate::aero::dlm::Scheme::Parabolic => "MSC Nastran's default: the parabolic kernel fit and Laschka's series, Rodden, Giesing and Kalman 1971",
                crate::aero::dlm::Scheme::Quartic => "NASTRAN QUARTICDLM = 1: the quartic kernel fit and Desmarais' series, Rodden, Taylor and McIntosh 1998",
            },
            lattice.boxes.len(),
            lattice.boxes.iter().map(|b| b.panel).collect::<std::collections::BTreeSet<_>>().len(),
            if lattice.symxz != 0 { format!(", SYMXZ = {}", lattice.symxz) } else { String::new() },
            self.splines,
            self.basis.as_ref().map(|b| format!("; it keeps {b}")).unwrap_or_default(),
            self.replaced_pairs.map(|n| format!("; at the (Mach, k) pairs of --mach and --k, in place of the {n} of its MKAERO cards")).unwrap_or_default(),
            self.sweep_moved.map(|m| format!(" (its FLUTTER card's Mach {m} is not among them: the sweep runs at the first Mach)")).unwrap_or_default()
        );
        let generalized = Generalized {
            mass: DMatrix::from_fn(n, n, |i, j| if i == j { modes.generalized_mass[i] } else { 0.0 }),
            stiffness: DMatrix::from_fn(n, n, |i, j| if i == j { modes.generalized_stiffness[i].max(0.0) } else { 0.0 }),
            omega: modes.frequencies_rad.clone(),
        };
        let mut model = build_model(Built { name: bdf, description, refc: self.refc, rhoref: self.rhoref, sweep: self.sweep, structure: generalized, pairs: self.pairs, pair_card: self.pair_card, q_list, ncols: n }, &self.opts, &whole)?;
        // (the view's lengths in the data's unit, as the reference length is)
        model.geometry = Some(self.geometry);
        model.structural_damping = self.damping;
        Ok(model)
    }
}
