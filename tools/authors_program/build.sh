#!/usr/bin/env bash
# Builds the authors' cart-pole program headless, once per learner:
#   tools/authors_program/build.sh [SOURCE]
# SOURCE: a folder with cart_pole.c, cart_pole.h, NGnet.c and NGnet.h (archive/morimoto/
# pole_balancing_2d/rl_rbf_ico of the public repository Wisienkas/gorobots_edu), or a checkout of
# that repository; without it the repository is cloned. The program's files are not part of this
# package: they are copied into tools/authors_program/build/ (ignored by git), learner.patch makes the
# learner a compile-time -D choice (the program selects it by editing a #define) and adds a
# -Dnormal_draw variant of its unit draw (Box-Muller of two rand() uniforms instead of its sum of
# twelve, built as cart_pole_<learner>_normal: compare.py --program-draw normal), and headless.c
# stands in for its OpenGL window. Its learning code is compiled as it is.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$here/build"
src="${1:-}"
sub=archive/morimoto/pole_balancing_2d/rl_rbf_ico
mkdir -p "$out"
if [ -z "$src" ]; then
  src="$out/gorobots_edu"
  [ -d "$src/.git" ] || git clone --depth 1 https://github.com/Wisienkas/gorobots_edu "$src"
fi
[ -f "$src/cart_pole.c" ] || src="$src/$sub"
for f in cart_pole.c cart_pole.h NGnet.c NGnet.h; do
  [ -f "$src/$f" ] || { echo "build.sh: $src/$f not found" >&2; exit 2; }
  cp "$src/$f" "$out/$f"
done
(cd "$out" && patch --batch -s -p1 < "$here/learner.patch")
for learner in combination acrl ico; do
  # -w: the 2010 program's implicit declarations (time, glut_loop) are warnings in C99.
  # quiet.h compiles printf out (a dozen console lines a step; the learning is the same, bit for
  # bit); the per-step data files go to /dev/null (compare.py sees to that).
  for draw in "" _normal; do
    gcc -std=gnu99 -O2 -w -D"$learner" ${draw:+-Dnormal_draw} -include "$here/quiet.h" \
        -o "$out/cart_pole_$learner$draw" "$out/cart_pole.c" "$out/NGnet.c" "$here/headless.c" -lm
  done
done
echo "built $out/cart_pole_combination, cart_pole_acrl, cart_pole_ico (and each _normal)"
