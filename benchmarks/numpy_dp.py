"""A vectorised numpy implementation of the dynamic program of Section 4.3, as the Fortran
core implements it (fortran/dynamic_program.f90), used as the benchmarks' baseline.

It is independent of the core: from a :class:`fuelplan.flight.Flight`'s inputs it builds the
nodes (Section 4.2, fortran/matrix.f90), fits and interpolates the weather (Section 3.3,
fortran/weather.f90), computes each node's temperature, pressure altitude, density (A-14/A-15,
fortran/atmosphere.f90) and headwinds with numpy, applies the mode (apply_mode: the courses and
the kinetic-energy constants, docs/fidelity.md F-11 and F-28), and runs the backward pass:

* step 1 (initial_segment): every (i,j,P-1) to (1,1,P) at the landing weight, the climb
  gradient, the idle floor and the maximum-fuel-flow check; OH = OV = 1, ALT = VEL = 1;
* step 2 (generic_segment) for k = P-1 .. 2, vectorised over every (i, j, m, n) of the stage
  with numpy broadcasting (axes i, j of the state at k-1 and m, n of the successor at k):
  2a(5) W(m,n,k) > 90,000, 2a(2) descent before ascent and 2a(3) deceleration before
  acceleration through the successor's flags (F-16), 2a(4) the climb gradient (F-15), a
  positive ground speed (F-12), 2a(1) the maximum fuel flow of the climb row when climbing,
  else the cruise row, at the mean altitude (F-23); a forbidden move burns B = 99,999;
  2d the first minimum of B + W(m,n,k) in the core's loop order (m outer, n inner, strict <)
  and the 2% rule exactly as the core applies it (F-17); 2e the flags; stage 1 only (1,1,1).

The Python loops are over the distance stages (the backward pass is sequential in k), the
node insertion of Section 4.2 (sequential by definition) and the path read-out; none is over
the (i, j, m, n) of a stage.

Every floating-point expression is evaluated in the order the Fortran writes it (no
reassociation). numpy's SIMD exp and power differ from glibc's (the core's) in the last bit for
some arguments, so the two agree to about 1e-16 relative rather than bit for bit; the check in
benchmarks/check_baseline.py asserts the same path, W(1,1,1) to 1e-6 relative and the same
evaluation count.

Only the turboprop fuel-burn form (Figure A-5, the King Air 200) is implemented: the other
forms raise NotImplementedError.

Fuel-burn evaluations are counted as the core counts them: a move's burn is counted when it is
computed, i.e. after the sentinel, flag and gradient checks pass and the ground speed is
positive (before the maximum-fuel-flow check).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# fortran/kinds.f90
G_FTS2 = 32.174
FT_PER_NMI = 6076.1155
FPS_PER_KT = FT_PER_NMI / 3600.0
KE_FPS_PER_KT_1982 = 1.68
KE_G_1982 = 32.17
PI = 3.14159265358979323846
DEG = PI / 180.0
B_FORBIDDEN = 99999.0
W_UNREACHABLE = 90000.0

#: Prune the forbidden moves before the burn (gather the allowed ones) when fewer than this
#: fraction of a stage's moves are allowed; above it the dense masked form is faster.
PRUNE_BELOW = 0.25


@dataclass
class Result:
    """What the baseline computes; indices from 1 as fuelplan.flight.Plan gives them."""

    altitude_nodes: np.ndarray
    velocity_nodes: np.ndarray
    distance_nodes: np.ndarray
    W: np.ndarray
    IOP: np.ndarray
    IFLAG: np.ndarray
    altitude_index: np.ndarray
    velocity_index: np.ndarray
    burn_evaluations: int
    two_percent_kept: int

    @property
    def departure_weight(self) -> float:
        return float(self.W[0, 0, 0])


@dataclass
class Problem:
    m: int
    n: int
    p: int
    ac: dict
    h: np.ndarray        # (M, P) density altitude, ft
    v: np.ndarray        # (N, P) true airspeed, kt
    d: np.ndarray        # (P,) nmi
    rho: np.ndarray      # (M, P) slug/ft^3
    hw_out: np.ndarray   # (M, P) headwind + 1j crosswind on the segment leaving the node, kt
    hw_in: np.ndarray    # (M, P) headwind + 1j crosswind on the segment arriving at the node, kt
    ke_fps_per_kt: float
    ke_g: float
    climb_gradient: float
    two_percent: float
    landing_weight: float
    alt_nodes: np.ndarray
    vel_nodes: np.ndarray
    wind_triangle: bool = False  # report mode: A-13's ground speed (F-12)


# ----------------------------------------------------------------------------- Section 4.2

def spread_nodes(lo: float, hi: float, m: int) -> np.ndarray:
    """H_i = H_MIN + (i - 1)/(M - 1) (H_MAX - H_MIN) (fortran/matrix.f90)."""
    return lo + np.arange(m, dtype=np.float64) / float(m - 1) * (hi - lo)


def insert_distance_nodes(wp_dist: np.ndarray, p: int):
    """The waypoints, then the midpoint of the largest gap (the first of equal gaps) until
    there are P nodes. Returns d, wp_before (0-based) and is_waypoint."""
    nwp = len(wp_dist)
    d = np.zeros(p)
    wp_before = np.zeros(p, dtype=np.int64)
    is_wp = np.zeros(p, dtype=bool)
    d[:nwp] = wp_dist
    wp_before[:nwp] = np.arange(nwp)
    is_wp[:nwp] = True
    n = nwp
    while n < p:
        q = int(np.argmax(np.diff(d[:n])))  # first of equal largest gaps
        gap = d[q + 1] - d[q]
        d[q + 2:n + 1] = d[q + 1:n].copy()
        wp_before[q + 2:n + 1] = wp_before[q + 1:n].copy()
        is_wp[q + 2:n + 1] = is_wp[q + 1:n].copy()
        d[q + 1] = d[q] + gap / 2.0
        wp_before[q + 1] = wp_before[q]
        is_wp[q + 1] = False
        n += 1
    return d, wp_before, is_wp


# ----------------------------------------------------------------------------- Section 3.3

def _seqsum(x: np.ndarray) -> float:
    """Left-to-right sum, the order of Fortran's SUM in the core (np.sum is pairwise)."""
    return float(np.cumsum(x)[-1])


def _line(x: np.ndarray, y: np.ndarray):
    xm = _seqsum(x) / len(x)
    ym = _seqsum(y) / len(y)
    sxx = _seqsum((x - xm) ** 2)
    b = _seqsum((x - xm) * (y - ym)) / sxx if sxx > 0.0 else 0.0
    return ym - b * xm, b


def fit_waypoint(wp) -> np.ndarray:
    """C1..C6: least-squares lines of the north and east wind components (magnetic) and the
    temperature over the waypoint's density altitudes."""
    alt = np.array([w.altitude for w in wp.weather])
    dirm = (np.array([w.wind_direction for w in wp.weather]) + wp.variation) * DEG
    speed = np.array([w.wind_speed for w in wp.weather])
    temp = np.array([w.temperature for w in wp.weather])
    wn = speed * np.cos(dirm)
    we = speed * np.sin(dirm)
    c = np.zeros(6)
    c[0], c[1] = _line(alt, wn)
    c[2], c[3] = _line(alt, we)
    c[4], c[5] = _line(alt, temp)
    return c


def density_a14(temp_f: np.ndarray, hp: np.ndarray) -> np.ndarray:
    """A-14 below 36,089 ft, the isothermal law above (F-03)."""
    with np.errstate(invalid="ignore", over="ignore"):
        low = 1.233 / (459.67 + temp_f) * (1.0 - 0.00000687 * hp) ** 5.2563
        high = 0.27544 / (459.67 + temp_f) * np.exp((36089.0 - hp) / (53.35 * 389.97))
    return np.where(hp <= 36089.0, low, high)


# ----------------------------------------------------------------------------- the problem

def build_problem(flight) -> Problem:
    ac = flight.aircraft
    if ac.engine != "turboprop":
        raise NotImplementedError(f"numpy baseline: only the turboprop form (got {ac.engine})")
    m, n, p = flight.m, flight.n, int(flight.distance_nodes)
    const = {name: ac[name] for name in (
        "K1", "K2", "K15", "K16", "K17", "SW", "WFIDLE", "VNE",
        "A1_CLIMB", "A2_CLIMB", "A3_CLIMB", "A4_CLIMB", "A5_CLIMB",
        "A1_CRUISE", "A2_CRUISE", "A3_CRUISE", "A4_CRUISE", "A5_CRUISE")}
    if isinstance(flight.altitude_nodes, int):
        alt = spread_nodes(min(flight.departure_altitude, flight.arrival_altitude),
                           flight.service_ceiling, m)
    else:
        alt = np.array(flight.altitude_nodes, dtype=np.float64)
    if isinstance(flight.velocity_nodes, int):
        vel = spread_nodes(min(flight.departure_velocity, flight.arrival_velocity), const["VNE"], n)
    else:
        vel = np.array(flight.velocity_nodes, dtype=np.float64)

    wps = flight.waypoints
    wp_dist = np.array([w.distance for w in wps])
    wp_heading = np.array([w.heading for w in wps])
    d, wp_before, is_wp = insert_distance_nodes(wp_dist, p)
    wpcoef = np.array([fit_waypoint(w) for w in wps])          # (NWP, 6)
    # Coefficients at the nodes: the waypoint's, or linear in distance between two waypoints.
    w0 = wp_before
    w1 = np.minimum(wp_before + 1, len(wps) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = (d - wp_dist[w0]) / (wp_dist[w1] - wp_dist[w0])
    interp = wpcoef[w0] + f[:, None] * (wpcoef[w1] - wpcoef[w0])
    coef = np.where(is_wp[:, None], wpcoef[w0], interp)        # (P, 6)

    h = np.repeat(alt[:, None], p, axis=1)
    v = np.repeat(vel[:, None], p, axis=1)
    h[0, 0] = flight.departure_altitude
    v[0, 0] = flight.departure_velocity
    h[0, p - 1] = flight.arrival_altitude
    v[0, p - 1] = flight.arrival_velocity

    # apply_mode (F-11, F-28)
    wind_triangle = flight.mode == "report"
    if flight.mode == "1982":
        ke_fps, ke_g = KE_FPS_PER_KT_1982, KE_G_1982
        course_out = np.zeros(p)
        course_out[p - 1] = wp_heading[-1]
        course_in = course_out.copy()
    elif flight.mode == "report":
        ke_fps, ke_g = FPS_PER_KT, G_FTS2
        course_out = wp_heading[wp_before]
        course_in = np.concatenate([course_out[:1], course_out[:-1]])
    else:
        raise ValueError(flight.mode)

    # node_conditions, for every node at once: (M, P)
    c = coef.T[:, None, :]                                      # (6, 1, P)
    temp = c[4] + c[5] * h
    hp = (temp - 59.0) / (-0.003566)
    rho = density_a14(temp, hp)
    if not np.all((temp > -459.67) & (rho > 0.0) & (rho < 1.0)):
        raise ValueError("weather: a node's fitted temperature leaves no air")

    def headwind(course):
        """Headwind + 1j crosswind (weather.f90's headwind and crosswind)."""
        cr = course * DEG
        c7 = c[0] * np.cos(cr) + c[2] * np.sin(cr)
        c8 = c[1] * np.cos(cr) + c[3] * np.sin(cr)
        s_, co = np.sin(cr), np.cos(cr)
        xw = -c[0] * s_ + c[2] * co + (-c[1] * s_ + c[3] * co) * h
        return (c7 + c8 * h) + 1j * xw

    return Problem(m, n, p, const, h, v, d, rho, headwind(course_out), headwind(course_in),
                   ke_fps, ke_g, flight.climb_gradient, flight.two_percent, flight.landing_weight,
                   alt, vel, wind_triangle)


# ----------------------------------------------------------------------------- the burns

def _ground_speed(pb, vbar, hwbar, xw2):
    """dynamic_program.f90's ground_speed: A-13's wind triangle in report mode."""
    if not pb.wind_triangle:
        return vbar - hwbar
    x = vbar ** 2 - xw2
    with np.errstate(invalid="ignore"):
        return np.where(x > 0.0, np.sqrt(np.maximum(x, 0.0)) - hwbar, -1.0)


def _max_fuel_flow(pb: Problem, hmean: np.ndarray, climbing: np.ndarray) -> np.ndarray:
    def poly(row):
        a = [pb.ac[f"A{q}_{row}"] for q in range(1, 6)]
        return (((a[0] * hmean + a[1]) * hmean + a[2]) * hmean + a[3]) * hmean + a[4]
    return np.where(climbing, poly("CLIMB"), poly("CRUISE"))


def _stage_burns(pb: Problem, k: int, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w, allowed,
                 pruned: bool | None = None):
    """move_burn and over_max_flow for the segments from node k-1 to node k (0-based k),
    broadcast over axes (i, j, m, n): h1, rho1, hw1 are (I,1,1,1)-shaped, v1 (1,J,1,1),
    h2, rho2, hw2 (1,1,M,1), v2 (1,1,1,N), w (1,1,M,N) and allowed (I,J,M,N) the moves
    that pass 2a(2..5). Returns the burns B (I,J,M,N), B_FORBIDDEN where forbidden, and the
    number of burns computed.

    pruned=True computes the burn only for the allowed moves with a positive ground speed
    (gathered with np.nonzero and take); pruned=False computes it for every move of the stage
    and masks afterwards; None (the default) prunes when fewer than PRUNE_BELOW of the moves
    are allowed, whichever is faster. All evaluate the same expressions in the same order."""
    a = pb.ac
    I, J, M, N = allowed.shape
    if pruned is None:
        pruned = np.count_nonzero(allowed) < PRUNE_BELOW * allowed.size
    dist = (pb.d[k] - pb.d[k - 1]) * FT_PER_NMI
    # per (i, m), shape (I,1,M,1)
    dh = h2 - h1
    hsum = h1 + h2
    slant = np.sqrt(dist ** 2 + dh ** 2)
    rhos = 0.5 * (rho1 + rho2) * a["SW"]
    expo = np.exp(a["K17"] * 0.5 * hsum)
    hwc = 0.5 * (hw1 + hw2)
    hws = hwc.real
    xw2 = hwc.imag ** 2
    mff = _max_fuel_flow(pb, 0.5 * hsum, h2 > h1)
    # per (j, n), shape (1,J,1,N)
    vs = 0.5 * (v1 + v2)
    vt = vs * FPS_PER_KT
    vt2 = vt ** 2
    dke = (v2 * pb.ke_fps_per_kt) ** 2 - (v1 * pb.ke_fps_per_kt) ** 2
    # per (m, n), shape (1,1,M,N)
    c2w = 2.0 * 1.0 * a["K2"] * w ** 2
    wke = w / (2.0 * pb.ke_g)
    w = np.broadcast_to(w, (1, 1, M, N))

    if pruned:
        i, j, m, n = np.nonzero(allowed)
        im = i * M + m
        jn = j * N + n
        mn = m * N + n
        gs = _ground_speed(pb, vs.ravel().take(jn), hws.ravel().take(im), xw2.ravel().take(im))
        ok = gs > 0.0
        if not ok.all():
            i, j, m, n, im, jn, mn, gs = (x[ok] for x in (i, j, m, n, im, jn, mn, gs))
        flat = ((i * J + j) * M + m) * N + n
        dh, slant, rhos, expo, mff = (x.ravel().take(im) for x in (dh, slant, rhos, expo, mff))
        vt, vt2, dke = (x.ravel().take(jn) for x in (vt, vt2, dke))
        c2w, wke, w = (np.ascontiguousarray(x).ravel().take(mn) for x in (c2w, wke, w))
        count = flat.size
    else:
        gs = _ground_speed(pb, vs, hws, xw2)
        computed = allowed & (gs > 0.0)
        count = int(np.count_nonzero(computed))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = slant / (gs * FPS_PER_KT)
        q = rhos * vt2
        tv = t * vt
        fn = 1.0 * a["K1"] * q / 2.0 + c2w / q
        fn += wke * dke / tv
        fn += w / tv * dh
        b = a["K15"] * t * vt * fn
        b += a["K16"] * t * expo
        np.maximum(b, a["WFIDLE"] * t, out=b)
        over = b / t > mff
    if pruned:
        out = np.full((I, J, M, N), B_FORBIDDEN)
        out.ravel()[flat] = np.where(over, B_FORBIDDEN, b)
        return out, count
    return np.where(computed & ~over, b, B_FORBIDDEN), count


# ----------------------------------------------------------------------------- Section 4.3

def solve(flight, problem: Problem | None = None, pruned: bool | None = None) -> Result:
    """The dynamic program of Section 4.3 for ``flight`` (or its prebuilt ``problem``), its
    optimum path (step 4), the evaluation count and the 2% count. ``pruned``: see
    _stage_burns."""
    pb = problem if problem is not None else build_problem(flight)
    M, N, P = pb.m, pb.n, pb.p
    W = np.full((M, N, P), B_FORBIDDEN)
    IOP = np.zeros((M, N, P), dtype=np.int32)
    IFLAG = np.zeros((M, N, P), dtype=np.int32)
    W[0, 0, P - 1] = pb.landing_weight
    IFLAG[0, 0, P - 1] = 11
    evals = 0
    n2pct = 0
    h, v = pb.h, pb.v

    # Step 1: (i, j, P-1) -> (1, 1, P); with P = 2 only (1,1,1).
    k = P - 1
    I, J = (1, 1) if P == 2 else (M, N)
    h1 = h[:I, k - 1][:, None, None, None]
    v1 = v[:J, k - 1][None, :, None, None]
    rho1 = pb.rho[:I, k - 1][:, None, None, None]
    hw1 = pb.hw_out[:I, k - 1][:, None, None, None]
    h2 = h[:1, k][None, None, :, None]
    v2 = v[:1, k][None, None, None, :]
    rho2 = pb.rho[:1, k][None, None, :, None]
    hw2 = pb.hw_in[:1, k][None, None, :, None]
    wk = W[:1, :1, k][None, None]
    grad_ok = (h2 - h1) / ((pb.d[k] - pb.d[k - 1]) * FT_PER_NMI) <= pb.climb_gradient
    allowed = np.broadcast_to(grad_ok, (I, J, 1, 1))
    b, e = _stage_burns(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, wk, allowed, pruned)
    evals += e
    W[:I, :J, k - 1] = b[:, :, 0, 0] + W[0, 0, k]
    IOP[:I, :J, k - 1] = 101
    IFLAG[:I, :J, k - 1] = 11

    # Step 2 for k = P-1 .. 2 (1-based): the stage from k-1 to k; at k-1 = 1 only (1,1,1).
    for k in range(P - 2, 0, -1):  # 0-based index of the successor stage
        I, J = (1, 1) if k - 1 == 0 else (M, N)
        h1v = h[:I, k - 1]
        v1v = v[:J, k - 1]
        h2v = h[:, k]
        v2v = v[:, k]
        h1 = h1v[:, None, None, None]
        v1 = v1v[None, :, None, None]
        h2 = h2v[None, None, :, None]
        v2 = v2v[None, None, None, :]
        wkk = W[:, :, k]
        fl = IFLAG[:, :, k]
        wk = wkk[None, None]
        # 2a(5), 2a(2), 2a(3), 2a(4), in the core's order (any order gives the same set)
        reach = ~(wkk > W_UNREACHABLE)[None, None]
        no_descent = ~((h1 > h2) & (fl // 10 == 0)[None, None])
        no_decel = ~((v1 > v2) & (fl % 10 == 0)[None, None])
        grad_ok = (h2 - h1) / ((pb.d[k] - pb.d[k - 1]) * FT_PER_NMI) <= pb.climb_gradient
        allowed = reach & no_descent & no_decel & grad_ok
        b, e = _stage_burns(pb, k, h1, v1, pb.rho[:I, k - 1][:, None, None, None],
                            pb.hw_out[:I, k - 1][:, None, None, None], h2, v2,
                            pb.rho[:, k][None, None, :, None], pb.hw_in[:, k][None, None, :, None],
                            wk, allowed, pruned)
        evals += e
        cand = (b + wk).reshape(I, J, M * N)
        # 2d: the first minimum in the order m outer, n inner (np.argmin returns the first)
        idx = np.argmin(cand, axis=2)
        best = np.take_along_axis(cand, idx[:, :, None], axis=2)[:, :, 0]
        bbest = np.take_along_axis(b.reshape(I, J, M * N), idx[:, :, None], axis=2)[:, :, 0]
        mb, nb = np.divmod(idx, N)
        # the 2% rule (F-17): the constant move (m = i, n = j) is kept when the best move's
        # burn differs from its burn by less than 2% of it
        ii = np.arange(I)[:, None]
        jj = np.arange(J)[None, :]
        bconst = b[ii, jj, ii, jj]
        const_ok = bconst < B_FORBIDDEN
        keep = (const_ok & ((mb != ii) | (nb != jj)) & (bbest < B_FORBIDDEN)
                & (np.abs(bbest - bconst) < pb.two_percent * bconst))
        mb = np.where(keep, ii, mb)
        nb = np.where(keep, jj, nb)
        best = np.where(keep, bconst + wkk[:I, :J], best)
        n2pct += int(np.count_nonzero(keep))
        W[:I, :J, k - 1] = best
        IOP[:I, :J, k - 1] = (mb + 1) * 100 + (nb + 1)
        # 2e: the successor's flags, ALT = 0 on a climb, VEL = 0 on an acceleration
        fsel = fl[mb, nb]
        alt = np.where(h2v[mb] > h1v[:, None], 0, fsel // 10)
        vel = np.where(v2v[nb] > v1v[None, :], 0, fsel % 10)
        IFLAG[:I, :J, k - 1] = alt * 10 + vel

    # Step 4: the path from IOP.
    ipath = np.ones(P, dtype=np.int32)
    jpath = np.ones(P, dtype=np.int32)
    for k in range(P - 1):
        code = IOP[ipath[k] - 1, jpath[k] - 1, k]
        ipath[k + 1] = code // 100
        jpath[k + 1] = code % 100
    return Result(pb.alt_nodes, pb.vel_nodes, pb.d, W, IOP, IFLAG, ipath, jpath, evals, n2pct)
