"""NumPy/SciPy side of `npm run bench`: LAPACK (through scipy.linalg.eigvals) on
1. the 50 companion matrices of the criterion benchmark sweep/bah_nonpade_50_points_with_refinement,
   with `eig` (eigenvalues and eigenvectors, as the sweep has) and with `eigvals` (eigenvalues
   only); no tracking, no refinement;
2. random complex matrices of order 20, 40, 80 and 160 (the sizes of eigen/schur_eigenvalues),
then the ratios to criterion's medians from the same `npm run bench` run
(target/criterion/.../new/estimates.json). Medians of repeated timings; OpenBLAS on one thread.

python3 scripts/bench_scipy.py COMPANIONS.json [CRITERION_DIR]
"""
import json
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402
import scipy.linalg as sl  # noqa: E402


def median_time(f, reps, rounds=7):
    ts = []
    for _ in range(rounds):
        t = time.perf_counter()
        for _ in range(reps):
            f()
        ts.append((time.perf_counter() - t) / reps)
    ts.sort()
    return ts[len(ts) // 2]


def criterion(group, bench):
    """criterion's median (s) of benchmark `bench` in `group` (criterion writes a group name's
    slashes as underscores)."""
    path = os.path.join(CRIT, group.replace("/", "_"), bench, "new", "estimates.json")
    try:
        with open(path) as f:
            return json.load(f)["median"]["point_estimate"] * 1e-9
    except (OSError, KeyError, ValueError):
        return None


def main():
    global CRIT
    comp = sys.argv[1]
    CRIT = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "target", "criterion")
    with open(comp) as f:
        mats = [np.array(m["re"]) + 1j * np.array(m["im"]) for m in json.load(f)["matrices"]]
    ours = criterion("sweep", "bah_nonpade_50_points_with_refinement")
    print(f"\nSciPy {__import__('scipy').__version__}, NumPy {np.__version__} (OpenBLAS threads: {os.environ['OPENBLAS_NUM_THREADS']})")
    if ours:
        print(f"flutterlab's whole 50-point BAH sweep (roots, eigenvectors, tracking, refinement): {ours * 1e3:.2f} ms")
    # eig: eigenvalues and right eigenvectors (the sweep has both); eigvals: eigenvalues only
    for name, f in (("eig", lambda a: sl.eig(a, check_finite=False)), ("eigvals", lambda a: sl.eigvals(a, check_finite=False))):
        t = median_time(lambda: [f(a) for a in mats], 5)
        line = f"SciPy {name} of the same 50 companion matrices (order {mats[0].shape[0]}) alone: {t * 1e3:.2f} ms"
        if ours:
            line += f"; ratio {t / ours:.2f}" + (" (goal >= 3)" if name == "eig" else "")
        print(line)
    rng = np.random.default_rng(1)
    for n in (20, 40, 80, 160):
        a = rng.random((n, n)) - 0.5 + 1j * (rng.random((n, n)) - 0.5)
        t = median_time(lambda: sl.eigvals(a, check_finite=False), max(3, 2_000_000 // n**3))
        o = criterion("eigen/schur_eigenvalues", str(n))
        print(f"eigvals, random complex {n} x {n}: SciPy {t * 1e6:.1f} us" + (f", flutterlab {o * 1e6:.1f} us, ratio {t / o:.2f}" if o else ""))


if __name__ == "__main__":
    main()
