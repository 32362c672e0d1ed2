//! The 50 companion matrices of the criterion benchmark `sweep/bah_nonpade_50_points_with_refinement`
//! (BAH plane, Mach 0.2, the seed's windows at V_ref = 394 m/s, the data's sweep at 50 points),
//! written as JSON for `scripts/bench_scipy.py`, which times NumPy/SciPy's `eigvals` on them.
//!
//! `cargo run --release --example companions -- OUT.json`
use flutterlab::fit::{self, NonPadeOptions};
use flutterlab::flutter::{self, Method, Settings, Structure, System};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).ok_or("usage: companions OUT.json")?;
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/www/data/bah-plane.json"))?;
    let model = flutterlab::Model::from_json_str(&text, Some("bah-plane.json"))?;
    let mut s = Settings::defaults(&model);
    s.mach = Some(0.2);
    s.method = Method::NonPade;
    s.sweep.points = 50;
    let block = &model.aero[model.block_index(s.mach)?];
    let w = flutter::seed_windows(&model, block, 394.0);
    let fit = fit::nonpade(&model, block, &NonPadeOptions { windows: w, real_coefficients: false, zero_c0: vec![] })?;
    let st = Structure::new(&model);
    let mut mats = Vec::new();
    for v in s.sweep.values() {
        let q = System::nonpade_quadratic(&st, &fit, &s.sweep.condition(v));
        let (a, _) = q.companion()?;
        let n = a.nrows();
        let re: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| a[(i, j)].re).collect()).collect();
        let im: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| a[(i, j)].im).collect()).collect();
        mats.push(serde_json::json!({ "re": re, "im": im }));
    }
    std::fs::write(&out, serde_json::to_string(&serde_json::json!({ "matrices": mats }))?)?;
    eprintln!("wrote {} companion matrices of order {} to {out}", mats.len(), st.m.nrows() * 2);
    Ok(())
}
