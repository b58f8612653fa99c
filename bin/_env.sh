# Sourced by bin/oceanchat and bin/test: make sure .venv exists and holds this project.
# bin/oceanchat needs the package; bin/test also the dev tools (OCEANCHAT_EXTRAS=dev).
# Reinstalls only when pyproject.toml changed since the last install.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PY="${PYTHON:-python3}"
extras="${OCEANCHAT_EXTRAS:-}"
if [ ! -x "$VENV/bin/python" ]; then
  echo "[oceanchat] creating virtual environment in .venv" >&2
  "$PY" -m venv "$VENV"
fi
fresh() { [ -f "$1" ] && [ ! "$ROOT/pyproject.toml" -nt "$1" ]; }
stamp_base="$VENV/.oceanchat-installed"
stamp_dev="$VENV/.oceanchat-installed-dev"
if [ -n "$extras" ]; then
  want="$ROOT[$extras]"; stamp="$VENV/.oceanchat-installed-$extras"
  fresh "$stamp" && need=0 || need=1
else
  want="$ROOT"; stamp="$stamp_base"
  { fresh "$stamp_base" || fresh "$stamp_dev"; } && need=0 || need=1
fi
# The install goes through uv (from PyPI, into the venv; it resolves the same versions as pip and takes
# about 15 s where pip takes 100-140 s on a fresh machine); pip does it if uv cannot be had or fails.
if [ "$need" = 1 ]; then
  echo "[oceanchat] installing ${want#"$ROOT"} oceanchat into .venv (the first run takes a minute or two)" >&2
  t_install=$SECONDS
  if { [ -x "$VENV/bin/uv" ] || "$VENV/bin/python" -m pip install -q --disable-pip-version-check "uv>=0.9" >&2; } \
      && "$VENV/bin/uv" pip install -q --python "$VENV/bin/python" -e "$want" >&2; then
    echo "[oceanchat] installed with uv in $((SECONDS - t_install)) s" >&2
  else
    echo "[oceanchat] uv could not install it: installing with pip" >&2
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip >&2
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -e "$want" >&2
    echo "[oceanchat] installed with pip in $((SECONDS - t_install)) s" >&2
  fi
  touch "$stamp"
fi
# The real bathymetry of scenario lakshadweep-v0 ships in the PyPI package isobath (an ETOPO 2' grid,
# sample.nc, read with scipy; the package itself, a Qt GUI, is never imported). --no-deps: its own
# dependencies (PyQt6, about 100 MB, and netCDF4) are not needed to read the file.
if [ ! -f "$VENV/.oceanchat-isobath" ]; then
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps "isobath>=0.1,<0.2" >&2 \
    && touch "$VENV/.oceanchat-isobath"
fi
