//! Modal structural damping as Nastran applies it in flutter (SDAMP selecting a TABDMP1, with
//! PARAM KDAMP): a table of damping against natural frequency, read at each structural mode's
//! own frequency, entering the structure as viscous damping B_ii = g_i omega_i M_ii
//! (KDAMP = 1, Nastran's default) or as complex stiffness K_ii (1 + i g_i) (KDAMP = -1).
//!
//! The table is interpolated linearly in frequency and extrapolated linearly from its two end
//! points (TABDMP1's rule); a table of one point is that value at every frequency. Its values
//! are structural damping g (`G`), fractions of critical damping zeta = g / 2 (`CRIT`) or
//! quality factors Q = 1 / g (`Q`). Rigid modes (no natural frequency) take none.

use crate::error::{Error, Result};
use serde_json::{json, Value};

/// What a table's values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingUnit {
    /// Structural damping g.
    G,
    /// Fraction of critical damping, zeta = g / 2.
    Crit,
    /// Quality factor, Q = 1 / g.
    Q,
}

impl DampingUnit {
    /// `G`, `CRIT` or `Q` (the TABDMP1 TYPE field; case-insensitive).
    pub fn parse(s: &str) -> Option<DampingUnit> {
        match s.trim().to_ascii_uppercase().as_str() {
            "" | "G" => Some(DampingUnit::G),
            "CRIT" => Some(DampingUnit::Crit),
            "Q" => Some(DampingUnit::Q),
            _ => None,
        }
    }
    /// The TYPE name.
    pub fn as_str(self) -> &'static str {
        match self {
            DampingUnit::G => "G",
            DampingUnit::Crit => "CRIT",
            DampingUnit::Q => "Q",
        }
    }
}

/// How the damping enters the structure (Nastran's PARAM KDAMP).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kdamp {
    /// KDAMP = 1: viscous, B_ii = g_i omega_i M_ii.
    Viscous,
    /// KDAMP = -1: complex stiffness, K_ii (1 + i g_i).
    ComplexStiffness,
}

impl Kdamp {
    /// From Nastran's KDAMP value: 1 (or any value but -1, as Nastran reads it) or -1.
    pub fn from_value(v: i64) -> Kdamp {
        if v == -1 { Kdamp::ComplexStiffness } else { Kdamp::Viscous }
    }
    /// Nastran's KDAMP value.
    pub fn value(self) -> i64 {
        match self {
            Kdamp::Viscous => 1,
            Kdamp::ComplexStiffness => -1,
        }
    }
}

/// A modal damping table.
#[derive(Debug, Clone, PartialEq)]
pub struct StructuralDamping {
    /// What the values are.
    pub unit: DampingUnit,
    /// Frequencies (Hz), increasing.
    pub f: Vec<f64>,
    /// Values at them.
    pub value: Vec<f64>,
    /// How it enters the structure.
    pub kdamp: Kdamp,
}

impl StructuralDamping {
    /// One structural damping g at every frequency.
    pub fn uniform(g: f64, kdamp: Kdamp) -> StructuralDamping {
        StructuralDamping { unit: DampingUnit::G, f: vec![0.0], value: vec![g], kdamp }
    }

    /// Check a table: 1 to 1000 points, frequencies finite, >= 0 and increasing (descending
    /// tables are turned around), values finite, g of every value within [-1, 1] (a Q far
    /// below 1 is a g far above), Q nonzero. `name` names the table in errors.
    pub fn new(unit: DampingUnit, f: Vec<f64>, value: Vec<f64>, kdamp: Kdamp, name: &str) -> Result<StructuralDamping> {
        let bad = |m: String| Error::Settings(format!("{name}: {m}"));
        if f.is_empty() || f.len() != value.len() || f.len() > 1000 {
            return Err(bad(format!("expected 1 to 1000 pairs of frequency and damping ({} frequencies, {} values)", f.len(), value.len())));
        }
        let (mut f, mut value) = (f, value);
        if f.len() > 1 && f[0] > f[f.len() - 1] {
            f.reverse();
            value.reverse();
        }
        for (i, (&x, &v)) in f.iter().zip(&value).enumerate() {
            if !(x.is_finite() && x >= 0.0) {
                return Err(bad(format!("frequency [{i}] {x}: expected a finite number of Hz >= 0")));
            }
            if i > 0 && !(x >= f[i - 1]) {
                return Err(bad(format!("frequency [{i}] {x}: the frequencies must be in order (ascending or descending, not both)")));
            }
            if !v.is_finite() || (unit == DampingUnit::Q && v == 0.0) {
                return Err(bad(format!("value [{i}] {v}: expected a finite number{}", if unit == DampingUnit::Q { " other than 0 (Q = 1 / g)" } else { "" })));
            }
            let g = to_g(unit, v);
            if !(-1.0..=1.0).contains(&g) {
                return Err(bad(format!("value [{i}] {v} ({}) is a structural damping g = {g}: expected |g| <= 1 (is it a percentage? 3 % is g = 0.03)", unit.as_str())));
            }
        }
        Ok(StructuralDamping { unit, f, value, kdamp })
    }

    /// The structural damping g at a frequency (Hz): TABDMP1's linear interpolation, linear
    /// extrapolation from the two end points; at a jump (two equal frequencies) the mean.
    pub fn g_at(&self, f: f64) -> f64 {
        let n = self.f.len();
        if n == 1 {
            return to_g(self.unit, self.value[0]);
        }
        // a frequency listed twice: a discontinuity, the mean of its two values there
        if let Some(i) = (0..n - 1).find(|&i| self.f[i] == self.f[i + 1] && self.f[i] == f) {
            return 0.5 * (to_g(self.unit, self.value[i]) + to_g(self.unit, self.value[i + 1]));
        }
        let i = match self.f.iter().position(|&x| x > f) {
            Some(0) => 0,
            Some(j) => j - 1,
            None => n - 2,
        };
        // (the segment below a jump, or above it, extrapolated when it has zero width)
        let (mut a, mut b) = (i, i + 1);
        while self.f[b] == self.f[a] && b + 1 < n {
            a += 1;
            b += 1;
        }
        while self.f[b] == self.f[a] && a > 0 {
            a -= 1;
            b -= 1;
        }
        let (fa, fb) = (self.f[a], self.f[b]);
        let v = if fb == fa { self.value[a] } else { self.value[a] + (self.value[b] - self.value[a]) * (f - fa) / (fb - fa) };
        to_g(self.unit, v)
    }

    /// The JSON form (`structural_damping` in `flutter-aero/1`).
    pub fn to_value(&self) -> Value {
        json!({"type": self.unit.as_str(), "f": self.f, "value": self.value, "kdamp": self.kdamp.value()})
    }

    /// Read the JSON form; `path` names the field in errors.
    pub fn from_value(v: &Value, path: &str) -> Result<StructuralDamping> {
        let inv = |field: &str, m: String| Error::invalid(&format!("{path}.{field}"), m);
        let o = v.as_object().ok_or_else(|| Error::invalid(path, "expected an object with type, f, value and kdamp"))?;
        if let Some(k) = o.keys().find(|k| !["type", "f", "value", "kdamp"].contains(&k.as_str())) {
            return Err(inv(k, "unknown field (expected type, f, value, kdamp)".into()));
        }
        let unit = match o.get("type") {
            None | Some(Value::Null) => DampingUnit::G,
            Some(Value::String(s)) => DampingUnit::parse(s).ok_or_else(|| inv("type", format!("{s:?}: expected \"G\", \"CRIT\" or \"Q\"")))?,
            Some(_) => return Err(inv("type", "expected \"G\", \"CRIT\" or \"Q\"".into())),
        };
        let nums = |field: &str| -> Result<Vec<f64>> {
            let a = o.get(field).and_then(Value::as_array).ok_or_else(|| inv(field, "expected an array of numbers".into()))?;
            a.iter().enumerate().map(|(i, x)| x.as_f64().ok_or_else(|| inv(&format!("{field}[{i}]"), "expected a number".into()))).collect()
        };
        let kdamp = match o.get("kdamp") {
            None | Some(Value::Null) => Kdamp::Viscous,
            Some(x) => match x.as_i64() {
                Some(1) => Kdamp::Viscous,
                Some(-1) => Kdamp::ComplexStiffness,
                _ => return Err(inv("kdamp", format!("{x}: expected 1 (viscous) or -1 (complex stiffness)"))),
            },
        };
        StructuralDamping::new(unit, nums("f")?, nums("value")?, kdamp, path).map_err(|e| match e {
            Error::Settings(m) => Error::invalid(path, m.trim_start_matches(&format!("{path}: ")).to_string()),
            e => e,
        })
    }

    /// The page's text form: `G` (one value), `F1:V1, F2:V2, ...` (Hz and values), either after
    /// an optional unit word `G`, `CRIT` or `Q`; empty: none.
    pub fn parse_text(text: &str, kdamp: Kdamp) -> Result<Option<StructuralDamping>> {
        let t = text.trim();
        if t.is_empty() {
            return Ok(None);
        }
        let (unit, rest) = match t.split_once(char::is_whitespace) {
            Some((w, rest)) if DampingUnit::parse(w).is_some() && w.chars().all(|c| c.is_ascii_alphabetic()) => (DampingUnit::parse(w).unwrap_or(DampingUnit::G), rest.trim()),
            _ => (DampingUnit::G, t),
        };
        if rest.contains(':') {
            return StructuralDamping::parse_table(rest, unit, kdamp).map(Some).map_err(|e| Error::Settings(e.to_string().trim_start_matches("settings: ").replace("--damping-table", "structural damping")));
        }
        let v = crate::limits::number_option("structural damping", rest)?;
        StructuralDamping::new(unit, vec![0.0], vec![v], kdamp, "structural damping").map(Some)
    }

    /// The text form of [`StructuralDamping::parse_text`].
    pub fn to_text(&self) -> String {
        let unit = if self.unit == DampingUnit::G { String::new() } else { format!("{} ", self.unit.as_str()) };
        if self.f.len() == 1 && self.f[0] == 0.0 {
            return format!("{unit}{}", self.value[0]);
        }
        format!("{unit}{}", self.f.iter().zip(&self.value).map(|(f, v)| format!("{f}:{v}")).collect::<Vec<_>>().join(", "))
    }

    /// Parse `--damping-table F1:V1,F2:V2,...` (Hz and values of `unit`).
    pub fn parse_table(s: &str, unit: DampingUnit, kdamp: Kdamp) -> Result<StructuralDamping> {
        let mut f = vec![];
        let mut v = vec![];
        for (i, pair) in s.split(',').filter(|t| !t.trim().is_empty()).enumerate() {
            let (a, b) = pair.split_once(':').ok_or_else(|| Error::Settings(format!("--damping-table: pair [{i}] {pair:?}: expected F:G (Hz and damping)")))?;
            let num = |t: &str| crate::limits::number_option("--damping-table", t.trim());
            f.push(num(a)?);
            v.push(num(b)?);
        }
        StructuralDamping::new(unit, f, v, kdamp, "--damping-table")
    }
}

/// A value of a unit as structural damping g.
pub fn to_g(unit: DampingUnit, v: f64) -> f64 {
    match unit {
        DampingUnit::G => v,
        DampingUnit::Crit => 2.0 * v,
        DampingUnit::Q => 1.0 / v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabdmp1_interpolates_and_extrapolates_linearly_from_its_ends() {
        let t = StructuralDamping::new(DampingUnit::G, vec![1.0, 2.0, 4.0], vec![0.01, 0.02, 0.06], Kdamp::Viscous, "t").unwrap();
        assert!((t.g_at(1.5) - 0.015).abs() < 1e-15);
        assert!((t.g_at(3.0) - 0.04).abs() < 1e-15);
        // beyond the ends: the end segments' lines
        assert!((t.g_at(0.0) - 0.0).abs() < 1e-15);
        assert!((t.g_at(5.0) - 0.08).abs() < 1e-15);
        // CRIT: g = 2 zeta; Q: g = 1 / Q
        let c = StructuralDamping::new(DampingUnit::Crit, vec![0.0, 10.0], vec![0.01, 0.03], Kdamp::Viscous, "t").unwrap();
        assert!((c.g_at(5.0) - 0.04).abs() < 1e-15);
        let q = StructuralDamping::new(DampingUnit::Q, vec![0.0], vec![50.0], Kdamp::Viscous, "t").unwrap();
        assert!((q.g_at(7.0) - 0.02).abs() < 1e-15);
        // a jump: the mean at it, each side's own line beside it (Nastran's Figure 1)
        let j = StructuralDamping::new(DampingUnit::G, vec![0.0, 1.0, 1.0, 2.0], vec![0.0, 0.01, 0.03, 0.03], Kdamp::Viscous, "t").unwrap();
        assert!((j.g_at(1.0) - 0.02).abs() < 1e-15);
        assert!((j.g_at(0.5) - 0.005).abs() < 1e-15);
        assert!((j.g_at(1.5) - 0.03).abs() < 1e-15);
        // descending tables are read the same
        let d = StructuralDamping::new(DampingUnit::G, vec![4.0, 2.0, 1.0], vec![0.06, 0.02, 0.01], Kdamp::Viscous, "t").unwrap();
        assert_eq!(d.g_at(3.0), t.g_at(3.0));
    }

    #[test]
    fn hostile_tables_are_refused_naming_the_entry() {
        for (f, v, unit, says) in [
            (vec![1.0, 0.5, 2.0], vec![0.0, 0.0, 0.0], DampingUnit::G, "frequency [1]"),
            (vec![-1.0], vec![0.01], DampingUnit::G, "frequency [0] -1"),
            (vec![1.0], vec![3.0], DampingUnit::G, "percentage"),
            (vec![1.0], vec![0.0], DampingUnit::Q, "other than 0"),
            (vec![1.0, 2.0], vec![0.01], DampingUnit::G, "2 frequencies, 1 values"),
            (vec![1.0], vec![f64::NAN], DampingUnit::G, "value [0]"),
        ] {
            let e = StructuralDamping::new(unit, f, v, Kdamp::Viscous, "TABDMP1 7").unwrap_err().to_string();
            assert!(e.contains(says) && e.contains("TABDMP1 7"), "{e}");
        }
    }
}
