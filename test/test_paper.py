"""The whole paper in one command (here two quick experiments), its generated report, and a rerun
that finds an untouched folder equal and names what was changed in a tampered one."""
import json
import os
import re
import subprocess
import sys

import pytest

from .conftest import ROOT


def _cli(*args, timeout=900):
    return subprocess.run([sys.executable, "-m", "dual_learner.cli", *args], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def test_two_quick_experiments_give_a_report_and_rerun_checks_them(tmp_path):
    out = tmp_path / "paper"
    r = _cli("paper", "--scale", "quick", "--only", "fig9,fig12", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "[1/2] fig9:" in r.stderr and "[2/2] fig12:" in r.stderr
    md = (out / "report.md").read_text()
    assert "## Figs. 9-11" in md and "## Fig. 12" in md and "**reproduced**" in md
    assert "Sec. 5.1, Fig. 9: with both parts of the converged weights the pole is balanced" in md
    assert "Command: `dual-learner fig9 --config paper --out" in md
    page = (out / "report.html").read_text()
    assert page.count("src='data:image/png;base64,") == 2
    assert not re.search(r"(src|href)=['\"](?!data:)", page)  # nothing outside the file
    for name in ("fig9", "fig12"):
        assert (out / name / "params.yaml").exists() and json.loads((out / name / "summary.json").read_text())["provenance"]
        assert json.loads((out / name / "done.json").read_text())["compile_seconds"] >= 0  # left out of estimates
    # A second run keeps what is done.
    r = _cli("paper", "--scale", "quick", "--only", "fig9,fig12", "--out", str(out))
    assert r.returncode == 0 and "fig9: kept from an earlier run" in r.stderr and "fig12: kept" in r.stderr
    # rerun: equal as it is; a tampered entry is named.
    r = _cli("rerun", str(out / "fig12"))
    assert r.returncode == 0 and "equal:" in r.stdout, r.stdout + r.stderr
    doc = json.loads((out / "fig12" / "summary.json").read_text())
    doc["orders"]["rl_first_ico_after"]["trials"] += 1
    (out / "fig12" / "summary.json").write_text(json.dumps(doc))
    r = _cli("rerun", str(out / "fig12"))
    assert r.returncode == 1 and "orders.rl_first_ico_after.trials" in r.stdout, r.stdout


def test_bad_paper_arguments_are_one_line(tmp_path):
    for args, words in ((["--only", "fig6,fig99", "--out", str(tmp_path / "p")], "fig99 is not an experiment"),
                        (["--out", "/proc/dual_learner_paper"], "/proc takes no new files")):
        r = _cli("paper", *args)
        lines = r.stderr.strip().splitlines()
        assert r.returncode == 2 and len(lines) == 1 and words in lines[0], r.stderr
    r = _cli("paper", "--scale", "huge", "--out", str(tmp_path / "p"))
    assert r.returncode == 2 and "invalid choice: 'huge'" in r.stderr
    assert not os.path.exists(tmp_path / "p")


CTRL_C_AT_SPAWN = """
import json, os, signal, subprocess, sys
from dual_learner import paper
# The experiment stands in: it leaves with 130 on Ctrl-C, else sleeps a minute.
paper.CHILD = "import os, signal, time; signal.signal(signal.SIGINT, lambda *_: os._exit(130)); print(flush=True); time.sleep(60)"
made = []
real = subprocess.Popen
def popen(*a, **k):
    p = real(*a, stdout=subprocess.PIPE, **k)
    made.append(p)
    os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C just as the child is made, before _child holds it
    return p
paper.subprocess.Popen = popen
try:
    paper._child([])
    out = "returned"
except KeyboardInterrupt:
    out = "interrupted"
child = made[0]
try:
    child.wait(timeout=40)
except subprocess.TimeoutExpired:
    child.kill()
print(json.dumps({"out": out, "child": child.returncode}))
"""


# The same Ctrl-C delivered to another thread of the command (one started before the child, as
# the background compile's is): Python raises it in the main thread, inside Popen.
OTHER_THREAD = CTRL_C_AT_SPAWN.replace(
    "    os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C just as the child is made, before _child holds it\n",
    "    go.set(); gone.wait(5)\n").replace("paper.subprocess.Popen = popen\n", """paper.subprocess.Popen = popen
import threading
go, gone = threading.Event(), threading.Event()
def other():  # started with Ctrl-C unblocked, so the kernel may deliver it here
    go.wait(); signal.pthread_kill(threading.get_ident(), signal.SIGINT); gone.set()
threading.Thread(target=other, daemon=True).start()
""")


@pytest.mark.parametrize("script", [CTRL_C_AT_SPAWN, OTHER_THREAD], ids=["this_thread", "another_thread"])
def test_a_ctrl_c_as_an_experiment_starts_reaches_it(script):
    # The window between the fork and _child's handle on the child: the Ctrl-C is held back (or,
    # delivered to another thread, noted) until the handle is there, then passed on, and the
    # experiment leaves with it.
    assert script.count("popen") >= 2
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout.strip().splitlines()[-1]) == {"out": "interrupted", "child": 130}, r.stderr
    assert "Traceback" not in r.stderr and "Exception ignored" not in r.stderr, r.stderr


@pytest.mark.parametrize("after_s", [0.1, 0.2, 0.3, 0.45, 0.6, 0.9, 1.2, 1.5])
def test_a_second_ctrl_c_while_the_first_is_said_is_no_traceback(tmp_path, after_s):
    """A terminal's Ctrl-C reaches `paper` and its experiment's process at once, and `paper` passed
    it on at once: the experiment had two. The second came while the first was being said (in the
    imports before what is kept is counted) and was a traceback (a cold CI run); a first one inside
    numpy's import left it half loaded, and counting what is kept failed on importing it again."""
    import signal
    import time

    from dual_learner.paper import CHILD
    p = subprocess.Popen([sys.executable, "-c", CHILD, "fig6", "--config", "paper", "--grid", "9", "13", "--runs", "3",
                          "--out", str(tmp_path / "fig6")], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    time.sleep(after_s)  # a moment of its start-up (imports and the kernels' load), not a wait for a condition
    p.send_signal(signal.SIGINT)
    time.sleep(0.002)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130 and "Traceback" not in err, err[-3000:]
    assert not err.strip() or err.strip().splitlines()[-1].startswith("interrupted: "), err[-1500:]


def test_ctrl_c_keeps_the_finished_experiments_and_a_rerun_goes_on(tmp_path):
    import signal
    import time
    out = tmp_path / "paper"
    # A terminal's Ctrl-C reaches the whole process group: the command and its experiment's process.
    p = subprocess.Popen([sys.executable, "-m", "dual_learner.cli", "paper", "--only", "fig9,fig6", "--out", str(out)],
                         cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 600
    while not (out / "fig9" / "done.json").exists() and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.2)
    assert p.poll() is None, "the command ended before fig9 was done"
    os.killpg(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert err.strip().splitlines()[-1] == (f"interrupted: 1 finished experiments kept in {out}; rerun the same "
                                            "command to resume"), err[-1500:]
    assert "Traceback" not in err and not (out / "report.md").exists()
    r = _cli("paper", "--only", "fig9", "--out", str(out))
    assert r.returncode == 0 and "fig9: kept from an earlier run" in r.stderr, r.stderr
