"""numba's compiled kernels are cached per version of the package's sources: an edit of a function
that a cached kernel inlines from another file compiles afresh (numba alone would load the old
code, keyed on the kernel's own file), and an unchanged tree loads what it compiled."""
import os
import shutil
import subprocess
import sys

import pytest

from .conftest import ROOT

CODE = ("from dual_learner import config; from dual_learner.tasks.cartpole.dynamics import pack_plant; "
        "from dual_learner.tasks.cartpole.kernel import initial_velocities; import os; "
        "print(repr(initial_velocities(pack_plant(config.defaults()), 1, 0, 0)), "
        "os.environ['NUMBA_CACHE_DIR'])")


def _run(tree, cache):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(tree), XDG_CACHE_HOME=str(cache))
    r = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, cwd=str(tree), env=env,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    value, folder = r.stdout.rsplit(" ", 1)
    return value, folder.strip()


def test_an_edit_of_an_inlined_function_compiles_afresh(tmp_path):
    tree, cache = tmp_path / "tree", tmp_path / "cache"
    shutil.copytree(os.path.join(ROOT, "dual_learner"), tree / "dual_learner",
                    ignore=shutil.ignore_patterns("__pycache__"))
    before, folder = _run(tree, cache)
    assert folder.startswith(str(cache / "dual_learner" / "numba")) and os.listdir(folder)  # cached there
    assert _run(tree, cache) == (before, folder)  # loaded from the cache
    noise = tree / "dual_learner" / "core" / "noise.py"
    text = noise.read_text()
    assert "    return square_root(-2.0 * log(u1)) * cos_wide(6.283185307179586 * u2)" in text
    noise.write_text(text.replace("    return square_root(-2.0 * log(u1))", "    return 0.5 * square_root(-2.0 * log(u1))"))
    after, folder2 = _run(tree, cache)
    assert folder2 != folder and after != before  # the edited tree's own folder, the edited result
    a, b = eval(before), eval(after)
    assert a[0] * 0.5 == b[0] and a[1] * 0.5 == b[1]


def test_a_compilation_is_said_while_it_lasts(monkeypatch):
    import io

    from numba import njit

    from dual_learner import notice
    monkeypatch.setattr(notice, "QUIET_S", 0.0)
    monkeypatch.setattr(notice, "POLL_S", 0.001)
    out = io.StringIO()

    def slow_to_compile(x):
        s = 0.0
        for i in range(x):
            s += (i % 7) * 0.5 - (i % 3)
        return s
    with notice.compile_notice(out):
        njit(slow_to_compile)(10)
        import time
        deadline = time.monotonic() + 5
        while "compiled in" not in out.getvalue() and time.monotonic() < deadline:
            time.sleep(0.05)
    text = out.getvalue()
    assert "compiling the kernels" in text and "compiled in" in text, text
    quiet = io.StringIO()
    monkeypatch.setattr(notice, "QUIET_S", 60.0)
    with notice.compile_notice(quiet):
        njit(slow_to_compile)(10)  # shorter than QUIET_S: not mentioned
    assert quiet.getvalue() == ""


def test_compile_time_is_counted_and_left_out_of_a_sweeps_estimate(monkeypatch, tmp_path):
    import io

    from numba import njit

    from dual_learner import notice
    from dual_learner.engine.jobs import Progress

    def f(x):
        return x * 2 + 1
    report = tmp_path / "compile_s"
    monkeypatch.setenv(notice.REPORT_ENV, str(report))
    before = notice.compile_seconds()
    with notice.compile_notice(io.StringIO()):
        njit(f)(3)  # a real compilation
    assert notice.compile_seconds() > before and not notice.compiling()
    assert float(report.read_text()) == pytest.approx(notice.compile_seconds(), abs=1e-3)
    # 100 s elapsed, 90 of them compiling, half the runs done: 10 s of work left, not 100.
    clock = {"c": 0.0, "on": False}
    monkeypatch.setattr(notice, "compile_seconds", lambda: clock["c"])
    monkeypatch.setattr(notice, "compiling", lambda: clock["on"])
    out = io.StringIO()
    p = Progress(10, "fig14", stream=out)
    p.t0 -= 100.0
    clock["c"] = 90.0
    p.add(5)
    assert "5/10 runs, 100 s elapsed (90 s of it compiling), ~10 s left" in out.getvalue(), out.getvalue()
    clock["on"], p.last = True, 0.0
    p.add(1)
    assert out.getvalue().splitlines()[-1].endswith(", compiling"), out.getvalue()


def test_the_background_compile_takes_what_later_experiments_need_and_the_cache_lacks(monkeypatch, tmp_path):
    from dual_learner import warm
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    every = ["fig6", "fig7", "fig7_authors_code", "fig9", "fig14", "fig15"]
    # fig6 compiles the four-lane kernel itself: the rest beside it, in the order of first use.
    assert warm.needed(every) == ["cartpole.scalar", "cartpole.rollout", "robot.trials"]
    assert warm.needed(["fig14", "fig15"]) == []  # fig14 compiles the robot's kernels at once
    assert warm.needed(["fig9", "fig7"]) == ["cartpole.lanes"]
    (tmp_path / "robot_0123").mkdir()
    (tmp_path / "robot_0123" / "kernel.rollout_robot-270.py311.nbi").write_bytes(b"")
    assert warm.cached("robot.trials") and not warm.cached("cartpole.lanes")
    assert warm.needed(every) == ["cartpole.scalar", "cartpole.rollout"]  # the robot's are cached
    assert warm.start([]) is None
    from dual_learner.paper import EXPERIMENTS
    used = {n for users in warm.USERS.values() for n in users}
    assert used <= set(EXPERIMENTS) and set(EXPERIMENTS) - used == {"fig13"}  # fig13 draws the arena only


def test_a_part_compiled_in_the_background_is_loaded_not_compiled_again(tmp_path):
    """The part's tiny call leaves the cache entries the experiment itself loads: fig9 after the
    cartpole.rollout part compiles nothing (numba's compile events, in a fresh process)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    subprocess.run([sys.executable, "-m", "dual_learner.warm", "cartpole.rollout"], env=env, check=True, timeout=600)
    code = ("import sys; from numba.core import event; n = []\n"
            "class L(event.Listener):\n"
            "    def on_start(self, ev): n.append(ev)\n"
            "    def on_end(self, ev): pass\n"
            "event.register('numba:compile', L())\n"
            "from dual_learner import cli\n"
            f"cli.main(['fig9', '--config', 'paper', '--out', {str(tmp_path / 'fig9')!r}])\n"
            "print('compilations', len(n))")
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "compilations 0" in r.stdout, r.stdout + r.stderr
