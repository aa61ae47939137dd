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
* Energy: trapezoidal PdV work,
  e^{n+1} = e^n - (0.5 (P^n + P^{n+1}) + 0.5 (q^{n-1/2} + q^{n+1/2})) dV.
  Because every EOS here is P = G(rho) + K(rho) e (linear in e), the implicit
  equation is solved exactly:
  e^{n+1} = (e^n - 0.5 (P^n + G^{n+1} + q^{n-1/2} + q^{n+1/2}) dV) / (1 + 0.5 K^{n+1} dV).
  This is the fixed point of the requested predictor-corrector (one iteration
  of it), so it is at least as accurate.  q is averaged over the two values
  the momentum equation applies around this step (q^{n-1/2} in the kick at n,
  q^{n+1/2} in the kick at n+1): with that choice the work done on the nodes
  equals the internal-energy change exactly for a constant dt (leapfrog
  kinetic energy 0.5 m u^{n-1/2} u^{n+1/2}), whereas using q^{n+1/2} alone
  (the brief's form) leaves an O(dx) energy error in the shock (measured
  5e-3 of KE0 at 200 cells/flyer in the first 16 ns, vs 5e-6 with the
  average).  The small residual comes from the variable dt.  In "clip" mode
  the contact does not conserve energy once it refuses tension (its node is
  pulled by neither side, yet both adjacent cells still do PdV work on it):
  |drift| up to ~3e-3 of KE0 in the full d = 25 um problem, while "split"
  stays below 1e-4 with identical gauges (0.3-0.9 mm).
* Time step: dt = cfl * min_cells dx / (b + sqrt(b^2 + c^2)),
  b = 2 (c2 |du| + c1 c) in compressing cells (0 otherwise), i.e. the acoustic
  CFL combined with the explicit-diffusion limit of the viscous stress
  (q acts like a viscosity nu = (c2|du| + c1 c) dx); cfl = 0.4.  The first
  step uses this bound for the impact jump |du| = v_f, and dt may grow by at
  most 2 %/step: sudden dt changes are what breaks the leapfrog's energy
  conservation (drift 2e-4 -> 5e-6 of KE0 in the plateau test).
* Interface (two coincident nodes, one per body):
  - "clip" (default, as specified): the two nodes move as one, and the force
    on that shared node uses max(s, 0) of the flyer-side and pellet-side cell
    (no tension transmitted through the contact).
  - "split" (physically cleaner alternative): each body has its own free
    surface node; they are kinematically joined (momentum-conserving
    inelastic contact) only while the contact is closing / compressive, so a
    gap can open.  Identical to "clip" while the contact is in compression.
* Window: cells ahead of the leading disturbance are at rest; they are
  frozen (not updated) until the disturbance (|u| > 1e-9 mm/us) gets within
  64 nodes of the window edge.  This only saves time (2-3x); the self-test
  checks it against --no-window.

Gauges are Lagrangian (fixed initial depth), report P (not P+q) linearly
interpolated between the two pellet cells whose initial centres bracket the
depth, and are sampled every --interval-ns (linear interpolation in time).

Run ``--self-test`` for the built-in validation (EOS, Hugoniot impedance
match, impact plateau, shock speed, energy conservation, symmetric impact,
window and contact-model invariance; about 1 s).

Usage:
  /usr/bin/python3 tools/lagrangian_1d.py --thickness-um 50 --velocity-km-s 2.2 \
      --pellet-mm 1.5 --cells-per-flyer 400 --t-end 0.4 --out DIR \
      [--gauges 0.02,0.3,0.5,0.7,0.9] [--c1 0.1 --c2 1.5] [--interval-ns 0.25] \
      [--cfl 0.4] [--interface clip|split] [--no-window]
Writes DIR/gauges.csv (t_us,P_<depth>mm,...) and DIR/summary.json (cells,
steps, wall_s, dx_um, c1, c2, energy_drift = (E - E0)/KE0 at t_end, plus
per-gauge arrival time at P = 0.5 GPa and peak P, from the 0.25-ns samples
and step-resolved).
"""

import argparse
import json
import math
import os
import sys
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
        return G, dG, g0 * r0, 0.0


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
        inv = 1.0 / mu
        t1 = A * np.exp(-R1 * inv)
        t2 = B * np.exp(-R2 * inv)
        h = t1 / R1 + t2 / R2
        wmu = w * mu
        G = t1 + t2 - wmu * h + wmu * cls.E0
        # d/dmu [A (1 - w mu/R1) e^{-R1/mu}] = A (-w/R1 + (1 - w mu/R1) R1/mu^2) e^{-R1/mu}
        dG = -w * h + inv * inv * (R1 * t1 + R2 * t2 - wmu * (t1 + t2)) + w * cls.E0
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
        if not np.any(low):                      # fast path: no expanded cells
            G, dGmu = cls.G_mu(mu)
        else:
            G, dGmu = cls.G_mu(np.where(low, cls.mu_L, mu))
            G = np.where(low, cls.G_L * cls.mu_L / mu, G)
            dGmu = np.where(low, -cls.G_L * cls.mu_L / mu ** 2, dGmu)
        return G, dGmu / cls.rho0, cls.omega * rho, cls.omega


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

    Layout: nodes 0..N+1 (node Nf = flyer contact node, Nf+1 = pellet contact
    node).  Cell k spans nodes k, k+1, so cell arrays have N+2 entries:
    0..Nf-1 flyer, Nf a zero-stress dummy "gap" cell between the two contact
    nodes, Nf+1..N pellet, N+1 a zero-stress ghost (vacuum right of the
    pellet).  With this layout the nodal force is simply s[k-1] - s[k]
    everywhere, both bodies have free surfaces at the contact, and the
    contact model only has to act on the two contact nodes.
    """
    wall0 = time.time()
    dx = d / cells_per_flyer
    Nf = int(cells_per_flyer)
    Np = int(round(L / dx))
    N = Nf + Np
    gauges = np.asarray(gauges, dtype=float)
    if np.any(gauges < 0.5 * dx) or np.any(gauges > (Np - 0.5) * dx):
        raise ValueError("gauge outside the pellet cell centres")
    FS = slice(0, Nf)                    # flyer cells
    PS_all = slice(Nf + 1, N + 1)        # pellet cells

    # --- cells ---------------------------------------------------------------
    m_e = np.zeros(N + 2)                # mass per area (0 for dummy and ghost)
    m_e[FS] = flyer.rho0 * dx
    m_e[PS_all] = pellet.rho0 * dx
    m_c = np.where(m_e > 0, m_e, 1.0)    # divisor for V (dummy/ghost: anything finite)
    V = 1.0 / m_c * dx                   # dummy/ghost V is never used
    e = np.zeros(N + 2)
    P = np.zeros(N + 2)
    c = np.ones(N + 2)                   # dummy/ghost c = 1 keeps the dt bound finite
    q = np.zeros(N + 2)
    for mat, sl in ((flyer, FS), (pellet, PS_all)):
        rho = 1.0 / V[sl]
        e[sl] = mat.e0
        P[sl] = pressure(mat, rho, e[sl])
        c[sl] = np.sqrt(sound_speed2(mat, rho, e[sl]))

    # --- nodes -----------------------------------------------------------------
    x = np.concatenate([-d + dx * np.arange(Nf + 1), dx * np.arange(Np + 1)])
    m_n = 0.5 * (np.concatenate([[0.0], m_e[:-1]]) + m_e)
    mfI, mpI = m_n[Nf], m_n[Nf + 1]
    u = np.concatenate([np.full(Nf + 1, v), np.zeros(Np + 1)])
    # Both contact nodes start at the momentum-conserving common velocity
    # (what a single shared node of mass mfI + mpI would have).
    u[Nf] = u[Nf + 1] = mfI * v / (mfI + mpI)
    S = np.zeros(N + 2)                  # stress P + q, work array
    F = np.zeros(N + 2)

    # --- gauges: Lagrangian, between bracketing pellet cell centres ----------
    r = gauges / dx - 0.5
    g_j = np.minimum(np.floor(r).astype(int), Np - 2)
    g_w = r - g_j
    g_i = Nf + 1 + g_j

    def gauge_values():
        return (1.0 - g_w) * P[g_i] + g_w * P[g_i + 1]

    n_samp = int(math.floor(t_end / interval + 1e-9)) + 1
    t_samp = interval * np.arange(n_samp)
    samples = np.zeros((n_samp, gauges.size))
    g_old = gauge_values()
    samples[0] = g_old
    k_next = 1
    p_trig = 0.5                         # step-resolved arrival and peak (diagnostics)
    arr_step = np.full(gauges.size, np.nan)
    peak_step = g_old.copy()

    # --- energy bookkeeping ----------------------------------------------------
    KE0 = 0.5 * np.sum(m_n * u * u)
    E0 = KE0 + np.sum(m_e * e)
    drift_max = 0.0

    # --- window: nodes 0..na-1 move, cells 0..na-2 are updated, cell na-1 is a
    # frozen rest cell (or the ghost once the window reaches the rear face).
    na = N + 2 if not window else min(N + 2, Nf + 1 + 128)
    # A node counts as disturbed above 1e-9 mm/us: well above the rest-state
    # rounding noise (~1e-12 mm/us, from V = dx/m evaluated with x ~ 1 mm),
    # which would otherwise drag the window ahead of the shock, and far below
    # anything a gauge can see (rho c u ~ 5e-9 GPa).
    u_thr = 1e-9

    def accel(na):
        """Nodal accelerations of nodes 0..na-1 from s = P + q (zero outside)."""
        np.add(P[:na], q[:na], out=S[:na])
        F[0] = -S[0]
        np.subtract(S[:na - 1], S[1:na], out=F[1:na])
        a = F[:na] / m_n[:na]
        if interface == "clip":
            # one shared contact node; compressive contact only (no tension)
            a[Nf] = a[Nf + 1] = (max(S[Nf - 1], 0.0) - max(S[Nf + 1], 0.0)) / (mfI + mpI)
        return a

    # First step: the impact is a velocity jump v across the contact, so start
    # from the viscous bound of that jump instead of the (much larger) acoustic
    # one; a large dt drop at the impact is what spoils energy conservation of
    # the variable-step leapfrog.  Afterwards dt may grow by at most 2 %/step.
    cmax = float(np.max(c[:N + 1]))
    b0 = 2.0 * (c2 * v + c1 * cmax)
    dt = cfl * dx / (b0 + math.sqrt(b0 * b0 + cmax * cmax))
    dt_old = 0.0
    t = 0.0
    steps = 0
    while t < t_end - 1e-15:
        dt = min(dt, t_end - t)
        nc = na - 1
        # ---- momentum (kick, contact, drift) --------------------------------
        a = accel(na)
        check = steps % energy_every == 0
        if check:
            u_prev = u[:na].copy()
        u[:na] += 0.5 * (dt_old + dt) * a
        if check:
            # leapfrog kinetic energy at integer time: 0.5 m u^{n-1/2} u^{n+1/2}
            E = 0.5 * np.sum(m_n[:na] * u_prev * u[:na]) + np.sum(m_e * e)
            drift_max = max(drift_max, abs(E - E0) / KE0)
        if interface == "split":
            if (x[Nf + 1] - x[Nf]) + dt * (u[Nf + 1] - u[Nf]) <= 0.0:
                # closing contact: perfectly inelastic, momentum-conserving join
                u[Nf] = u[Nf + 1] = (mfI * u[Nf] + mpI * u[Nf + 1]) / (mfI + mpI)
        x[:na] += dt * u[:na]
        # ---- cell kinematics and viscosity ----------------------------------
        width = x[1:nc + 1] - x[:nc]
        Vn = width / m_c[:nc]
        Vn[Nf] = 1.0                                     # dummy gap cell: keep finite
        adu = np.maximum(u[:nc] - u[1:nc + 1], 0.0)     # |du| in compressing cells, else 0
        Vo = V[:nc]
        dV = Vn - Vo
        cc = c[:nc]
        qn = (2.0 / (Vn + Vo)) * adu * (c2 * adu + c1 * cc)
        qn[Nf] = 0.0
        # ---- energy (exact trapezoidal solve, EOS linear in e) -------------
        for mat, sl in ((flyer, FS), (pellet, slice(Nf + 1, nc))):
            rho_n = 1.0 / Vn[sl]
            G, dG, K, dK = mat.GK(rho_n)
            dVs = dV[sl]
            en = (e[sl] - 0.5 * (P[sl] + G + q[sl] + qn[sl]) * dVs) / (1.0 + 0.5 * K * dVs)
            Pn = G + K * en
            c2n = dG + en * dK + K * Pn * Vn[sl] ** 2
            e[sl] = en
            P[sl] = Pn
            c[sl] = np.sqrt(np.maximum(c2n, 1e-12))
        V[:nc] = Vn
        q[:nc] = qn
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
        cc = c[:nc]
        b = 2.0 * (c2 * adu + c1 * cc * (adu > 0.0))
        lim = width / (b + np.sqrt(b * b + cc * cc))
        lim[Nf] = np.inf                                 # the dummy gap cell has no dynamics
        dt_old = dt
        dt = min(cfl * float(np.min(lim)), 1.02 * dt)
        # ---- grow the window --------------------------------------------------
        if window and na < N + 2 and steps % 16 == 0:
            moving = np.flatnonzero(np.abs(u[Nf + 1:na]) > u_thr)
            front = Nf + 1 + (moving[-1] if moving.size else 0)
            if front + 64 > na:
                na = min(N + 2, front + 128)

    # final energy: leapfrog KE with u^{n+1/2} from one more kick
    u_next = u[:na] + 0.5 * (dt_old + dt) * accel(na)
    E = 0.5 * np.sum(m_n[:na] * u[:na] * u_next) + np.sum(m_e * e)
    drift_final = (E - E0) / KE0
    drift_max = max(drift_max, abs(drift_final))
    return dict(t=t_samp, P=samples, gauges=gauges, cells=N, steps=steps,
                wall_s=time.time() - wall0, dx_um=dx * 1e3, c1=c1, c2=c2, cfl=cfl,
                interface=interface, energy_drift=drift_final,
                energy_drift_max=drift_max, KE0_discrete=KE0,
                KE0_physical=0.5 * flyer.rho0 * d * v * v,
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
    """Per gauge: arrival at trig and peak, from the samples and step-resolved.
    A gauge that never reaches trig gets None (JSON null), not NaN."""
    def num(x):
        return None if math.isnan(x) else float(x)
    out = {}
    for k, g in enumerate(res["gauges"]):
        p = res["P"][:, k]
        out[fmt_g(g)] = dict(arrival_us=num(arrival_time(res["t"], p, trig)),
                             peak_GPa=float(np.max(p)),
                             t_peak_us=float(res["t"][int(np.argmax(p))]),
                             arrival_step_us=num(res["arrival_step"][k]),
                             peak_step_GPa=float(res["peak_step"][k]))
    return out


def write_run(res, out, args_dict):
    os.makedirs(out, exist_ok=True)
    names = ["P_%smm" % fmt_g(g) for g in res["gauges"]]
    with open(os.path.join(out, "gauges.csv"), "w") as f:
        f.write("t_us," + ",".join(names) + "\n")
        for i, t in enumerate(res["t"]):
            # rest-state rounding noise (~1e-11 GPa) is written as 0
            row = [0.0 if abs(p) < 1e-9 else p for p in res["P"][i]]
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
    ok &= _check("energy drift (plateau run) < 2e-5", res["energy_drift_max"] < 2e-5, "%.2e" % res["energy_drift_max"])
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
    ok = _check("window on/off identical", diff < 1e-7, "max |dP| %.1e GPa" % diff)
    # The contact model only matters once the flyer release puts the contact
    # in tension (late tail of the 0.02 mm gauge); the pulse must not notice.
    ma, ms = gauge_metrics(a), gauge_metrics(s)
    diff = max(max(abs(ma[g]["arrival_us"] - ms[g]["arrival_us"]), abs(ma[g]["peak_GPa"] - ms[g]["peak_GPa"])) for g in ma)
    ok &= _check("clip vs split: same arrivals and peaks", diff < 1e-6, "max diff %.1e" % diff)
    diff = float(np.max(np.abs(a["P"][:, 1] - s["P"][:, 1])))
    ok &= _check("clip vs split: same 0.2 mm history", diff < 1e-6, "max |dP| %.1e GPa" % diff)
    ok &= _check("energy drift clip (50 cells, 0.08 us) < 1e-3", a["energy_drift_max"] < 1e-3, "%.2e" % a["energy_drift_max"])
    ok &= _check("energy drift split (50 cells, 0.08 us) < 5e-5", s["energy_drift_max"] < 5e-5, "%.2e" % s["energy_drift_max"])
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


def _reexec_with_sticky_malloc():
    """Re-run this script once with glibc malloc told to keep freed memory.

    Every numpy temporary here is 0.1-0.4 MB; by default glibc returns such
    blocks to the OS on free (mmap threshold / heap trimming), so each new
    temporary page-faults again.  On the test VM that made a time step 2.5x
    (large grids) to 18x (the JWL kernel alone) slower.  Results are unchanged.
    """
    if os.environ.get("LAGRANGIAN_1D_MALLOC") == "1":
        return
    env = dict(os.environ, LAGRANGIAN_1D_MALLOC="1",
               MALLOC_MMAP_THRESHOLD_=str(64 << 20), MALLOC_TOP_PAD_=str(256 << 20),
               MALLOC_TRIM_THRESHOLD_=str(1 << 30))
    try:
        os.execve(sys.executable, [sys.executable, os.path.abspath(__file__)] + sys.argv[1:], env)
    except OSError:
        pass                                      # just run slower


def main():
    _reexec_with_sticky_malloc()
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
        arr = "%.5f us" % m["arrival_us"] if m["arrival_us"] is not None else "never"
        print("  %5s mm  t(0.5 GPa) = %s  peak = %.4f GPa at %.4f us" % (g, arr, m["peak_GPa"], m["t_peak_us"]))


if __name__ == "__main__":
    main()
