//! The import with an OUTPUT4 file (`import nastran --op4`): the matrices, the deck's cards and
//! an f06 into a data set, and [`build_model`], the one composition both imports end in.

use super::*;

/// Import a Nastran set: bulk data (with includes) `bdf`, OUTPUT4 text `op4`, f06 text `f06`.
/// `files` holds every text by name (the deck, its includes, the op4 and the f06).
pub fn import(bdf: Option<&str>, op4: &str, f06: Option<&str>, files: &HashMap<String, String>, opts: &ImportOptions) -> Result<Model> {
    let op4_text = lookup(files, op4).ok_or_else(|| Error::Io { file: op4.to_string(), message: "file not provided".into() })?;
    let mats = read_op4(op4, op4_text)?;
    let Deck { cards, mut pairs, mut pair_card, refc: deck_refc, rhoref: deck_rhoref } = bdf.map(|b| read_deck(b, files)).transpose()?.unwrap_or_default();
    // where REFC and RHOREF came from, for messages
    let refc_at = deck_refc.as_ref().map(|(_, at)| at.clone());
    let rhoref_at = deck_rhoref.as_ref().map(|(_, at)| at.clone());
    let refc = deck_refc.map(|(r, _)| r).or(opts.refc);
    let rhoref = deck_rhoref.map(|(r, _)| r).or(opts.rhoref);
    let sweep = match bdf {
        Some(bdf) => flutter_sweep(&cards, lookup(files, bdf).map(|s| s.as_str()).unwrap_or(""), rhoref)?,
        None => None,
    };
    let damping = match bdf {
        Some(bdf) => structural_damping(&cards, bdf, lookup(files, bdf).map(|s| s.as_str()).unwrap_or(""))?,
        None => None,
    };
    // what the messages about the deck as a whole name: the deck, else the OUTPUT4 file
    let deck = bdf.unwrap_or(op4);
    let whole = |m: String| Error::Nastran { file: deck.to_string(), line: None, message: m };
    // an option the deck overrides would not take effect: refused
    for (given, at, card, option) in [(opts.refc, &refc_at, "REFC", "--refc"), (opts.rhoref, &rhoref_at, "RHOREF", "--rhoref")] {
        if let (Some(x), Some((f, l))) = (given, at) {
            return Err(nerr(f, *l, format!("AERO gives {card}, which {option} {x} would replace: {option} is for an OUTPUT4 file without an AERO card (leave it out, or edit the card)")));
        }
    }
    if opts.mach_k.is_some() && !pairs.is_empty() {
        let (f, l) = &pair_card[0];
        return Err(nerr(f, *l, "the MKAERO cards give the (Mach, k) list, which --k and --mach would replace: they are for an OUTPUT4 file without MKAERO cards (leave them out)"));
    }
    if pairs.is_empty() {
        pairs = opts.mach_k.clone().unwrap_or_default();
        // the list gives the k of the OUTPUT4 matrices in their order: increasing, each once (a
        // list out of order would pair the matrices with other k)
        if let Some(j) = (1..pairs.len()).find(|&j| !(pairs[j].1 > pairs[j - 1].1)) {
            return Err(Error::Settings(format!("--k: k {} = {} is not above k {} = {}: the list gives the k of the OUTPUT4 matrices in their order, increasing, each once", j + 1, pairs[j].1, j, pairs[j - 1].1)));
        }
        pair_card = vec![(deck.to_string(), 0); pairs.len()];
    }
    if pairs.is_empty() {
        return Err(whole("no MKAERO1/MKAERO2 cards: give the (Mach, k) list of the aero matrices (--mach, --k)".into()));
    }
    if let Some(r) = rhoref.filter(|r| !(*r > 0.0)) {
        return Err(whole(format!("the reference density (--rhoref) {r} must be > 0")));
    }
    let refc = refc.ok_or_else(|| whole("no AERO card with REFC: give the reference chord (--refc)".into()))?;
    if !(refc > 0.0) {
        return Err(match refc_at {
            Some((f, l)) => nerr(&f, l, format!("AERO: REFC = {refc} must be > 0")),
            None => whole(format!("the reference chord (--refc) {refc} must be > 0")),
        });
    }
    // aero matrices
    let want = opts.matrix.clone();
    let aero: Vec<&Op4Matrix> = mats
        .iter()
        .filter(|m| match &want {
            Some(w) => m.name.eq_ignore_ascii_case(w),
            None => m.name.eq_ignore_ascii_case("QHH") || m.name.eq_ignore_ascii_case("QHHL"),
        })
        .collect();
    if aero.is_empty() {
        return Err(Error::Nastran { file: op4.to_string(), line: None, message: format!("no {} matrix in the file (found: {})", want.unwrap_or_else(|| "QHH or QHHL".into()), mats.iter().map(|m| m.name.clone()).collect::<Vec<_>>().join(", ")) });
    }
    let nrow = aero[0].data.nrows();
    let mut q_list: Vec<DMatrix<C64>> = Vec::new();
    for m in &aero {
        if m.data.nrows() != nrow {
            return Err(Error::Nastran { file: op4.to_string(), line: None, message: format!("matrix {} has {} rows, the first has {nrow}", m.name, m.data.nrows()) });
        }
        let nc = m.data.ncols();
        // a wide matrix holds several k side by side
        let width = if nc % pairs.len() == 0 && nc / pairs.len() >= nrow && aero.len() == 1 { nc / pairs.len() } else { nc };
        for s in 0..nc / width {
            q_list.push(m.data.columns(s * width, width).into_owned());
        }
    }
    if q_list.len() != pairs.len() {
        return Err(Error::Nastran { file: op4.to_string(), line: None, message: format!("{} aero matrices for {} (Mach, k) pairs of the MKAERO cards", q_list.len(), pairs.len()) });
    }
    let ncols = q_list[0].ncols();
    // structure
    let (mass, stiffness, omega) = match f06 {
        Some(f) => {
            let text = lookup(files, f).ok_or_else(|| Error::Io { file: f.to_string(), message: "file not provided".into() })?;
            let rows = read_f06_eigenvalues(f, text)?;
            if rows.len() < nrow {
                return Err(Error::Nastran { file: f.to_string(), line: None, message: format!("the eigenvalue table has {} modes, the aero matrices {nrow}", rows.len()) });
            }
            let r = &rows[..nrow];
            (
                DMatrix::from_fn(nrow, nrow, |i, j| if i == j { r[i].mass } else { 0.0 }),
                DMatrix::from_fn(nrow, nrow, |i, j| if i == j { r[i].stiffness } else { 0.0 }),
                r.iter().map(|x| x.radians).collect::<Vec<f64>>(),
            )
        }
        None => {
            let get = |nm: &str| mats.iter().find(|m| m.name.eq_ignore_ascii_case(nm)).map(|m| m.data.map(|z| z.re));
            match (get("MHH"), get("KHH")) {
                (Some(m), Some(k)) if m.nrows() == nrow && k.nrows() == nrow && m.ncols() == nrow && k.ncols() == nrow => {
                    let om = (0..nrow).map(|i| (k[(i, i)] / m[(i, i)]).max(0.0).sqrt()).collect();
                    (m, k, om)
                }
                _ => return Err(Error::Nastran { file: op4.to_string(), line: None, message: "no f06 given and no MHH/KHH matrices of the aero matrices' size in the OUTPUT4 file".into() }),
            }
        }
    };
    let others = [bdf, f06].iter().flatten().cloned().collect::<Vec<_>>().join(", ");
    let description = if others.is_empty() { format!("Imported from Nastran: {op4} (QHH).") } else { format!("Imported from Nastran: {op4} (QHH), {others}.") };
    let name = bdf.unwrap_or(op4);
    let structure = Generalized { mass, stiffness, omega };
    let mut model = build_model(Built { name, description, refc, rhoref, sweep, structure, pairs, pair_card, q_list, ncols }, opts, &whole)?;
    model.structural_damping = damping;
    Ok(model)
}

/// The generalized structure of the modes: mass, stiffness (diagonal for normal modes) and the
/// in-vacuo frequencies (rad/s).
pub(super) struct Generalized {
    pub(super) mass: DMatrix<f64>,
    pub(super) stiffness: DMatrix<f64>,
    pub(super) omega: Vec<f64>,
}

/// What an import has gathered, for [`build_model`].
pub(super) struct Built<'a> {
    pub(super) name: &'a str,
    pub(super) description: String,
    pub(super) refc: f64,
    pub(super) rhoref: Option<f64>,
    pub(super) sweep: Option<SweepSpec>,
    pub(super) structure: Generalized,
    pub(super) pairs: Vec<(f64, f64)>,
    pub(super) pair_card: Vec<(String, usize)>,
    pub(super) q_list: Vec<DMatrix<C64>>,
    pub(super) ncols: usize,
}

/// The data set of an import: the modes named as Nastran numbers them (rigid where the in-vacuo
/// frequency is at most 1e-4 of the largest), the aero matrices grouped by Mach and sorted by k
/// (a k twice in one Mach is an error naming its cards), validated through the format itself.
pub(super) fn build_model(b: Built, opts: &ImportOptions, whole: &dyn Fn(String) -> Error) -> Result<Model> {
    let Built { name, mut description, refc, rhoref, sweep, structure, pairs, pair_card, q_list, ncols } = b;
    let Generalized { mass, stiffness, omega } = structure;
    let nrow = omega.len();
    let wmax = omega.iter().cloned().fold(0.0, f64::max);
    let mut modes: Vec<Mode> = (0..nrow)
        .map(|i| {
            let rigid = omega[i] <= 1e-4 * wmax;
            Mode {
                name: if rigid { format!("mode {} (rigid)", i + 1) } else { format!("mode {} ({:.4} Hz)", i + 1, omega[i] / (2.0 * std::f64::consts::PI)) },
                kind: if rigid { ModeKind::Rigid } else { ModeKind::Structural },
            }
        })
        .collect();
    for j in nrow..ncols {
        modes.push(Mode { name: format!("input {}", j + 1), kind: ModeKind::Control });
    }
    // group by Mach
    let mut machs: Vec<f64> = Vec::new();
    for &(m, _) in &pairs {
        if !machs.iter().any(|&x| (x - m).abs() < 1e-9) {
            machs.push(m);
        }
    }
    machs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    let mut blocks = Vec::new();
    for &m in &machs {
        let mut entries: Vec<(f64, DMatrix<C64>, usize)> = pairs.iter().zip(&q_list).enumerate().filter(|(_, (p, _))| (p.0 - m).abs() < 1e-9).map(|(i, (p, q))| (p.1, q.clone(), i)).collect();
        entries.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
        for w in entries.windows(2) {
            if w[0].0 == w[1].0 {
                let (f, l) = &pair_card[w[1].2];
                let message = format!("Mach {m}: k = {} appears twice in the MKAERO cards (pairs {} and {})", w[0].0, w[0].2 + 1, w[1].2 + 1);
                return Err(if *l > 0 { nerr(f, *l, message) } else { whole(message) });
            }
        }
        blocks.push(AeroBlock::new(m, entries.iter().map(|e| e.0).collect(), entries.into_iter().map(|e| e.1).collect()));
    }
    if let Some(d) = &opts.description {
        description = format!("{description} {d}");
    }
    let model = Model {
        name: opts.name.clone().unwrap_or_else(|| name.rsplit(['/', '\\']).next().unwrap_or("nastran").trim_end_matches(".bdf").to_string()),
        description,
        units: opts.units.unwrap_or(Units::SI),
        length_unit: opts.length_unit.clone(),
        reference_length: refc / 2.0,
        density: rhoref,
        velocity: None,
        modes,
        mass,
        stiffness,
        damping: DMatrix::zeros(nrow, nrow),
        aero: blocks,
        sweep,
        control: None,
        geometry: None,
        structural_damping: None,
    };
    // validate through the format itself; what it finds is named as a field of the imported data
    Model::from_value(&model.to_value()).map_err(|e| match e {
        Error::Invalid { field, message, .. } => whole(format!("the imported data's {field}: {message}")),
        e => e,
    })
}
