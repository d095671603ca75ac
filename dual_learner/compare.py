"""The method side by side with the RL a user would otherwise pick: the combined learner, the
actor-critic alone and ICO alone against PPO and SAC (sbx, the JAX port of Stable-Baselines3)
on the same plants, from the same starts, with the same success rule, counted in the same
environment steps (`dual-learner compare`, `make compare`; docs/results/compare).

- A trial of ours is one episode of theirs: from a reset to the failing step (terminated) or to
  the success length (truncated). A run ends at its first successful trial, as the paper's runs
  do, or when the plant has taken `budget` steps, whichever comes first; a trial cut by the
  budget is not counted.
- Our learners step the plant through the roles (roles.run_in_process); the baselines step it
  through its Gymnasium face. The paper's cart-pole is tasks/cartpole/dynamics.step in both (its
  face, dual_learner/CartPole-v0, is checked step for step against the engine), with the run's
  initial velocities drawn alike (run = seed); MuJoCo's environments draw their own starts from
  the same distribution for every learner.
- Each run is one file in OUT/runs/; a rerun takes the files it finds (same budget) and runs the
  rest, so an interrupted comparison goes on where it stopped."""
import json
import math
import os
import signal
import sys
import time
from dataclasses import dataclass, field

import numpy as np

OURS = ("combined", "actor_critic", "ico")
BASELINES = ("ppo", "sac")
LEARNERS = OURS + BASELINES
TITLES = {"combined": "combined (ICO + AC)", "actor_critic": "actor-critic alone", "ico": "ICO alone",
          "ppo": "PPO (sbx)", "sac": "SAC (sbx)"}

# The cart-pole's success here is 5000 steps (50 s at dt 0.01) for every learner, not the paper's
# 50000 (500 s): SAC takes about 130 steps/s on one core here, and 30 cart-pole runs of SAC
# past a 500 s trial would be 3 core-hours of it alone. MuJoCo's success is its time limit, 1000
# steps (40 s and 50 s).
CARTPOLE_SUCCESS = 5000


@dataclass(frozen=True)
class Plant:
    name: str
    title: str
    env_id: str
    ours: tuple                 # our learners' presets
    overrides: dict = field(default_factory=dict)   # theirs, as config overrides
    env_kwargs: dict = field(default_factory=dict)  # the baselines' gymnasium.make keyword arguments


def _cartpole(name, x, theta_deg, fig):
    o = {"cartpole_sim.init_x": x, "cartpole_sim.init_theta_deg": theta_deg,
         "cartpole_sim.max_trial_steps": CARTPOLE_SUCCESS}
    return Plant(name, f"paper's cart-pole from ({x:g} m, {theta_deg:g} deg), {fig}", "dual_learner/CartPole-v0",
                 ("paper",), o, {"config": "paper", "overrides": o})


PLANTS = {p.name: p for p in (
    _cartpole("cartpole_fig7a", 1.0, -1.0, "Fig. 7"),
    _cartpole("cartpole_fig7b", -1.8, -5.0, "Fig. 7"),
    _cartpole("cartpole_fig8", 2.1, 11.0, "Fig. 8"),
    Plant("inverted_pendulum", "InvertedPendulum-v5", "InvertedPendulum-v5", ("gym_inverted_pendulum",)),
    Plant("inverted_double_pendulum", "InvertedDoublePendulum-v5", "InvertedDoublePendulum-v5",
          ("gym_inverted_double_pendulum",)),
)}

# The baselines' settings: RL Zoo's published ones (DLR-RM/rl-baselines3-zoo, hyperparams/ppo.yml
# at 00128b5, tuned for InvertedPendulum-v3 and InvertedDoublePendulum-v3: the same models as v5)
# where it has them; the library's defaults where it has none (SAC on these three, PPO on the
# paper's cart-pole). RL Zoo's n_timesteps is replaced by the comparison's budget.
ZOO = {
    ("ppo", "InvertedPendulum-v5"): dict(
        normalize=True, n_steps=32, batch_size=64, gamma=0.999, learning_rate=0.000222425,
        ent_coef=1.37976e-07, clip_range=0.4, n_epochs=5, gae_lambda=0.9, max_grad_norm=0.3, vf_coef=0.19816),
    ("ppo", "InvertedDoublePendulum-v5"): dict(
        normalize=True, n_steps=128, batch_size=512, gamma=0.98, learning_rate=0.000155454,
        ent_coef=1.05057e-06, clip_range=0.4, n_epochs=10, gae_lambda=0.8, max_grad_norm=0.5, vf_coef=0.695929),
}


def settings(learner, plant):
    """The baseline's keyword arguments and where they come from."""
    hp = ZOO.get((learner, plant.env_id))
    return (dict(hp), "RL Zoo (tuned, hyperparams/ppo.yml)") if hp else ({}, "the library's defaults")


def one_thread():
    """One core per run: runs go side by side (--jobs), not threads within one."""
    os.environ.setdefault("XLA_FLAGS", "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1")
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMBA_NUM_THREADS"):
        os.environ.setdefault(k, "1")


def _ours_cfg(plant, learner, seed, budget):
    from . import config, tasks
    from .presets import presets_paths
    from .tasks.task import learner_cfg
    cfg = config.load(presets_paths(list(plant.ours)))
    # the budget, not a trial limit, ends a run that does not succeed
    # The budget, not a trial limit, ends a run that does not succeed. A trial takes at least one
    # step but one whose first command is not finite (a learner's weights gone to NaN): the run
    # then ends after `budget` such trials.
    cfg = cfg.with_overrides({**plant.overrides, "/**.run": int(seed), f"{tasks.of(cfg).section}.max_trials": budget})
    return learner_cfg(cfg, learner)


def run_ours(plant, learner, seed, budget):
    """One of our learners' runs: [(steps at the trial's end, its length, success)], times, and
    whether it diverged (a command not finite: the log ends at that trial)."""
    from .roles import run_in_process
    cfg = _ours_cfg(plant, learner, seed, budget)
    run_in_process(cfg, budget=2)  # the kernels loaded before the clocks start
    w0, c0 = time.perf_counter(), time.process_time()
    log, _w, _s = run_in_process(cfg, budget=budget)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    bad = next((i for i, t in enumerate(log) if t["reason"] == "invalid command"), None)
    log = log if bad is None else log[:bad + 1]
    return [(t["total_steps"], t["steps"], bool(t["success"])) for t in log], wall, cpu, bad is not None


def run_baseline(plant, learner, seed, budget):
    """One PPO or SAC training run on the plant's Gymnasium face until its first successful episode
    or the budget: its episodes as run_ours gives trials, and times (the library's JIT included)."""
    import gymnasium
    from sbx import PPO, SAC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from . import gym as _registers  # noqa: F401  (dual_learner/CartPole-v0)
    hp, _src = settings(learner, plant)
    normalize = hp.pop("normalize", False)
    w0, c0 = time.perf_counter(), time.process_time()
    env = make_vec_env(lambda: gymnasium.make(plant.env_id, **plant.env_kwargs), n_envs=1, seed=int(seed))
    if normalize:  # RL Zoo's `normalize: true`
        env = VecNormalize(env, gamma=hp.get("gamma", 0.99))
    episodes = []

    class Episodes(BaseCallback):
        def _on_step(self):
            for done, info in zip(self.locals["dones"], self.locals["infos"]):
                if done:
                    ok = bool(info.get("TimeLimit.truncated", False))
                    episodes.append((int(self.num_timesteps), int(info["episode"]["l"]), ok))
                    if ok:
                        return False
            return self.num_timesteps < budget

    model = (PPO if learner == "ppo" else SAC)("MlpPolicy", env, seed=int(seed), verbose=0, **hp)
    model.learn(total_timesteps=int(budget), callback=Episodes())
    env.close()
    return episodes, time.perf_counter() - w0, time.process_time() - c0, False


def _run_file(out, plant, learner, seed):
    return os.path.join(out, "runs", plant, learner, f"seed_{seed}.json")


def _load_run(path, budget):
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError):
        return None
    if "episodes" in r:  # a run kept by the first version: (end, length, success) per trial
        r["lengths"] = [e[1] for e in r.pop("episodes")]
    return r if r.get("budget") == budget else None


def trials_of(rec):
    """A run's trials as (steps at its end, its length, success): a run ends at its first success."""
    ends = np.cumsum(rec["lengths"]).tolist()
    n = len(ends)
    return [(int(e), int(n_), rec["success"] and i == n - 1) for i, (e, n_) in enumerate(zip(ends, rec["lengths"]))]


def one_run(out, plant_name, learner, seed, budget):
    """Run and keep one (plant, learner, seed); returns its record."""
    one_thread()
    from .io import atomic_write_text
    plant = PLANTS[plant_name]
    fn = run_ours if learner in OURS else run_baseline
    episodes, wall, cpu, diverged = fn(plant, learner, seed, budget)
    episodes = [e for e in episodes if e[0] <= budget]
    first = next((i for i, e in enumerate(episodes) if e[2]), None)
    episodes = episodes if first is None else episodes[:first + 1]
    rec = {"plant": plant_name, "learner": learner, "seed": seed, "budget": budget, "lengths": [e[1] for e in episodes],
           "success": first is not None,
           "steps_to_success": None if first is None else episodes[first][0],
           "trials_to_success": None if first is None else first + 1,
           "steps": episodes[first][0] if first is not None else budget,
           "wall_s": wall, "cpu_s": cpu, "diverged": diverged}
    if [e[0] for e in episodes] != np.cumsum(rec["lengths"]).tolist():
        raise RuntimeError(f"{plant_name} {learner} seed {seed}: the trials' ends are not their lengths' sums")
    path = _run_file(out, plant_name, learner, seed)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    atomic_write_text(path, json.dumps(rec, separators=(",", ":")) + "\n")
    return rec


def _quartiles_censored(values, n):
    """[q1, median, q3] over n runs, the failed ones (not in `values`) counted as beyond the
    budget (inf): a median of inf says fewer than half succeeded."""
    v = np.array(sorted(values) + [math.inf] * (n - len(values)), float)
    return None if n == 0 else [float(np.quantile(v, q, method="inverted_cdf")) for q in (0.25, 0.5, 0.75)]


def curve(rec, grid):
    """The length of the last trial ended by each step of `grid` (0 before the first); after a
    successful trial the run holds its length (the run has ended there)."""
    ends = np.cumsum(rec["lengths"] or [0]).astype(float)
    lens = np.array(rec["lengths"] or [0], float)
    i = np.searchsorted(ends, grid, side="right") - 1
    return np.where(i >= 0, lens[np.maximum(i, 0)], 0.0)


def summarise(out, plants, learners, seeds, budget, started, argv):
    """summary.json of every kept run, with provenance; the curves' figures."""
    from . import stats
    from .io import atomic_json
    from .provenance import cpu_model, git_state, now
    s = {"budget": budget, "seeds": list(seeds), "cartpole_success_steps": CARTPOLE_SUCCESS, "plants": {}}
    grid = np.linspace(0, budget, 201)
    for pn in plants:
        p = PLANTS[pn]
        s["plants"][pn] = {"title": p.title, "env_id": p.env_id, "learners": {}}
        for ln in learners:
            recs = [r for r in (_load_run(_run_file(out, pn, ln, sd), budget) for sd in seeds) if r]
            ok = [r for r in recs if r["success"]]
            cur = np.array([curve(r, grid) for r in recs]) if recs else np.zeros((0, grid.size))
            s["plants"][pn]["learners"][ln] = {
                "runs": len(recs), "successes": len(ok), "success": stats.share(len(ok), len(recs)),
                "diverged": sum(bool(r.get("diverged")) for r in recs),
                "steps_to_success_quartiles": _quartiles_censored([r["steps_to_success"] for r in ok], len(recs)),
                "trials_to_success_quartiles": _quartiles_censored([r["trials_to_success"] for r in ok], len(recs)),
                "wall_s_median": float(np.median([r["wall_s"] for r in recs])) if recs else None,
                "cpu_s_median": float(np.median([r["cpu_s"] for r in recs])) if recs else None,
                "cpu_s_total": float(sum(r["cpu_s"] for r in recs)),
                "steps_total": int(sum(r["steps"] for r in recs)),
                "settings": None if ln in OURS else dict(zip(("values", "source"), settings(ln, p))),
                "ours_presets": list(p.ours) if ln in OURS else None,
                "curve": {"steps": grid.tolist(),
                          "quartiles": (np.percentile(cur, [25, 50, 75], axis=0).tolist() if recs else None)}}
    s["complete"] = all(v["runs"] == len(seeds) for p in s["plants"].values() for v in p["learners"].values())
    commit, dirty = git_state()
    s["provenance"] = {"command": " ".join(["dual-learner"] + list(argv)), "git_commit": commit, "git_dirty": dirty,
                       "started": started, "ended": now(), "versions": _versions(learners),
                       "machine": {"cpu": cpu_model(), "cores": os.cpu_count()}}
    atomic_json(os.path.join(out, "summary.json"), s)
    _keep_runs(out, budget)
    plot(s, out)
    return s


def _unpack_kept(out):
    """The runs of OUT/runs.json.gz that OUT/runs/ lacks (a fresh clone of a committed comparison),
    written back, so that a rerun resumes from them too."""
    import gzip
    path = os.path.join(out, "runs.json.gz")
    if not os.path.exists(path):
        return
    from .io import atomic_write_text
    with gzip.open(path, "rt") as f:
        for r in json.load(f):
            p = _run_file(out, r["plant"], r["learner"], r["seed"])
            if _load_run(p, r["budget"]) is None:
                os.makedirs(os.path.dirname(p), exist_ok=True)
                atomic_write_text(p, json.dumps(r, separators=(",", ":")) + "\n")


def _keep_runs(out, budget):
    """runs.json.gz: every kept run of the budget in one file (its trials' lengths, times, success), what a
    results folder commits; OUT/runs/ is the working copy a rerun resumes from."""
    import glob
    import gzip
    runs = sorted((r for f in glob.glob(os.path.join(out, "runs", "*", "*", "seed_*.json"))
                   if (r := _load_run(f, budget))), key=lambda r: (r["plant"], r["learner"], r["seed"]))
    data = (json.dumps(runs, separators=(",", ":"), sort_keys=True) + "\n").encode()
    tmp = os.path.join(out, "runs.json.gz.tmp")
    with open(tmp, "wb") as f:
        f.write(gzip.compress(data, mtime=0))
    os.replace(tmp, os.path.join(out, "runs.json.gz"))


def _versions(learners):
    from importlib.metadata import PackageNotFoundError, version
    out = {}
    for pkg in ["numpy", "numba", "gymnasium", "mujoco"] + (["sbx-rl", "stable-baselines3", "jax", "torch"]
                                                            if set(learners) & set(BASELINES) else []):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


COLOURS = {"combined": "tab:red", "actor_critic": "tab:blue", "ico": "tab:green", "ppo": "tab:purple",
           "sac": "tab:orange"}


def plot(s, out):
    """One figure per plant (the cart-pole's three starts as panels of one): the trial length
    against environment steps, median and quartiles over the seeds."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = {}
    for pn in s["plants"]:
        groups.setdefault(pn.split("_fig")[0], []).append(pn)
    for g, names in groups.items():
        fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 4.3), squeeze=False)
        for ax, pn in zip(axes[0], names):
            p = s["plants"][pn]
            for ln, r in p["learners"].items():
                q = r["curve"]["quartiles"]
                if q is None:
                    continue
                x = np.array(r["curve"]["steps"])
                ax.plot(x, q[1], color=COLOURS[ln], label=f"{TITLES[ln]} ({r['successes']}/{r['runs']})")
                ax.fill_between(x, q[0], q[2], color=COLOURS[ln], alpha=0.15, lw=0)
            ax.set_title(p["title"], fontsize=9)
            ax.set_xlabel("environment steps")
            ax.set_ylabel("trial (episode) length [steps]")
            ax.legend(fontsize=7)
        fig.suptitle(f"median and quartiles over the seeds (successes / runs in the legend);\na run ends at its "
                     f"first successful trial or after {s['budget']} steps", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"curves_{g}.png"), dpi=110)
        plt.close(fig)


def parse_list(text, known, what):
    names = [n.strip() for n in text.split(",") if n.strip()]
    bad = [n for n in names if n not in known]
    if bad or not names:
        raise ValueError(f"--{what} {text!r}: unknown {bad[0] if bad else '(none)'}; known: {', '.join(known)}")
    return names


def run(out, plants, learners, seeds, budget, jobs=1, argv=()):
    """Every (plant, learner, seed) not yet kept, `jobs` at a time; then summary.json."""
    from .provenance import now
    if set(learners) & set(BASELINES):
        try:
            import sbx  # noqa: F401
        except ImportError:
            raise ValueError("PPO and SAC need sbx-rl: pip install 'dual_learner[compare]' (make compare)") from None
    started = now()
    _unpack_kept(out)
    # seed by seed within a learner: an interrupted comparison has the first seeds of every plant
    todo = [(pn, ln, sd) for ln in learners for sd in seeds for pn in plants
            if _load_run(_run_file(out, pn, ln, sd), budget) is None]
    kept = len(plants) * len(learners) * len(seeds) - len(todo)
    print(f"compare: {len(todo)} runs to do, {kept} kept in {out}/runs", flush=True)
    t0 = time.monotonic()

    def done(k, rec):
        res = (f"success at {rec['steps_to_success']} steps, trial {rec['trials_to_success']}" if rec["success"]
               else f"no success in {budget} steps ({len(rec['lengths'])} trials"
               + (", diverged: a command not finite)" if rec["diverged"] else ")"))
        print(f"[{k}/{len(todo)}, {time.monotonic() - t0:.0f} s] {rec['plant']} {rec['learner']} seed {rec['seed']}: "
              f"{res}; {rec['wall_s']:.1f} s", flush=True)
    if jobs == 1:
        for k, t in enumerate(todo, 1):
            done(k, one_run(out, *t, budget))
    else:
        import concurrent.futures as cf
        import multiprocessing as mp
        with cf.ProcessPoolExecutor(jobs, mp_context=mp.get_context("spawn")) as ex:
            futs = [ex.submit(one_run, out, *t, budget) for t in todo]
            try:
                for k, f in enumerate(cf.as_completed(futs), 1):
                    done(k, f.result())
            except BaseException:
                for f in futs:
                    f.cancel()
                raise
    return summarise(out, plants, learners, seeds, budget, started, argv)


def show(s):
    for pn, p in s["plants"].items():
        print(f"== {p['title']} ({s['budget']} steps)")
        for ln, r in p["learners"].items():
            q = r["steps_to_success_quartiles"]
            print(f"  {TITLES[ln]}: {r['successes']}/{r['runs']} succeeded; steps to success "
                  f"{fmt_quartiles(q)}; CPU {r['cpu_s_median']:.1f} s a run" if r["runs"] else f"  {TITLES[ln]}: no runs")


def fmt_quartiles(q):
    """median [q1, q3] of a censored quartile list (inf: beyond the budget)."""
    if q is None:
        return "-"
    f = [("> budget" if math.isinf(v) else f"{v:g}") for v in q]
    return f"{f[1]} [{f[0]}, {f[2]}]"


def main(args, argv):
    try:
        plants = parse_list(args.plants, list(PLANTS), "plants")
        learners = parse_list(args.learners, LEARNERS, "learners")
    except ValueError as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    try:
        s = run(args.out, plants, learners, list(range(args.seeds)), args.budget, args.jobs, argv)
    except ValueError as exc:
        print(f"dual-learner: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while this is said
        import glob
        kept = len(glob.glob(os.path.join(args.out, "runs", "*", "*", "seed_*.json")))
        print(f"compare: interrupted; {kept} runs kept in {args.out}/runs, the same command goes on from them",
              file=sys.stderr)
        return 130
    show(s)
    print(f"wrote {args.out}/summary.json and curves_*.png")
    return 0
