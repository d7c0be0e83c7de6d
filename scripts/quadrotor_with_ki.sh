#!/usr/bin/env bash
# The whole default quadrotor section (a quadrotor section is a whole file) with the
# controller's integral term on, to stdout: without it a steady wind pushes the vehicle off its
# reference. Used by the plant study, the mismatch soak and the wind study.
set -euo pipefail
"$1" config | /usr/bin/python3 -c '
import sys
t = sys.stdin.read()
q = t[t.index("quadrotor:"):t.index("\nsensor:") + 1]
assert "    ki_acc: 0\n" in q
sys.stdout.write(q.replace("    ki_acc: 0\n", "    ki_acc: 2\n"))'
