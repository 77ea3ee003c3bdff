#!/usr/bin/env bash
# Source this file: creates .venv with the JSBSim oracle (jsbsim==1.3.3, and numpy for the
# turbulence statistics) if missing and exports FTMA_PYTHON so ftma finds JSBSim's aircraft
# data and the tests find the oracle.
_ftma_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -x "$_ftma_root/.venv/bin/python" ] || ! "$_ftma_root/.venv/bin/python" -c "import jsbsim, numpy" 2>/dev/null; then
  python3 -m venv "$_ftma_root/.venv"
  "$_ftma_root/.venv/bin/pip" install --quiet --disable-pip-version-check "jsbsim==1.3.3" numpy
fi
export FTMA_PYTHON="$_ftma_root/.venv/bin/python"
