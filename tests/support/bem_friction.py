"""An independent discretised solver of the uncoupled plane frictional contact of a rigid punch on an elastic
half plane (Dundurs' beta = 0), stepped through a load history: the reference that tests/cli/test_history_bem.py
holds punchline's load histories (theory.md §12) to. It uses none of punchline's closed forms.

The half plane of compliance A (theory.md §0): uz' = -(A/pi) PV int p/(x - t) dt, ux' = -(A/pi) PV int q/(x - t) dt.
Pressure and traction are piecewise constant on a uniform mesh of a window around the contact; displacements are
collocated at the element centres through the closed-form integral of the log kernel over each element. In 2D a
displacement exists only relative to a datum, so only differences are used: the unknown rigid approach (normal)
and rigid shift (tangential) absorb the datum, and the total forces close the systems.

Normal problem at a force P: p >= 0 on the contact set, gap >= 0 off it. Along a segment of the history it is
affine in P between events (an element touches or lets go), so the solver steps from event to event: an
element enters contact, and starts to stick, exactly when its gap closes (substeps alone would let it enter up
to a substep late, an error of O(1/substeps) that does not fall with the mesh).
Tangential problem, incremental (Coulomb with memory): the state is the slip s = delta - ux of the punch
relative to the surface at every element. In an increment the stick set keeps s and has |q| <= f p; the slip
set has q = sign f p and an increment of s of that sign; the punch's rigid shift makes sum q = Q. Convention of
theory.md §6, §12: q acts on the body in +x; in a slip zone q = s f p with s the direction of the punch's slip
relative to the surface (the sign of the load increment while loading).

NumPy only (the test runs on meson's py_numeric interpreter).
"""
import numpy as np


def log_strip(d, h):
    """int over an element of width h of ln|x - t| dt, at the distance d = x - (the element's centre):
    int_{t1}^{t2} ln|x - t| dt = G(x - t1) - G(x - t2), G(u) = u ln|u| - u, G(0) = 0."""
    def G(u):
        au = np.abs(u)
        return u * np.log(np.where(au > 0, au, 1.0)) - u

    return G(d + h / 2) - G(d - h / 2)


def log_strip_matrix(n, h):
    """K[i, j] = log_strip(x_i - x_j): on a uniform mesh a Toeplitz matrix in |i - j|."""
    i = np.arange(n)
    return log_strip(np.arange(n) * h, h)[np.abs(i[:, None] - i[None, :])]


def _saddle(C, idx, rhs, total, h):
    """C[idx, idx] v + c = rhs, h sum v = total (rhs and total may carry several columns): the rigid unknown c
    carries the datum."""
    n = len(idx)
    M = np.empty((n + 1, n + 1))
    M[:n, :n] = C[np.ix_(idx, idx)]
    M[:n, n] = 1.0
    M[n, :n] = h
    M[n, n] = 0.0
    sol = np.linalg.solve(M, np.vstack([np.reshape(rhs, (n, -1)), np.reshape(total, (1, -1))]))
    return sol[:n], sol[n]


class Normal:
    """The normal solution on a fixed contact set, affine in P: p = pa + P pb, gap = ga + P gb (gap = the punch's
    surface minus the body's, zero on the contact). C @ p is minus the surface's displacement into the body."""

    def __init__(self, C, h, zx, contact):
        idx = np.flatnonzero(contact)
        v, c = _saddle(C, idx, np.c_[zx[idx], np.zeros(len(idx))], np.array([0.0, 1.0]), h)
        self.pa, self.pb = np.zeros(len(zx)), np.zeros(len(zx))
        self.pa[idx], self.pb[idx] = v[:, 0], v[:, 1]
        self.ga, self.gb = zx - C @ self.pa - c[0], -(C @ self.pb) - c[1]
        self.contact = contact

    def p(self, P):
        return self.pa + P * self.pb

    def gap(self, P):
        return np.where(self.contact, 0.0, self.ga + P * self.gb)


def solve_normal(C, h, zx, P, contact):
    """The contact set at force P by an active-set iteration from the guess `contact` (boolean mask)."""
    contact = contact.copy()
    tol = 1e-13 * (np.max(np.abs(zx)) + 1e-300)
    for _ in range(500):
        n = Normal(C, h, zx, contact)
        negative = contact & (n.p(P) < 0)
        penetrating = ~contact & (n.gap(P) < -tol)
        if not negative.any() and not penetrating.any():
            return n
        # drop negative pressures first: adding penetrating elements in the same pass can cycle
        if negative.any():
            contact = contact & ~negative
        else:
            contact = contact | penetrating
    raise RuntimeError("the normal active set did not converge")


def solve_tangential(C, h, p, contact, Q, f, s_old, stick, sign):
    """One increment of the tangential problem from the guess (stick, sign) (new contact elements stick). s_old:
    the slip state (up to one constant) at every element before it. Returns (q, s_new, stick, sign, shift)."""
    stick = (stick | (sign == 0)) & contact
    sign = np.where(contact & ~stick, sign, 0.0)
    for _ in range(400):
        T, L = np.flatnonzero(stick), np.flatnonzero(contact & ~stick)
        if len(T) == 0:
            raise RuntimeError("full slip: no stick element left (|Q| >= f P)")
        q = np.zeros_like(p)
        q[L] = sign[L] * f * p[L]
        # stick: C q + shift = s_old, with the slip elements' traction known
        qT, shift = _saddle(C, T, s_old[T] - C[np.ix_(T, L)] @ q[L], Q - h * q[L].sum(), h)
        q[T] = qT[:, 0]
        s_new = C @ q + shift[0]
        ds = s_new - s_old
        tol = 1e-11 * (np.max(np.abs(ds[contact])) + 1e-300)
        over = stick & (np.abs(q) > f * p * (1 + 1e-12))
        back = contact & ~stick & (sign * ds < -tol)  # slipping against its traction: it sticks instead
        if not over.any() and not back.any():
            return q, s_new, stick, sign, shift[0]
        # an overloaded stick element slips in its traction's direction; a wrong slip sticks again. The
        # incremental problem is a convex minimisation (elastic energy plus f p |ds|): its solution is unique
        sign = np.where(over, np.sign(q), np.where(back, 0.0, sign))
        stick = (stick & ~over) | back
    raise RuntimeError("the tangential active set did not converge")


def _edge(x, v, i, j):
    """Where v (~ sqrt of the distance to a zone's end: the pressure at a smooth edge, f p - s q at a stick zone's
    end) extrapolates to 0 beyond element i, from i and its inner neighbour j: v^2 is linear in x there."""
    v2i, v2j = v[i] ** 2, v[j] ** 2
    if v2j <= v2i:
        return x[i] + (x[i] - x[j]) / 2  # no sqrt-like rise: the element's outer side
    return x[i] + (x[i] - x[j]) * v2i / (v2j - v2i)


def solve_history(z, A, f, steps, x_window, n_elements, substeps, xref=None):
    """Step a load history through the BEM.

    z: the gap profile (the punch's height above its lowest point), a vectorised callable of x.
    steps: [(P, Q), ...], each reached along a straight segment from the one before; the first is a normal load
    (Q = 0) from nothing. substeps: an int, or one per step: the equal parts of each segment (normal events
    split them further). Returns per step a dict: P, Q, x (the element centres), p, q, contact (left, right),
    stick (left, right) (ends interpolated to a fraction of an element), the masks in_contact and stick_mask,
    sign (each slip element's traction direction), increments (the tangential solves taken) and, given a datum
    xref (outside the window), delta: the punch's tangential displacement relative to the surface at xref."""
    lo, hi = x_window
    h = (hi - lo) / n_elements
    x = lo + h * (np.arange(n_elements) + 0.5)
    C = (A / np.pi) * log_strip_matrix(n_elements, h)
    zx = z(x) - np.min(z(x))
    counts = [substeps] * len(steps) if np.isscalar(substeps) else list(substeps)
    if steps[0][1] != 0:
        raise ValueError("the first step is a normal load")
    first = np.zeros(n_elements, bool)
    first[np.argmin(zx)] = True  # the first guess: the punch's lowest point
    normal = solve_normal(C, h, zx, steps[0][0], first)
    P0, Q0 = steps[0]
    p, q, s = normal.p(P0), np.zeros(n_elements), np.zeros(n_elements)  # nothing has slipped yet
    stick, sign = normal.contact.copy(), np.zeros(n_elements)
    out, solves, shift = [], 0, 0.0
    for n_step, ((P1, Q1), m) in enumerate(zip(steps, counts)):
        t = 0.0 if n_step else 1.0  # the fraction of the segment done
        for k in range(1, m + 1):
            while t < k / m:
                # the next event of the normal solution on this contact set, or the substep's end
                tk, P = k / m, P0 + (k / m) * (P1 - P0)
                Pt = P0 + t * (P1 - P0)
                pk, gk = normal.p(P), normal.gap(P)
                pt, gt = normal.p(Pt), normal.gap(Pt)
                leaving = normal.contact & (pk < 0)
                touching = ~normal.contact & (gk < 0)
                crossing = leaving | touching
                if crossing.any():
                    # affine in P: the fraction where each crossing value reaches zero
                    vt, vk = np.where(leaving, pt, gt), np.where(leaving, pk, gk)
                    theta = np.where(crossing, vt / np.where(crossing, vt - vk, 1.0), np.inf)
                    th = theta.min()
                    tk = t + th * (tk - t)
                    P = P0 + tk * (P1 - P0)
                    event = crossing & (theta <= th + 1e-9)
                Q = Q0 + tk * (Q1 - Q0)
                p = normal.p(P)
                q, s, stick, sign, shift = solve_tangential(C, h, p, normal.contact, Q, f, s, stick, sign)
                solves += 1
                if crossing.any():
                    normal = Normal(C, h, zx, normal.contact ^ event)
                t = tk
        # at the step's end a fresh active-set solution must keep the set that the events reached
        if (solve_normal(C, h, zx, P1, normal.contact).contact != normal.contact).any():
            raise RuntimeError("the normal events missed a change of the contact set")
        contact = normal.contact
        idx = np.flatnonzero(contact)
        cl, cr = _edge(x, p, idx[0], idx[0] + 1), _edge(x, p, idx[-1], idx[-1] - 1)
        sl, sr = cl, cr
        idx = np.flatnonzero(stick)
        if contact[idx[0] - 1] and not stick[idx[0] - 1]:
            sl = _edge(x, f * p - sign[idx[0] - 1] * q, idx[0], idx[0] + 1)
        if contact[idx[-1] + 1] and not stick[idx[-1] + 1]:
            sr = _edge(x, f * p - sign[idx[-1] + 1] * q, idx[-1], idx[-1] - 1)
        # s at xref, as at the elements: (A/pi) int q ln|xref - t| dt + shift
        delta = None if xref is None else (A / np.pi) * log_strip(xref - x, h) @ q + shift
        out.append(dict(P=P1, Q=Q1, x=x, p=p, q=q, contact=(cl, cr), stick=(sl, sr), in_contact=contact,
                        stick_mask=stick.copy(), sign=sign.copy(), increments=solves, delta=delta))
        P0, Q0 = P1, Q1
    return out
