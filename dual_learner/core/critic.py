"""Critic of Eq. 6-8: a normalized Gaussian RBF network on a grid.

a_j = exp(-sum_d ((u_d - c_{j,d}) / sigma_{j,d})^2). On a grid, c_{j,d} and sigma_{j,d} depend only
on the index of j along d, so a_j is a product of per-dimension factors: sum_d n_d exponentials and
~M products replace M * D exponentials, and sum_j a_j = prod_d sum_i e_{d,i}.

The compiled functions serve one run (arrays of shape (n,), inputs u an array) and several runs in
SIMD lanes (arrays of shape (n, WIDTH), one row per entry and one lane per run, u a tuple of Lanes)
with the same operations in each lane (`simd.generic`).
"""

from collections import namedtuple

import numpy as np
from numba import njit, types, uint64
from numba.extending import overload

from ..simd.arrays import axpy
from ..simd.generic import put_weight, select, weight, zero_like
from ..simd.lanes import WIDTH
from ..simd.libm import exp, exp4

# Unsigned indices in the hot loops: numba adds a negative-index check to every signed index it
# cannot prove non-negative, which keeps LLVM from simplifying these short loops.


class Grid:
    """Per-dimension centres and widths, flattened for the compiled kernels."""

    def __init__(self, centres, widths=None):
        centres = [np.asarray(c, dtype=float) for c in centres]
        if not centres or any(c.size == 0 for c in centres):
            raise ValueError("critic grid needs at least one centre in every dimension")
        if widths is None:
            widths = [nearest_widths(c) for c in centres]
        widths = [np.asarray(s, dtype=float) for s in widths]
        if [c.size for c in centres] != [s.size for s in widths]:
            raise ValueError("critic grid: one width per centre is needed")
        if any((s <= 0).any() or not np.isfinite(s).all() for s in widths):
            raise ValueError("critic grid: widths must be finite and positive")
        self.counts = np.array([c.size for c in centres], dtype=np.int64)
        self.offsets = np.concatenate([[0], np.cumsum(self.counts)[:-1]]).astype(np.int64)
        self.centres = np.concatenate(centres)
        self.widths = np.concatenate(widths)
        self.inv_widths = 1.0 / self.widths
        self.M = int(np.prod(self.counts))
        self.D = len(centres)

    def dense(self):
        """(M, D) centre and width matrices in the kernel's row-major basis order."""
        idx = np.array(np.unravel_index(np.arange(self.M), tuple(self.counts))).T
        C = np.empty((self.M, self.D))
        S = np.empty((self.M, self.D))
        for d in range(self.D):
            C[:, d] = self.centres[self.offsets[d] + idx[:, d]]
            S[:, d] = self.widths[self.offsets[d] + idx[:, d]]
        return C, S


def nearest_widths(c):
    """Width = 2 x the distance to the nearest neighbouring centre along the dimension
    (the paper's rule, read per dimension: the units of the dimensions differ)."""
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        return np.ones(1)
    order = np.sort(c)
    gaps = np.diff(order)
    if (gaps <= 0).any():
        raise ValueError("critic grid: centres along a dimension must be distinct")
    near = np.empty(c.size)
    near[0] = gaps[0]
    near[-1] = gaps[-1]
    near[1:-1] = np.minimum(gaps[:-1], gaps[1:])
    out = np.empty(c.size)
    out[np.argsort(c)] = 2.0 * near
    return out


# The smallest Z whose inverse is finite (1 / Z_MIN = 1.797...e308, the largest double).
Z_MIN = 5.562684646268003e-309


@njit(cache=True, inline="always")
def exponentials(u, centres, inv_widths, offsets, counts, e):
    """e_{d,i} = exp(-((u_d - c_{d,i}) / sigma_{d,i})^2); returns 1 / Z, Z = prod_d sum_i e_{d,i}
    = sum_j a_j. Far outside the grid the exponentials underflow and 1/Z is taken as 0: no basis
    speaks for such a state (also where Z is a subnormal whose inverse overflows, as for a failed
    state with large velocities; the authors' network, which forms each basis's exponential whole,
    sees every activation underflow to 0 there). e holds sum(counts) entries (written without
    bounds checks)."""
    D = counts.shape[0]
    for d in range(D):
        o = uint64(offsets[d])
        ud = weight(u, d)
        for i in range(uint64(counts[d])):
            q = (ud - centres[o + i]) * inv_widths[o + i]
            put_weight(e, o + i, -q * q)
    # All the dimensions' exponentials in one pass; n = sum(counts), a constant with a static
    # grid shape (centres.shape[0] is not).
    exp_first(e, uint64(offsets[D - 1] + counts[D - 1]))
    Z = zero_like(weight(u, 0)) + 1.0
    for d in range(D):
        s = zero_like(Z)
        o = uint64(offsets[d])
        for i in range(uint64(counts[d])):
            s = s + weight(e, o + i)
        Z = Z * s
    # The inner select keeps a float's division away from 0 (numba raises there).
    return select(Z > Z_MIN, 1.0 / select(Z > Z_MIN, Z, 1.0), 0.0)


def exp_first(e, n):
    """e[:n] = exp(e[:n]): for (n,) arrays four entries at a time, for (n, WIDTH) arrays row by row."""
    for j in range(n):
        e[j] = np.exp(e[j])


@overload(exp_first)
def _ov_exp_first(e, n):
    if isinstance(e, types.Array) and e.ndim == 2:
        def rows(e, n):
            for j in range(n):
                exp4(e, uint64(WIDTH) * j)
        return rows

    def flat(e, n):
        j = uint64(0)
        while j + uint64(WIDTH) <= n:
            exp4(e, j)
            j += uint64(WIDTH)
        while j < n:
            e[j] = exp(e[j])
            j += uint64(1)
    return flat


@njit(cache=True, inline="always")
def outer_dims(e, scale, offsets, counts, d0, d1, out, base):
    """out[base + j] = scale * prod_{d0 <= d < d1} e_{d, i_d(j)}, row-major over dims d0..d1-1.
    Returns the number of entries. Products are formed left to right, (scale * e_0) * e_1 * ...,
    in either branch."""
    if d1 - d0 == 2:
        # The common case (both blocks of the cart-pole grid, the robot's grid): no in-place pass.
        o0, o1 = uint64(offsets[d0]), uint64(offsets[d0 + 1])
        n0, n1 = uint64(counts[d0]), uint64(counts[d0 + 1])
        ub = uint64(base)
        for i in range(n0):
            si = scale * weight(e, o0 + i)
            row = ub + i * n1
            for k in range(n1):
                put_weight(out, row + k, si * weight(e, o1 + k))
        return counts[d0] * counts[d0 + 1]
    L = 1
    put_weight(out, base, scale)
    for d in range(d0, d1):
        n = counts[d]
        o = offsets[d]
        # Backwards, so that no entry is overwritten before it is read.
        for i in range(L - 1, -1, -1):
            val = weight(out, base + i)
            for k in range(n - 1, -1, -1):
                put_weight(out, base + i * n + k, val * weight(e, o + k))
        L *= n
    return L


@njit(cache=True, inline="always")
def split(counts):
    """The basis index j = a * B + b: b runs over the last two dimensions (a block long enough for
    a fast inner loop), a over the others."""
    D = counts.shape[0]
    return D - 2 if D >= 2 else 0


@njit(cache=True, inline="always")
def factors(e, inv_z, offsets, counts, f):
    """f[:A] = outer factors (times 1/Z), f[A:A+B] = inner factors; returns (A, B)."""
    D = counts.shape[0]
    s = split(counts)
    A = outer_dims(e, inv_z, offsets, counts, 0, s, f, 0)
    B = outer_dims(e, 1.0, offsets, counts, s, D, f, A)
    return A, B


@njit(cache=True, inline="always")
def blocks(counts):
    """(A, B) of `factors` without forming them."""
    s = split(counts)
    A = 1
    B = 1
    for d in range(counts.shape[0]):
        if d < s:
            A *= counts[d]
        else:
            B *= counts[d]
    return A, B


@njit(cache=True, inline="always")
def n_bases(counts):
    """M, the number of bases: the product of the counts."""
    M = 1
    for d in range(counts.shape[0]):
        M *= counts[d]
    return M


@njit(cache=True, inline="always")
def keep_next(e_new, f_new, e_old, f_old, counts, prune):
    """x' becomes the next step's x: e_old := e_new, and f_old := what `value_of` of x' wrote
    into f_new (the factors, or with pruning all M activations), so they are not formed again."""
    for k in range(e_old.shape[0]):
        put_weight(e_old, k, weight(e_new, k))
    A, B = blocks(counts)
    n = A * B if prune > 0.0 else A + B
    for j in range(n):
        put_weight(f_old, j, weight(f_new, j))


@njit(cache=True)
def scratch_size(counts, K):
    """Length of the scratch arrays `value_of` and `update_value_of` take (the one rule, for the
    kernels and the roles): the factors and the t_b of `factored_value` (A + 2B), or with pruning
    all M activations, and the K added bases' after them (`with_extras`)."""
    A, B = blocks(counts)
    return max(A + 2 * B, n_bases(counts) + K)


@njit(cache=True)
def outer(e, inv_z, offsets, counts, prune, y):
    """y_j = a_j / Z (Eq. 7) from the per-dimension factors, row-major basis order (last
    dimension fastest); y_j below `prune` set to 0 (the authors' code uses 0.001)."""
    L = outer_dims(e, inv_z, offsets, counts, 0, counts.shape[0], y, 0)
    if prune > 0.0:
        for j in range(L):
            yj = weight(y, j)
            put_weight(y, j, select(yj < prune, 0.0, yj))


@njit(cache=True)
def features(u, centres, inv_widths, offsets, counts, prune, y, e):
    """Normalized activations y_j (Eq. 7) of the critic inputs u, written into y."""
    outer(e, exponentials(u, centres, inv_widths, offsets, counts, e), offsets, counts, prune, y)


@njit(cache=True, inline="always")
def value_of(v, e, inv_z, offsets, counts, prune, f):
    """V = sum_j v_j y_j (Eq. 6) for the factors e, 1/Z of a state, with y_{aB+b} = f_a f_{A+b}
    never formed: t_b = sum_a f_a v_{aB+b} runs B independent sums (no long chain of dependent
    additions), then V = sum_b t_b f_{A+b}. f is scratch of scratch_size(counts)."""
    if prune > 0.0:
        outer(e, inv_z, offsets, counts, prune, f)
        return value(v, f)
    Ai, Bi = factors(e, inv_z, offsets, counts, f)
    return factored_value(v, f, uint64(Ai), uint64(Bi))


def factored_value(v, f, A, B):
    """sum_b t_b f_{A+b} with t_b = sum_a f_a v_{aB+b}: each t_b summed over a in order from 0,
    then V in two partial sums, of even and of odd b. One run's (n,) arrays keep the t_b in the
    scratch f[A+B:A+2B] and go four b at a time; (n, WIDTH) arrays keep each t_b in a register."""


@overload(factored_value)
def _ov_factored_value(v, f, A, B):
    if isinstance(f, types.Array) and f.ndim == 2:
        def rows(v, f, A, B):
            s0 = s1 = zero_like(weight(f, 0))
            for b in range(B):
                t = zero_like(s0)
                for a in range(A):
                    t = t + weight(f, a) * weight(v, a * B + b)
                if b & uint64(1):
                    s1 = s1 + t * weight(f, A + b)
                else:
                    s0 = s0 + t * weight(f, A + b)
            return s0 + s1
        return rows

    def flat(v, f, A, B):
        t = A + B
        for b in range(B):
            f[t + b] = 0.0
        for a in range(A):
            axpy(f, t, f[a], v, a * B, B)
        s0 = s1 = 0.0
        b = uint64(0)
        while b + uint64(2) <= B:
            s0 = s0 + f[t + b] * f[A + b]
            s1 = s1 + f[t + b + uint64(1)] * f[A + b + uint64(1)]
            b += uint64(2)
        if b < B:
            s0 = s0 + f[t + b] * f[A + b]
        return s0 + s1
    return flat


@njit(cache=True, inline="always")
def overlap(e_old, inv_z_old, e_new, inv_z_new, offsets, counts):
    """sum_j y_j(x) y_j(x') = prod_d (sum_i e_{d,i}(x) e_{d,i}(x')) / (Z Z'): separable too."""
    p = inv_z_old * inv_z_new
    for d in range(counts.shape[0]):
        o = offsets[d]
        s = zero_like(p)
        for i in range(counts[d]):
            s = s + weight(e_old, o + i) * weight(e_new, o + i)
        p = p * s
    return p


@njit(cache=True, inline="always")
def update_value_of(v, g, old, new, V_new, offsets, counts, prune):
    """v_j += g y_j(x) (Eq. 8 with g = lambda delta); returns V(x') with the updated v, given
    V_new = V(x') before the update: V_new + g sum_j y_j(x) y_j(x'). old, new: (e, 1/Z, f) of x
    and x', each f scratch."""
    e_old, inv_z_old, f_old = old
    e_new, inv_z_new, f_new = new
    if prune > 0.0:
        outer(e_old, inv_z_old, offsets, counts, prune, f_old)
        outer(e_new, inv_z_new, offsets, counts, prune, f_new)
    else:
        factors(e_old, inv_z_old, offsets, counts, f_old)
    return update_value_kept(v, g, old, new, V_new, offsets, counts, prune)


@njit(cache=True, inline="always")
def update_value_kept(v, g, old, new, V_new, offsets, counts, prune):
    """`update_value_of` with old's f already holding what `value_of` of x wrote (and, with
    pruning, new's f what `value_of` of x' wrote): the same arithmetic, without forming them again."""
    e_old, inv_z_old, f_old = old
    e_new, inv_z_new, f_new = new
    critic_update(v, g, f_old, counts, prune)
    if prune > 0.0:
        return value(v, f_new)
    return value_after_update(V_new, g, e_old, inv_z_old, e_new, inv_z_new, offsets, counts)


@njit(cache=True, inline="always")
def value_after_update(V_new, g, e_old, inv_z_old, e_new, inv_z_new, offsets, counts):
    """V(x') after v_j += g y_j(x), from V(x') before it: V_new + g sum_j y_j(x) y_j(x')."""
    return V_new + g * overlap(e_old, inv_z_old, e_new, inv_z_new, offsets, counts)


@njit(cache=True, inline="always")
def critic_update(v, g, f, counts, prune):
    """v_j += g y_j (Eq. 8, g = lambda delta), from what `value_of` wrote into f: with pruning
    the y_j themselves (the added bases' too), otherwise the factors, y_{aB+b} = f_a f_{A+b}."""
    if prune > 0.0:
        for j in range(v.shape[0]):
            put_weight(v, j, weight(v, j) + g * weight(f, j))
        return
    Ai, Bi = blocks(counts)
    A, B = uint64(Ai), uint64(Bi)
    for a in range(A):
        axpy(v, a * B, g * weight(f, a), f, A, B)


def features_direct(u, C, S):
    """Eq. 7 term by term (M exponentials), the reference for the separable form."""
    a = np.exp(-np.sum(((np.asarray(u) - C) / S) ** 2, axis=1))
    return a / a.sum()


@njit(cache=True, inline="always")
def value(v, y):
    """V = sum_j v_j y_j (Eq. 6). Four partial sums in a fixed order: deterministic, and they
    break the chain of dependent additions that would otherwise set the speed."""
    n = v.shape[0]
    s0 = s1 = s2 = s3 = zero_like(weight(y, 0))
    j = 0
    while j + 4 <= n:
        s0 = s0 + weight(v, j) * weight(y, j)
        s1 = s1 + weight(v, j + 1) * weight(y, j + 1)
        s2 = s2 + weight(v, j + 2) * weight(y, j + 2)
        s3 = s3 + weight(v, j + 3) * weight(y, j + 3)
        j += 4
    while j < n:
        s0 = s0 + weight(v, j) * weight(y, j)
        j += 1
    return (s0 + s1) + (s2 + s3)


# -- Bases added while learning (actor_critic.add_bases; the authors' NGnet.c) -------------------
# Beyond the grid's M bases, up to K more, each centred where it was added, with one width per
# dimension; they share the grid's normalisation Z and its pruning. Their weights are v[M:M+K] and
# their normalized activations y[M:M+K] (0 for the slots not used yet), so the value and the update
# over all of v and y take them in. Only the formed-activations path (prune > 0) carries them.
# Extras: c (K, D) the added centres; inv_w (D,) their 1/sigma; n (1,) how many are used; amax (1,)
# the largest activation (not normalized) of the state observed last; act, td: the thresholds.
Extras = namedtuple("Extras", "c inv_w n amax act td")
# The critic's grid as the kernels take it: every dimension's centres and inverse widths end to
# end, each dimension's offset into them and its count of centres.
CriticGrid = namedtuple("CriticGrid", "centres inv_widths offsets counts")


def with_extras(ext, u, inv_z, e, y, offsets, counts, prune):
    """1/Z of the state u with the added bases' activations in Z, their normalized (and pruned)
    activations written into y[M:M+K], and ext.amax[0] the state's largest activation; None: no
    added bases, 1/Z as it was."""


@overload(with_extras)
def _ov_with_extras(ext, u, inv_z, e, y, offsets, counts, prune):
    if isinstance(ext, (types.NoneType, types.Omitted)):
        return lambda ext, u, inv_z, e, y, offsets, counts, prune: inv_z

    def impl(ext, u, inv_z, e, y, offsets, counts, prune):
        K = ext.c.shape[0]
        if K == 0:
            return inv_z
        M = n_bases(counts)
        amax = 1.0  # the grid's largest activation: the product of each dimension's largest factor
        for d in range(counts.shape[0]):
            m = 0.0
            for i in range(counts[d]):
                m = max(m, e[offsets[d] + i])
            amax *= m
        S = 0.0
        n = ext.n[0]
        for k in range(K):
            a = 0.0
            if k < n:
                q = 0.0
                for d in range(u.shape[0]):
                    t = (u[d] - ext.c[k, d]) * ext.inv_w[d]
                    q += t * t
                a = np.exp(-q)
                S += a
                amax = max(amax, a)
            y[M + k] = a
        ext.amax[0] = amax
        Z = (1.0 / inv_z if inv_z > 0.0 else 0.0) + S
        inv_zt = 1.0 / Z if Z > Z_MIN else 0.0
        for k in range(n):
            yk = y[M + k] * inv_zt
            y[M + k] = 0.0 if yk < prune else yk
        return inv_zt
    return impl


def add_basis(ext, u, delta, counts):
    """A new basis at u (weight 0) where |delta| > ext.td, the state's largest activation is below
    ext.act and a slot is free (NGnet.c's incsbox_update); None: nothing."""


@overload(add_basis)
def _ov_add_basis(ext, u, delta, counts):
    if isinstance(ext, (types.NoneType, types.Omitted)):
        return lambda ext, u, delta, counts: None

    def impl(ext, u, delta, counts):
        n = ext.n[0]
        if n < ext.c.shape[0] and abs(delta) > ext.td and ext.amax[0] < ext.act:
            for d in range(u.shape[0]):
                ext.c[n, d] = u[d]
            ext.n[0] = n + 1
    return impl


def extras_for(P_add, counts, offsets, inv_widths, max_bases, width_scale, act, td):
    """Empty Extras for a run: room for max_bases - M added bases (none without add_bases), each
    dimension's width the grid's (at its first centre) times width_scale."""
    M = int(np.prod(counts))
    K = max(0, int(max_bases) - M) if P_add else 0
    inv_w = np.array([inv_widths[offsets[d]] / width_scale for d in range(len(counts))])
    return Extras(np.zeros((K, len(counts))), inv_w, np.zeros(1, np.int64), np.zeros(1), float(act), float(td))
