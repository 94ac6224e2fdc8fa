#!/usr/bin/env bash
# Side-by-side comparison of flexrobot with Pinocchio, Drake and Exudyn: one command, one run, one
# machine. From the repository root (or anywhere):
#
#   bash bench/compare/run.sh                 # everything (~25 min on 2 idle cores): writes bench/compare/results/*
#                                             # and prints the tables of BENCHMARKS.md
#   bash bench/compare/run.sh --write         # ... and rewrites the generated section of BENCHMARKS.md
#   SMOKE=1 bash bench/compare/run.sh         # a quick check that every side runs (~1 min after the installs;
#                                             # no criterion, no C++ build; results go to a temp dir)
#
# What it does, in order:
#   1. a venv at ${VENV:-target/peers-venv-py3.12} with the pinned peers of requirements.txt (pip; nothing system-wide);
#   2. cargo build --release of the `flexrobot` command;
#   3. our criterion benches: flexlink `hub_dynamics`, chain `linearize` when that bench exists, chain `dynamics`
#      (rig, elbow-roll arm, UR5: ID, M, FD); the report picks up every target/criterion/**/new/estimates.json
#      written in this run, so a new bench appears without editing this script;
#   4. Pinocchio in C++ (rnea_timing.cpp against the wheel's libpinocchio; rnea, crba, aba, computeABADerivatives);
#   5. rigid_peers.py: accuracy of ours vs Pinocchio vs Drake at the ten reference states, [A B] of Pinocchio vs
#      Drake, Python-binding timings of both;
#   6. spinup_exudyn.py: the Kane-Ryan-Banerjee spin-up in flexrobot (2/4/8 modes) and Exudyn (ANCF cables);
#   7. two_link_exudyn.py: the two-link arm (robots/two_link_arm*.urdf) in flexrobot (the loaded basis at 1-8
#      modes, the clamped-free one at 1-16, four integrators) and Exudyn (ANCF cables, geometrically exact 3-D
#      beams), ~17 min on 2 idle cores; writes
#      results/two_link.json and results/two_link_exudyn_reference.csv (TWO_LINK=0 skips it and keeps them);
#   8. report.py: machine, versions, the tables (markdown on stdout), results/summary.json.
# Environment: VENV, PYTHON (the interpreter that makes the venv, default python3.12, else python3), OMEGAS (spin-up rates,
# default "4 6"), REPEAT (default 3), SMOKE, CRITERION=0 to reuse the last criterion results, TWO_LINK=0 to reuse
# the last two-link results, TWO_LINK_ARGS (extra options of two_link_exudyn.py, e.g. "--beam-attr basis=NAME").
set -euo pipefail
export PYTHONDONTWRITEBYTECODE=1   # no __pycache__ in bench/compare
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
cd "$REPO"
# drake 1.52+ has no CPython 3.11 wheels: make the venv with python3.12 where there is one
if [[ -z "${PYTHON:-}" ]]; then
  for c in python3.12 $(ls -d "$(pyenv root 2>/dev/null || echo /nonexistent)"/versions/3.12*/bin/python3.12 2>/dev/null) python3; do
    if "$c" -c 'import sys; assert sys.version_info >= (3, 12)' 2>/dev/null || [[ "$c" == python3 ]]; then PYTHON="$c"; break; fi
  done
fi
VENV="${VENV:-$REPO/target/peers-venv-py$("$PYTHON" -c 'import sys; print("%d.%d" % sys.version_info[:2])')}"
REPEAT="${REPEAT:-3}"
OMEGAS="${OMEGAS:-4 6}"
SMOKE="${SMOKE:-}"
WRITE=""
[[ "${1:-}" == "--write" ]] && WRITE="--write $REPO/BENCHMARKS.md"
if [[ -n "$SMOKE" ]]; then RESULTS="$(mktemp -d)"; else RESULTS="$HERE/results"; fi
mkdir -p "$RESULTS"
STARTED="$(date +%s)"
SINCE="$STARTED"   # the report takes the criterion results written after this time

echo "== 1. peers venv ($VENV)"
[[ -x "$VENV/bin/python" ]] || "$PYTHON" -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-warn-script-location \
  -r "$HERE/requirements.txt"
PY="$VENV/bin/python"
"$PY" "$HERE/report.py" --results "$RESULTS" --snapshot   # machine, compilers, load at the start

echo "== 2. cargo build --release (flexrobot)"
cargo build --release --quiet -p flexrobot --bin flexrobot
TARGET_DIR="$(cargo metadata --format-version 1 --no-deps | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
EXE="$TARGET_DIR/release/flexrobot"

[[ "${CRITERION:-1}" == 0 ]] && SINCE=0
if [[ -z "$SMOKE" && "${CRITERION:-1}" != 0 ]]; then
  echo "== 3. criterion benches"
  # chain's dynamics (and linearize) last, right before the Pinocchio C++ driver they are compared with
  cargo bench --quiet -p flexlink --bench hub_dynamics 2>&1 | grep -E '^[a-z_0-9]+/|time:' || true
  if [[ -f chain/benches/linearize.rs ]]; then
    cargo bench --quiet -p flexrobot-chain --bench linearize 2>&1 | grep -E '^[a-z_0-9]+/|time:' || true
  fi
  cargo bench --quiet -p flexrobot-chain --bench dynamics 2>&1 | grep -E '^[a-z_0-9]+/|time:' || true
fi

CPP_OUT="${OUT:-/tmp/flexrobot-pinocchio-bench}"
if [[ -z "$SMOKE" ]]; then
  echo "== 4. Pinocchio C++ (rnea_timing.cpp, wheel variant)"
  if [[ -x "$CPP_OUT/rnea_timing_wheel" && "$CPP_OUT/rnea_timing_wheel" -nt "$HERE/rnea_timing.cpp" ]]; then
    RUN_ONLY=1 PYTHON="$PY" VARIANTS=wheel REPEAT="$REPEAT" OUT="$CPP_OUT" bash "$HERE/build_rnea_timing.sh" \
      | tee "$RESULTS/pinocchio_cpp.txt"
  else
    PYTHON="$PY" VARIANTS=wheel REPEAT="$REPEAT" OUT="$CPP_OUT" bash "$HERE/build_rnea_timing.sh" \
      | tee "$RESULTS/pinocchio_cpp.txt"
  fi
fi

echo "== 5. rigid limit: flexrobot vs Pinocchio vs Drake"
"$PY" "$HERE/rigid_peers.py" --flexrobot "$EXE" --out "$RESULTS/rigid.json" --repeat "$REPEAT" ${SMOKE:+--smoke}

echo "== 6. flexible: the KRB spin-up, flexrobot vs Exudyn"
for w in $OMEGAS; do
  "$PY" -W ignore::DeprecationWarning "$HERE/spinup_exudyn.py" --flexrobot "$EXE" --omega "$w" \
    --out "$RESULTS/spinup_omega$w.json" --repeat "$REPEAT" ${SMOKE:+--smoke}
done

if [[ "${TWO_LINK:-1}" != 0 ]]; then
  echo "== 7. flexible, two links: flexrobot vs Exudyn"
  # shellcheck disable=SC2086
  "$PY" -W ignore::DeprecationWarning "$HERE/two_link_exudyn.py" --flexrobot "$EXE" --out "$RESULTS/two_link.json" \
    --repeat "$REPEAT" ${SMOKE:+--smoke} ${TWO_LINK_ARGS:-}
fi

echo "== 8. report"
"$PY" "$HERE/report.py" --results "$RESULTS" --criterion "$TARGET_DIR/criterion" --since "$SINCE" $WRITE
[[ -n "$SMOKE" ]] && rm -rf "$RESULTS"
echo "== done in $(( $(date +%s) - STARTED )) s"
