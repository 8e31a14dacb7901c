#!/usr/bin/env bash
# Rebuilds the pystokes reference velocities (needs PyPI; pystokes builds
# from source in about two minutes). The tests only read the CSV files.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
top="$(cd "$here/../.." && pwd)"
if [ ! -x "$top/.venv-pystokes/bin/python" ]; then
  python3 -m venv "$top/.venv-pystokes"
  "$top/.venv-pystokes/bin/pip" install numpy cython
  "$top/.venv-pystokes/bin/pip" install pystokes==2.3.2
fi
"$top/.venv-pystokes/bin/python" "$here/make_reference.py"
