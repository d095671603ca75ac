"""Writes dual_learner/slots.py, the packed vectors' slot constants, from the schema:
`python -m dual_learner.tools.slots_gen` after a parameter gains, loses or moves a slot
(test_config checks the committed file is current)."""
import os
import sys

from ..config import slot_names

PATH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "slots.py")


TITLES = {"P": "the learners and the mixer", "C": "the cart-pole's plant", "W": "the robot's world"}


def source():
    vectors = slot_names()

    def consts(names):
        return "".join(f"{n} = {i}\n" for i, n in enumerate(names))

    def names(t):
        return "(\n" + "".join(f"    {n!r},\n" for n in t) + ")"
    return ('"""The slots of the kernels\' packed vectors P, C and W (packing.py), one constant each: generated\n'
            'from the schema by `python -m dual_learner.tools.slots_gen`; do not edit."""\n\n'
            + "".join(f"# {v}: {TITLES[v]}\n{consts(ns)}\n" for v, ns in vectors.items())
            + "".join(f"{v}_SLOTS = {names(ns)}\n" for v, ns in vectors.items()))


def main():
    with open(PATH, "w") as f:
        f.write(source())
    print(f"wrote {PATH}", file=sys.stderr)


if __name__ == "__main__":
    main()
