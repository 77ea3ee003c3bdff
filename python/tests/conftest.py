"""What the tests share: the `ftma` binary they compare against (``ftma fly``, ``train``,
``eval``) and the markers that skip a test whose oracle is missing.

The binary is $FTMA_BIN (scripts/test.sh sets it; a test then fails if it is missing), else
the repository's target/release/ftma (tests that need it are skipped, saying so, until
``cargo build --release`` made it). JSBSim's aircraft come from $JSBSIM_ROOT (scripts/test.sh
sets it from the oracle venv's jsbsim package); tests that fly them are skipped without it.
"""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
FTMA_BIN = os.environ.get("FTMA_BIN", str(REPO / "target" / "release" / "ftma"))

needs_binary = pytest.mark.skipif(
    "FTMA_BIN" not in os.environ and not os.path.exists(FTMA_BIN),
    reason="no ftma binary: run `cargo build --release` (or set FTMA_BIN)")
needs_jsbsim = pytest.mark.skipif(not os.environ.get("JSBSIM_ROOT"), reason="JSBSIM_ROOT is not set")
