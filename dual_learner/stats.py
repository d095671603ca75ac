"""The few statistics the summaries report: binomial errors of a success share, quartiles."""
import math

import numpy as np


def share(k, n):
    """A success share k / n with its binomial standard error and its 95 % Wilson interval (which,
    unlike share +- 2 se, stays within [0, 1])."""
    if n == 0:
        return {"share": None, "se": None, "ci95": None, "n": 0}
    p = k / n
    z = 1.959963984540054
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return {"share": p, "se": math.sqrt(p * (1 - p) / n), "ci95": [max(0.0, centre - half), min(1.0, centre + half)],
            "n": n}


def quartiles(values):
    """[q1, median, q3] of finite values, or None if there are none."""
    v = np.asarray([x for x in values if x is not None], float)
    v = v[np.isfinite(v)]
    return None if v.size == 0 else [float(q) for q in np.percentile(v, [25, 50, 75])]


def _two_sided_normal(z):
    return math.erfc(abs(z) / math.sqrt(2.0))


def two_shares(k1, n1, k2, n2):
    """Two success shares compared: (difference, its standard error, two-sided p of the pooled z
    test). Good from about ten successes and failures a side (the summaries' 50 to 200 runs)."""
    p1, p2 = k1 / n1, k2 / n2
    se = math.sqrt(p1 * (1 - p1) / n1 + p2 * (1 - p2) / n2)
    pool = (k1 + k2) / (n1 + n2)
    s0 = math.sqrt(pool * (1 - pool) * (1 / n1 + 1 / n2))
    return p1 - p2, se, (1.0 if s0 == 0 else _two_sided_normal((p1 - p2) / s0))


def mann_whitney(a, b):
    """The Mann-Whitney U test of two samples (normal approximation with the tie correction, as
    scipy's asymptotic method without continuity correction): (U of a, two-sided p)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n1, n2 = len(a), len(b)
    if n1 == 0 or n2 == 0:
        return None, None
    allv = np.concatenate([a, b])
    order = np.argsort(allv, kind="mergesort")
    ranks = np.empty(len(allv))
    sorted_v = allv[order]
    i = 0
    ties = 0.0
    while i < len(allv):
        j = i
        while j + 1 < len(allv) and sorted_v[j + 1] == sorted_v[i]:
            j += 1
        ranks[order[i:j + 1]] = 0.5 * (i + j) + 1.0
        t = j - i + 1
        ties += t ** 3 - t
        i = j + 1
    u = ranks[:n1].sum() - n1 * (n1 + 1) / 2.0
    n = n1 + n2
    var = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)))
    if var <= 0:
        return float(u), 1.0
    return float(u), _two_sided_normal((u - n1 * n2 / 2.0) / math.sqrt(var))


def fisher_exact(k1, n1, k2, n2):
    """Fisher's exact test of two success shares k1/n1 and k2/n2: the two-sided p (the tables of
    the same margins no more likely than the one seen), as scipy.stats.fisher_exact."""
    if n1 == 0 or n2 == 0:
        return 1.0
    K, N = k1 + k2, n1 + n2

    def logp(a):  # P(a successes in the first sample | the margins)
        return (math.lgamma(K + 1) - math.lgamma(a + 1) - math.lgamma(K - a + 1)
                + math.lgamma(N - K + 1) - math.lgamma(n1 - a + 1) - math.lgamma(N - K - n1 + a + 1)
                - (math.lgamma(N + 1) - math.lgamma(n1 + 1) - math.lgamma(N - n1 + 1)))
    seen = logp(k1)
    lo, hi = max(0, K - n2), min(K, n1)
    p = sum(math.exp(logp(a)) for a in range(lo, hi + 1) if logp(a) <= seen + 1e-7)
    return min(1.0, p)


def holm(ps):
    """Holm's step-down adjustment of p-values (the family-wise error held at the level over all
    of them): the adjusted p-values, in the order given."""
    order = sorted(range(len(ps)), key=lambda i: ps[i])
    out, run = [1.0] * len(ps), 0.0
    for rank, i in enumerate(order):
        run = max(run, min(1.0, (len(ps) - rank) * ps[i]))
        out[i] = run
    return out


def orderings(shares, trials, names):
    """Every pair of learners compared: their success shares (difference, se, p) and their trials
    to success (medians, Mann-Whitney p); significant at 0.05. shares: {name: (k, n)}; trials:
    {name: [trials of the successful runs]}."""
    out = {}
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            d, se, p = two_shares(*shares[a], *shares[b])
            _, pt = mann_whitney(trials[a], trials[b])
            out[f"{a} vs {b}"] = {"share_difference": d, "share_difference_se": se, "p_share": p,
                                  "share_significant": p < 0.05,
                                  "median_trials": [quartiles(trials[a])[1] if len(trials[a]) else None,
                                                    quartiles(trials[b])[1] if len(trials[b]) else None],
                                  "p_trials": pt, "trials_significant": pt is not None and pt < 0.05}
    return out
