"""Files written all or nothing (a temporary file in the same folder, then a rename), for the
nodes and the batch engine alike: a crash never leaves a half-written weights or results file."""
import json
import os
import tempfile

import numpy as np

# mkstemp creates 0600 files; a results file gets the mode any new file of this user would.
_UMASK = os.umask(0)
os.umask(_UMASK)


def _atomic(path, mode, write):
    """Write through a temporary file in the same folder, then rename: all or nothing. The
    temporary file is hidden and ends in .tmp, so that no glob for the results (`*.npz`, a
    reader of kept chunks) sees one half-written."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as f:
            write(f)
            os.fchmod(f.fileno(), 0o666 & ~_UMASK)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_save(path, **arrays):
    _atomic(path, "wb", lambda f: np.savez_compressed(f, **arrays))


def atomic_write_text(path, text):
    _atomic(path, "w", lambda f: f.write(text))


def atomic_json(path, obj):
    atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")
