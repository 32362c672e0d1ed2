//! Eigensolvers: backward errors, Schur reconstruction, and agreement with nalgebra's own
//! complex Schur eigenvalues (an independent implementation).
use flutterlab::eigen::{schur, Quadratic};
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;

/// Deterministic pseudo-random numbers (xorshift) so that the cases are reproducible.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn cmat(&mut self, n: usize, scale: f64) -> DMatrix<C64> {
        DMatrix::from_fn(n, n, |_, _| C64::new(self.next() * scale, self.next() * scale))
    }
}

fn flutter_like(n: usize, rng: &mut Rng) -> Quadratic {
    // structure-like: M ~ I, K with frequencies 1..300 rad/s squared, plus complex aero terms
    let mut m = rng.cmat(n, 0.05);
    let mut k = rng.cmat(n, 50.0);
    for i in 0..n {
        m[(i, i)] += C64::new(1.0, 0.0);
        let w = 1.0 + 300.0 * (i as f64 / n as f64).powi(2);
        k[(i, i)] += C64::new(w * w, 0.0);
    }
    Quadratic { m, b: rng.cmat(n, 2.0), k }
}

#[test]
fn quadratic_backward_error_below_1e_10() {
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for &n in &[2usize, 10, 20, 40] {
        for _ in 0..3 {
            let q = flutter_like(n, &mut rng);
            let pairs = q.eigenpairs().unwrap();
            assert_eq!(pairs.len(), 2 * n);
            for e in &pairs {
                let be = q.backward_error(e.p, &e.x);
                assert!(be <= 1e-10, "n = {n}: backward error {be:e} at p = {}", e.p);
            }
        }
    }
}

#[test]
fn quadratic_with_wide_frequency_range_and_random_coefficients() {
    let mut rng = Rng(12345);
    for &n in &[3usize, 10, 20] {
        let q = Quadratic { m: rng.cmat(n, 1.0) + DMatrix::identity(n, n) * C64::new(3.0, 0.0), b: rng.cmat(n, 1.0), k: rng.cmat(n, 1.0) };
        for e in q.eigenpairs().unwrap() {
            assert!(q.backward_error(e.p, &e.x) <= 1e-10);
        }
    }
}

#[test]
fn scalar_quadratic_roots_are_exact() {
    // m p^2 + b p + k with m = 1, b = 0.2, k = 25: p = -0.1 +- i sqrt(25 - 0.01)
    let one = |x: f64| DMatrix::from_element(1, 1, C64::new(x, 0.0));
    let q = Quadratic { m: one(1.0), b: one(0.2), k: one(25.0) };
    let mut ps = q.eigenvalues().unwrap();
    ps.sort_by(|a, b| a.im.partial_cmp(&b.im).unwrap());
    let w = (25.0f64 - 0.01).sqrt();
    assert!((ps[1] - C64::new(-0.1, w)).norm() < 1e-13);
    assert!((ps[0] - C64::new(-0.1, -w)).norm() < 1e-13);
}

#[test]
fn schur_reconstructs_the_input() {
    let mut rng = Rng(777);
    for &n in &[1usize, 2, 5, 20, 60] {
        let a = rng.cmat(n, 1.0);
        let s = schur::decompose(a.clone()).unwrap();
        // D^-1 A D = Z T Z^H
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, s.scale.iter().map(|&x| C64::new(x, 0.0))));
        let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(n, s.scale.iter().map(|&x| C64::new(1.0 / x, 0.0))));
        let rec = &d * &s.z * &s.t * s.z.adjoint() * &dinv;
        let err = (&rec - &a).norm() / a.norm();
        assert!(err < 1e-13, "n = {n}: reconstruction error {err:e}");
        let unit = (s.z.adjoint() * &s.z - DMatrix::<C64>::identity(n, n)).norm();
        assert!(unit < 1e-13, "n = {n}: Z not unitary ({unit:e})");
        for j in 0..n {
            for i in j + 1..n {
                assert_eq!(s.t[(i, j)], C64::new(0.0, 0.0));
            }
        }
        // eigenvectors by back-substitution: A v = lambda v
        let v = s.eigenvectors();
        for (j, lam) in s.eigenvalues().into_iter().enumerate() {
            let x = v.column(j);
            let r = (&a * x - x * lam).norm() / (a.norm() * x.norm());
            assert!(r < 1e-12, "n = {n}: eigenvector residual {r:e}");
        }
    }
}

#[test]
fn eigenvalues_agree_with_nalgebra() {
    let mut rng = Rng(4242);
    for &n in &[4usize, 10, 20] {
        let a = rng.cmat(n, 1.0);
        let mut ours = schur::eigenvalues(a.clone()).unwrap();
        let theirs = a.clone().schur().eigenvalues().expect("nalgebra eigenvalues");
        let mut theirs: Vec<C64> = theirs.iter().cloned().collect();
        let key = |z: &C64| (z.re * 1e6).round() as i64 * 10_000_000 + (z.im * 1e3).round() as i64;
        ours.sort_by_key(key);
        theirs.sort_by_key(key);
        for (a, b) in ours.iter().zip(&theirs) {
            assert!((a - b).norm() < 1e-9 * (1.0 + b.norm()), "n = {n}: {a} vs {b}");
        }
    }
}

#[test]
fn non_finite_input_is_an_error() {
    let mut a = DMatrix::<C64>::identity(3, 3);
    a[(1, 2)] = C64::new(f64::NAN, 0.0);
    assert!(schur::eigenvalues(a).is_err());
}
