"""The layout the design promises (docs/DESIGN.md): core/ holds the paper's equations and imports
no task, engine, node or ROS module; the nodes import nothing from the engine; the package's rooms
stand in layers, every import running down, and only the registry knows the tasks."""
import ast
import os
import subprocess
import sys

from .conftest import ROOT

PKG = os.path.join(ROOT, "dual_learner")


def _imports(path):
    tree = ast.parse(open(path).read())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            yield node.level, node.module or ""
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield 0, a.name


def test_core_imports_only_the_core_and_simd():
    for name in sorted(os.listdir(os.path.join(PKG, "core"))):
        if not name.endswith(".py"):
            continue
        for level, mod in _imports(os.path.join(PKG, "core", name)):
            if level == 1:
                assert "." not in mod or mod.split(".")[0] in {"actor", "critic", "ico", "learners", "mixer",
                                                               "noise", "td"}, (name, mod)
            elif level >= 2:
                assert mod.split(".")[0] == "simd", (name, mod)
            else:
                assert not mod.startswith(("dual_learner", "rclpy", "pymunk")), (name, mod)


def test_nodes_import_nothing_from_the_engine():
    code = ("import sys\n"
            "import dual_learner.nodes.cartpole_sim, dual_learner.nodes.robot_sim, dual_learner.nodes.ico_learner\n"
            "import dual_learner.nodes.actor_critic, dual_learner.nodes.mixer, dual_learner.nodes.recorder\n"
            "from dual_learner import tasks\n"
            "[tasks.get(t).node_for(e) for t, e in (('cartpole', 'cartpole_sim'), ('robot', 'robot_sim'), "
            "('robot', 'base_bridge'))]\n"
            "print(sorted(m for m in sys.modules if m.startswith('dual_learner.engine')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "[]"


def test_each_task_folder_provides_what_design_lists():
    from dual_learner import tasks
    for task in ("cartpole", "robot"):
        files = set(os.listdir(os.path.join(PKG, "tasks", task)))
        assert {"__init__.py", "sections.py", "kernel.py", "batch.py", "sim.py", "node.py", "experiments.py",
                "plots.py", "commands.py"} <= files, task
        assert files & {"dynamics.py", "world.py"}, task
        t = tasks.get(task)
        for part in ("sections", "sim", "node", "batch", "inputs", "experiments", "plots", "commands"):
            assert getattr(t, part).startswith(f"dual_learner.tasks.{task}."), (task, part)
            assert t.load(part) is not None
        assert t.load("sections").SECTIONS[t.section][0].name == "mode"  # the simulator protocol first


def _module(path):
    rel = os.path.relpath(path, ROOT)[:-3].replace(os.sep, ".")
    return rel.removesuffix(".__init__")


def _room(module):
    """A module's room: a subpackage, a top-level module, the registry, or one of a task folder's
    sides (its engine side; its nodes, which stand above the generic nodes; its subcommands and
    the runs they make through the roles, which stand with the command line)."""
    parts = module.split(".")[1:]
    if not parts:
        return "dual_learner"
    if parts[0] != "tasks":
        return parts[0]
    if len(parts) == 1 or parts[1] == "task":
        return "tasks(registry)"
    if parts[1] == "common":
        return "tasks.common"
    if len(parts) > 2 and parts[2] in ("commands", "runs"):
        return "task(commands)"  # its subcommands and the runs they make through the roles
    return "task(nodes)" if len(parts) > 2 and parts[2].endswith("node") else "task"


# Lowest first; a room imports only rooms of its own layer or below.
LAYERS = [
    {"simd", "param_spec", "slots", "io", "notice", "stats", "tasks(registry)", "paper_experiments", "commands",
     "presets"},
    {"core"},
    {"config"},
    {"packing", "provenance", "plots"},
    {"engine"},
    {"tasks.common"},
    {"task"},
    {"roles"},
    {"nodes"},
    {"task(nodes)"},
    {"sweep_file", "paper", "warm", "report", "launching", "tools", "cli", "gym", "roles_jobs", "compare",
     "dual_learner"},
    {"task(commands)"},
]


def _arrows():
    """(module, imported module) of every import in the package, module-level and deferred."""
    out = []
    for d, _, files in os.walk(PKG):
        for f in files:
            if not f.endswith(".py"):
                continue
            path = os.path.join(d, f)
            mod = _module(path)
            pkg = mod if f == "__init__.py" else mod.rsplit(".", 1)[0]
            for node in ast.walk(ast.parse(open(path).read())):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom):
                    base = node.module or ""
                    if node.level:
                        parts = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                        base = ".".join(parts + ([base] if base else []))
                    # `from . import x`: x may be a module of its own
                    names = [f"{base}.{a.name}" if os.path.exists(os.path.join(ROOT, *base.split("."), a.name + ".py"))
                             or os.path.isdir(os.path.join(ROOT, *base.split("."), a.name)) else base
                             for a in node.names]
                else:
                    continue
                out += [(mod, n) for n in names if n.startswith("dual_learner")]
    return out


def test_every_import_runs_down_the_layers_and_no_rooms_import_each_other():
    layer = {room: i for i, rooms in enumerate(LAYERS) for room in rooms}
    edges = set()
    for mod, name in _arrows():
        a, b = _room(mod), _room(name)
        assert a in layer and b in layer, (mod, name)
        assert layer[b] <= layer[a], f"{mod} imports {name}: {a} stands below {b}"
        if a != b:
            edges.add((a, b))
    # No circle: a pair of rooms of one layer that import each other would be one.
    assert not {(a, b) for a, b in edges if (b, a) in edges}


def test_only_the_registry_and_each_task_folder_name_a_task():
    # The engine, params, the roles, the nodes, the CLI and the tools reach a task only through
    # the registry; a task's folder imports no other task's.
    for mod, name in _arrows():
        here, there = mod.split("."), name.split(".")
        if len(there) > 2 and there[1] == "tasks" and there[2] not in ("task", "common"):
            assert len(here) > 2 and here[1] == "tasks" and here[2] == there[2], f"{mod} imports {name}"


def test_no_step_function_takes_more_than_ten_parameters():
    """The learners' steps take records (core/learners.py): no function of core/, the kernels or
    roles.py takes more than ten parameters or runs over 80 lines (issue 39 had 10 and 2)."""
    import glob
    files = (glob.glob(os.path.join(PKG, "core", "*.py")) + glob.glob(os.path.join(PKG, "tasks", "*", "kernel*.py"))
             + glob.glob(os.path.join(PKG, "tasks", "*", "lane_kernel.py")) + [os.path.join(PKG, "roles.py")])
    many, long_ = [], []
    for path in files:
        for node in ast.walk(ast.parse(open(path).read())):
            if isinstance(node, ast.FunctionDef):
                a = node.args
                n = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) - int(bool(a.args) and a.args[0].arg == "self")
                if n > 10:
                    many.append((os.path.relpath(path, ROOT), node.name, n))
                if node.end_lineno - node.lineno + 1 > 80:
                    long_.append((os.path.relpath(path, ROOT), node.name, node.end_lineno - node.lineno + 1))
    assert len(files) >= 12 and not many and not long_, (many, long_)
