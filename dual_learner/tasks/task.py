"""The Task record, by which the registry (tasks/__init__.py) finds a task's parts, and the learner
variants every task runs. Plain Python: reading the registry imports neither numba nor ROS."""
import importlib
from dataclasses import dataclass, field

# The learner variants of every task: each learner's switches, set explicitly, so that a file that
# switches a learner off still gives the three learners their own runs. A learner alone has
# nothing to combine: its runs are the same whatever /**.combination says.
LEARNERS = {
    "combined": {"/**.use_ico": True, "/**.use_rl": True},
    "actor_critic": {"/**.use_ico": False, "/**.use_rl": True, "/**.combination": "parallel"},
    "ico": {"/**.use_ico": True, "/**.use_rl": False, "/**.combination": "parallel"},
}


def learner_cfg(cfg, learner):
    """cfg with one learner variant's switches (LEARNERS)."""
    return cfg.with_overrides(LEARNERS[learner])


@dataclass(frozen=True)
class Task:
    """Where a task's parts are, as "module" or "module:name" strings, loaded when first used (so
    that reading the registry imports neither the kernels nor ROS). Its folder's __init__.py
    defines one as TASK; the registry (tasks/__init__.py) lists it."""
    name: str
    section: str          # its simulator's parameter section, also the simulator node's name
    sections: str         # a module with SECTIONS (its parameter sections), LIVE and check(cfg)
    sim: str              # its simulator role: a class taking the Config
    node: str             # its simulator node: a nodes.sim_node.SimNode subclass
    batch: str            # a module with sweep_job(cfg, inits, runs, chunk, label, chunk_dir) -> engine Job
    inputs: str           # input_scales(cfg, raw) -> the divisors of a learner's inputs
    experiments: str      # a module with its experiments (the paper's figures) and, for sweeps, SWEEP
                          # (a sweep_file.SweepSummary; without one, the plain summary)
    weights: tuple        # names of the final weights a run gives (rho ..., w ...)
    plots: str = ""       # a module with its figures
    chunk: int = 25       # runs per chunk of a sweep: a few seconds of one core
    runs: int = 5         # a sweep file's runs per learner and point when it names none
    executable: str = ""  # its installed simulator executable; empty: `task_sim <name>`
    add_bases: bool = False  # its kernel runs actor_critic.add_bases
    nodes: dict = field(default_factory=dict)  # its other nodes: executable -> "module:name"
    commands: str = ""    # a light module with COMMANDS (dual_learner.commands.Command) and show(name, summary)
    env: str = ""         # its Gymnasium environment: a gymnasium.Env taking the Config ("module:Class")
    env_id: str = ""      # and its id in Gymnasium's registry (dual_learner.gym registers it)

    def load(self, part):
        """One of its parts (a field's name), imported."""
        return _resolve(getattr(self, part))

    def node_for(self, executable):
        """Its node (a class or factory that run_node takes) for one of its executables."""
        return _resolve(self.nodes[executable]) if executable in self.nodes else self.load("node")

    def make_sim(self, cfg):
        return self.load("sim")(cfg)

    def input_scales(self, cfg, raw):
        return self.load("inputs")(cfg, raw)


def _resolve(ref):
    module, _, attr = ref.partition(":")
    mod = importlib.import_module(module)
    return getattr(mod, attr) if attr else mod
