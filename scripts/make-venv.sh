#!/usr/bin/env bash
# Create the project virtualenv .venv with the pinned post-processing packages and
# install postprocess/ (package spdem) into it. pip's own cache (~/.cache/pip) makes
# a second run in a fresh clone fast.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
py=${PYTHON:-python3}
command -v "$py" >/dev/null || "$here/scripts/ensure-debian-packages.sh" python3
if ! "$py" -c "import venv, ensurepip" 2>/dev/null; then
  "$here/scripts/ensure-debian-packages.sh" python3-venv
fi
# Mesa's EGL/OSMesa libraries for headless pictures (pyvista/vtk)
"$here/scripts/ensure-debian-packages.sh" libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libxrender1
[ -x .venv/bin/python ] || "$py" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -r postprocess/requirements.txt
.venv/bin/python -m pip install -q --no-deps -e postprocess
echo "[venv] ready: $(.venv/bin/python --version) in $here/.venv"
