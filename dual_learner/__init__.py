"""dual_learner: the combinatorial learning of Manoonpong, Kolodziejski, Woergoetter and Morimoto
(2013) as a ROS 2 package and a compiled batch engine.

Importing the package picks numba's cache folder (unless NUMBA_CACHE_DIR is set): numba keys a
cached kernel on its own file only, so after an edit of a function it inlines from another file it
would load the old code. The folder is keyed on a hash of all the package's sources, in the user's
cache directory, so that every entry point (the CLI, the nodes, make, a user's script) shares one
compilation of an unchanged tree and an edited tree compiles afresh."""
import os as _os

CACHE_KEEP = 4  # source versions whose kernels are kept


def source_hash(root=None):
    """sha1 of the package's .py files (paths and contents, in sorted order), 12 hex digits."""
    import hashlib
    root = root or _os.path.dirname(_os.path.abspath(__file__))
    h = hashlib.sha1()
    files = sorted(_os.path.relpath(_os.path.join(d, f), root) for d, _, fs in _os.walk(root)
                   for f in fs if f.endswith(".py"))
    for rel in files:
        h.update(rel.encode())
        with open(_os.path.join(root, rel), "rb") as f:
            h.update(f.read())
    return h.hexdigest()[:12]


def numba_cache_dir():
    base = _os.environ.get("XDG_CACHE_HOME") or _os.path.join(_os.path.expanduser("~"), ".cache")
    return _os.path.join(base, "dual_learner", "numba", source_hash())


def _use_numba_cache():
    import sys
    if "NUMBA_CACHE_DIR" in _os.environ:
        return
    path = numba_cache_dir()
    _os.environ["NUMBA_CACHE_DIR"] = path  # read when numba is imported, and by child processes
    if "numba" in sys.modules:  # imported before this package: numba reads config.CACHE_DIR when caching
        sys.modules["numba"].config.CACHE_DIR = path
    try:
        _os.makedirs(path, exist_ok=True)
        _os.utime(path)
        parent = _os.path.dirname(path)
        versions = sorted((_os.path.join(parent, d) for d in _os.listdir(parent)), key=_os.path.getmtime)
        for old in versions[:-CACHE_KEEP]:  # the folders of source versions not used for longest
            import shutil
            shutil.rmtree(old, ignore_errors=True)
    except OSError:
        pass  # an unwritable cache: numba compiles without caching


_use_numba_cache()
