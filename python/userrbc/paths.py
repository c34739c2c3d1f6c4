"""Where the USER-RBC data are: ``potentials/``, ``examples/`` and ``src/USER-RBC`` (the decks' ``rbc_root``).

In order: the environment variable ``USER_RBC_ROOT``; the checkout this package sits in (``python/userrbc``);
the ``share/user-rbc`` folder of the prefix it was installed into (``cmake --install``, the ``.deb``:
``<prefix>/lib/python3/dist-packages/userrbc``; a venv made by ``pip install``: ``<venv>/share/user-rbc`` if
present); then ``/usr/share/user-rbc`` and ``/usr/local/share/user-rbc``.
"""
import os
import sys

_PKG = os.path.dirname(os.path.abspath(__file__))


def _is_root(d: str) -> bool:
    return os.path.isfile(os.path.join(d, "potentials", "rbc_params.in"))


def candidates() -> list:
    out = []
    env = os.environ.get("USER_RBC_ROOT", "")
    if env:
        out.append(os.path.abspath(env))
    out.append(os.path.normpath(os.path.join(_PKG, "..", "..")))                  # checkout
    out.append(os.path.normpath(os.path.join(_PKG, "..", "..", "..", "..", "share", "user-rbc")))  # prefix
    out.append(os.path.join(sys.prefix, "share", "user-rbc"))
    out += ["/usr/share/user-rbc", "/usr/local/share/user-rbc"]
    return out


def data_root() -> str:
    """The first candidate holding ``potentials/rbc_params.in`` (``USER_RBC_ROOT`` wins even if it does not:
    then the error names it); the checkout guess if none does."""
    c = candidates()
    if os.environ.get("USER_RBC_ROOT"):
        return c[0]
    for d in c:
        if _is_root(d):
            return d
    return c[0]


def default_lmp(root: str) -> str:
    """``<checkout>/build/lmp_rbc`` in a checkout that has one, else ``lmp_rbc`` (found on PATH)."""
    p = os.path.join(root, "build", "lmp_rbc")
    return p if os.path.exists(p) else "lmp_rbc"
