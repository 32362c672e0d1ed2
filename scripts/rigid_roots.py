"""The rigid-body real roots of BAH's p-k equation at k = 0, evaluated with the matrices taken at
a reduced frequency k_e near 0 instead (docs/methods.md, "p-k and the f06"): an independent
NumPy/SciPy evaluation of www/data/bah-plane.json (Mach 0.2, rho = 1.225), not flutterlab's code.

    python3 scripts/rigid_roots.py

prints, for 30 and 102.4 m/s, the k_c at which the two roots meet at p = 0, the roots for
several k_e with |p| / sqrt(k_c - k_e), and the k_e that gives the f06's real root; then the
f06's whole real pair (its PK table's mode 1 and its "LESS CRITICAL REAL ROOTS") against the pair
of the k = 0 equation, and the (alpha, beta) of the k = 0 matrices that reproduce both f06 roots
at each velocity."""
import json
import pathlib

import numpy as np
from scipy.interpolate import CubicSpline

root = pathlib.Path(__file__).resolve().parent.parent
d = json.loads((root / "www/data/bah-plane.json").read_text())
M, K, b, rho = np.array(d["mass"]), np.array(d["stiffness"]), d["reference_length"], 1.225
blk = next(a for a in d["aero"] if abs(a["mach"] - 0.2) < 1e-6)
ks, n = np.array(blk["k"]), len(M)
Q = np.array([np.array(q["re"])[:, :n] + 1j * np.array(q["im"])[:, :n] for q in blk["q"]])
# natural cubic spline entry by entry (flutterlab's default interpolation), linear outside
sR = CubicSpline(ks, Q.real, bc_type="natural", axis=0)
sI = CubicSpline(ks, Q.imag, bc_type="natural", axis=0)


def real_roots(V, ke):
    """Real roots of M p^2 - rho V b Q^I(ke) / (2 ke) p + K - rho V^2 Q^R(ke) / 2 near 0."""
    qr, qik = sR(ke), sI(ke) / ke
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K - 0.5 * rho * V * V * qr), np.linalg.solve(M, rho * V * b * qik / 2)]])
    e = np.linalg.eigvals(A)
    e = e[np.abs(e) < 0.5]
    return np.sort(e[np.abs(e.imag) < 1e-12].real), e[np.abs(e.imag) >= 1e-12]


def positive(V, ke):
    r = real_roots(V, ke)[0]
    r = r[r > 0]
    return r.min() if len(r) else 0.0


for V, f06 in ((30.0, 0.00869013), (102.4138, 0.0297343)):
    grid = np.linspace(0.0009, 0.001, 2001)
    kc = next(grid[i] for i in range(len(grid) - 1) if positive(V, grid[i]) > 0 and positive(V, grid[i + 1]) == 0)
    print(f"V = {V} m/s: the real pair meets at p = 0 at k_c = {kc:.6f}; at k_e = 0.001: {np.round(real_roots(V, 0.001)[1], 5)}")
    for ke in (0.0004, 0.0008, 0.000887):
        p = positive(V, ke)
        print(f"  k_e = {ke}: roots {np.round(real_roots(V, ke)[0], 5)}, |p| / sqrt(k_c - k_e) = {p / np.sqrt(kc - ke):.4f}")
    grid = np.linspace(0.0003, 0.001, 1401)
    v = [positive(V, k) - f06 for k in grid]
    hit = [grid[i] for i in range(len(grid) - 1) if v[i] * v[i + 1] < 0]
    print(f"  the f06's real root {f06} is the root at k_e = {hit[0]:.6f}" if hit else "  no k_e gives the f06's root")

# The f06's whole real pair: mode 1 of the PK table and the negative root of its "LESS CRITICAL
# REAL ROOTS" blocks (subcase 2), against the pair of the k = 0 equation; then the two-parameter
# family Q^R(0) = Q^R(k1) + alpha (Q^R(k2) - Q^R(k1)), (Q^I/k)(0) likewise with beta, solved for
# the (alpha, beta) that reproduce both f06 roots at each velocity: no fixed pair does.
import re

from scipy.optimize import least_squares

f06 = (root / "tests/data/bah_plane/bah_plane_qhh.f06").read_text().split("\n")
less = {}
for i, ln in enumerate(f06):
    if "LESS CRITICAL REAL ROOTS FOR LOOP" in ln:
        mach, v = (float(x) for x in f06[i + 1].split()[:2])
        if abs(mach - 0.2) < 1e-6:
            vals = [float(r.split()[2]) for r in f06[i + 4:i + 8] if re.match(r"^\s+0\.0000\s", r) and float(r.split()[3]) == 0.0]
            less[v] = vals
pk = json.loads((root / "tests/data/bah_plane/bah_pk_f06.json").read_text())
sc = next(s for s in pk["subcases"] if abs(s["mach"] - 0.2) < 1e-6)
m1 = sc["modes"][0]
R0, R1 = Q[0].real, Q[1].real
D0, D1 = Q[0].imag / ks[0], Q[1].imag / ks[1]


def pair(V, al, be):
    qr, qik = R0 + al * (R1 - R0), D0 + be * (D1 - D0)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K - 0.5 * rho * V * V * qr), np.linalg.solve(M, rho * V * b * qik / 2)]])
    e = np.linalg.eigvals(A)
    return np.sort_complex(e[np.abs(e) < 0.3])


print("\nthe f06's real pair (Mach 0.2), ours at k = 0 (natural cubic), and the (alpha, beta) that give the f06's:")
x0 = [0.0, 0.0]
for j, V in enumerate(m1["velocity"]):
    if V > 340:
        continue
    near = [x for key, xs in less.items() if abs(key - V) < 1e-2 for x in xs if abs(x) < 1.0]
    if not near:
        continue
    neg, pos = min(near, key=abs), m1["eigr"][j]
    qr, qik = sR(0.0), sI(ks[0]) / ks[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K - 0.5 * rho * V * V * qr), np.linalg.solve(M, rho * V * b * qik / 2)]])
    e = np.linalg.eigvals(A)
    small = np.sort(e[(np.abs(e) < 0.3 * V / 30) & (np.abs(e.imag) < 1e-9)].real)

    def miss(x):
        e2 = pair(V, *x)
        return [(e2[0].real - neg) * 1e4, (e2[-1].real - pos) * 1e4] if len(e2) == 2 else [1e3, 1e3]

    # (continued from the last velocity's solution: the family has other, far solutions)
    r = least_squares(miss, x0, xtol=1e-14)
    x0 = list(r.x)
    if j % 7:
        continue
    print(f"  V = {V:7.2f}: f06 {neg:+.6f} {pos:+.6f} (sum {neg + pos:+.2e}, +root / V {pos / V:.4e}); ours {np.round(small, 5)}; alpha = {r.x[0]:+.5f}, beta = {r.x[1]:+.5f}")
