#!/usr/bin/env python3
"""
Reads the FLUTTER SUMMARY tables of a Nastran f06 with pyNastran's own reader
(pyNastran.f06.parse_flutter.make_flutter_response, tested with 1.4.1) and
prints them as JSON on stdout.

usage: python3 read_f06.py FILE.f06

Output: a JSON list, one entry per subcase (= one pyNastran FlutterResponse):
  {"subcase": 1, "method": "PK", "mach": 0.2, "density_ratio": 1.0,
   "configuration": "AEROSG2D", "xysym": "ASYMMETRIC", "xzsym": "SYMMETRIC",
   "nmodes": 2, "npoints": 3,
   "modes": [{"mode": 1,                  # the POINT number in the f06
              "velocity": [...],          # VELOCITY column, as printed (no unit change)
              "damping": [...],           # DAMPING (g)
              "frequency": [...],         # FREQUENCY, Hz
              "kfreq": [...],             # KFREQ
              "inv_kfreq": [...],         # 1./KFREQ
              "eigr": [...], "eigi": [...]  # COMPLEX EIGENVALUE (eigi = omega, rad/s)
              # PKNL only: "density": [...], "mach": [...]
             }, ...]}
Non-finite numbers (NaN, inf) are written as null.  For PKNL, "mach" and
"density_ratio" at subcase level are null (pyNastran stores them per point).

Exit status: 0 on success; 1 if pyNastran fails to parse the file or finds no
flutter table; 2 on bad usage.
"""
import contextlib
import io
import json
import math
import sys


def _clean(values):
    out = []
    for v in values:
        v = float(v)
        out.append(v if math.isfinite(v) else None)
    return out


def _scalar(v):
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def read(f06_filename):
    # pyNastran / cpylog print log lines on stdout; keep stdout clean for JSON
    captured = io.StringIO()
    with contextlib.redirect_stdout(captured):
        from cpylog import SimpleLogger
        from pyNastran.f06.parse_flutter import make_flutter_response
        log = SimpleLogger(level='error')
        flutters = make_flutter_response(f06_filename, log=log)
    if captured.getvalue().strip():
        sys.stderr.write(captured.getvalue())

    # pyNastran >= 1.5 returns (flutters, data); 1.4.1 returns flutters
    if isinstance(flutters, tuple):
        flutters = flutters[0]
    if not flutters:
        raise RuntimeError('no FLUTTER SUMMARY table found')

    out = []
    for subcase, resp in sorted(flutters.items()):
        res = resp.results
        if res.ndim != 3 or res.shape[0] == 0 or res.shape[1] == 0:
            raise RuntimeError(f'subcase {subcase}: unexpected results shape {res.shape}')
        nmodes, npoints = res.shape[:2]
        method = resp.method
        entry = {
            'subcase': int(subcase),
            'method': method,
            'mach': _scalar(getattr(resp, 'mach', None)),
            'density_ratio': _scalar(getattr(resp, 'density_ratio', None)),
            'configuration': resp.configuration,
            'xysym': getattr(resp, 'xysym', None),
            'xzsym': getattr(resp, 'xzsym', None),
            'nmodes': int(nmodes),
            'npoints': int(npoints),
            'modes': [],
        }
        for imode in range(nmodes):
            r = res[imode]
            mode = {
                'mode': int(resp.modes[imode]),
                'velocity': _clean(r[:, resp.ivelocity]),
                'damping': _clean(r[:, resp.idamping]),
                'frequency': _clean(r[:, resp.ifreq]),
                'kfreq': _clean(r[:, resp.ikfreq]),
                'inv_kfreq': _clean(r[:, resp.ikfreq_inv]),
                'eigr': _clean(r[:, resp.ieigr]),
                'eigi': _clean(r[:, resp.ieigi]),
            }
            if method == 'PKNL':
                mode['density'] = _clean(r[:, resp.idensity])
                mode['mach'] = _clean(r[:, resp.imach])
            entry['modes'].append(mode)
        out.append(entry)
    return out


def main(argv):
    if len(argv) != 2 or argv[1] in ('-h', '--help'):
        sys.stderr.write('usage: python3 read_f06.py FILE.f06\n')
        return 2
    f06_filename = argv[1]
    try:
        data = read(f06_filename)
    except Exception as exc:  # pyNastran raises many kinds (ValueError, IndexError, NotImplementedError...)
        if isinstance(exc, NotImplementedError) and str(exc) == 'None':
            # 1.4.1 builds a FlutterResponse with method=None when it found no table
            # (or when a 'SUBCASE n' header at col>=109 with n>1 came before any table)
            exc = RuntimeError('no FLUTTER SUMMARY table was read (pyNastran raised NotImplementedError(None))')
        sys.stderr.write(f'read_f06.py: pyNastran failed to parse {f06_filename!r}: '
                         f'{type(exc).__name__}: {exc}\n')
        return 1
    json.dump(data, sys.stdout, indent=1, allow_nan=False)
    sys.stdout.write('\n')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
