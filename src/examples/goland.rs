//! The Goland wing: a uniform cantilever with coupled bending and torsion, strip-theory
//! Theodorsen aerodynamics, an optional outboard flap (control column) and a Sears gust column.
//!
//! Structure: `n_el` beam finite elements along the span y, each with Hermite cubics for the
//! bending deflection h (positive down) and linear shape functions for the twist theta (nose up),
//! coupled through the static unbalance S = m x_cg (centre of gravity aft of the elastic axis):
//! ```text
//! T = 1/2 int ( m h'^2 + 2 S h' theta' + I_a theta'^2 ) dy,   U = 1/2 int ( EI h''^2 + GJ theta'^2 ) dy
//! ```
//! Clamped at the root. The lowest `modes` eigenvectors, mass-normalized, are the generalized
//! coordinates (M = I, K = diag(omega^2)).
//!
//! Aerodynamics: each strip carries Theodorsen's 2-D forces on (h/b, theta), the same as
//! [`TypicalSection::q_full`], so `Q_ij = int [ (h_i/b)(A_hh h_j/b + A_ht theta_j) + theta_i (A_th h_j/b
//! + A_tt theta_j) ] dy`, integrated exactly over the elements by Gauss quadrature.
//! The flap column integrates Theodorsen's flap forces (T-functions) over the flap span; the
//! gust column is a uniform vertical gust w_g (up) with Sears' function, coordinate w_g / V.

use super::typical::{sears, Flap, TypicalSection};
use crate::error::{Error, Result};
use crate::model::{AeroBlock, Mode, ModeKind, Model, SweepKind, SweepSpec, Units};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

use crate::units::{FT, SLUG};

/// Parameters of the Goland wing (stored in US units; `units` picks the output system).
#[derive(Debug, Clone, PartialEq)]
pub struct Goland {
    /// Semi-span, ft.
    pub span: f64,
    /// Chord, ft.
    pub chord: f64,
    /// Elastic axis, fraction of chord from the leading edge.
    pub ea: f64,
    /// Centre of gravity, fraction of chord from the leading edge.
    pub cg: f64,
    /// Mass per length, slug/ft.
    pub mass: f64,
    /// Pitch inertia per length about the elastic axis, slug ft^2 / ft.
    pub inertia: f64,
    /// Bending stiffness, lbf ft^2.
    pub ei: f64,
    /// Torsional stiffness, lbf ft^2.
    pub gj: f64,
    /// Density for the default sweep, slug/ft^3.
    pub density: f64,
    /// Number of modes kept.
    pub modes: usize,
    /// Number of beam elements.
    pub elements: usize,
    /// Tabular reduced frequencies (b = chord / 2).
    pub k: Vec<f64>,
    /// Add an outboard trailing-edge flap as a control column.
    pub control_surface: bool,
    /// Add a gust column.
    pub gust: bool,
    /// Output unit system.
    pub units: Units,
}

/// The outboard flap: from 75% semi-span to the tip, hinge at 80% chord.
pub const FLAP_START: f64 = 0.75;
/// Hinge of the flap, fraction of chord.
pub const FLAP_HINGE: f64 = 0.8;

impl Default for Goland {
    /// Goland's wing (1945) at sea level, 10 modes, 40 elements.
    fn default() -> Self {
        Goland {
            span: 20.0,
            chord: 6.0,
            ea: 0.33,
            cg: 0.43,
            mass: 0.746,
            inertia: 1.943,
            ei: 23.65e6,
            gj: 2.39e6,
            density: 0.002378,
            modes: 10,
            elements: 40,
            k: default_k(),
            control_surface: false,
            gust: false,
            units: Units::US,
        }
    }
}

/// k = 0, 0.02, ..., 1, then 1.1, ..., 2, then 2.5, 3, 4, 5, 6, 8.
pub fn default_k() -> Vec<f64> {
    let mut k: Vec<f64> = (0..=50).map(|i| i as f64 * 0.02).collect();
    k.extend((11..=20).map(|i| i as f64 * 0.1));
    k.extend([2.5, 3.0, 4.0, 5.0, 6.0, 8.0]);
    k
}

/// Beam finite-element matrices and the free-vibration modes.
#[derive(Debug, Clone)]
pub struct BeamModes {
    /// Natural frequencies, rad/s, ascending.
    pub omega: Vec<f64>,
    /// Mass-normalized eigenvectors (columns) on the free DOFs [h, h', theta] per node 1..=n_el.
    pub shapes: DMatrix<f64>,
    /// Element length.
    pub le: f64,
    /// Number of elements.
    pub n_el: usize,
}

/// Gauss-Legendre points and weights on [0, 1] (4 points: exact to degree 7).
fn gauss4() -> [(f64, f64); 4] {
    let (x1, x2) = (0.339_981_043_584_856_3, 0.861_136_311_594_052_6);
    let (w1, w2) = (0.652_145_154_862_546_1, 0.347_854_845_137_453_9);
    [((1.0 - x2) / 2.0, w2 / 2.0), ((1.0 - x1) / 2.0, w1 / 2.0), ((1.0 + x1) / 2.0, w1 / 2.0), ((1.0 + x2) / 2.0, w2 / 2.0)]
}

/// Hermite cubic shape functions at xi in [0, 1] (h1, h1', h2, h2') and their second
/// derivatives with respect to y, for an element of length l.
fn hermite(xi: f64, l: f64) -> ([f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [1.0 - 3.0 * x2 + 2.0 * x3, l * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, l * (-x2 + x3)];
    let d2 = [(-6.0 + 12.0 * xi) / (l * l), (-4.0 + 6.0 * xi) / l, (6.0 - 12.0 * xi) / (l * l), (-2.0 + 6.0 * xi) / l];
    (n, d2)
}

/// The element DOF map: global DOF of each local (h1, h1', t1, h2, h2', t2), None when clamped.
fn dofs(e: usize) -> [Option<usize>; 6] {
    let node = |n: usize, c: usize| if n == 0 { None } else { Some(3 * (n - 1) + c) };
    [node(e, 0), node(e, 1), node(e, 2), node(e + 1, 0), node(e + 1, 1), node(e + 1, 2)]
}

/// Assemble `int (wh h_i h_j + ws (h_i t_j + t_i h_j) + wt t_i t_j) dy` (and, with `stiff`,
/// `int (EI h_i'' h_j'' + GJ t_i' t_j')`) over the elements whose midpoint lies in [y0, y1].
fn assemble(n_el: usize, le: f64, f: impl Fn(&[f64; 6], &[f64; 6], &[f64; 6], &[f64; 6]) -> f64, y0: f64, y1: f64) -> DMatrix<f64> {
    let nd = 3 * n_el;
    let mut a = DMatrix::zeros(nd, nd);
    for e in 0..n_el {
        let ym = (e as f64 + 0.5) * le;
        if ym < y0 || ym > y1 {
            continue;
        }
        let map = dofs(e);
        let mut ke = [[0.0; 6]; 6];
        for (xi, w) in gauss4() {
            let (hn, hd2) = hermite(xi, le);
            // local vectors: h values, h'' values, theta values, theta' values per local DOF
            let hv = [hn[0], hn[1], 0.0, hn[2], hn[3], 0.0];
            let h2 = [hd2[0], hd2[1], 0.0, hd2[2], hd2[3], 0.0];
            let tv = [0.0, 0.0, 1.0 - xi, 0.0, 0.0, xi];
            let t1 = [0.0, 0.0, -1.0 / le, 0.0, 0.0, 1.0 / le];
            for (i, row) in ke.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    let ei = [hv[i], h2[i], tv[i], t1[i], 0.0, 0.0];
                    let ej = [hv[j], h2[j], tv[j], t1[j], 0.0, 0.0];
                    *v += w * le * f(&ei, &ej, &hv, &tv);
                }
            }
        }
        for i in 0..6 {
            for j in 0..6 {
                if let (Some(gi), Some(gj)) = (map[i], map[j]) {
                    a[(gi, gj)] += ke[i][j];
                }
            }
        }
    }
    a
}

impl Goland {
    fn check(&self) -> Result<()> {
        for (n, v) in [("span", self.span), ("chord", self.chord), ("mass", self.mass), ("inertia", self.inertia), ("ei", self.ei), ("gj", self.gj), ("density", self.density)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::Settings(format!("goland: {n} = {v} must be > 0")));
            }
        }
        if !(self.ea > 0.0 && self.ea < 1.0 && self.cg.is_finite()) {
            return Err(Error::Settings(format!("goland: elastic axis {} must lie inside the chord", self.ea)));
        }
        let s = self.mass * (self.cg - self.ea) * self.chord;
        if self.inertia * self.mass <= s * s {
            return Err(Error::Settings("goland: the inertia about the elastic axis is below S^2 / m (indefinite mass)".into()));
        }
        if self.elements < 2 || self.elements > 400 {
            return Err(Error::Settings(format!("goland: --elements {} must be 2 to 400", self.elements)));
        }
        if self.modes == 0 || self.modes > 3 * self.elements / 2 {
            return Err(Error::Settings(format!("goland: --modes {} must be 1 to {} for {} elements", self.modes, 3 * self.elements / 2, self.elements)));
        }
        if self.control_surface && self.elements % 4 != 0 {
            return Err(Error::Settings("goland: with --control-surface the number of elements must be a multiple of 4 (the flap starts at 75% span)".into()));
        }
        if self.k.len() < 3 || self.k.windows(2).any(|w| w[1] <= w[0]) || self.k[0] < 0.0 {
            return Err(Error::Settings("goland: the k list needs at least 3 increasing values >= 0".into()));
        }
        Ok(())
    }

    /// The parameters converted to the output unit system: (span, chord, m, I, EI, GJ, rho).
    fn physical(&self) -> [f64; 7] {
        match self.units {
            Units::US => [self.span, self.chord, self.mass, self.inertia, self.ei, self.gj, self.density],
            Units::SI => {
                let lbf = SLUG * FT; // slug ft / s^2 in N
                [self.span * FT, self.chord * FT, self.mass * SLUG / FT, self.inertia * SLUG * FT, self.ei * lbf * FT * FT, self.gj * lbf * FT * FT, self.density * SLUG / (FT * FT * FT)]
            }
        }
    }

    /// Finite-element mass and stiffness on the free DOFs.
    pub fn fe_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>, f64) {
        let [span, chord, m, ia, ei, gj, _] = self.physical();
        let le = span / self.elements as f64;
        let s = m * (self.cg - self.ea) * chord;
        let mm = assemble(self.elements, le, |i, j, _, _| m * i[0] * j[0] + s * (i[0] * j[2] + i[2] * j[0]) + ia * i[2] * j[2], 0.0, span);
        let kk = assemble(self.elements, le, |i, j, _, _| ei * i[1] * j[1] + gj * i[3] * j[3], 0.0, span);
        (mm, kk, le)
    }

    /// Free-vibration modes of the beam model.
    pub fn beam_modes(&self) -> Result<BeamModes> {
        self.check()?;
        let (mm, kk, le) = self.fe_matrices();
        let l = mm.clone().cholesky().ok_or_else(|| Error::Numeric("goland: mass matrix not positive definite".into()))?;
        let linv = l.l().try_inverse().ok_or_else(|| Error::Numeric("goland: singular mass factor".into()))?;
        let a = &linv * kk * linv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = nalgebra::SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let nm = self.modes;
        let mut shapes = DMatrix::zeros(mm.nrows(), nm);
        let mut omega = Vec::with_capacity(nm);
        for (c, &i) in order.iter().take(nm).enumerate() {
            omega.push(eig.eigenvalues[i].max(0.0).sqrt());
            // phi = L^-T y is M-orthonormal
            let mut phi = linv.transpose() * eig.eigenvectors.column(i);
            // sign: the tip's larger component (h or b theta) positive
            let nd = phi.len();
            let b = self.physical()[1] / 2.0;
            let (ht, tt) = (phi[nd - 3], phi[nd - 1] * b);
            let lead = if ht.abs() >= tt.abs() { ht } else { tt };
            if lead < 0.0 {
                phi = -phi;
            }
            shapes.set_column(c, &phi);
        }
        Ok(BeamModes { omega, shapes, le, n_el: self.elements })
    }

    /// Fraction of each mode's strain energy that is bending (the rest is torsion).
    pub fn bending_fraction(&self, modes: &BeamModes) -> Vec<f64> {
        let [span, _, _, _, ei, gj, _] = self.physical();
        let kb = assemble(self.elements, modes.le, |i, j, _, _| ei * i[1] * j[1], 0.0, span);
        let kt = assemble(self.elements, modes.le, |i, j, _, _| gj * i[3] * j[3], 0.0, span);
        (0..modes.omega.len())
            .map(|c| {
                let v = modes.shapes.column(c);
                let eb = (v.transpose() * &kb * v)[(0, 0)];
                let et = (v.transpose() * &kt * v)[(0, 0)];
                eb / (eb + et)
            })
            .collect()
    }

    /// The `flutter-aero/1` model.
    pub fn model(&self) -> Result<Model> {
        let bm = self.beam_modes()?;
        let [span, chord, _, _, _, _, rho] = self.physical();
        let b = chord / 2.0;
        let a = 2.0 * self.ea - 1.0;
        let nm = self.modes;
        let phi = &bm.shapes;
        // span integrals of mode products: hh, ht, th, tt (full span) and over the flap span
        let integral = |w: [f64; 3], y0: f64| {
            let m = assemble(self.elements, bm.le, |i, j, _, _| w[0] * i[0] * j[0] + w[1] * i[0] * j[2] + w[2] * i[2] * j[2], y0, span);
            phi.transpose() * m * phi
        };
        let ihh = integral([1.0, 0.0, 0.0], 0.0);
        let iht = integral([0.0, 1.0, 0.0], 0.0); // int h_i t_j
        let itt = integral([0.0, 0.0, 1.0], 0.0);
        // flap and gust columns: int h_i and int t_i (over the flap span, or the whole span)
        let column = |y0: f64| -> (DVector<f64>, DVector<f64>) {
            let ones = |comp: usize| {
                let mut v = DVector::zeros(3 * self.elements);
                for e in 0..self.elements {
                    let ym = (e as f64 + 0.5) * bm.le;
                    if ym < y0 {
                        continue;
                    }
                    let map = dofs(e);
                    for (xi, w) in gauss4() {
                        let (hn, _) = hermite(xi, bm.le);
                        let loc = if comp == 0 { [hn[0], hn[1], 0.0, hn[2], hn[3], 0.0] } else { [0.0, 0.0, 1.0 - xi, 0.0, 0.0, xi] };
                        for (d, g) in map.iter().enumerate() {
                            if let Some(g) = g {
                                v[*g] += w * bm.le * loc[d];
                            }
                        }
                    }
                }
                phi.transpose() * v
            };
            (ones(0), ones(2))
        };
        let flap = Flap { c: 2.0 * FLAP_HINGE - 1.0, x_beta: 0.0, r2_beta: 1.0, omega_beta: 1.0, as_control: true };
        let strip = TypicalSection { a, b, flap: Some(flap), ..Default::default() };
        let (fh, ft) = column(FLAP_START * span);
        let (gh, gt) = column(0.0);
        let ncols = nm + self.control_surface as usize + self.gust as usize;
        let q: Vec<DMatrix<C64>> = self
            .k
            .iter()
            .map(|&k| {
                let a2 = strip.q_full(k);
                let mut q = DMatrix::zeros(nm, ncols);
                for i in 0..nm {
                    for j in 0..nm {
                        q[(i, j)] = a2[(0, 0)] * (ihh[(i, j)] / (b * b)) + a2[(0, 1)] * (iht[(i, j)] / b) + a2[(1, 0)] * (iht[(j, i)] / b) + a2[(1, 1)] * itt[(i, j)];
                    }
                    let mut c = nm;
                    if self.control_surface {
                        q[(i, c)] = a2[(0, 2)] * (fh[i] / b) + a2[(1, 2)] * ft[i];
                        c += 1;
                    }
                    if self.gust {
                        // uniform gust w_g up: circulatory lift 2 pi rho V b S(k) w_g at midchord,
                        // b P / q_D = -4 pi b^2 S (w_g / V), M_a / q_D = 4 pi b^2 (a + 1/2) S (w_g / V)
                        let s = sears(k);
                        q[(i, c)] = -4.0 * PI * b * b * s * (gh[i] / b) + 4.0 * PI * b * b * (a + 0.5) * s * gt[i];
                    }
                }
                q
            })
            .collect();
        let frac = self.bending_fraction(&bm);
        let (mut nb, mut nt) = (0, 0);
        let mut modes: Vec<Mode> = frac
            .iter()
            .zip(&bm.omega)
            .map(|(&f, &w)| {
                let name = if f >= 0.5 {
                    nb += 1;
                    format!("bending {nb}, {w:.1} rad/s")
                } else {
                    nt += 1;
                    format!("torsion {nt}, {w:.1} rad/s")
                };
                Mode { name, kind: ModeKind::Structural }
            })
            .collect();
        if self.control_surface {
            modes.push(Mode { name: "flap (outboard)".into(), kind: ModeKind::Control });
        }
        if self.gust {
            modes.push(Mode { name: "gust w_g/V".into(), kind: ModeKind::Gust });
        }
        let (lu, vu, ru) = match self.units {
            Units::US => ("ft", "ft/s", "slug/ft^3"),
            Units::SI => ("m", "m/s", "kg/m^3"),
        };
        let vf = match self.units {
            Units::US => 450.0,
            Units::SI => 450.0 * FT,
        };
        let mut description = format!(
            "Goland wing (1945): uniform cantilever, semi-span {span:.4} {lu}, chord {chord:.4} {lu}, elastic axis at {:.0}% chord, centre of gravity at {:.0}% chord; {} beam elements (Hermite bending, linear torsion), {} mass-normalized coupled modes; strip theory with Theodorsen's function. Published strip-theory flutter at sea level: about 450 ft/s (137 m/s) at about 70 rad/s.",
            100.0 * self.ea,
            100.0 * self.cg,
            self.elements,
            nm
        );
        let control = if self.control_surface {
            let mut shape = vec![0.0; nm];
            if nm > 1 {
                shape[1] = 1.0;
            }
            description.push_str(" Control law (closed loop): first-torsion rate feedback to the flap, delta = gain q_1', gain = 0.05 (q_1 the mass-normalized torsion coordinate), through a third-order actuator of 1000 rad/s; it raises the p-k flutter speed from about 449 to about 496 ft/s.");
            Some(serde_json::json!({
                "surface": "flap (outboard)",
                "actuator": super::typical::actuator_tf(1000.0),
                "sensor": {"shape": shape, "quantity": "velocity"},
                "law": {"num": [1.0], "den": [1.0]},
                "gain": 0.05
            }))
        } else {
            None
        };
        if self.control_surface {
            description.push_str(&format!(" Control column: outboard trailing-edge flap from {:.0}% semi-span to the tip, hinge at {:.0}% chord (Theodorsen's T-functions), deflection in rad, trailing edge down.", 100.0 * FLAP_START, 100.0 * FLAP_HINGE));
        }
        if self.gust {
            description.push_str(" Gust column: uniform vertical gust (up), coordinate w_g / V, Sears' function referred to midchord.");
        }
        description.push_str(&format!(" Units {}: lengths in {lu}, velocities in {vu}, density in {ru}.", self.units.as_str()));
        super::typical::valid_with(Model {
            name: "goland".into(),
            description,
            units: self.units,
            length_unit: Some(if self.units == Units::US { "ft" } else { "m" }.into()),
            reference_length: b,
            density: Some(rho),
            velocity: Some(vf),
            modes,
            mass: DMatrix::identity(nm, nm),
            stiffness: DMatrix::from_diagonal(&DVector::from_iterator(nm, bm.omega.iter().map(|w| w * w))),
            damping: DMatrix::zeros(nm, nm),
            aero: vec![AeroBlock::new(0.0, self.k.clone(), q)],
            sweep: Some(SweepSpec { kind: SweepKind::Velocity, from: vf / 4.5, to: vf * 1.5, points: 60, density: Some(rho), velocity: None, mach: None }),
            control: None,
            geometry: None,
            structural_damping: None,
        }, control, "goland")
    }
}
