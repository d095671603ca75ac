"""The tasks, one folder each: the plant or world, its compiled learning run (the batch engine's
kernels), its simulator role (what its ROS node wraps), its experiments and figures.
docs/DESIGN.md lists what a new task provides.

The registry: each task's name, the `/**` parameter `task`, and the module whose TASK
(tasks.common.Task) says where the task's parts are. The rest of the package reaches a task only
through it. A task from outside the package is named in the environment variable
DUAL_LEARNER_TASKS ("name=module[,name=module]"), read once per process, so that every process
of a graph (the engine's, each node's) finds the same tasks."""
import importlib
import os

BUILTIN = {"cartpole": "dual_learner.tasks.cartpole", "robot": "dual_learner.tasks.robot", "gym": "dual_learner.tasks.gym",
           "double_pole": "dual_learner.tasks.double_pole"}
ENV = "DUAL_LEARNER_TASKS"


def _modules():
    out = dict(BUILTIN)
    for item in filter(None, (s.strip() for s in os.environ.get(ENV, "").split(","))):
        name, sep, module = (s.strip() for s in item.partition("="))
        if not (sep and name and module):
            # Every import of the package reads the registry: a bad entry is one line, not a traceback.
            raise SystemExit(f"{ENV}: {item!r} is not name=module")
        out[name] = module
    return out


MODULES = _modules()
_LOADED = {}


def names():
    """The registered tasks' names, the built-in ones first."""
    return tuple(MODULES)


def get(name):
    """The Task called `name`."""
    task = _LOADED.get(name)
    if task is None:
        if name not in MODULES:
            raise LookupError(f"no task {name!r}; the tasks are {', '.join(MODULES)}")
        try:
            task = importlib.import_module(MODULES[name]).TASK
        except (ImportError, AttributeError) as exc:
            if name in BUILTIN:
                raise
            raise SystemExit(f"{ENV}: task {name!r}: {MODULES[name]} gives no TASK ({exc})") from None
        if task.name != name:
            raise ValueError(f"{MODULES[name]}.TASK is named {task.name!r}, registered as {name!r}")
        _LOADED[name] = task
    return task


def of(cfg):
    """The task an experiment runs (its /**.task)."""
    return get(cfg["mixer"]["task"])


def every():
    return [get(n) for n in MODULES]
