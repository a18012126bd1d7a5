"""The 3/3 proportional servo-valve's flow areas A_f(u) (paper Fig 2, missing: a table of the user's valve)."""

from .._jit import kernel


@kernel
def flow_areas(u, P, off_u, off_sup, off_exh, n):
    """(supply-port area, exhaust-port area) in m^2 at the command voltage u, from the valve table in P.

    Linear between the table points, clamped at the ends; one search serves both ports.
    """
    if u <= P[off_u]:
        return P[off_sup], P[off_exh]
    if u >= P[off_u + n - 1]:
        return P[off_sup + n - 1], P[off_exh + n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if P[off_u + mid] <= u:
            lo = mid
        else:
            hi = mid
    w = (u - P[off_u + lo]) / (P[off_u + hi] - P[off_u + lo])
    a_s = P[off_sup + lo] + (P[off_sup + hi] - P[off_sup + lo]) * w
    a_e = P[off_exh + lo] + (P[off_exh + hi] - P[off_exh + lo]) * w
    return a_s, a_e


@kernel
def region_of(u, P, off_u, n, u_min, u_max):
    """The valve region of a command u: -1 below u_min, n - 1 above u_max, else the table segment holding u."""
    if u < u_min:
        return -1.0
    if u > u_max:
        return float(n - 1)
    j = 0
    while j < n - 2 and P[off_u + j + 1] <= u:
        j += 1
    return float(j)


@kernel
def region_bounds(region, P, off_u, n, u_min, u_max):
    """(lo, hi) of the command within which a region's flow areas are one linear (or constant) function."""
    j = int(region)
    if j < 0:
        return -1e300, u_min
    if j >= n - 1:
        return u_max, 1e300
    return max(P[off_u + j], u_min), min(P[off_u + j + 1], u_max)


@kernel
def region_areas(u, region, P, off_u, off_sup, off_exh, n, u_min, u_max):
    """(effective command, supply area, exhaust area) in a region, continued linearly past its ends.

    Within a region the areas are smooth in u, so an adaptive step never straddles a kink of the table: the
    integrator locates the crossing of the region's bounds as an event and switches region there.
    """
    j = int(region)
    if j < 0:
        a_s, a_e = flow_areas(u_min, P, off_u, off_sup, off_exh, n)
        return u_min, a_s, a_e
    if j >= n - 1:
        a_s, a_e = flow_areas(u_max, P, off_u, off_sup, off_exh, n)
        return u_max, a_s, a_e
    u0, u1 = P[off_u + j], P[off_u + j + 1]
    w = (u - u0) / (u1 - u0)
    a_s = P[off_sup + j] + (P[off_sup + j + 1] - P[off_sup + j]) * w
    a_e = P[off_exh + j] + (P[off_exh + j + 1] - P[off_exh + j]) * w
    return u, a_s, a_e


@kernel
def next_region(region, u, P, off_u, n, u_min, u_max):
    """The region the command enters when it leaves ``region``: the neighbour on the side it left by (skipping
    table segments that lie wholly outside [u_min, u_max]). Stepping by direction, not by value, keeps a command
    that sits exactly on a knot from being put back into the region it is leaving."""
    lo, hi = region_bounds(region, P, off_u, n, u_min, u_max)
    step = -1 if u <= lo else 1
    r = int(region) + step
    while -1 < r < n - 1:
        a, b = region_bounds(float(r), P, off_u, n, u_min, u_max)
        if a < b:
            break
        r += step
    return float(max(-1, min(n - 1, r)))
