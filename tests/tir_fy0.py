#!/usr/bin/env python3
"""tir_fy0.py - the pure lateral Magic Formula computed from the published
equations, independently of zmptui's C code, to check its --tyre-curve.

  MF 6.1/6.2 (FITTYP 61, 62): Pacejka, Tire and Vehicle Dynamics, 3rd ed.,
  eqs. 4.E19-4.E30 (zeta = 1, LMUV = 0, alpha* = tan(alpha), gamma* = sin(gamma)).
  MF 5.2 / PAC2002: the MF-Tyre 5.2 form (PKY4 = 2, gamma_y = gamma LGAY,
  no pressure terms).

Usage: tir_fy0.py FILE.tir CURVES.json [PRESSURE_PA]
Reads the .tir with its own small reader (SI units only: the test files
given to it are in SI) and prints "ok ..." / "FAIL ..." per curve:
every point within 1e-6 of the load.
"""
import json, math, sys

def read_tir(path):
    p = {}
    for raw in open(path, encoding='latin-1'):
        s = raw.strip()
        if not s or s[0] in '!$[{' or '=' not in s:
            continue
        k, v = s.split('=', 1)
        v = v.split('$')[0].strip()
        if v.startswith("'"):
            v = v.strip("'")
        else:
            try:
                v = float(v)
            except ValueError:
                pass
        p[k.strip().upper()] = v
    return p

def g(p, k, d=0.0):
    return float(p.get(k, d))

def sign(x):
    return (x > 0) - (x < 0)

def fy_mf61(p, alpha, fz, gamma, pres):
    Fz0p = g(p, 'FNOMIN') * g(p, 'LFZO', 1)
    dfz = (fz - Fz0p) / Fz0p
    p0 = g(p, 'NOMPRES')
    dpi = (pres - p0) / p0
    gs = math.sin(gamma)
    a_s = math.tan(alpha)
    lmuy = g(p, 'LMUY', 1)
    lmuyp = 10 * lmuy / (1 + (10 - 1) * lmuy)           # 4.E8
    LKYC = g(p, 'LKYC', 1)
    Kya = (g(p, 'PKY1') * Fz0p * (1 + g(p, 'PPY1') * dpi) * (1 - g(p, 'PKY3') * abs(gs))
           * math.sin(g(p, 'PKY4', 2) * math.atan(fz / Fz0p /
                      ((g(p, 'PKY2') + g(p, 'PKY5') * gs ** 2) * (1 + g(p, 'PPY2') * dpi))))
           * g(p, 'LKY', 1))                              # 4.E25
    SVyg = fz * (g(p, 'PVY3') + g(p, 'PVY4') * dfz) * gs * LKYC * lmuyp   # 4.E28
    Kyg0 = fz * (g(p, 'PKY6') + g(p, 'PKY7') * dfz) * (1 + g(p, 'PPY5') * dpi) * LKYC  # 4.E30
    SHy = (g(p, 'PHY1') + g(p, 'PHY2') * dfz) * g(p, 'LHY', 1) + (Kyg0 * gs - SVyg) / Kya  # 4.E27
    SVy = fz * (g(p, 'PVY1') + g(p, 'PVY2') * dfz) * g(p, 'LVY', 1) * lmuyp + SVyg          # 4.E29
    ay = a_s + SHy                                        # 4.E20
    Cy = g(p, 'PCY1') * g(p, 'LCY', 1)                    # 4.E21
    muy = ((g(p, 'PDY1') + g(p, 'PDY2') * dfz) * (1 + g(p, 'PPY3') * dpi + g(p, 'PPY4') * dpi ** 2)
           * (1 - g(p, 'PDY3') * gs ** 2) * lmuy)         # 4.E23
    Dy = muy * fz                                         # 4.E22
    Ey = ((g(p, 'PEY1') + g(p, 'PEY2') * dfz)
          * (1 + g(p, 'PEY5') * gs ** 2 - (g(p, 'PEY3') + g(p, 'PEY4') * gs) * sign(ay))
          * g(p, 'LEY', 1))                               # 4.E24
    Ey = min(Ey, 1.0)
    By = Kya / (Cy * Dy)                                  # 4.E26
    return Dy * math.sin(Cy * math.atan(By * ay - Ey * (By * ay - math.atan(By * ay)))) + SVy  # 4.E19

def fy_pac2002(p, alpha, fz, gamma, pres):
    Fz0 = g(p, 'FNOMIN')
    LFZO = g(p, 'LFZO', 1)
    Fz0p = Fz0 * LFZO
    dfz = (fz - Fz0p) / Fz0p
    gy = gamma * g(p, 'LGAY', 1)
    LMUY = g(p, 'LMUY', 1)
    Cy = g(p, 'PCY1') * g(p, 'LCY', 1)
    Dy = (g(p, 'PDY1') + g(p, 'PDY2') * dfz) * (1 - g(p, 'PDY3') * gy ** 2) * LMUY * fz
    Ky = (g(p, 'PKY1') * Fz0 * math.sin(2 * math.atan(fz / (g(p, 'PKY2') * Fz0 * LFZO)))
          * (1 - g(p, 'PKY3') * abs(gy)) * LFZO * g(p, 'LKY', 1))
    SHy = (g(p, 'PHY1') + g(p, 'PHY2') * dfz) * g(p, 'LHY', 1) + g(p, 'PHY3') * gy
    SVy = fz * ((g(p, 'PVY1') + g(p, 'PVY2') * dfz) * g(p, 'LVY', 1)
                + (g(p, 'PVY3') + g(p, 'PVY4') * dfz) * gy) * LMUY
    ay = math.tan(alpha) + SHy
    Ey = (g(p, 'PEY1') + g(p, 'PEY2') * dfz) * (1 - (g(p, 'PEY3') + g(p, 'PEY4') * gy) * sign(ay)) * g(p, 'LEY', 1)
    Ey = min(Ey, 1.0)
    By = Ky / (Cy * Dy)
    return Dy * math.sin(Cy * math.atan(By * ay - Ey * (By * ay - math.atan(By * ay)))) + SVy

def main():
    p = read_tir(sys.argv[1])
    curves = json.load(open(sys.argv[2]))['tyre_curve']
    fit = int(g(p, 'FITTYP', 0))
    mf6 = fit in (61, 62)
    pres = float(sys.argv[3]) if len(sys.argv) > 3 else g(p, 'INFLPRES', g(p, 'NOMPRES', 0))
    f = fy_mf61 if mf6 else fy_pac2002
    for c in curves:
        fz, gam = c['fz_n'], math.radians(c['camber_deg'])
        worst = max(abs(q['fy_n'] - f(p, math.radians(q['slip_deg']), fz, gam, pres)) / fz
                    for q in c['points'])
        n = len(c['points'])
        ok = worst <= 1e-6 and n == 81 and c['points'][0]['slip_deg'] == -20 \
            and c['points'][-1]['slip_deg'] == 20
        print('%s %s %s fz %g camber %g: %d points, worst |dFy|/Fz %.3g'
              % ('ok' if ok else 'FAIL', sys.argv[1].split('/')[-1], c['axle'], fz,
                 c['camber_deg'], n, worst))

if __name__ == '__main__':
    main()
