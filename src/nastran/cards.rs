//! The aerodynamic cards an import reads beside the matrices: AERO (REFC, RHOREF), MKAERO1 and
//! MKAERO2 (the Mach and k pairs), and the FLUTTER card with its FLFACTs selected by the case
//! control's FMETHOD (the data set's default sweep).

use super::*;

/// Case-control FMETHOD ids in order of appearance.
pub(super) fn fmethods(text: &str) -> Vec<i64> {
    let mut v = Vec::new();
    for l in text.lines() {
        let u = l.trim().to_uppercase();
        if u.starts_with("BEGIN BULK") {
            break;
        }
        if let Some(rest) = u.strip_prefix("FMETHOD") {
            if let Some(x) = rest.trim().trim_start_matches('=').trim().split_whitespace().next() {
                if let Ok(id) = x.parse::<i64>() {
                    v.push(id);
                }
            }
        }
    }
    v
}

/// What a deck gives the import: its cards, the (Mach, k) pairs of its MKAERO cards with the
/// card (file, line) of each, and REFC and RHOREF of its AERO card with where they are.
#[derive(Default)]
pub(super) struct Deck {
    pub(super) cards: Vec<Card>,
    pub(super) pairs: Vec<(f64, f64)>,
    pub(super) pair_card: Vec<(String, usize)>,
    pub(super) refc: Option<(f64, (String, usize))>,
    pub(super) rhoref: Option<(f64, (String, usize))>,
}

pub(super) fn read_deck(bdf: &str, files: &HashMap<String, String>) -> Result<Deck> {
    let cards = read_bulk(bdf, files)?;
    let mut d = Deck::default();
    for c in &cards {
        match c.name.as_str() {
            "MKAERO1" => {
                let vals: Result<Vec<Option<f64>>> = (0..c.fields.len()).map(|j| num_field(c, j, "Mach or k")).collect();
                let vals = vals?;
                let machs: Vec<f64> = vals.iter().take(8).flatten().cloned().collect();
                let ks: Vec<f64> = vals.iter().skip(8).take(8).flatten().cloned().collect();
                if machs.is_empty() || ks.is_empty() {
                    return Err(nerr(&c.file, c.line, "MKAERO1 needs Mach numbers and a continuation with k values"));
                }
                for (j, &m) in machs.iter().enumerate() {
                    if m < 0.0 {
                        return Err(nerr(&c.file, c.line, format!("MKAERO1: Mach number {} = {m} is negative", j + 1)));
                    }
                }
                for (j, &k) in ks.iter().enumerate() {
                    if k < 0.0 {
                        return Err(nerr(&c.file, c.line, format!("MKAERO1: reduced frequency {} = {k} is negative", j + 1)));
                    }
                }
                for &m in &machs {
                    for &k in &ks {
                        d.pairs.push((m, k));
                        d.pair_card.push((c.file.clone(), c.line));
                    }
                }
            }
            "MKAERO2" => {
                let vals: Vec<f64> = (0..c.fields.len()).map(|j| num_field(c, j, "Mach or k")).collect::<Result<Vec<_>>>()?.into_iter().flatten().collect();
                if vals.len() % 2 != 0 {
                    return Err(nerr(&c.file, c.line, "MKAERO2 needs (Mach, k) pairs"));
                }
                for (j, p) in vals.chunks(2).enumerate() {
                    if p[0] < 0.0 || p[1] < 0.0 {
                        return Err(nerr(&c.file, c.line, format!("MKAERO2: pair {} (Mach {}, k {}) has a negative value", j + 1, p[0], p[1])));
                    }
                    d.pairs.push((p[0], p[1]));
                    d.pair_card.push((c.file.clone(), c.line));
                }
            }
            "AERO" => {
                if let Some(r) = num_field(c, 2, "REFC")? {
                    if r <= 0.0 {
                        return Err(nerr(&c.file, c.line, format!("AERO: field 4 (REFC) = {r} must be > 0")));
                    }
                    d.refc = Some((r, (c.file.clone(), c.line)));
                }
                if let Some(r) = num_field(c, 3, "RHOREF")? {
                    if r <= 0.0 {
                        return Err(nerr(&c.file, c.line, format!("AERO: field 5 (RHOREF) = {r} must be > 0")));
                    }
                    d.rhoref = Some((r, (c.file.clone(), c.line)));
                }
            }
            _ => {}
        }
    }
    d.cards = cards;
    Ok(d)
}

pub(super) fn num_field(c: &Card, idx: usize, what: &str) -> Result<Option<f64>> {
    match c.fields.get(idx) {
        None => Ok(None),
        Some(s) if s.trim().is_empty() => Ok(None),
        Some(s) => parse_real(s).map(Some).ok_or_else(|| nerr(&c.file, c.line, format!("{}: field {} ({what}) {:?} is not a finite number (within 1e100)", c.name, idx + 2, s.trim()))),
    }
}

/// The sweep of the FLUTTER card selected by the last FMETHOD of the case control (or the
/// last FLUTTER card): velocities from its FLFACT, at RHOREF times its density ratio.
pub(super) fn flutter_sweep(cards: &[Card], deck: &str, rhoref: Option<f64>) -> Result<Option<SweepSpec>> {
    let flutters: Vec<&Card> = cards.iter().filter(|c| c.name == "FLUTTER").collect();
    if flutters.is_empty() {
        return Ok(None);
    }
    let ids = fmethods(deck);
    let chosen = ids
        .last()
        .and_then(|id| flutters.iter().find(|c| c.fields.first().and_then(|s| s.parse::<i64>().ok()) == Some(*id)))
        .or(flutters.last())
        .copied();
    let c = match chosen {
        Some(c) => c,
        None => return Ok(None),
    };
    let fid = |j: usize| c.fields.get(j).and_then(|s| s.trim().parse::<i64>().ok());
    // the values of the FLFACT card `id`, each checked by `ok` (what it must be, else the message)
    let flfact = |id: Option<i64>, what: &str, ok: fn(f64) -> bool, must: &str| -> Result<Vec<f64>> {
        let id = match id {
            Some(i) => i,
            None => return Ok(vec![]),
        };
        let card = match cards.iter().find(|f| f.name == "FLFACT" && f.fields.first().and_then(|s| s.trim().parse::<i64>().ok()) == Some(id)) {
            Some(x) => x,
            None => return Ok(vec![]),
        };
        let values = flfact_values(card, id)?;
        if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !ok(**v)) {
            return Err(nerr(&card.file, card.line, format!("FLFACT {id} ({what} of FLUTTER {}): value {} = {v} {must}", c.fields.first().map(|s| s.trim()).unwrap_or(""), i + 1)));
        }
        Ok(values)
    };
    let dens = flfact(fid(2), "density ratios", |v| v > 0.0, "must be > 0")?;
    let mach = flfact(fid(3), "Mach numbers", |v| v >= 0.0, "must be >= 0")?;
    let vel: Vec<f64> = flfact(fid(4), "velocities", |_| true, "")?.into_iter().map(f64::abs).collect();
    if vel.len() < 2 {
        return Ok(None);
    }
    let vmin = vel.iter().cloned().fold(f64::INFINITY, f64::min);
    let vmax = vel.iter().cloned().fold(0.0, f64::max);
    if !(vmin > 0.0 && vmax > vmin) {
        return Ok(None);
    }
    let ratio = dens.first().copied().unwrap_or(1.0);
    Ok(Some(SweepSpec {
        kind: SweepKind::Velocity,
        from: vmin,
        to: vmax,
        points: vel.len().max(50),
        density: rhoref.map(|r| r * ratio),
        velocity: None,
        mach: mach.first().copied(),
    }))
}

/// The values of an FLFACT card: listed, or generated by `F1, THRU, FNF, NF`; every one a
/// finite number (a bad one is an error naming the card's line and the value's index).
pub(super) fn flfact_values(card: &Card, id: i64) -> Result<Vec<f64>> {
    let f = &card.fields[1..];
    let finite = |s: &str| parse_real(s).filter(|v| v.is_finite());
    if f.get(1).map(|s| s.trim().eq_ignore_ascii_case("THRU")).unwrap_or(false) {
        let a = finite(&f[0]).ok_or_else(|| nerr(&card.file, card.line, format!("FLFACT {id}: F1 {:?} is not a finite number (within 1e100)", f[0].trim())))?;
        let b = f.get(2).and_then(|s| finite(s)).ok_or_else(|| nerr(&card.file, card.line, format!("FLFACT {id}: FNF is not a finite number (within 1e100)")))?;
        let nf = f.get(3).and_then(|s| s.trim().parse::<usize>().ok()).ok_or_else(|| nerr(&card.file, card.line, format!("FLFACT {id}: NF is not a whole number")))?;
        if nf > MAX_FLFACT {
            return Err(nerr(&card.file, card.line, format!("FLFACT {id}: NF = {nf} is over the limit of {MAX_FLFACT} values")));
        }
        return Ok((0..nf).map(|i| a + (b - a) * i as f64 / (nf.max(2) - 1) as f64).collect());
    }
    // every value a finite number (a bad one is an error, never dropped)
    f.iter()
        .enumerate()
        .filter(|(_, s)| !s.trim().is_empty())
        .map(|(i, s)| finite(s).ok_or_else(|| nerr(&card.file, card.line, format!("FLFACT {id}: value {} {:?} is not a finite number (within 1e100)", i + 1, s.trim()))))
        .collect()
}

/// The modal structural damping a deck's case control selects: `SDAMP(ING) = TID` names a
/// TABDMP1 (TID, TYPE G/CRIT/Q, then pairs f_i g_i from field 10 on, to ENDT; SKIP pairs left
/// out), entering as PARAM KDAMP says (1 or absent: viscous; -1: complex stiffness). None
/// without SDAMP. Each error names its card and field.
pub(crate) fn structural_damping(cards: &[Card], bdf: &str, text: &str) -> Result<Option<crate::damping::StructuralDamping>> {
    use crate::damping::{DampingUnit, Kdamp, StructuralDamping};
    let sdamp = crate::fem::CaseControl::parse(bdf, text)?.sdamp;
    let Some((id, line)) = sdamp else { return Ok(None) };
    let card = cards
        .iter()
        .find(|c| c.name == "TABDMP1" && c.fields.first().and_then(|f| f.trim().parse::<i64>().ok()) == Some(id))
        .ok_or_else(|| nerr(bdf, line, format!("SDAMP = {id}: no TABDMP1 {id} in the deck")))?;
    let at = |m: String| nerr(&card.file, card.line, format!("TABDMP1 {id}: {m}"));
    let ty = card.fields.get(1).map(|s| s.trim()).unwrap_or("");
    let unit = DampingUnit::parse(ty).ok_or_else(|| at(format!("field 3 (TYPE) {ty:?} is not G, CRIT or Q")))?;
    let (mut f, mut g) = (vec![], vec![]);
    let mut j = 8;
    let mut ended = false;
    while j < card.fields.len() {
        let (a, b) = (card.fields[j].trim(), card.fields.get(j + 1).map(|s| s.trim()).unwrap_or(""));
        if a.eq_ignore_ascii_case("ENDT") || b.eq_ignore_ascii_case("ENDT") {
            ended = true;
            break;
        }
        if a.eq_ignore_ascii_case("SKIP") || b.eq_ignore_ascii_case("SKIP") || (a.is_empty() && b.is_empty()) {
            j += 2;
            continue;
        }
        let num = |s: &str, k: usize| parse_real(s).ok_or_else(|| at(format!("field {} of the table ({} of pair {}) {s:?} is not a number", k - 7, if k % 2 == 0 { "f" } else { "g" }, (k - 8) / 2 + 1)));
        f.push(num(a, j)?);
        g.push(num(b, j + 1)?);
        j += 2;
    }
    if !ended {
        return Err(at("no ENDT: the table's end is marked by ENDT after its last pair".into()));
    }
    let kdamp = match cards.iter().find(|c| c.name == "PARAM" && c.fields.first().is_some_and(|k| k.trim().eq_ignore_ascii_case("KDAMP"))) {
        None => Kdamp::Viscous,
        Some(c) => {
            let v = c.fields.get(1).map(|s| s.trim()).unwrap_or("");
            match v.parse::<i64>() {
                Ok(x) => Kdamp::from_value(x),
                Err(_) => return Err(nerr(&c.file, c.line, format!("PARAM KDAMP: field 3 (V1) {v:?} is not an integer (1: viscous, -1: complex stiffness)"))),
            }
        }
    };
    StructuralDamping::new(unit, f, g, kdamp, &format!("TABDMP1 {id}")).map(Some).map_err(|e| match e {
        Error::Settings(m) => nerr(&card.file, card.line, m),
        e => e,
    })
}
