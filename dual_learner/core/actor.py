"""Actor of Eq. 3 and 5 with the exploration of Eq. 4 or the authors' learned sigma."""
from numba import njit

from ..simd.generic import absolute, both, put_weight, select, weight
from ..simd.libm import exp

EXPLORATION_DOYA = 0     # Eq. 4: eps = xi n clip((Vmax - V)/(Vmax - Vmin), 0, 1)
EXPLORATION_LEARNED = 1  # authors' code: eps = sigma n, sigma = xi / (1 + e^-s), s learned from eps
EXPLORATIONS = {"doya": EXPLORATION_DOYA, "learned_sigma": EXPLORATION_LEARNED}


@njit(cache=True, inline="always")
def doya_factor(V, v_max, v_min):
    """Eq. 4's min[1, max[0, (V_max - V) / (V_max - V_min)]] (floats or Lanes)."""
    f = (v_max - V) / (v_max - v_min)
    return select(f < 0.0, 0.0, select(f > 1.0, 1.0, f))


@njit(cache=True, inline="always")
def lowpass(e_prev, n, beta):
    """e <- (1 - beta) e + beta n; beta = 1 is unfiltered noise."""
    return (1.0 - beta) * e_prev + beta * n


@njit(cache=True, inline="always")
def learned_sigma(s, sigma_max):
    """sigma = sigma_max / (1 + e^-s) (floats or Lanes; simd.libm's exp is glibc's)."""
    return sigma_max / (1.0 + exp(-s))


@njit(cache=True, inline="always")
def clip1(v):
    return select(v > 1.0, 1.0, select(v < -1.0, -1.0, v))


@njit(cache=True, inline="always")
def actor_output(eps, w, x):
    """O_RL = eps + sum_k w_k x_k (Eq. 3). x: an array of floats, or a tuple of Lanes with w an
    (n, WIDTH) array."""
    o = eps
    for k in range(len(x)):
        o = o + weight(w, k) * x[k]
    return o


@njit(cache=True, inline="always")
def actor_update(w, x, alpha, delta, eps, on):
    """Eq. 5: w_k += alpha delta x_k eps where `on` holds (floats, or Lanes as in actor_output
    with `on` a lane mask)."""
    g = alpha * delta * eps
    for k in range(len(x)):
        wk = weight(w, k)
        put_weight(w, k, select(on, wk + g * x[k], wk))


@njit(cache=True, inline="always")
def learned_sigma_update(w, x, s, eps, sigma, alpha, sigma_rate, sigma_max, delta, on):
    """The authors' Gullapalli-style step for the applied noise eps = sigma n; returns the new s.
    w_k += alpha delta clip(eps / sigma^2) x_k; s += sigma_rate delta clip((eps^2 - sigma^2)
    (1 - sigma / sigma_max) / sigma^2), whose mean over n is zero but for the clipping. Only where
    `on` holds, sigma > 0 and eps != 0 (for floats the caller makes sure of the latter two)."""
    on = both(on, both(sigma > 0.0, eps != 0.0))
    g = alpha * delta * clip1(eps / (sigma * sigma))
    for k in range(len(x)):
        wk = weight(w, k)
        put_weight(w, k, select(on, wk + g * x[k], wk))
    return select(on, s + sigma_rate * delta * clip1((eps * eps - sigma * sigma) * (1.0 - sigma / sigma_max)
                                                     / (sigma * sigma)), s)


@njit(cache=True, inline="always")
def reset_large(w, limit, on):
    """The authors' program sets an actor weight to 0 once |w_k| >= limit (its (int)|k| > 50),
    where `on` holds; limit <= 0: never."""
    if limit > 0.0:
        for k in range(w.shape[0]):
            wk = weight(w, k)
            put_weight(w, k, select(both(on, absolute(wk) >= limit), 0.0, wk))
