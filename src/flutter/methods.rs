//! The methods' registry: one [`Entry`] per solution method, with its name and parameter (how
//! the command line and the page name it and how it is parsed), its family (what the sweep,
//! the reports and the closed loop do with it), its rows in the page's method table, and the
//! system it builds. Adding a method is one module (its [`FlutterSystem`]) and one entry in
//! [`METHODS`]. Within a family, the family's own code tells its members apart (`rational.rs`
//! builds Padé's or minimum-state's fit by the entry, the non-Padé fit takes real coefficients
//! for `nonpade-real`, the session computes the non-Padé entry's extra rows by their keys).

use super::*;

/// What kind of aerodynamics a method solves with; the analysis, the reports and the closed
/// loop ask only this.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Non-Padé parabolas fitted over each row's window (the windows, their automatic rule,
    /// the live drag); a state-space form.
    NonPade,
    /// Rational fits over one fit range with aerodynamic states (Padé lags, minimum-state
    /// states); a state-space form.
    Rational,
    /// The table itself, interpolated at each root's k, in the frequency domain along the
    /// flight-condition sweep (p-k, the g-method).
    Table,
    /// The table swept in k, each k's flight condition found from the root (the k-method,
    /// V-g); its own analysis ([`kmethod::analyze`]).
    KSweep,
}

impl Family {
    /// The method's aerodynamics are a fit (non-Padé, Padé, minimum-state): away from the fit's
    /// range its roots are the fit's extrapolation, and it has its own divergence (a real root
    /// crossing zero).
    pub fn fitted(self) -> bool {
        matches!(self, Family::NonPade | Family::Rational)
    }

    /// The closed loop is a state matrix (the fitted methods), not the transfer function at
    /// each root.
    pub fn state_form(self) -> bool {
        self.fitted()
    }

    /// In words, for the page and the docs.
    pub fn as_str(self) -> &'static str {
        match self {
            Family::NonPade => "nonpade",
            Family::Rational => "rational",
            Family::Table => "table",
            Family::KSweep => "k-sweep",
        }
    }
}

/// A method's integer parameter (`pade:N`, `ms:N`).
#[derive(Debug)]
pub struct Param {
    /// What it counts, for the messages ("lag terms").
    pub what: &'static str,
    /// Smallest value.
    pub min: usize,
    /// Largest value.
    pub max: usize,
    /// The value of the bare name (`ms` alone), or None when the parameter must be given.
    pub default: Option<usize>,
}

/// A row of the page's method table.
#[derive(Debug)]
pub struct Row {
    /// The row's key: a method's name (`pk`, `pade:2`) or a session variant of it
    /// (`nonpade-auto`, [`crate::session::Session::analyze_method`]).
    pub key: &'static str,
    /// The row's label.
    pub label: &'static str,
    /// The row is computed over the page's current windows (a drag makes it stale).
    pub windows: bool,
}

/// The system a method builds for a block and the settings, over the given windows (used by
/// the non-Padé methods only).
pub type Build = fn(&Model, &AeroBlock, &Settings, &[Window]) -> Result<System>;

/// One solution method.
#[derive(Debug)]
pub struct Entry {
    /// The name on the command line and in reports (`pade`, with its parameter `pade:2`).
    pub name: &'static str,
    /// Its parameter, if it takes one.
    pub param: Option<Param>,
    /// What kind of aerodynamics it solves with.
    pub family: Family,
    /// Its state matrix is real (real coefficients): complex stiffness has no place in it.
    pub real_state: bool,
    /// Its rows in the page's method table.
    pub rows: &'static [Row],
    /// The system it builds; None for the k-method, which sweeps k in its own analysis.
    pub build: Option<Build>,
    /// The closed loop is open to it.
    pub closed_loop: bool,
}

const fn row(key: &'static str, label: &'static str) -> Row {
    Row { key, label, windows: false }
}

fn build_nonpade(model: &Model, block: &AeroBlock, settings: &Settings, windows: &[Window]) -> Result<System> {
    Ok(System::NonPade { fit: fit::nonpade(model, block, &nonpade_options(settings, windows))? })
}

fn build_rational(model: &Model, block: &AeroBlock, settings: &Settings, _windows: &[Window]) -> Result<System> {
    rational_system(model, block, settings, settings.pade_range.unwrap_or_else(|| default_pade_range(model, block, settings)), &[])
}

fn build_pk(_model: &Model, block: &AeroBlock, settings: &Settings, _windows: &[Window]) -> Result<System> {
    let kfloor = block.k.iter().cloned().find(|&k| k > 0.0).unwrap_or(1e-3);
    Ok(System::PK(PkSystem { interp: block.interpolant(settings.spline), kfloor, unsettled: Default::default() }))
}

fn build_g(_model: &Model, block: &AeroBlock, settings: &Settings, _windows: &[Window]) -> Result<System> {
    Ok(System::Other(std::sync::Arc::new(gmethod::GSystem::new(block, settings.spline)?)))
}

/// p-k (Nastran's PK form) on the interpolated table.
pub const PK: Entry = Entry { name: "pk", param: None, family: Family::Table, real_state: false, rows: &[row("pk", "p-k (reference)")], build: Some(build_pk), closed_loop: true };
/// The non-Padé complex parabola (seed Eq. 2), order 2n.
pub const NON_PADE: Entry = Entry {
    name: "nonpade",
    param: None,
    family: Family::NonPade,
    real_state: false,
    rows: &[
        Row { key: "nonpade", label: "non-Padé, current windows", windows: true },
        row("nonpade-auto", "non-Padé, the automatic rule (every pass)"),
        row("nonpade-fixed", "non-Padé, the automatic windows fixed (one sweep)"),
        row("nonpade-full", "non-Padé, unrestricted (all k)"),
    ],
    build: Some(build_nonpade),
    closed_loop: true,
};
/// The non-Padé parabola with real coefficients, order 2n.
pub const NON_PADE_REAL: Entry = Entry {
    name: "nonpade-real",
    param: None,
    family: Family::NonPade,
    real_state: true,
    rows: &[Row { key: "nonpade-real", label: "non-Padé, real coefficients", windows: true }],
    build: Some(build_nonpade),
    closed_loop: true,
};
/// Roger's Padé with n_L lag terms, order 2n + n n_L.
pub const PADE: Entry = Entry {
    name: "pade",
    param: Some(Param { what: "lag terms", min: 0, max: 6, default: None }),
    family: Family::Rational,
    real_state: true,
    rows: &[row("pade:1", "Padé n_L = 1"), row("pade:2", "Padé n_L = 2"), row("pade:3", "Padé n_L = 3"), row("pade:4", "Padé n_L = 4")],
    build: Some(build_rational),
    closed_loop: true,
};
/// Karpel's minimum-state approximation with N aerodynamic states, order 2n + N.
pub const MIN_STATE: Entry = Entry {
    name: "ms",
    param: Some(Param { what: "minimum-state aerodynamic states", min: 1, max: 64, default: Some(fit::minstate::MS_DEFAULT_STATES) }),
    family: Family::Rational,
    real_state: true,
    rows: &[row("ms", "minimum-state")],
    build: Some(build_rational),
    closed_loop: true,
};
/// The k-method (V-g) on the table.
pub const K: Entry = Entry { name: "k", param: None, family: Family::KSweep, real_state: false, rows: &[row("k", "k-method")], build: None, closed_loop: true };
/// Chen's g-method (damping perturbation) on the table ([`gmethod`]).
pub const G: Entry = Entry { name: "g", param: None, family: Family::Table, real_state: false, rows: &[row("g", "g-method (Chen)")], build: Some(build_g), closed_loop: false };

/// Every method, in the order of the page's method table.
pub const METHODS: &[&Entry] = &[&PK, &NON_PADE, &NON_PADE_REAL, &PADE, &MIN_STATE, &K, &G];

/// A solution method: its registry entry and its parameter (0 for a method without one).
#[derive(Clone, Copy)]
pub struct Method {
    entry: &'static Entry,
    n: usize,
}

impl PartialEq for Method {
    fn eq(&self, other: &Method) -> bool {
        self.entry.name == other.entry.name && self.n == other.n
    }
}

impl Eq for Method {}

impl std::fmt::Debug for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

#[allow(non_upper_case_globals)]
impl Method {
    /// Non-Padé.
    pub const NonPade: Method = Method { entry: &NON_PADE, n: 0 };
    /// Non-Padé with real coefficients.
    pub const NonPadeReal: Method = Method { entry: &NON_PADE_REAL, n: 0 };
    /// p-k.
    pub const PK: Method = Method { entry: &PK, n: 0 };
    /// The k-method.
    pub const K: Method = Method { entry: &K, n: 0 };

    /// Padé with `n` lag terms (no check of the range: [`Method::parse`] checks it).
    pub const fn pade(n: usize) -> Method {
        Method { entry: &PADE, n }
    }

    /// Minimum-state with `n` aerodynamic states.
    pub const fn min_state(n: usize) -> Method {
        Method { entry: &MIN_STATE, n }
    }

    /// Parse a method's name as [`Entry::usage`] lists them (`nonpade`, `pade:N`, `ms[:N]`, ...).
    pub fn parse(s: &str) -> Result<Method> {
        for &entry in METHODS {
            let (name, n) = match s.split_once(':') {
                Some((name, n)) => (name, Some(n)),
                None => (s, None),
            };
            if name != entry.name {
                continue;
            }
            return match (&entry.param, n) {
                (None, None) => Ok(Method { entry, n: 0 }),
                (Some(p), None) => match p.default {
                    Some(n) => Ok(Method { entry, n }),
                    None => Err(Error::Settings(format!("--method {s}: give the number of {} as {}:N, {} to {}", p.what, entry.name, p.min, p.max))),
                },
                (Some(p), Some(n)) => match n.parse::<usize>() {
                    Ok(n) if (p.min..=p.max).contains(&n) => Ok(Method { entry, n }),
                    _ => Err(Error::Settings(format!("--method {s}: the number of {} must be {} to {}", p.what, p.min, p.max))),
                },
                (None, Some(_)) => Err(Error::Settings(format!("--method {s}: {} takes no number", entry.name))),
            };
        }
        let names: Vec<String> = usage().split('|').map(String::from).collect();
        Err(Error::Settings(format!("unknown method {s:?}; expected {} or {}", names[..names.len() - 1].join(", "), names[names.len() - 1])))
    }

    /// The name used on the command line and in reports (`pade:2`).
    pub fn name(&self) -> String {
        match self.entry.param {
            Some(_) => format!("{}:{}", self.entry.name, self.n),
            None => self.entry.name.to_string(),
        }
    }

    /// Its registry entry.
    pub fn entry(&self) -> &'static Entry {
        self.entry
    }

    /// Its family.
    pub fn family(&self) -> Family {
        self.entry.family
    }

    /// Its parameter (Padé's lag terms, minimum-state's states; 0 for the others).
    pub fn param(&self) -> usize {
        self.n
    }

    /// The same method (ignoring its parameter) as `entry`.
    pub fn is(&self, entry: &Entry) -> bool {
        self.entry.name == entry.name
    }
}

impl Entry {
    /// How the usage text writes it (`pade:N`, `ms[:N]`, `pk`).
    pub fn usage(&self) -> String {
        match &self.param {
            Some(Param { default: Some(_), .. }) => format!("{}[:N]", self.name),
            Some(_) => format!("{}:N", self.name),
            None => self.name.to_string(),
        }
    }
}

/// The methods as the usage text lists them: `nonpade|nonpade-real|pade:N|...`, in the
/// command line's order (the fits first).
pub fn usage() -> String {
    let order = [&NON_PADE, &NON_PADE_REAL, &PADE, &MIN_STATE];
    order.iter().copied().chain(METHODS.iter().copied().filter(|e| !order.iter().any(|o| o.name == e.name))).map(|e| e.usage()).collect::<Vec<_>>().join("|")
}

/// The names of the methods whose entry passes `keep`, for the messages (`pk, nonpade, k, g`:
/// the methods that take complex stiffness, `|e| !e.real_state`).
pub fn names_where(keep: impl Fn(&Entry) -> bool) -> String {
    METHODS.iter().filter(|e| keep(e)).map(|e| e.name).collect::<Vec<_>>().join(", ")
}

/// The page's method table: every method's rows in order, as `{key, label, family, windows,
/// closed_loop}`.
pub fn table_rows() -> serde_json::Value {
    serde_json::Value::Array(
        METHODS
            .iter()
            .flat_map(|e| e.rows.iter().map(move |r| serde_json::json!({"key": r.key, "label": r.label, "family": e.family.as_str(), "windows": r.windows, "closed_loop": e.closed_loop})))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_back_to_its_method() {
        for &e in METHODS {
            let m = match &e.param {
                Some(p) => Method::parse(&format!("{}:{}", e.name, p.max)).unwrap(),
                None => Method::parse(e.name).unwrap(),
            };
            assert!(m.is(e));
            assert_eq!(Method::parse(&m.name()).unwrap(), m);
            // every table row's key is a method's name or a variant the session knows
            for r in e.rows {
                assert!(Method::parse(r.key).is_ok() || r.key.starts_with(e.name), "{}", r.key);
            }
        }
        assert_eq!(Method::parse("ms").unwrap(), Method::min_state(fit::minstate::MS_DEFAULT_STATES));
        assert!(Method::parse("pade:7").is_err());
        assert!(Method::parse("pade").is_err());
        assert!(Method::parse("pk:2").is_err());
        assert!(Method::parse("ms:0").is_err());
        assert_ne!(Method::pade(2), Method::pade(3));
        assert_eq!(usage(), "nonpade|nonpade-real|pade:N|ms[:N]|pk|k|g");
    }
}
