"""What a long silence would hide: numba's first compilation of the kernels (one to three minutes
after an install or an edit, nothing printed by numba itself) said on stderr while it lasts."""
import contextlib
import os
import sys
import threading
import time

QUIET_S = 2.0    # a compilation shorter than this is not mentioned
EVERY_S = 30.0   # while it lasts, a line this often
POLL_S = 0.5
# Wall seconds this process spent compiling under compile_notice: progress estimates leave them
# out (a first run's minutes of compilation are not work that the remaining runs repeat).
_DONE = [0.0]
_NOW = []  # the start of the compilation under way, if any
REPORT_ENV = "DUAL_LEARNER_COMPILE_REPORT"  # a file to write the process's compile seconds into


def compile_seconds():
    """Seconds spent compiling so far in this process (the one under way included)."""
    return _DONE[0] + (time.monotonic() - _NOW[0] if _NOW else 0.0)


def compiling():
    """Whether a compilation is under way."""
    return bool(_NOW)


class _Compiling:
    """numba's "numba:compile" events (fired only when a function is really compiled, not when it
    is loaded from the cache), from any thread; nested events count once."""

    def __init__(self, stream, who):
        self.stream, self.who = stream, who
        self.lock = threading.Lock()
        self.depth = 0
        self.since = None
        self.said = 0
        self.stop = threading.Event()

    # numba.core.event.Listener's interface
    def notify(self, event):
        with self.lock:
            if event.is_start:
                self.depth += 1
                if self.depth == 1:
                    self.since = time.monotonic()
                    _NOW[:] = [self.since]
            else:
                self.depth -= 1
                if self.depth == 0:
                    _DONE[0] += time.monotonic() - self.since
                    _NOW.clear()
                if self.depth == 0 and self.said:
                    self._say(f"compiled in {time.monotonic() - self.since:.0f} s")
                    self.said = 0

    def _say(self, text):
        self.stream.write(f"{self.who}{text}\n")
        self.stream.flush()

    def watch(self):
        while not self.stop.wait(POLL_S):
            with self.lock:
                if not self.depth:
                    continue
                el = time.monotonic() - self.since
                if not self.said and el >= QUIET_S:
                    self._say("compiling the kernels (the first run after an install or an edit of the "
                              "package; one to three minutes; later runs load them from the cache) ...")
                    self.said = 1
                elif self.said and el >= self.said * EVERY_S:
                    self._say(f"... still compiling, {el:.0f} s")
                    self.said += 1


@contextlib.contextmanager
def compile_notice(stream=None, who=""):
    """Within the block, numba's compilations are said on `stream` (stderr) as they last."""
    from numba.core import event
    c = _Compiling(stream or sys.stderr, who)

    class Listener(event.Listener):
        def on_start(self, ev):
            c.notify(ev)

        def on_end(self, ev):
            c.notify(ev)
    listener = Listener()
    event.register("numba:compile", listener)
    t = threading.Thread(target=c.watch, daemon=True, name="compile-notice")
    t.start()
    try:
        yield c
    finally:
        c.stop.set()
        event.unregister("numba:compile", listener)
        if os.environ.get(REPORT_ENV):  # `paper` reads its experiments' compile times from here
            with contextlib.suppress(OSError):
                with open(os.environ[REPORT_ENV], "w") as f:
                    f.write(f"{compile_seconds():.3f}\n")
