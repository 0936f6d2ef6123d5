#!/usr/bin/python3
"""Independent reference implementation of /work/shared/MODEL.md (tentacle and
tentacle-legacy), written without reading the C model sources.

Usage:
    /usr/bin/python3 model_ref.py tentacle l c f A [--rtol R --atol A]
    /usr/bin/python3 model_ref.py legacy   l c f A
Prints JSON {"thrust_mN": .., "velocity_cms": ..} (plus a few diagnostics).
Units in: l [m], c [-], f [Hz], A [deg].
"""
import argparse
import json
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# ---------------------------------------------------------------- parameters
PAR = dict(
    rho_water=1000.0, rho_silicone=1070.0,
    e_stiff=4.25e4, e_soft=8.0e3,
    b_stiff=0.10, b_soft=0.05,
    cd=2.0, ca=1.0,
    d_base=0.020, d_tip=0.005,
    segment=0.025,
    body_mass=0.5, body_cda=0.01,
    t_end=60.0, average_from=0.0,
)


# ---------------------------------------------------------------- waveform
class Sawtooth:
    """theta_0(t) = A - A (1/2 - (1/pi) sum_k (-1)^k sin(2 pi (k+1) f t)/(k+1))."""

    def __init__(self, f, A_deg, K=4):
        self.f = float(f)
        self.A = math.radians(A_deg)
        self.K = K
        k = np.arange(K)
        self.sgn = (-1.0) ** k
        self.kk = k + 1.0

    def theta(self, t):
        t = np.asarray(t, dtype=float)
        ph = 2 * np.pi * self.f * np.multiply.outer(t, self.kk)
        s = np.sum(self.sgn * np.sin(ph) / self.kk, axis=-1)
        return self.A - self.A * (0.5 - s / np.pi)

    def omega(self, t):
        t = np.asarray(t, dtype=float)
        ph = 2 * np.pi * self.f * np.multiply.outer(t, self.kk)
        return 2 * self.A * self.f * np.sum(self.sgn * np.cos(ph), axis=-1)

    def alpha(self, t):
        # d/dt omega_0 = -4 pi A f^2 sum_k (-1)^k (k+1) sin(2 pi (k+1) f t)
        t = np.asarray(t, dtype=float)
        ph = 2 * np.pi * self.f * np.multiply.outer(t, self.kk)
        return -4 * np.pi * self.A * self.f ** 2 * np.sum(self.sgn * self.kk * np.sin(ph), axis=-1)


def c_round(x):
    """C's round(): halves away from zero."""
    return math.floor(x + 0.5) if x >= 0 else -math.floor(-x + 0.5)


# ---------------------------------------------------------------- tentacle
class Tentacle:
    def __init__(self, l, c, f, A_deg, p=PAR, K=4):
        self.p = p
        self.l, self.c = float(l), float(c)
        self.wave = Sawtooth(f, A_deg, K)
        n = max(1, c_round(self.l / p["segment"]))
        L = self.l / n
        s = np.arange(n + 1) * L
        d = p["d_base"] + (p["d_tip"] - p["d_base"]) * s / self.l
        d0, d1 = d[:-1], d[1:]
        dm = 0.5 * (d0 + d1)
        m = p["rho_silicone"] * (np.pi * L / 12) * (d0 ** 2 + d0 * d1 + d1 ** 2)
        I = m * L ** 2 / 12
        J = np.pi * dm ** 4 / 64
        centre = (np.arange(1, n + 1) - 0.5) * L
        stiff = centre < self.c * self.l
        E = np.where(stiff, p["e_stiff"], p["e_soft"])
        b = np.where(stiff, p["b_stiff"], p["b_soft"])
        k = 3 * E * J / (4 * L)
        self.n, self.L, self.d, self.dm = n, L, d, dm
        self.m, self.I, self.k, self.b = m, I, k, b
        self.k_next = np.append(k[1:], 0.0)
        self.b_next = np.append(b[1:], 0.0)
        self.a = dm * L
        self.ma = p["ca"] * p["rho_water"] * (np.pi * dm ** 2 / 4) * L
        self.mtot = p["body_mass"] + m.sum()
        self.N = 2 * n + 3
        self.nfev = 0

    # all kinematics, vectorised over columns of y (shape (N, k))
    def kin(self, t, y):
        n, L, p = self.n, self.L, self.p
        th, om = y[:n], y[n:2 * n]
        th0 = self.wave.theta(t)
        om0 = self.wave.omega(t)
        c, s = np.cos(th), np.sin(th)

        def excl(x):
            cs = np.cumsum(x, axis=0)
            return np.vstack([np.zeros((1,) + x.shape[1:]), cs[:-1]])

        Cw, Sw = excl(om * c), excl(om * s)
        U = L * (c * Cw + s * Sw) + 0.5 * L * om
        W = L * (s * Cw - c * Sw)
        Mh = (1.0 / 12) * p["rho_water"] * p["cd"] * (self.a * L ** 2)[:, None] * om * np.abs(U)
        th_prev = np.vstack([np.full((1, y.shape[1]), th0), th[:-1]])
        om_prev = np.vstack([np.full((1, y.shape[1]), om0), om[:-1]])
        th_next = np.vstack([th[1:], np.zeros((1, y.shape[1]))])
        om_next = np.vstack([om[1:], np.zeros((1, y.shape[1]))])
        kc, bc = self.k[:, None], self.b[:, None]
        kn, bn = self.k_next[:, None], self.b_next[:, None]
        Mtot = (kc * (th - th_prev) + kn * (th - th_next)
                + bc * (om - om_prev) + bn * (om - om_next) + Mh)
        al = -Mtot / self.I[:, None]
        Ca, Sa = excl(al * c), excl(al * s)
        C2, S2 = excl(om ** 2 * c), excl(om ** 2 * s)
        P = L * (c * Ca + s * Sa) + L * (s * C2 - c * S2) + 0.5 * L * al
        a_, ma = self.a[:, None], self.ma[:, None]
        D = -0.5 * p["rho_water"] * p["cd"] * a_ * U * np.abs(U)
        G = -ma * ((P - om * W) * s + U * om * c)
        T = np.sum(D * s + G, axis=0)
        return dict(th=th, om=om, al=al, U=U, W=W, P=P, D=D, G=G, T=T, s=s, c=c)

    def rhs(self, t, y):
        self.nfev += 1
        vec = y.ndim == 2
        Y = y if vec else y[:, None]
        n, p = self.n, self.p
        K = self.kin(t, Y)
        v = Y[2 * n]
        drag_area = p["body_cda"] + p["cd"] * np.sum(self.a[:, None] * np.abs(K["s"]), axis=0)
        dv = (K["T"] - 0.5 * p["rho_water"] * v * np.abs(v) * drag_area) / self.mtot
        out = np.vstack([K["om"], K["al"], dv[None], K["T"][None], v[None]])
        return out if vec else out[:, 0]

    def y0(self):
        y = np.zeros(self.N)
        y[:self.n] = self.wave.theta(0.0)
        return y

    def simulate(self, rtol=1e-10, atol=1e-12, method="Radau", t_eval=None):
        p = self.p
        t0 = time.time()
        sol = solve_ivp(self.rhs, (0.0, p["t_end"]), self.y0(), method=method,
                        rtol=rtol, atol=atol, vectorized=True, dense_output=True,
                        t_eval=t_eval)
        if not sol.success:
            raise RuntimeError(sol.message)
        n = self.n
        ta, te = p["average_from"], p["t_end"]
        ya = sol.sol(ta) if ta > 0 else self.y0()
        ye = sol.y[:, -1] if t_eval is None else sol.sol(te)
        dt = te - ta
        thrust = (ye[2 * n + 1] - ya[2 * n + 1]) / dt
        vel = (ye[2 * n + 2] - ya[2 * n + 2]) / dt
        # added-mass check: integral of G = -(change of forward impulse sum ma U sin th)
        Ka, Ke = self.kin(ta, ya[:, None]), self.kin(te, ye[:, None])
        imp = lambda K: float(np.sum(self.ma[:, None] * K["U"] * K["s"]))
        return dict(thrust_mN=1e3 * thrust, velocity_cms=1e2 * vel,
                    n=n, nfev=int(sol.nfev), njev=int(sol.njev), nsteps=len(sol.t) - 1,
                    cpu_s=round(time.time() - t0, 2),
                    addedmass_mean_mN=1e3 * (-(imp(Ke) - imp(Ka)) / dt),
                    sol=sol)


# ---------------------------------------------------------------- legacy
class Legacy:
    def __init__(self, l, c, f, A_deg, p=PAR, K=4):
        self.p = p
        self.l, self.c = float(l), float(c)
        self.wave = Sawtooth(f, A_deg, K)
        n = int(np.round(self.l / p["segment"]))      # numpy: half to even
        L = self.l / (n + 1)                          # the code's slip
        dn = np.linspace(p["d_base"], p["d_tip"], n + 1)
        dm = 0.5 * (dn[:-1] + dn[1:])
        m = p["rho_silicone"] * np.pi * (dm / 2) ** 2 * L
        I = m * L ** 2 / 12
        J = np.pi * dm ** 4 / 64
        x = self.c * self.l / L
        i_full = int(math.floor(x))
        w = x - i_full
        idx = np.arange(n)
        wst = np.where(idx < i_full, 1.0, np.where(idx == i_full, w, 0.0))
        k = (wst * p["e_stiff"] + (1 - wst) * p["e_soft"]) * 3 * J / (4 * L)
        b = wst * p["b_stiff"] + (1 - wst) * p["b_soft"]
        self.n, self.L, self.dm, self.m, self.I, self.k, self.b = n, L, dm, m, I, k, b
        kn, bn = np.append(k[1:], 0.0), np.append(b[1:], 0.0)
        # linear system: alpha = Kth th + Kom om + forcing(base)
        Kth = np.diag(-(k + kn)) + np.diag(kn[:-1], 1) + np.diag(k[1:], -1)
        Kom = np.diag(-(b + bn)) + np.diag(bn[:-1], 1) + np.diag(b[1:], -1)
        Kth /= I[:, None]
        Kom /= I[:, None]
        self.Jac = np.block([[np.zeros((n, n)), np.eye(n)], [Kth, Kom]])
        self.fk = k[0] / I[0]
        self.fb = b[0] / I[0]

    def rhs(self, t, y):
        n = self.n
        d = self.Jac @ y
        d[n] += self.fk * self.wave.theta(t) + self.fb * self.wave.omega(t)
        return d

    def simulate(self, rtol=1e-4, atol=1e-6, max_step=1e-3, method="BDF", analytic_jac=True):
        p, n, L = self.p, self.n, self.L
        t0 = time.time()
        tk = np.linspace(0.0, 60.0, 60000)
        kw = dict(jac=self.Jac) if analytic_jac else {}
        sol = solve_ivp(self.rhs, (0.0, 60.0), np.zeros(2 * n), method=method,
                        t_eval=tk, rtol=rtol, atol=atol, max_step=max_step, **kw)
        if not sol.success:
            raise RuntimeError(sol.message)
        th, om = sol.y[:n], sol.y[n:]
        rho, cd = p["rho_water"], p["cd"]
        a = np.pi * self.dm * L
        mfl = rho * a * L
        U = om * L
        P = np.gradient(U, L, axis=0)
        T = np.sum((-0.5 * rho * cd * a[:, None] * U * np.abs(U) - mfl[:, None] * P) * np.sin(th), axis=0)
        m = self.m.sum()
        dt = tk[1] - tk[0]
        area = self.l * (p["d_base"] + p["d_tip"]) / 2
        v = np.zeros_like(T)
        for i in range(1, len(tk)):
            v[i] = v[i - 1] + dt * (T[i] - 0.5 * rho * cd * area * v[i - 1] * abs(v[i - 1])) / m
        return dict(thrust_mN=1e3 * float(T.mean()), velocity_cms=1e2 * float(v.mean()),
                    n=n, nfev=int(sol.nfev), cpu_s=round(time.time() - t0, 2))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("model", choices=["tentacle", "legacy"])
    ap.add_argument("l", type=float)
    ap.add_argument("c", type=float)
    ap.add_argument("f", type=float)
    ap.add_argument("A", type=float)
    ap.add_argument("--rtol", type=float, default=None)
    ap.add_argument("--atol", type=float, default=None)
    ap.add_argument("--method", default=None)
    ap.add_argument("--diag", action="store_true", help="print diagnostics too")
    a = ap.parse_args(argv)
    if a.model == "tentacle":
        r = Tentacle(a.l, a.c, a.f, a.A).simulate(rtol=a.rtol or 1e-10, atol=a.atol or 1e-12,
                                                  method=a.method or "Radau")
        r.pop("sol")
    else:
        r = Legacy(a.l, a.c, a.f, a.A).simulate(rtol=a.rtol or 1e-4, atol=a.atol or 1e-6,
                                                method=a.method or "BDF")
    out = {"thrust_mN": r["thrust_mN"], "velocity_cms": r["velocity_cms"]}
    if a.diag:
        out.update({k: v for k, v in r.items() if k not in out})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
