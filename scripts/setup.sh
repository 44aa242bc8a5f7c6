#!/usr/bin/env bash
# Create ./.venv with Python >= 3.12 and install the project into it.
#   scripts/setup.sh          the env suite (astribot-gym) and the LeRobot plugin (lerobot_policy_duocore)
#   scripts/setup.sh --test   ... plus the test extras and Ray (the benchmark's cluster backend is tested)
# Python: python3.12 on PATH, else pyenv's 3.12, else any Python >= 3.13; override with PYTHON=/path/to/python.
set -euo pipefail
cd "$(dirname "$0")/.."

with_tests=0
for arg in "$@"; do
  case "$arg" in
    --test) with_tests=1 ;;
    *) echo "usage: scripts/setup.sh [--test]" >&2; exit 2 ;;
  esac
done

is_py312() { "$1" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 12) else 1)' >/dev/null 2>&1; }

find_python() {
  if [ -n "${PYTHON:-}" ]; then
    is_py312 "$PYTHON" && { echo "$PYTHON"; return 0; }
    echo "PYTHON=$PYTHON is not a working Python >= 3.12" >&2; return 1
  fi
  # Prefer 3.12 (what LeRobot 0.6 is tested with): on PATH, then pyenv's; then any newer Python.
  if command -v python3.12 >/dev/null 2>&1 && is_py312 python3.12; then command -v python3.12; return 0; fi
  local root="" version
  if command -v pyenv >/dev/null 2>&1; then root="$(pyenv root)"; fi
  for pattern in '^3\.12(\.[0-9]+)?$' '^3\.(1[3-9])(\.[0-9]+)?$'; do
    if [ -n "$root" ]; then
      for version in $(pyenv versions --bare 2>/dev/null | grep -E "$pattern" | sort -t. -k2,2nr -k3,3nr); do
        if is_py312 "$root/versions/$version/bin/python"; then echo "$root/versions/$version/bin/python"; return 0; fi
      done
    fi
  done
  for candidate in python3.13 python3.14 python3; do
    if command -v "$candidate" >/dev/null 2>&1 && is_py312 "$candidate"; then command -v "$candidate"; return 0; fi
  done
  return 1
}

if ! python_bin="$(find_python)"; then
  cat >&2 <<'MSG'
No Python >= 3.12 found (LeRobot 0.6 needs it). Install one, e.g.
  sudo apt-get install python3.12 python3.12-venv      (Debian/Ubuntu with 3.12 packages)
  pyenv install 3.12                                    (pyenv)
  uv python install 3.12                                (uv)
then rerun, or point PYTHON=/path/to/python3.12 at it.
MSG
  exit 1
fi

if [ -x .venv/bin/python ] && ! is_py312 .venv/bin/python; then
  echo "replacing .venv: it was made with $(.venv/bin/python --version 2>&1)"; rm -rf .venv
fi
[ -x .venv/bin/python ] || { echo "creating .venv with $("$python_bin" --version 2>&1) ($python_bin)"; "$python_bin" -m venv .venv; }

.venv/bin/python -m pip install --quiet --upgrade pip
# LeRobot 0.6 pins torch < 2.12: pip then installs a CUDA build of torch (several GB, a few minutes).
if [ "$with_tests" = 1 ]; then
  .venv/bin/python -m pip install --quiet -e ".[test,ray]" -e "./lerobot_duocore[test]"
else
  .venv/bin/python -m pip install --quiet -e . -e ./lerobot_duocore
fi
echo "ready: $(.venv/bin/python --version) in .venv"
