# Sourced by bin/oceanchat and bin/test: make sure .venv exists and holds this project.
# Reinstalls only when pyproject.toml changed since the last install.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PY="${PYTHON:-python3}"
extras="${OCEANCHAT_EXTRAS:-dev}"
stamp="$VENV/.oceanchat-installed-$extras"
if [ ! -x "$VENV/bin/python" ]; then
  echo "[oceanchat] creating virtual environment in .venv" >&2
  "$PY" -m venv "$VENV"
fi
if [ ! -f "$stamp" ] || [ "$ROOT/pyproject.toml" -nt "$stamp" ]; then
  echo "[oceanchat] installing oceanchat[$extras] into .venv (first run takes a few minutes)" >&2
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --upgrade pip >&2
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check -e "$ROOT[$extras]" >&2
  touch "$stamp"
fi
