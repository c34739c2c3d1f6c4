"""How the CLI tests start ``python -m userrbc``: by default /usr/bin/python3 on the checkout's ``python/``;
with ``USERRBC_TEST_INSTALLED=1`` (scripts/install_test.sh) the interpreter running pytest (a venv with the
installed package) and no PYTHONPATH, so the subprocesses import the installed copy too."""
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
INSTALLED = os.environ.get("USERRBC_TEST_INSTALLED") == "1"
PYTHON = sys.executable if INSTALLED or not os.path.exists("/usr/bin/python3") else "/usr/bin/python3"


def env(**extra) -> dict:
    e = dict(os.environ, **extra)
    if INSTALLED:
        e.pop("PYTHONPATH", None)
    else:
        e["PYTHONPATH"] = os.path.join(ROOT, "python") + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    return e
