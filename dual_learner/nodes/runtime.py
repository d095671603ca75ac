"""main() of every executable: the executor, the spin loop, and leaving cleanly on SIGINT and
SIGTERM (the save hook first, a watchdog should the middleware hang)."""
import faulthandler
import os
import signal
import sys
import threading
import time

import rclpy
import rclpy.duration
import rclpy.executors
from rclpy.signals import SignalHandlerOptions

from ..config import ConfigError
from . import EARLY_STOP, EXECUTORS, executor_kind
from .parameters import ParamError, load_node_config, ros_names


def make_executor(ctx, kind=None):
    """The executor a node spins: rclpy's EventsExecutor by default (its wait and dispatch run in
    C++; the lockstep graph's rate is set by per-message overhead, and this one carries the graph
    past a bare chain on the default executor), or the SingleThreadedExecutor with
    DUAL_LEARNER_EXECUTOR=single (or where rclpy has no EventsExecutor)."""
    kind = kind or executor_kind()
    if kind not in EXECUTORS:
        raise ParamError(f"DUAL_LEARNER_EXECUTOR={kind!r}: expected one of {', '.join(EXECUTORS)}")
    if kind == "events":
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:
            kind = "single"
        else:
            return EventsExecutor(context=ctx)
    return rclpy.executors.SingleThreadedExecutor(context=ctx)


def run_node(factory, args=None):
    """main() of every executable: a one-line reason and exit status 2 on bad parameters; SIGINT
    and SIGTERM only ask the spin loop to stop (the context is never shut down under a running
    callback), then the node's save hook runs and the process exits 0."""
    args = sys.argv if args is None else args
    prog = os.path.splitext(os.path.basename(args[0]))[0]  # "mixer" also when run as a module's mixer.py
    stop = []

    def ask_stop(*_):
        if not stop:
            # The last resort, a C thread that needs no GIL: should the main thread hang in C++
            # while holding it (so that the watchdog thread below cannot run either), dump every
            # thread's stack and leave, with status 1.
            faulthandler.dump_traceback_later(LEAVE_BOUND_S + 10.0, exit=True)
        stop.append(True)
    signal.signal(signal.SIGINT, ask_stop)
    signal.signal(signal.SIGTERM, ask_stop)
    if EARLY_STOP:
        return 0
    section = getattr(factory, "section", None)
    if section:
        # The files are read before rcl reads them: a missing or broken one is one line (rcl's
        # own refusal is an RCLError traceback).
        ns, name = ros_names(args)
        try:
            load_node_config(args, section, ns or "/", name or section)
        except ConfigError as exc:
            print(f"{prog}: error: {exc}", file=sys.stderr, flush=True)
            return 2
    try:
        init = rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rcl refused the ROS arguments (RCLError)
        reason = " ".join(str(exc).split())
        print(f"{prog}: error: the ROS arguments were refused: {reason}", file=sys.stderr, flush=True)
        return 2
    with init:
        ctx = rclpy.get_default_context()
        try:
            executor = make_executor(ctx)
            node = factory(args)
        except ParamError as exc:
            print(f"{prog}: error: {exc}", file=sys.stderr, flush=True)
            return 2
        executor.add_node(node)
        save = _once(getattr(node, "on_shutdown", lambda: None))
        # rclpy's SingleThreadedExecutor makes a timer for each timed wait (about 11 us, every
        # message): it waits untimed here, woken on a signal by a guard condition the watchdog
        # thread triggers. The EventsExecutor's timed wait is C++ and costs nothing extra.
        wake = None
        if isinstance(executor, rclpy.executors.SingleThreadedExecutor):
            wake = node.create_guard_condition(lambda: None)
        _arm_watchdog(save, wake)
        timeout = 0.1 if wake is None else None
        try:
            while not stop and ctx.ok() and getattr(node, "leave_with", None) is None:
                executor.spin_once(timeout_sec=timeout)
        except SystemExit as exc:
            node.leave_with = exc.code or 0
        except rclpy.executors.ExternalShutdownException:
            pass
        finally:
            code = getattr(node, "leave_with", None)
            if stop or code is not None:
                # A GIL-free bound on the save hook and the exit itself (see ask_stop).
                faulthandler.dump_traceback_later(LEAVE_BOUND_S + 10.0, exit=True)
            save()
            if stop or code is not None:
                leave_now(code or 0)
            teardown(executor, node)  # the context was shut down from outside (in-process use)
    return getattr(node, "leave_with", None) or 0


def leave_now(code=0):
    """After a signal or at a run's end, with everything written: exit without tearing the
    middleware down.
    The EventsExecutor hands the middleware a listener callback per subscription; unregistering
    or destroying those while messages still arrive (a signal comes mid-run, the other nodes
    still publish) runs into rmw_fastrtps' unsynchronised listener teardown: a lock-order
    inversion between its on_new_message mutex and Fast DDS's reader lock (a hang in C++ that
    holds the GIL, seen here in 1 of 20 SIGINT cases under load; rmw_fastrtps#646 and #890), or
    a callback into a freed subscription (a SIGSEGV in destroy_node). At a run's end the other
    nodes are still publishing their last messages, and the teardown hung there too (a simulator
    whose log ends at "run ended", in CI). The process's exit frees everything at once; the other
    nodes see this one's endpoints go with its lease."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


ACK_SLICE_S = 0.05


def wait_acked(publishers, seconds):
    """Wait up to `seconds` for every subscriber to acknowledge what each publisher sent: True if
    all did. rclpy's wait_for_all_acked holds the GIL for its whole wait (a 1-ms Python thread
    ticked once during a 2-s wait here), so no watchdog thread could run while a middleware wait
    hangs; waiting in slices of ACK_SLICE_S lets them run in between."""
    deadline = time.monotonic() + seconds
    pending, slice_ = list(publishers), rclpy.duration.Duration(seconds=ACK_SLICE_S)
    while pending:
        pending = [p for p in pending if not p.wait_for_all_acked(slice_)]
        if pending and time.monotonic() >= deadline:
            return False
    return True


def teardown(executor, node):
    """At the run's end (no message in flight): the executor first, then the node (the context goes
    after, with rclpy.init's block). The EventsExecutor's remove_node only schedules the removal
    of the node's callbacks for its next spin: destroying the node before its shutdown() would
    free what the middleware's listeners still point to. shutdown() stops the queue, waits for a
    running callback, and unregisters every callback and timer before it returns."""
    executor.shutdown()
    node.destroy_node()


def _once(fn):
    """fn, run at most once whichever thread calls first."""
    lock, done = threading.Lock(), []

    def run():
        with lock:
            if not done:
                done.append(True)
                fn()
    return run


LEAVE_BOUND_S = 10.0  # after SIGINT/SIGTERM, the longest a node may take to leave


def _arm_watchdog(save, wake=None):
    """A node leaves within LEAVE_BOUND_S of SIGINT or SIGTERM even if the middleware's wait or
    teardown hangs: a thread, woken by the signal itself (Python's wakeup fd is written by the C
    handler, while the main thread may be blocked in C++), waits out the bound, runs the save
    hook if the main thread has not, prints where the main thread is, and exits 0. Meanwhile it
    triggers `wake` (a guard condition of an untimed wait) every 50 ms, so that the spin loop
    returns to see the signal's flag (once is not enough: the flag may be set just after the
    loop looked)."""
    r, w = os.pipe()
    os.set_blocking(w, False)
    signal.set_wakeup_fd(w)

    def watch():
        os.read(r, 1)
        deadline = time.monotonic() + LEAVE_BOUND_S
        while wake is not None and time.monotonic() < deadline:
            try:
                wake.trigger()
            except Exception:  # the node is gone: nothing left to wake
                break
            time.sleep(0.05)
        time.sleep(max(0.0, deadline - time.monotonic()))
        save()
        print(f"{os.path.basename(sys.argv[0])}: did not leave within {LEAVE_BOUND_S:.0f} s of the signal; "
              "leaving now. Where it was:", file=sys.stderr, flush=True)
        faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
        os._exit(0)
    threading.Thread(target=watch, daemon=True, name="leave-watchdog").start()
