//! The `flutter-aero/1` data format: reading, validation and writing.
//!
//! See `docs/flutter-aero-1.md` for the specification and a complete example.
//! Convention: `M q'' + B q' + K q = q_D Q(ik) q` with `q_D = rho V^2 / 2` and `k = omega b / V`
//! (Nastran's QHH sign). Rows of `Q` are the structural and rigid modes; columns are those modes,
//! then the control columns, then the gust columns, in the order of `modes`.

use crate::error::{Error, Result};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use serde_json::{json, Map, Value};

use crate::interp::{Interpolant, Spline};
use crate::limits::{MAX_BLOCKS, MAX_K, MAX_MODES, MAX_Q_ENTRIES, MAX_SWEEP_POINTS};

/// Schema tag of the format.
pub const SCHEMA: &str = "flutter-aero/1";

/// Unit system of all stored numbers. Display units never change stored numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// m, kg, s.
    SI,
    /// in or ft, lbf, s (consistent; slug or slinch masses).
    US,
}

impl Units {
    /// The name used in the format ("SI" or "US").
    pub fn as_str(self) -> &'static str {
        match self {
            Units::SI => "SI",
            Units::US => "US",
        }
    }
    /// Parse a command-line name: "SI" or "US" (either case; the format itself is strict).
    pub fn parse(s: &str) -> Option<Units> {
        match s {
            "SI" | "si" => Some(Units::SI),
            "US" | "us" => Some(Units::US),
            _ => None,
        }
    }
}

/// What a mode (a column of Q) is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// An elastic structural mode (a row and a column).
    Structural,
    /// A rigid-body mode (a row and a column, zero frequency).
    Rigid,
    /// A control-surface deflection (a column only).
    Control,
    /// A gust input (a column only).
    Gust,
}

impl ModeKind {
    /// The name used in the format.
    pub fn as_str(self) -> &'static str {
        match self {
            ModeKind::Structural => "structural",
            ModeKind::Rigid => "rigid",
            ModeKind::Control => "control",
            ModeKind::Gust => "gust",
        }
    }
    fn rank(self) -> u8 {
        match self {
            ModeKind::Structural | ModeKind::Rigid => 0,
            ModeKind::Control => 1,
            ModeKind::Gust => 2,
        }
    }
}

/// One entry of `modes`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Display name.
    pub name: String,
    /// Kind.
    pub kind: ModeKind,
}

/// Tabulated generalized aerodynamic forces at one Mach number.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroBlock {
    /// Mach number.
    pub mach: f64,
    /// Reduced frequencies, strictly increasing, >= 0.
    pub k: Vec<f64>,
    /// One `n x (n + nc + ng)` complex matrix per k.
    pub q: Vec<DMatrix<C64>>,
    /// The table's interpolants, made at their first use (a block's k and q do not change once
    /// it is made: [`AeroBlock::new`]).
    interp: InterpCache,
    /// A block made by [`Model::insert_mach`] between two of the data's blocks: their Mach
    /// numbers (lower, upper). Not data: the writer leaves it out.
    pub between: Option<(f64, f64)>,
}

impl AeroBlock {
    /// A block of tabulated Q at `mach` (no check: [`Model::validate`] checks a model's blocks).
    pub fn new(mach: f64, k: Vec<f64>, q: Vec<DMatrix<C64>>) -> AeroBlock {
        AeroBlock { mach, k, q, interp: InterpCache::default(), between: None }
    }

    /// The table's interpolant by `spline`, made once per block and scheme (p-k, the k-method,
    /// the exact points and the static divergence of every pass of an analysis share it).
    pub fn interpolant(&self, spline: Spline) -> std::sync::Arc<Interpolant> {
        let i = match spline {
            Spline::Linear => 0,
            Spline::Cubic => 1,
            Spline::Nastran => 2,
        };
        self.interp.0[i].get_or_init(|| std::sync::Arc::new(Interpolant::new(&self.k, &self.q, spline))).clone()
    }
}

/// The interpolants of a block, one per [`Spline`] (not data: two blocks with the same table
/// are equal whatever their caches hold).
#[derive(Clone, Default)]
struct InterpCache([std::sync::OnceLock<std::sync::Arc<Interpolant>>; 3]);

impl PartialEq for InterpCache {
    fn eq(&self, _: &InterpCache) -> bool {
        true
    }
}

impl std::fmt::Debug for InterpCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("InterpCache")
    }
}

/// Which quantity a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepKind {
    /// Velocity at a fixed density (Nastran PK style).
    Velocity,
    /// Dynamic pressure at a fixed velocity; density varies (the seed's sweep).
    DynamicPressure,
}

impl SweepKind {
    /// The name used in the format and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            SweepKind::Velocity => "velocity",
            SweepKind::DynamicPressure => "dynamic-pressure",
        }
    }
    /// Parse "velocity" or "dynamic-pressure".
    pub fn parse(s: &str) -> Option<SweepKind> {
        match s {
            "velocity" => Some(SweepKind::Velocity),
            "dynamic-pressure" => Some(SweepKind::DynamicPressure),
            _ => None,
        }
    }
}

/// A sweep stored with a data set (the default analysis of a sample).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// Kind of sweep.
    pub kind: SweepKind,
    /// First value of the swept quantity.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of points.
    pub points: usize,
    /// Fixed density (velocity sweeps); the data's density when absent.
    pub density: Option<f64>,
    /// Fixed velocity (dynamic-pressure sweeps); the data's velocity when absent.
    pub velocity: Option<f64>,
    /// Mach number of the aero block to use; the first block when absent.
    pub mach: Option<f64>,
}

/// A validated `flutter-aero/1` data set.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Short name.
    pub name: String,
    /// Free description (origin, license notice, ...).
    pub description: String,
    /// Unit system.
    pub units: Units,
    /// Length unit of the stored numbers: "m" (SI), "ft" or "in" (US). None: m for SI, ft
    /// for US.
    pub length_unit: Option<String>,
    /// b, with k = omega b / V (Nastran: REFC / 2).
    pub reference_length: f64,
    /// Default density for sweeps.
    pub density: Option<f64>,
    /// Default velocity for dynamic-pressure sweeps.
    pub velocity: Option<f64>,
    /// All modes: structural and rigid first, then control, then gust.
    pub modes: Vec<Mode>,
    /// Generalized mass, n x n.
    pub mass: DMatrix<f64>,
    /// Generalized stiffness, n x n.
    pub stiffness: DMatrix<f64>,
    /// Generalized damping, n x n (zeros when absent).
    pub damping: DMatrix<f64>,
    /// Aero blocks, one per Mach number.
    pub aero: Vec<AeroBlock>,
    /// Optional default sweep.
    pub sweep: Option<SweepSpec>,
    /// Optional closed-loop section, parsed and validated when the data is read (its JSON is
    /// kept in [`Control::source`] and written back unchanged).
    pub control: Option<crate::control::Control>,
    /// Optional geometry for the 3-D view (the deck-alone import writes it); nothing computes
    /// with it.
    pub geometry: Option<crate::geometry::Geometry>,
    /// Optional modal structural damping (Nastran's SDAMP / TABDMP1 with PARAM KDAMP), applied
    /// by every analysis on top of `damping` ([`crate::damping`]).
    pub structural_damping: Option<crate::damping::StructuralDamping>,
}

impl Model {
    /// The length unit: the stored one, or m for SI and ft for US.
    pub fn length(&self) -> &str {
        match (&self.length_unit, self.units) {
            (Some(u), _) => u,
            (None, Units::SI) => "m",
            (None, Units::US) => "ft",
        }
    }
    /// Metres per stored length unit.
    pub fn metres_per_length(&self) -> f64 {
        crate::units::metres_per(self.length())
    }
    /// The unit of a density in the data's units: kg/m^3, or lbf s^2 per L^4 for US data with
    /// length L: a slug per cubic foot in feet, a slinch per cubic inch in inches.
    pub fn density_unit(&self) -> String {
        match (self.units, self.length()) {
            (Units::SI, _) => "kg/m^3".into(),
            (Units::US, "ft") => "slug/ft^3".into(),
            (Units::US, "in") => "slinch/in^3".into(),
            (Units::US, l) => format!("lbf s^2/{l}^4"),
        }
    }
    /// Sea level's density (ISA) in the data's units.
    pub fn sea_level_density(&self) -> f64 {
        crate::units::SEA_LEVEL_DENSITY / crate::units::density_to_si(self.units == Units::US, self.metres_per_length())
    }
    /// A sweep's density is in the data's units: refused, naming the unit, when it lies outside
    /// [`crate::units::DENSITY_RANGE`] times sea level or more than
    /// [`crate::units::DENSITY_FROM_OWN`] from the data's own density.
    pub fn check_density(&self, rho: f64) -> Result<()> {
        let sl = self.sea_level_density();
        let r = rho / sl;
        let (lo, hi) = crate::units::DENSITY_RANGE;
        // (the unit's name is made for a message only: the check runs at every analysis, a
        // drag's frames included)
        if !(r >= lo && r <= hi) {
            let unit = self.density_unit();
            return Err(Error::Settings(format!("density {rho} is {r:.3e} times sea level in the data's units ({unit}, sea level {sl:.5e}): give the density in {unit}")));
        }
        if let Some(own) = self.density {
            let f = rho / own;
            if !(f <= crate::units::DENSITY_FROM_OWN && f >= 1.0 / crate::units::DENSITY_FROM_OWN) {
                let unit = self.density_unit();
                return Err(Error::Settings(format!("density {rho} is {f:.3e} times the data's own ({own} {unit}): give the density in {unit}")));
            }
        }
        Ok(())
    }
    /// Number of structural plus rigid modes (rows of Q).
    pub fn n(&self) -> usize {
        self.mass.nrows()
    }
    /// Number of columns of Q.
    pub fn ncols(&self) -> usize {
        self.modes.len()
    }
    /// Column indices of the control modes.
    pub fn control_columns(&self) -> Vec<usize> {
        self.columns_of(ModeKind::Control)
    }
    /// Column indices of the gust modes.
    pub fn gust_columns(&self) -> Vec<usize> {
        self.columns_of(ModeKind::Gust)
    }
    fn columns_of(&self, kind: ModeKind) -> Vec<usize> {
        self.modes.iter().enumerate().filter(|(_, m)| m.kind == kind).map(|(i, _)| i).collect()
    }
    /// Index of the aero block for a Mach number (nearest within 1e-6), or the first block.
    pub fn block_index(&self, mach: Option<f64>) -> Result<usize> {
        match mach {
            None => Ok(0),
            Some(m) => self
                .aero
                .iter()
                .position(|b| (b.mach - m).abs() <= 1e-6 * (1.0 + m.abs()))
                .ok_or_else(|| {
                    let list: Vec<String> = self.aero.iter().map(|b| format!("{}", b.mach)).collect();
                    Error::Settings(format!("no aero block at Mach {m}; the data has Mach {}", list.join(", ")))
                }),
        }
    }
    /// The data's own blocks (not those [`Model::insert_mach`] made).
    pub fn data_blocks(&self) -> impl Iterator<Item = &AeroBlock> {
        self.aero.iter().filter(|b| b.between.is_none())
    }

    /// Make the block at Mach `m` when the data has none there: Q interpolated linearly in Mach
    /// between the two data blocks around `m`, at every k of both tables inside the k range
    /// they share (where their k differ, each table is read at the other's k by its cubic
    /// spline). Blocks made before are removed first, so at most one stands. A Mach outside the
    /// data's range is refused: the tables are interpolated, never extrapolated. Returns the
    /// Mach numbers of the two blocks when a block was made.
    pub fn insert_mach(&mut self, m: f64) -> Result<Option<(f64, f64)>> {
        if self.aero.iter().any(|b| b.between.is_none() && (b.mach - m).abs() <= 1e-6 * (1.0 + m.abs())) {
            self.aero.retain(|b| b.between.is_none());
            return Ok(None);
        }
        self.aero.retain(|b| b.between.is_none());
        let list = || self.aero.iter().map(|b| format!("{}", b.mach)).collect::<Vec<_>>().join(", ");
        if !m.is_finite() || m < 0.0 {
            return Err(Error::Settings(format!("Mach {m}: expected a Mach number >= 0 (the data has Mach {})", list())));
        }
        let lo = self.aero.iter().filter(|b| b.mach < m).max_by(|a, b| a.mach.total_cmp(&b.mach));
        let hi = self.aero.iter().filter(|b| b.mach > m).min_by(|a, b| a.mach.total_cmp(&b.mach));
        let (Some(lo), Some(hi)) = (lo, hi) else {
            return Err(Error::Settings(format!(
                "no aero block at Mach {m}, and it lies outside the data's Mach numbers ({}): the tables are interpolated in Mach between blocks, never extrapolated",
                list()
            )));
        };
        let (k0, k1) = (lo.k[0].max(hi.k[0]), lo.k[lo.k.len() - 1].min(hi.k[hi.k.len() - 1]));
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
        let mut ks: Vec<f64> = lo.k.iter().chain(hi.k.iter()).copied().filter(|&k| k >= k0 - 1e-12 * (1.0 + k0) && k <= k1 + 1e-12 * (1.0 + k1)).collect();
        ks.sort_by(f64::total_cmp);
        ks.dedup_by(|a, b| same(*a, *b));
        if ks.len() < 2 {
            return Err(Error::Settings(format!("Mach {m}: the blocks at Mach {} and {} share fewer than two k (their k ranges [{}, {}] and [{}, {}]), so they cannot be interpolated", lo.mach, hi.mach, lo.k[0], lo.k[lo.k.len() - 1], hi.k[0], hi.k[hi.k.len() - 1])));
        }
        let read = |b: &AeroBlock, k: f64| match b.k.iter().position(|&t| same(t, k)) {
            Some(i) => b.q[i].clone(),
            None => b.interpolant(Spline::Cubic).eval(k),
        };
        let w = (m - lo.mach) / (hi.mach - lo.mach);
        let q: Vec<DMatrix<C64>> = ks.iter().map(|&k| read(lo, k) * C64::from(1.0 - w) + read(hi, k) * C64::from(w)).collect();
        let between = (lo.mach, hi.mach);
        let mut b = AeroBlock::new(m, ks, q);
        b.between = Some(between);
        self.aero.push(b);
        Ok(Some(between))
    }

    /// The frequency scale of the roots' rules (real root, bands): the highest natural
    /// frequency, at least 1e-6 rad/s.
    pub fn omega_scale(&self) -> f64 {
        self.natural_frequencies().into_iter().fold(1e-6, f64::max)
    }

    /// Natural frequencies (rad/s) of the structural modes from the diagonal of K and M
    /// (exact for modal data); rigid modes give 0.
    pub fn natural_frequencies(&self) -> Vec<f64> {
        (0..self.n())
            .map(|i| {
                if self.modes[i].kind == ModeKind::Rigid {
                    0.0
                } else {
                    (self.stiffness[(i, i)] / self.mass[(i, i)]).max(0.0).sqrt()
                }
            })
            .collect()
    }

    /// Parse and validate a `flutter-aero/1` JSON text. `file` names the file in errors.
    pub fn from_json_str(text: &str, file: Option<&str>) -> Result<Model> {
        // a UTF-8 byte-order mark (some editors on Windows write one) is not part of the text
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // the aero tables, most of a large file, read straight into numbers (a 40-mode wing's
        // 4.5 MB in about half the time of a JSON value tree); a file this reading or its
        // validation refuses is read again the general way, whose message names the field
        if let Some(m) = Model::read_fast(text) {
            return Ok(m);
        }
        let v: Value = serde_json::from_str(text).map_err(|e| Error::Parse {
            file: file.map(str::to_string),
            message: e.to_string(),
        })?;
        let r = Model::from_value(&v);
        match file {
            Some(f) => r.map_err(|e| e.in_file(f)),
            None => r,
        }
    }

    /// The fast reading of [`Model::from_json_str`]: the q matrices as numbers, the rest as
    /// JSON values validated by the general code; None for anything it or the validation refuses.
    fn read_fast(text: &str) -> Option<Model> {
        let FastDoc { aero, mut rest } = serde_json::from_str::<FastDoc>(text).ok()?;
        let (blocks, tables): (Vec<Value>, Vec<Vec<FastQ>>) = aero.into_iter().map(|b| (Value::Object(b.rest), b.q)).unzip();
        rest.insert("aero".into(), Value::Array(blocks));
        Model::from_value_with(&Value::Object(rest), Some(&tables)).ok()
    }

    /// Validate a parsed JSON value.
    pub fn from_value(v: &Value) -> Result<Model> {
        Model::from_value_with(v, None)
    }

    /// [`Model::from_value`], with the aero blocks' q matrices already read as numbers
    /// (`tables`, per block; the blocks of `v` then hold no `q`).
    fn from_value_with(v: &Value, tables: Option<&[Vec<FastQ>]>) -> Result<Model> {
        let obj = v.as_object().ok_or_else(|| Error::invalid("(top level)", "expected a JSON object"))?;
        let schema = obj.get("schema").and_then(Value::as_str).unwrap_or("");
        if schema != SCHEMA {
            return Err(Error::invalid("schema", format!("expected \"{SCHEMA}\", found {:?}", obj.get("schema").map(|s| s.to_string()).unwrap_or_else(|| "nothing".into()))));
        }
        let name = opt_str(obj, "name")?.unwrap_or_default();
        let description = opt_str(obj, "description")?.unwrap_or_default();
        let units = match obj.get("units").and_then(Value::as_str) {
            Some("SI") => Units::SI,
            Some("US") => Units::US,
            _ => return Err(Error::invalid("units", "expected \"SI\" or \"US\"")),
        };
        let length_unit = match obj.get("length_unit") {
            None | Some(Value::Null) => None,
            Some(Value::String(u)) => match (units, u.as_str()) {
                (Units::SI, "m") | (Units::US, "ft") | (Units::US, "in") => Some(u.clone()),
                _ => return Err(Error::invalid("length_unit", format!("{u:?} does not fit units {}: use \"m\" for SI, \"ft\" or \"in\" for US", if units == Units::SI { "SI" } else { "US" }))),
            },
            Some(_) => return Err(Error::invalid("length_unit", "expected a string")),
        };
        let reference_length = positive(obj.get("reference_length"), "reference_length")?;
        let density = match obj.get("density") {
            None | Some(Value::Null) => None,
            x => Some(positive(x, "density")?),
        };
        let velocity = match obj.get("velocity") {
            None | Some(Value::Null) => None,
            x => Some(positive(x, "velocity")?),
        };
        let modes_v = obj.get("modes").and_then(Value::as_array).ok_or_else(|| Error::invalid("modes", "expected an array of modes"))?;
        if modes_v.is_empty() {
            return Err(Error::invalid("modes", "needs at least one mode"));
        }
        if modes_v.len() > MAX_MODES {
            return Err(Error::invalid("modes", format!("has {} modes, over the limit of {MAX_MODES}", modes_v.len())));
        }
        let mut modes = Vec::with_capacity(modes_v.len());
        let mut last_rank = 0u8;
        for (i, m) in modes_v.iter().enumerate() {
            let path = format!("modes[{i}]");
            let mo = m.as_object().ok_or_else(|| Error::invalid(&path, "expected an object with name and kind"))?;
            let name = match mo.get("name") {
                Some(Value::String(s)) => s.clone(),
                None => format!("mode {}", i + 1),
                _ => return Err(Error::invalid(format!("{path}.name"), "expected a string")),
            };
            let kind = match mo.get("kind").and_then(Value::as_str) {
                Some("structural") => ModeKind::Structural,
                Some("rigid") => ModeKind::Rigid,
                Some("control") => ModeKind::Control,
                Some("gust") => ModeKind::Gust,
                _ => return Err(Error::invalid(format!("{path}.kind"), "expected \"structural\", \"rigid\", \"control\" or \"gust\"")),
            };
            if kind.rank() < last_rank {
                return Err(Error::invalid(format!("{path}.kind"), "structural and rigid modes come first, then control, then gust"));
            }
            last_rank = kind.rank();
            modes.push(Mode { name, kind });
        }
        let n = modes.iter().filter(|m| m.kind.rank() == 0).count();
        if n == 0 {
            return Err(Error::invalid("modes", "needs at least one structural or rigid mode"));
        }
        let ncols = modes.len();
        let mass = real_matrix(obj.get("mass"), "mass", n, n)?;
        let stiffness = real_matrix(obj.get("stiffness"), "stiffness", n, n)?;
        let damping = match obj.get("damping") {
            None | Some(Value::Null) => DMatrix::zeros(n, n),
            x => real_matrix(x, "damping", n, n)?,
        };
        let sym = (&mass + mass.transpose()) * 0.5;
        if let Some(bad) = cholesky_failure(&sym) {
            return Err(Error::invalid("mass", format!("not positive definite (Cholesky fails at diagonal {bad})")));
        }
        let aero_v = obj.get("aero").and_then(Value::as_array).ok_or_else(|| Error::invalid("aero", "expected an array of aero blocks"))?;
        if aero_v.is_empty() {
            return Err(Error::invalid("aero", "needs at least one block"));
        }
        if aero_v.len() > MAX_BLOCKS {
            return Err(Error::invalid("aero", format!("has {} blocks, over the limit of {MAX_BLOCKS}", aero_v.len())));
        }
        let mut entries = 0usize;
        let mut aero = Vec::with_capacity(aero_v.len());
        for (b, blk) in aero_v.iter().enumerate() {
            let path = format!("aero[{b}]");
            let bo = blk.as_object().ok_or_else(|| Error::invalid(&path, "expected an object with mach, k and q"))?;
            let mach = finite(bo.get("mach"), &format!("{path}.mach"))?;
            if mach < 0.0 {
                return Err(Error::invalid(format!("{path}.mach"), "must be >= 0"));
            }
            let kv = bo.get("k").and_then(Value::as_array).ok_or_else(|| Error::invalid(format!("{path}.k"), "expected an array of reduced frequencies"))?;
            if kv.len() < 3 {
                return Err(Error::invalid(format!("{path}.k"), format!("has {} values, at least 3 are needed", kv.len())));
            }
            if kv.len() > MAX_K {
                return Err(Error::invalid(format!("{path}.k"), format!("has {} values, over the limit of {MAX_K}", kv.len())));
            }
            entries += n * ncols * kv.len();
            if entries > MAX_Q_ENTRIES {
                return Err(Error::invalid(format!("{path}.q"), format!("the blocks up to this one hold {entries} complex entries ({n} rows x {ncols} columns x k), over the limit of {MAX_Q_ENTRIES}")));
            }
            let mut k = Vec::with_capacity(kv.len());
            for (j, x) in kv.iter().enumerate() {
                let val = finite(Some(x), &format!("{path}.k[{j}]"))?;
                if val < 0.0 {
                    return Err(Error::invalid(format!("{path}.k[{j}]"), format!("{val} is negative")));
                }
                if let Some(&prev) = k.last() {
                    if val <= prev {
                        return Err(Error::invalid(format!("{path}.k[{j}]"), format!("{val} is not greater than k[{}] = {prev}; k must increase strictly", j - 1)));
                    }
                }
                k.push(val);
            }
            if let Some(t) = tables {
                // (a refusal here is never shown: the file goes to the general reading)
                let fits = |tq: &Vec<FastQ>| tq.len() == k.len() && tq.iter().all(|m| rows_fit(&m.re, n, ncols) && rows_fit(&m.im, n, ncols));
                let tq = t.get(b).filter(|tq| fits(tq)).ok_or_else(|| Error::invalid(format!("{path}.q"), "refused by the fast reading"))?;
                let q = tq.iter().map(|m| DMatrix::from_fn(n, ncols, |r, c| C64::new(m.re[r][c], m.im[r][c]))).collect();
                aero.push(AeroBlock::new(mach, k, q));
                continue;
            }
            let qv = bo.get("q").and_then(Value::as_array).ok_or_else(|| Error::invalid(format!("{path}.q"), "expected an array of complex matrices"))?;
            if qv.len() != k.len() {
                return Err(Error::invalid(format!("{path}.q"), format!("has {} matrices, expected {} (one per k)", qv.len(), k.len())));
            }
            let mut q = Vec::with_capacity(qv.len());
            for (j, m) in qv.iter().enumerate() {
                let mp = format!("{path}.q[{j}]");
                let mo = m.as_object().ok_or_else(|| Error::invalid(&mp, "expected an object with re and im"))?;
                let re = real_matrix(mo.get("re"), &format!("{mp}.re"), n, ncols)?;
                let im = real_matrix(mo.get("im"), &format!("{mp}.im"), n, ncols)?;
                q.push(DMatrix::from_fn(n, ncols, |r, c| C64::new(re[(r, c)], im[(r, c)])));
            }
            aero.push(AeroBlock::new(mach, k, q));
        }
        let sweep = match obj.get("sweep") {
            None | Some(Value::Null) => None,
            Some(s) => Some(parse_sweep(s)?),
        };
        let mut model = Model { name, description, units, length_unit, reference_length, density, velocity, modes, mass, stiffness, damping, aero, sweep, control: None, geometry: None, structural_damping: None };
        // the stored sweep's Mach names a block (the same match as --mach)
        if let Some(m) = model.sweep.as_ref().and_then(|s| s.mach) {
            model.block_index(Some(m)).map_err(|e| Error::invalid("sweep.mach", e.to_string().trim_start_matches("settings: ").to_string()))?;
        }
        if let Some(d) = obj.get("structural_damping").filter(|d| !d.is_null()) {
            model.structural_damping = Some(crate::damping::StructuralDamping::from_value(d, "structural_damping")?);
        }
        if let Some(g) = obj.get("geometry").filter(|g| !g.is_null()) {
            model.geometry = Some(crate::geometry::Geometry::from_value(g, model.n())?);
        }
        // a control section is parsed when the data is read, whether or not the loop is closed
        if let Some(c) = obj.get("control").filter(|c| !c.is_null()) {
            model.control = Some(crate::control::Control::parse(c, &model)?);
        }
        Ok(model)
    }

    /// The document as a JSON value (numbers written with round-trip precision).
    pub fn to_value(&self) -> Value {
        let mut o = Map::new();
        o.insert("schema".into(), json!(SCHEMA));
        o.insert("name".into(), json!(self.name));
        o.insert("description".into(), json!(self.description));
        o.insert("units".into(), json!(self.units.as_str()));
        if let Some(u) = &self.length_unit {
            o.insert("length_unit".into(), json!(u));
        }
        o.insert("reference_length".into(), json!(self.reference_length));
        if let Some(d) = self.density {
            o.insert("density".into(), json!(d));
        }
        if let Some(v) = self.velocity {
            o.insert("velocity".into(), json!(v));
        }
        if let Some(s) = &self.sweep {
            let mut so = Map::new();
            so.insert("kind".into(), json!(s.kind.as_str()));
            so.insert("from".into(), json!(s.from));
            so.insert("to".into(), json!(s.to));
            so.insert("points".into(), json!(s.points));
            if let Some(d) = s.density {
                so.insert("density".into(), json!(d));
            }
            if let Some(v) = s.velocity {
                so.insert("velocity".into(), json!(v));
            }
            if let Some(m) = s.mach {
                so.insert("mach".into(), json!(m));
            }
            o.insert("sweep".into(), Value::Object(so));
        }
        o.insert("modes".into(), Value::Array(self.modes.iter().map(|m| json!({"name": m.name, "kind": m.kind.as_str()})).collect()));
        o.insert("mass".into(), matrix_value(&self.mass));
        o.insert("stiffness".into(), matrix_value(&self.stiffness));
        if self.damping.iter().any(|&x| x != 0.0) {
            o.insert("damping".into(), matrix_value(&self.damping));
        }
        let blocks: Vec<Value> = self
            .data_blocks()
            .map(|b| {
                let q: Vec<Value> = b
                    .q
                    .iter()
                    .map(|m| json!({"re": matrix_value(&m.map(|z| z.re)), "im": matrix_value(&m.map(|z| z.im))}))
                    .collect();
                json!({"mach": b.mach, "k": b.k, "q": q})
            })
            .collect();
        o.insert("aero".into(), Value::Array(blocks));
        if let Some(c) = &self.control {
            o.insert("control".into(), c.source.clone());
        }
        if let Some(d) = &self.structural_damping {
            o.insert("structural_damping".into(), d.to_value());
        }
        if let Some(g) = &self.geometry {
            o.insert("geometry".into(), g.to_value());
        }
        Value::Object(o)
    }

    /// The document as pretty JSON text, with one matrix row per line.
    pub fn to_json_string(&self) -> String {
        pretty_compact_rows(&self.to_value())
    }
}

fn parse_sweep(s: &Value) -> Result<SweepSpec> {
    let so = s.as_object().ok_or_else(|| Error::invalid("sweep", "expected an object"))?;
    let kind = match so.get("kind").and_then(Value::as_str).and_then(SweepKind::parse) {
        Some(k) => k,
        None => return Err(Error::invalid("sweep.kind", "expected \"velocity\" or \"dynamic-pressure\"")),
    };
    let from = finite(so.get("from"), "sweep.from")?;
    let to = finite(so.get("to"), "sweep.to")?;
    if from < 0.0 || to <= from {
        return Err(Error::invalid("sweep.to", format!("the range {from} to {to} must be increasing and start at >= 0")));
    }
    let points = match so.get("points") {
        Some(Value::Number(x)) if x.as_u64().map_or(false, |p| (2..=MAX_SWEEP_POINTS as u64).contains(&p)) => x.as_u64().unwrap_or(2) as usize,
        _ => return Err(Error::invalid("sweep.points", format!("expected a whole number from 2 to the limit of {MAX_SWEEP_POINTS}"))),
    };
    let density = match so.get("density") { None | Some(Value::Null) => None, x => Some(positive(x, "sweep.density")?) };
    let velocity = match so.get("velocity") { None | Some(Value::Null) => None, x => Some(positive(x, "sweep.velocity")?) };
    let mach = match so.get("mach") { None | Some(Value::Null) => None, x => Some(finite(x, "sweep.mach")?) };
    Ok(SweepSpec { kind, from, to, points, density, velocity, mach })
}

fn opt_str(obj: &Map<String, Value>, key: &str) -> Result<Option<String>> {
    match obj.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => Err(Error::invalid(key, "expected a string")),
    }
}

/// A finite JSON number at `path`, or an error naming it and what was found.
pub(crate) fn finite(v: Option<&Value>, path: &str) -> Result<f64> {
    match v {
        Some(Value::Number(x)) => match x.as_f64() {
            Some(f) if crate::limits::in_range(f) => Ok(f),
            Some(f) if f.is_finite() => Err(Error::invalid(path, format!("{f:e} is over the limit of 1e100 in size"))),
            _ => Err(Error::invalid(path, "not a finite number")),
        },
        None => Err(Error::invalid(path, "missing")),
        Some(other) => Err(Error::invalid(path, format!("expected a number, found {}", short(other)))),
    }
}

fn positive(v: Option<&Value>, path: &str) -> Result<f64> {
    let x = finite(v, path)?;
    if x <= 0.0 {
        return Err(Error::invalid(path, format!("must be > 0, found {x}")));
    }
    Ok(x)
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 24 { format!("{}...", &s[..s.char_indices().nth(20).map(|c| c.0).unwrap_or(s.len())]) } else { s }
}

/// A `flutter-aero/1` text with its aero blocks' q matrices read as numbers
/// ([`Model::from_json_str`]'s fast reading); every other field stays a JSON value.
#[derive(serde::Deserialize)]
struct FastDoc {
    aero: Vec<FastBlock>,
    #[serde(flatten)]
    rest: Map<String, Value>,
}

/// An aero block of [`FastDoc`].
#[derive(serde::Deserialize)]
struct FastBlock {
    q: Vec<FastQ>,
    #[serde(flatten)]
    rest: Map<String, Value>,
}

/// One complex matrix of [`FastBlock`], as rows of numbers. (The map of other keys makes it
/// accept an object only: a derived struct alone would also take an array `[re, im]`, which the
/// general reading refuses.)
#[derive(serde::Deserialize)]
struct FastQ {
    re: Vec<Vec<f64>>,
    im: Vec<Vec<f64>>,
    #[serde(flatten)]
    _other: Map<String, Value>,
}

/// The checks of [`real_matrix`] on rows already read as numbers: the shape, every value in
/// range. (No message: a refusal sends the file to the general reading, which names the field.)
fn rows_fit(m: &[Vec<f64>], rows: usize, cols: usize) -> bool {
    m.len() == rows && m.iter().all(|row| row.len() == cols && row.iter().all(|&x| crate::limits::in_range(x)))
}

/// Read a rows x cols real matrix given as an array of row arrays.
pub(crate) fn real_matrix(v: Option<&Value>, path: &str, rows: usize, cols: usize) -> Result<DMatrix<f64>> {
    let arr = match v {
        Some(Value::Array(a)) => a,
        None => return Err(Error::invalid(path, format!("missing; expected a {rows} x {cols} matrix (array of rows)"))),
        Some(other) => return Err(Error::invalid(path, format!("expected a {rows} x {cols} matrix (array of rows), found {}", short(other)))),
    };
    if arr.len() != rows {
        return Err(Error::invalid(path, format!("has {} rows, expected {rows}", arr.len())));
    }
    let mut m = DMatrix::zeros(rows, cols);
    for (r, row) in arr.iter().enumerate() {
        let ra = row.as_array().ok_or_else(|| Error::invalid(format!("{path}[{r}]"), "expected an array of numbers"))?;
        if ra.len() != cols {
            return Err(Error::invalid(path, format!("row {r} has {} values, expected {cols}", ra.len())));
        }
        for (c, x) in ra.iter().enumerate() {
            // the field's path is formatted only for an error
            m[(r, c)] = match x.as_f64() {
                Some(f) if crate::limits::in_range(f) => f,
                _ => finite(Some(x), &format!("{path}[{r}][{c}]"))?,
            };
        }
    }
    Ok(m)
}

/// Index of the first failing pivot of a Cholesky factorization, or None when positive definite.
fn cholesky_failure(a: &DMatrix<f64>) -> Option<usize> {
    let n = a.nrows();
    let mut l = DMatrix::<f64>::zeros(n, n);
    let scale = a.diagonal().iter().fold(0.0f64, |s, x| s.max(x.abs()));
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d > 1e-13 * scale) {
            return Some(j);
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    None
}

pub(crate) fn matrix_value(m: &DMatrix<f64>) -> Value {
    Value::Array((0..m.nrows()).map(|r| Value::Array((0..m.ncols()).map(|c| json!(m[(r, c)])).collect())).collect())
}

/// Pretty-print JSON, keeping arrays of numbers on one line.
pub fn pretty_compact_rows(v: &Value) -> String {
    let mut out = String::new();
    write_value(v, 0, &mut out);
    out.push('\n');
    out
}

fn write_value(v: &Value, indent: usize, out: &mut String) {
    let pad = |n: usize| "  ".repeat(n);
    match v {
        Value::Object(o) => {
            if o.is_empty() {
                out.push_str("{}");
                return;
            }
            out.push_str("{\n");
            for (i, (k, x)) in o.iter().enumerate() {
                out.push_str(&pad(indent + 1));
                out.push_str(&Value::String(k.clone()).to_string());
                out.push_str(": ");
                write_value(x, indent + 1, out);
                if i + 1 < o.len() {
                    out.push(',');
                }
                out.push('\n');
            }
            out.push_str(&pad(indent));
            out.push('}');
        }
        Value::Array(a) if a.iter().all(|x| !x.is_object() && !x.is_array()) => {
            out.push_str(&v.to_string());
        }
        Value::Array(a) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&pad(indent + 1));
                write_value(x, indent + 1, out);
                if i + 1 < a.len() {
                    out.push(',');
                }
                out.push('\n');
            }
            out.push_str(&pad(indent));
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast reading takes the repository's data sets itself (so that the equality test of
    /// `tests/format.rs` compares two readings, not one with itself), gives the general
    /// reading's data set, and refuses a q matrix written as an array `[re, im]`, as the general
    /// reading does.
    #[test]
    fn the_fast_reading_takes_the_samples_and_refuses_what_the_general_one_refuses() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/www/data");
        let mut n = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            // (the data sets; the deck sample's folder holds a deck)
            if p.extension().and_then(|x| x.to_str()) != Some("json") {
                continue;
            }
            let text = std::fs::read_to_string(&p).unwrap();
            let Ok(general) = Model::from_value(&serde_json::from_str(&text).unwrap()) else { continue };
            let fast = Model::read_fast(&text).unwrap_or_else(|| panic!("{}: the fast reading refused it", p.display()));
            assert_eq!(fast.to_json_string(), general.to_json_string(), "{}", p.display());
            n += 1;
        }
        assert!(n >= 5, "{n} data sets");
        let mut v: Value = serde_json::from_str(include_str!("../docs/example.json")).unwrap();
        for q in v["aero"][0]["q"].as_array_mut().unwrap() {
            *q = json!([q["re"].clone(), q["im"].clone()]);
        }
        let text = v.to_string();
        assert!(Model::read_fast(&text).is_none());
        let e = Model::from_json_str(&text, None).unwrap_err().to_string();
        assert!(e.contains("aero[0].q[0]: expected an object with re and im"), "{e}");
    }
}
