"""Check package.xml's dependency keys against a ros/rosdistro checkout and record what was found
(not a test: test/test_package_xml.py reads the record).

    python scripts/check_rosdep_keys.py ROSDISTRO [--distros jazzy kilted] [--out test/data/rosdep_keys.yaml]

A ROS package's key resolves when a release repository of every distro lists it
(DISTRO/distribution.yaml); a system key when rosdep/base.yaml or rosdep/python.yaml maps it on both
Ubuntu and Debian (an apt package or a pip entry). ROSDISTRO is a clone (its HEAD is recorded)."""
import argparse
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KINDS = ("depend", "build_depend", "exec_depend", "test_depend", "build_export_depend")


def package_keys(path):
    root = ET.parse(path).getroot()
    return {e.text.strip(): e.tag for kind in KINDS for e in root.findall(kind)}


def released(rosdistro, distro):
    with open(os.path.join(rosdistro, distro, "distribution.yaml")) as f:
        doc = yaml.safe_load(f)
    out = set()
    for name, repo in doc["repositories"].items():
        rel = repo.get("release")
        if rel:
            out.update(rel.get("packages", [name]))
    return out


def system_rule(rosdistro, key):
    for name in ("base.yaml", "python.yaml"):
        with open(os.path.join(rosdistro, "rosdep", name)) as f:
            doc = yaml.safe_load(f)
        if key in doc:
            return name, doc[key]
    return None, None


def _resolves(rule, os_name):
    r = (rule or {}).get(os_name)
    if isinstance(r, dict) and "*" in r:
        r = r["*"]
    return bool(r)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rosdistro")
    ap.add_argument("--distros", nargs="+", default=["jazzy", "kilted"])
    ap.add_argument("--out", default=os.path.join(ROOT, "test", "data", "rosdep_keys.yaml"))
    a = ap.parse_args()
    commit = subprocess.run(["git", "-C", a.rosdistro, "rev-parse", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or None
    rel = {d: released(a.rosdistro, d) for d in a.distros}
    keys, bad = {}, []
    for key, tag in sorted(package_keys(os.path.join(ROOT, "package.xml")).items()):
        where, rule = system_rule(a.rosdistro, key)
        if where:
            entry = {"source": f"rosdep/{where}", "ubuntu": _resolves(rule, "ubuntu"),
                     "debian": _resolves(rule, "debian")}
            ok = entry["ubuntu"] and entry["debian"]
        else:
            entry = {"source": "distribution.yaml", **{d: key in rel[d] for d in a.distros}}
            ok = all(entry[d] for d in a.distros)
        keys[key] = entry
        if not ok:
            bad.append(key)
        print(f"{key} ({tag}): {entry}")
    with open(a.out, "w") as f:
        f.write("# package.xml's rosdep keys as scripts/check_rosdep_keys.py found them in ros/rosdistro\n")
        yaml.safe_dump({"rosdistro_commit": commit, "distros": a.distros, "keys": keys}, f, sort_keys=False)
    if bad:
        print(f"no key on Ubuntu and Debian (or not released in {', '.join(a.distros)}): {', '.join(bad)}")
        sys.exit(1)


if __name__ == "__main__":
    main()
