#!/usr/bin/python3
"""Independent 1D Lagrangian reference solver for the ignis flyer-impact problem.

This is deliberately *not* SPH: it is a staggered-grid von Neumann-Richtmyer
(VNR) finite-difference scheme, written from scratch in numpy, used to check
the inert (unreacted) 1D problem that ignis solves with SPH:

    a Kapton flyer [-d, 0) moving at v_f hits an HNS-IV pellet [0, L) at rest.

Units: mm, us, g/cm^3, GPa, kJ/g  (1 g/cm^3 * (mm/us)^2 = 1 GPa, 1 GPa*cm^3/g = 1 kJ/g).

Scheme
------
* Nodes carry x, u (u lives at half steps, leapfrog); cells carry mass per unit
  area m, specific volume V, specific internal energy e, pressure P, sound
  speed c and artificial viscosity q.  Node mass = half of each adjacent cell.
* Momentum:  u^{n+1/2} = u^{n-1/2} + dt_c (s_{left} - s_{right}) / m_node,
  s = P^n + q^{n-1/2}, zero stress outside both free surfaces.
* Viscosity (compressing cells only, du = u_R - u_L < 0):
  q = rho_{n+1/2} (c2 du^2 + c1 c |du|).
* Energy: trapezoidal PdV work with the time-centred q,
  e^{n+1} = e^n - (0.5 (P^n + P^{n+1}) + q) dV.  Because every EOS here is
  P = G(rho) + K(rho) e (linear in e), the implicit equation is solved exactly:
  e^{n+1} = (e^n - (0.5 (P^n + G^{n+1}) + q) dV) / (1 + 0.5 K^{n+1} dV).
  This is the fixed point of the requested predictor-corrector (which is one
  iteration of it), so it is at least as accurate and costs nothing extra.
* Time step: dt = cfl * min_cells dx / (b + sqrt(b^2 + c^2)),
  b = 2 (c2 |du| + c1 c) in compressing cells (0 otherwise), i.e. the acoustic
  CFL combined with the explicit-diffusion limit of the viscous stress
  (q acts like a viscosity nu = (c2|du| + c1 c) dx); cfl = 0.4; growth <= 20 %/step.
* Interface (two coincident nodes, one per body):
  - "clip" (default, as specified): the two nodes move as one, and the force
    on that shared node uses max(s, 0) of the flyer-side and pellet-side cell
    (no tension transmitted through the contact).
  - "split" (physically cleaner alternative): each body has its own free
    surface node; they are kinematically joined (momentum-conserving
    inelastic contact) only while the contact is closing / compressive, so a
    gap can open.  Identical to "clip" while the contact is in compression.
* Window: cells ahead of the leading disturbance are exactly at rest; they are
  frozen (not updated) until the disturbance (|u| > 1e-13 mm/us) gets within
  64 nodes of the window edge.  This only saves time; --no-window disables it.

Gauges are Lagrangian (fixed initial depth), report P (not P+q) linearly
interpolated between the two pellet cells whose initial centres bracket the
depth, and are sampled every --interval-ns (linear interpolation in time).

Run ``--self-test`` for the built-in validation (EOS, Hugoniot impedance
match, impact plateau, shock speed, energy conservation, symmetric impact).
"""

import argparse
import json
import math
import os
import time

import numpy as np

# ----------------------------------------------------------------------------
# Equations of state: P = G(rho) + K(rho) e, with analytic dG/drho, dK/drho.
# ----------------------------------------------------------------------------


class Kapton:
    """Mie-Grueneisen (linear Us-up) Kapton, K = gamma0 rho0 (standard form)."""

    name = "kapton"
    rho0 = 1.414
    C0 = 2.737
    gamma0 = 0.76
    s = 1.41
    e0 = 0.0

    @classmethod
    def GK(cls, rho):
        """Return G, dG/drho, K, dK/drho at density rho (array)."""
        r0, C0, g0, s = cls.rho0, cls.C0, cls.gamma0, cls.s
        eta = 1.0 - r0 / rho
        comp = eta >= 0.0
        etac = np.where(comp, eta, 0.0)          # avoid evaluating the Hugoniot branch in tension
        den = 1.0 - s * etac
        G_c = r0 * C0 * C0 * etac * (1.0 - 0.5 * g0 * etac) / den ** 2
        # d/deta [eta (1 - g eta/2) / (1 - s eta)^2] = (1 + (s - g) eta) / (1 - s eta)^3
        dG_c = r0 * C0 * C0 * (1.0 + (s - g0) * etac) / den ** 3 * (r0 / rho ** 2)
        G_t = r0 * C0 * C0 * (rho / r0 - 1.0)     # linear expansion branch
        G = np.where(comp, G_c, G_t)
        dG = np.where(comp, dG_c, C0 * C0)
        K = np.full_like(rho, g0 * r0)
        dK = np.zeros_like(rho)
        return G, dG, K, dK


class HNS:
    """JWL unreacted HNS-IV (standard form, K = omega rho) with the 'power'
    low-density correction G = G(mu_L) mu_L / mu for mu < mu_L."""

    name = "hns4"
    rho0 = 1.6
    A = 3.318e4
    B = -2.5154
    R1 = 11.5
    R2 = 1.15
    omega = 0.5675
    E0 = 0.0
    mu_L = None   # set by _init()
    G_L = None
    e0 = None

    @classmethod
    def G_mu(cls, mu):
        """JWL cold term G(mu) and dG/dmu (no low-density correction)."""
        A, B, R1, R2, w = cls.A, cls.B, cls.R1, cls.R2, cls.omega
        x1 = np.exp(-R1 / mu)
        x2 = np.exp(-R2 / mu)
        G = A * (1 - w * mu / R1) * x1 + B * (1 - w * mu / R2) * x2 + w * mu * cls.E0
        dG = (A * (-w / R1 + (1 - w * mu / R1) * R1 / mu ** 2) * x1
              + B * (-w / R2 + (1 - w * mu / R2) * R2 / mu ** 2) * x2 + w * cls.E0)
        return G, dG

    @classmethod
    def Q(cls, mu):
        """Function whose root defines mu_L (as in the brief)."""
        A, B, R1, R2, w = cls.A, cls.B, cls.R1, cls.R2, cls.omega
        return (A * (R1 + (1 - w) * mu - 2 * w * mu ** 2 / R1) * math.exp(-R1 / mu)
                + B * (R2 + (1 - w) * mu - 2 * w * mu ** 2 / R2) * math.exp(-R2 / mu)
                + 2 * w * mu ** 2 * cls.E0)

    @classmethod
    def _init(cls):
        cls.mu_L = bisect(cls.Q, 0.5, 1.0)
        cls.G_L = float(cls.G_mu(np.array(cls.mu_L))[0])
        G1 = float(cls.G_mu(np.array(1.0))[0])
        cls.e0 = -G1 / (cls.omega * cls.rho0)   # P = 0 at rest

    @classmethod
    def GK(cls, rho):
        mu = rho / cls.rho0
        low = mu < cls.mu_L
        muc = np.where(low, cls.mu_L, mu)
        G, dGmu = cls.G_mu(muc)
        G = np.where(low, cls.G_L * cls.mu_L / mu, G)
        dGmu = np.where(low, -cls.G_L * cls.mu_L / mu ** 2, dGmu)
        return G, dGmu / cls.rho0, cls.omega * rho, np.full_like(rho, cls.omega)


def bisect(f, a, b, tol=1e-14, it=200):
    """Plain bisection on a sign change of f in [a, b]."""
    fa = f(a)
    fb = f(b)
    if fa * fb > 0:
        raise ValueError("no sign change in bisect")
    for _ in range(it):
        m = 0.5 * (a + b)
        fm = f(m)
        if fa * fm <= 0:
            b, fb = m, fm
        else:
            a, fa = m, fm
        if b - a < tol:
            break
    return 0.5 * (a + b)


HNS._init()


def pressure(mat, rho, e):
    G, _, K, _ = mat.GK(np.asarray(rho, dtype=float))
    return G + K * e


def sound_speed2(mat, rho, e):
    """Isentropic c^2 = dG/drho + e dK/drho + K P / rho^2."""
    G, dG, K, dK = mat.GK(np.asarray(rho, dtype=float))
    P = G + K * e
    return dG + e * dK + K * P / rho ** 2


# ----------------------------------------------------------------------------
# Hugoniots and impedance match
# ----------------------------------------------------------------------------


def hugoniot(mat, rho):
    """Principal Hugoniot from the rest state (rho0, e0, P = 0) at density rho.

    Rankine-Hugoniot energy e - e0 = P/2 (1/rho0 - 1/rho) with P = G + K e is
    linear in e:  P = (G + K e0) / (1 - K dV / 2),  dV = 1/rho0 - 1/rho.
    Returns P, up, Us.
    """
    G, _, K, _ = mat.GK(np.asarray(rho, dtype=float))
    dV = 1.0 / mat.rho0 - 1.0 / rho
    P = (G + K * mat.e0) / (1.0 - 0.5 * K * dV)
    up = np.sqrt(np.maximum(P * dV, 0.0))
    Us = up / (1.0 - mat.rho0 / rho)
    return P, up, Us


def hugoniot_at_up(mat, up):
    """Invert the Hugoniot: density, P, Us at particle velocity up (> 0)."""
    f = lambda r: float(hugoniot(mat, np.array(r))[1]) - up
    rho = bisect(f, mat.rho0 * (1 + 1e-12), mat.rho0 * 3.0)
    P, _, Us = hugoniot(mat, np.array(rho))
    return rho, float(P), float(Us)


def impedance_match(v):
    """Kapton flyer at v on HNS at rest: returns (P, u_interface, Us_HNS, Us_kapton)."""
    def f(u):
        return hugoniot_at_up(HNS, u)[1] - hugoniot_at_up(Kapton, v - u)[1]
    u = bisect(f, 1e-6 * v, v * (1 - 1e-6), tol=1e-13)
    _, P, Us_h = hugoniot_at_up(HNS, u)
    _, _, Us_k = hugoniot_at_up(Kapton, v - u)
    return P, u, Us_h, Us_k


# ----------------------------------------------------------------------------
# Solver
# ----------------------------------------------------------------------------


def fmt_g(x):
    """C-like %g formatting of gauge depths (0.02, 0.3, ...)."""
    return "%g" % x


def simulate(d, v, L, cells_per_flyer, t_end, gauges=(0.02, 0.3, 0.5, 0.7, 0.9),
             c1=0.1, c2=1.5, interval=0.25e-3, cfl=0.4, interface="clip",
             window=True, flyer=Kapton, pellet=HNS, energy_every=200):
    """Run the VNR scheme; return a dict with gauge histories and diagnostics.

    d, L in mm, v in mm/us, t_end and interval in us.
    """
    wall0 = time.time()
    dx = d / cells_per_flyer
    Nf = int(cells_per_flyer)
    Np = int(round(L / dx))
    N = Nf + Np
    gauges = np.asarray(gauges, dtype=float)
    if np.any(gauges < 0.5 * dx) or np.any(gauges > (Np - 0.5) * dx):
        raise ValueError("gauge outside the pellet cell centres")

    # --- cells: 0..Nf-1 flyer, Nf..N-1 pellet -------------------------------
    rho0 = np.concatenate([np.full(Nf, flyer.rho0), np.full(Np, pellet.rho0)])
    m_c = rho0 * dx
    V = 1.0 / rho0
    e = np.concatenate([np.full(Nf, flyer.e0), np.full(Np, pellet.e0)])
    P = np.empty(N)
    c = np.empty(N)
    q = np.zeros(N)
    fs, ps = slice(0, Nf), slice(Nf, N)
    for mat, sl in ((flyer, fs), (pellet, ps)):
        P[sl] = pressure(mat, rho0[sl], e[sl])
        c[sl] = np.sqrt(sound_speed2(mat, rho0[sl], e[sl]))

    # --- nodes: 0..Nf flyer (Nf = flyer interface node), Nf+1..N+1 pellet ----
    x = np.concatenate([-d + dx * np.arange(Nf + 1), dx * np.arange(Np + 1)])
    m_n = np.zeros(N + 2)
    m_n[0:Nf] += 0.5 * m_c[0:Nf]
    m_n[1:Nf + 1] += 0.5 * m_c[0:Nf]
    m_n[Nf + 1:N + 1] += 0.5 * m_c[Nf:N]
    m_n[Nf + 2:N + 2] += 0.5 * m_c[Nf:N]
    mfI, mpI = m_n[Nf], m_n[Nf + 1]
    u = np.concatenate([np.full(Nf + 1, v), np.zeros(Np + 1)])
    # Both interface nodes start at the momentum-conserving common velocity
    # (what a single shared node of mass mfI + mpI would have).
    u[Nf] = u[Nf + 1] = mfI * v / (mfI + mpI)

    # Stress work array with zero-stress padding: flyer cell k at S[k+1],
    # pellet cell k (global index) at S[k+3]; S[0], S[Nf+1], S[Nf+2], S[N+3] = 0.
    S = np.zeros(N + 4)
    F = np.zeros(N + 2)

    # --- gauges: Lagrangian, between bracketing pellet cell centres ----------
    r = gauges / dx - 0.5
    g_j = np.floor(r).astype(int)
    g_j = np.minimum(g_j, Np - 2)
    g_w = r - g_j
    g_i = Nf + g_j

    def gauge_values():
        return (1.0 - g_w) * P[g_i] + g_w * P[g_i + 1]

    n_samp = int(math.floor(t_end / interval + 1e-9)) + 1
    t_samp = interval * np.arange(n_samp)
    samples = np.zeros((n_samp, gauges.size))
    g_old = gauge_values()
    samples[0] = g_old
    k_next = 1
    # step-resolved arrival (P = 0.5 GPa) and peak, for diagnostics
    p_trig = 0.5
    arr_step = np.full(gauges.size, np.nan)
    peak_step = g_old.copy()

    # --- energy bookkeeping ----------------------------------------------------
    KE_phys = 0.5 * flyer.rho0 * d * v * v
    E0 = 0.5 * np.sum(m_n * u * u) + np.sum(m_c * e)
    KE0 = 0.5 * np.sum(m_n * u * u)
    drift_max = 0.0

    # --- window of active nodes (0..na-1) --------------------------------------
    na = N + 2 if not window else min(N + 2, Nf + 1 + 80)
    u_thr = 1e-13

    def accel(na):
        """Nodal accelerations of nodes 0..na-1 from s = P + q (zero outside)."""
        nc = na - 2                       # cells 0..nc-1 are updated
        kf = min(nc + 1, N)               # pellet cells written to S (incl. one frozen)
        S[1:Nf + 1] = P[:Nf] + q[:Nf]
        S[Nf + 3:kf + 3] = P[Nf:kf] + q[Nf:kf]
        F[:Nf + 1] = S[0:Nf + 1] - S[1:Nf + 2]
        F[Nf + 1:na] = S[Nf + 2:na + 1] - S[Nf + 3:na + 2]
        a = F[:na] / m_n[:na]
        if interface == "clip":
            # shared node, compressive contact only
            aI = (max(S[Nf], 0.0) - max(S[Nf + 3], 0.0)) / (mfI + mpI)
            a[Nf] = a[Nf + 1] = aI
        return a

    t = 0.0
    # first step: acoustic limit only (no viscosity yet)
    dt_old = 0.0
    dt = cfl * dx / np.max(c)
    steps = 0
    while t < t_end - 1e-15:
        dt = min(dt, t_end - t)
        nc = na - 2
        # ---- momentum -------------------------------------------------------
        a = accel(na)
        dtc = 0.5 * (dt_old + dt)
        check = steps % energy_every == 0
        if check:
            u_prev = u[:na].copy()
        u[:na] += dtc * a
        if check:
            # leapfrog kinetic energy at integer time: 0.5 m u^{n-1/2} u^{n+1/2}
            E = 0.5 * np.sum(m_n[:na] * u_prev * u[:na]) + np.sum(m_c * e)
            drift_max = max(drift_max, abs(E - E0) / KE_phys)
        if interface == "split":
            gap = x[Nf + 1] - x[Nf]
            if gap + dt * (u[Nf + 1] - u[Nf]) <= 0.0:
                # closing contact: perfectly inelastic, momentum-conserving join
                uc = (mfI * u[Nf] + mpI * u[Nf + 1]) / (mfI + mpI)
                u[Nf] = u[Nf + 1] = uc
        x[:na] += dt * u[:na]
        # ---- cell kinematics ------------------------------------------------
        Vn = np.concatenate([x[1:Nf + 1] - x[0:Nf], x[Nf + 2:nc + 2] - x[Nf + 1:nc + 1]])
        du = np.concatenate([u[1:Nf + 1] - u[0:Nf], u[Nf + 2:nc + 2] - u[Nf + 1:nc + 1]])
        width = Vn.copy()
        Vn /= m_c[:nc]
        Vo = V[:nc]
        dV = Vn - Vo
        rho_h = 2.0 / (Vn + Vo)
        cc = c[:nc]
        comp = du < 0.0
        adu = np.abs(du)
        qn = np.where(comp, rho_h * (c2 * du * du + c1 * cc * adu), 0.0)
        # ---- energy (exact trapezoidal solve, EOS linear in e) -------------
        rho_n = 1.0 / Vn
        Pn = np.empty(nc)
        c2n = np.empty(nc)
        en = np.empty(nc)
        for mat, sl in ((flyer, slice(0, Nf)), (pellet, slice(Nf, nc))):
            G, dG, K, dK = mat.GK(rho_n[sl])
            dVs = dV[sl]
            en[sl] = (e[sl] - (0.5 * (P[sl] + G + q[sl] + qn[sl])) * dVs) / (1.0 + 0.5 * K * dVs)
            Pn[sl] = G + K * en[sl]
            c2n[sl] = dG + en[sl] * dK + K * Pn[sl] / rho_n[sl] ** 2
        cn = np.sqrt(np.maximum(c2n, 1e-12))
        V[:nc] = Vn
        e[:nc] = en
        P[:nc] = Pn
        q[:nc] = qn
        c[:nc] = cn
        t += dt
        steps += 1
        # ---- gauges -----------------------------------------------------------
        g_new = gauge_values()
        while k_next < n_samp and t_samp[k_next] <= t + 1e-12:
            w = (t_samp[k_next] - (t - dt)) / dt
            samples[k_next] = (1 - w) * g_old + w * g_new
            k_next += 1
        hit = np.isnan(arr_step) & (g_new >= p_trig) & (g_old < p_trig)
        if np.any(hit):
            arr_step[hit] = t - dt + dt * (p_trig - g_old[hit]) / (g_new[hit] - g_old[hit])
        np.maximum(peak_step, g_new, out=peak_step)
        g_old = g_new
        # ---- next time step ---------------------------------------------------
        b = np.where(comp, 2.0 * (c2 * adu + c1 * cn), 0.0)
        dt_new = cfl * np.min(width / (b + np.sqrt(b * b + cn * cn)))
        dt_old = dt
        dt = min(dt_new, 1.2 * dt)
        # ---- grow the window --------------------------------------------------
        if window and na < N + 2 and steps % 16 == 0:
            moving = np.flatnonzero(np.abs(u[Nf + 1:na]) > u_thr)
            front = Nf + 1 + (moving[-1] if moving.size else 0)
            if front + 64 > na:
                na = min(N + 2, front + 128)

    # final energy: leapfrog KE with u^{n+1/2} from one more kick
    u_next = u[:na] + 0.5 * (dt_old + dt) * accel(na)
    E = 0.5 * np.sum(m_n[:na] * u[:na] * u_next) + np.sum(m_c * e)
    drift_final = (E - E0) / KE_phys
    drift_max = max(drift_max, abs(drift_final))
    wall = time.time() - wall0
    return dict(t=t_samp, P=samples, gauges=gauges, cells=N, steps=steps,
                wall_s=wall, dx_um=dx * 1e3, c1=c1, c2=c2, cfl=cfl,
                interface=interface, energy_drift=drift_final,
                energy_drift_max=drift_max, KE0_discrete=KE0, KE0_physical=KE_phys,
                arrival_step=arr_step, peak_step=peak_step,
                u_interface=float(u[Nf]), gap=float(x[Nf + 1] - x[Nf]))


# ----------------------------------------------------------------------------
# Post-processing
# ----------------------------------------------------------------------------


def arrival_time(t, p, trig=0.5):
    """First up-crossing of trig, linear interpolation between samples."""
    idx = np.flatnonzero((p[1:] >= trig) & (p[:-1] < trig))
    if idx.size == 0:
        return float("nan")
    i = idx[0]
    return float(t[i] + (t[i + 1] - t[i]) * (trig - p[i]) / (p[i + 1] - p[i]))


def gauge_metrics(res, trig=0.5):
    out = {}
    for k, g in enumerate(res["gauges"]):
        p = res["P"][:, k]
        out[fmt_g(g)] = dict(arrival_us=arrival_time(res["t"], p, trig),
                             peak_GPa=float(np.max(p)),
                             t_peak_us=float(res["t"][int(np.argmax(p))]),
                             arrival_step_us=float(res["arrival_step"][k]),
                             peak_step_GPa=float(res["peak_step"][k]))
    return out


def write_run(res, out, args_dict):
    os.makedirs(out, exist_ok=True)
    names = ["P_%smm" % fmt_g(g) for g in res["gauges"]]
    with open(os.path.join(out, "gauges.csv"), "w") as f:
        f.write("t_us," + ",".join(names) + "\n")
        for i, t in enumerate(res["t"]):
            row = [0.0 if abs(p) < 1e-12 else p for p in res["P"][i]]
            f.write("%.10g," % t + ",".join("%.9g" % p for p in row) + "\n")
    summ = {"solver": "lagrangian_1d", "cells": res["cells"], "steps": res["steps"],
            "wall_s": round(res["wall_s"], 3), "dx_um": res["dx_um"], "c1": res["c1"],
            "c2": res["c2"], "energy_drift": res["energy_drift"],
            "energy_drift_max": res["energy_drift_max"], "cfl": res["cfl"],
            "interface": res["interface"], "KE0_physical": res["KE0_physical"],
            "KE0_discrete": res["KE0_discrete"], "args": args_dict,
            "P_trig_GPa": 0.5, "gauges": gauge_metrics(res)}
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summ, f, indent=2)
    return summ


# ----------------------------------------------------------------------------
# Self-test
# ----------------------------------------------------------------------------


def _check(name, ok, detail):
    print("%-4s %-42s %s" % ("PASS" if ok else "FAIL", name, detail))
    return ok


def test_eos():
    """mu_L, e0, P = 0 at rest, continuity at mu_L, analytic vs FD c^2."""
    ok = _check("HNS mu_L = 0.850248", abs(HNS.mu_L - 0.850248) < 1e-6, "%.7f" % HNS.mu_L)
    ok &= _check("HNS e0 = 0.0923993 kJ/g", abs(HNS.e0 - 0.0923993) < 1e-7, "%.8f" % HNS.e0)
    p_rest = float(pressure(HNS, np.array([HNS.rho0]), HNS.e0)[0])
    ok &= _check("HNS P(rho0, e0) = 0", abs(p_rest) < 1e-12, "%.2e" % p_rest)
    r = HNS.rho0 * HNS.mu_L
    jump = float(pressure(HNS, np.array([r * (1 - 1e-12)]), 0.1)[0] - pressure(HNS, np.array([r * (1 + 1e-12)]), 0.1)[0])
    ok &= _check("HNS G continuous at mu_L", abs(jump) < 1e-9, "%.2e" % jump)
    worst = 0.0
    for mat, rhos, es in ((Kapton, [1.2, 1.40, 1.43, 1.6, 2.3], [0.0, 0.3]),
                          (HNS, [1.2, 1.4, 1.6, 2.0, 2.6], [HNS.e0, 0.5])):
        for rho in rhos:
            for e0 in es:
                # isentrope derivative by central differences along de = P/rho^2 drho
                h = 1e-5 * rho

                def p_on_isentrope(dr):
                    # 2nd-order: integrate de/drho = P/rho^2 with a midpoint step
                    rm = rho + 0.5 * dr
                    em = e0 + float(pressure(mat, np.array([rho]), e0)[0]) / rho ** 2 * 0.5 * dr
                    e1 = e0 + float(pressure(mat, np.array([rm]), em)[0]) / rm ** 2 * dr
                    return float(pressure(mat, np.array([rho + dr]), e1)[0])
                fd = (p_on_isentrope(h) - p_on_isentrope(-h)) / (2 * h)
                an = float(sound_speed2(mat, np.array([rho]), e0)[0])
                worst = max(worst, abs(fd - an) / abs(an))
    # (points avoid the branch kinks at rho0 (Kapton) and mu_L (HNS), where FD is O(h))
    ok &= _check("c^2 analytic vs finite difference", worst < 1e-6, "max rel err %.1e" % worst)
    return ok


def test_impedance_match():
    P, u, Us_h, Us_k = impedance_match(2.2)
    ok = _check("impedance match P = 6.9345 GPa", abs(P - 6.9345) < 5e-4, "P=%.5f u=%.5f" % (P, u))
    ok &= _check("impedance match Us(HNS) = 4.0576", abs(Us_h - 4.0576) < 5e-4, "Us=%.5f (Kapton Us=%.4f)" % (Us_h, Us_k))
    return ok


def test_plateau():
    """d = 50 um, 2.2 km/s, 200 cells/flyer: plateau at 0.02 mm within 0.5 %,
    shock speed between 0.01 and 0.04 mm within 1 %, energy drift small."""
    P_ref, u_ref, Us_ref, Us_k = impedance_match(2.2)
    d, v = 0.05, 2.2
    res = simulate(d, v, 0.1, 200, 0.016, gauges=(0.01, 0.02, 0.04), interval=0.05e-3)
    t, p = res["t"], res["P"]
    # The 0.02 mm gauge sees the shock at ~4.9 ns; the flyer release cannot
    # reach it before ~20 ns (Kapton shock transit 11.5 ns + return + 5 ns).
    win = (t > 0.008) & (t < 0.016)
    plateau = float(np.median(p[win, 1]))
    err = plateau / P_ref - 1
    ok = _check("plateau @0.02 mm vs impedance match", abs(err) < 5e-3, "%.4f GPa (%+.3f %%)" % (plateau, 100 * err))
    spread = float(np.max(p[win, 1]) - np.min(p[win, 1])) / P_ref
    ok &= _check("plateau flat (max-min < 1 %)", spread < 1e-2, "%.3f %%" % (100 * spread))
    ta = arrival_time(t, p[:, 0], 0.5 * P_ref)
    tb = arrival_time(t, p[:, 2], 0.5 * P_ref)
    Us = 0.03 / (tb - ta)
    ok &= _check("shock speed 0.01->0.04 mm", abs(Us / Us_ref - 1) < 1e-2, "%.4f vs %.4f mm/us" % (Us, Us_ref))
    ok &= _check("interface velocity", abs(res["u_interface"] / u_ref - 1) < 5e-3, "%.4f vs %.4f" % (res["u_interface"], u_ref))
    ok &= _check("energy drift (plateau run) < 2e-4", res["energy_drift_max"] < 2e-4, "%.2e" % res["energy_drift_max"])
    return ok


def test_symmetric():
    """Kapton on Kapton: interface velocity v/2 and Hugoniot P(v/2)."""
    v = 2.0
    _, P_ref, _ = hugoniot_at_up(Kapton, v / 2)
    res = simulate(0.05, v, 0.05, 200, 0.008, gauges=(0.02,), interval=0.05e-3,
                   pellet=Kapton)
    t, p = res["t"], res["P"][:, 0]
    plateau = float(np.median(p[t > 0.0065]))
    ok = _check("symmetric Kapton impact P", abs(plateau / P_ref - 1) < 5e-3, "%.4f vs %.4f GPa" % (plateau, P_ref))
    ok &= _check("symmetric interface u = v/2", abs(res["u_interface"] - v / 2) < 1e-3, "%.5f" % res["u_interface"])
    return ok


def test_energy_and_window():
    """Whole pulse (release + attenuation) at coarse resolution: energy drift
    bound, window on/off identical, clip vs split interface both conservative."""
    kw = dict(d=0.05, v=2.2, L=0.4, cells_per_flyer=50, t_end=0.08, gauges=(0.02, 0.2),
              interval=0.25e-3)
    a = simulate(**kw)
    b = simulate(window=False, **kw)
    s = simulate(interface="split", **kw)
    diff = float(np.max(np.abs(a["P"] - b["P"])))
    ok = _check("window on/off identical", diff < 1e-9, "max |dP| %.1e GPa" % diff)
    ok &= _check("energy drift clip (50 cells, 0.08 us) < 1e-3", a["energy_drift_max"] < 1e-3, "%.2e" % a["energy_drift_max"])
    ok &= _check("energy drift split (50 cells, 0.08 us) < 1e-3", s["energy_drift_max"] < 1e-3, "%.2e" % s["energy_drift_max"])
    return ok


def self_test():
    t0 = time.time()
    ok = True
    for f in (test_eos, test_impedance_match, test_plateau, test_symmetric, test_energy_and_window):
        ok &= f()
    print("self-test %s in %.1f s" % ("PASSED" if ok else "FAILED", time.time() - t0))
    return ok


# ----------------------------------------------------------------------------
# CLI
# ----------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--thickness-um", type=float, default=50.0)
    ap.add_argument("--velocity-km-s", type=float, default=2.2)
    ap.add_argument("--pellet-mm", type=float, default=1.5)
    ap.add_argument("--cells-per-flyer", type=int, default=400)
    ap.add_argument("--t-end", type=float, default=0.4, help="us")
    ap.add_argument("--out", default=None)
    ap.add_argument("--gauges", default="0.02,0.3,0.5,0.7,0.9", help="depths in mm")
    ap.add_argument("--c1", type=float, default=0.1, help="linear viscosity coefficient")
    ap.add_argument("--c2", type=float, default=1.5, help="quadratic viscosity coefficient")
    ap.add_argument("--interval-ns", type=float, default=0.25)
    ap.add_argument("--cfl", type=float, default=0.4)
    ap.add_argument("--interface", choices=("clip", "split"), default="clip")
    ap.add_argument("--no-window", action="store_true", help="update all cells every step")
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    if args.self_test:
        raise SystemExit(0 if self_test() else 1)
    if not args.out:
        ap.error("--out is required")
    gauges = [float(s) for s in args.gauges.split(",") if s.strip()]
    res = simulate(args.thickness_um * 1e-3, args.velocity_km_s, args.pellet_mm,
                   args.cells_per_flyer, args.t_end, gauges=gauges, c1=args.c1, c2=args.c2,
                   interval=args.interval_ns * 1e-3, cfl=args.cfl, interface=args.interface,
                   window=not args.no_window)
    summ = write_run(res, args.out, vars(args))
    print("cells %d steps %d wall %.1f s drift %.2e" % (res["cells"], res["steps"], res["wall_s"], res["energy_drift"]))
    for g, m in summ["gauges"].items():
        print("  %5s mm  t(0.5 GPa) = %.5f us  peak = %.4f GPa at %.4f us" % (g, m["arrival_us"], m["peak_GPa"], m["t_peak_us"]))


if __name__ == "__main__":
    main()
