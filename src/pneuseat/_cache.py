"""Keep numba's on-disk cache of the compiled kernel consistent with its sources.

numba keys each cached function on its *own* file's time stamp only: change ``physics/orifice.py`` and the cached
integrator in ``solve/dopri.py``, which inlines it, would be loaded stale. On import, pneuseat hashes every
kernel source file of the package and, when the hash differs from the one stored beside the cache, removes the cached
kernels so they are compiled afresh (once). An installed release never changes, so this costs one hash per
import (about a millisecond).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

_ROOT = Path(__file__).resolve().parent
_STAMP = _ROOT / "__pycache__" / "pneuseat-kernel-sources.sha256"


def sources_hash() -> str:
    """Hash of the kernel's sources: every module with a numba function, and the index layout they share."""
    h = hashlib.sha256()
    for path in sorted(_ROOT.rglob("*.py")):
        data = path.read_bytes()
        if b"@njit" in data or b"@kernel" in data or path.name == "layout.py":
            h.update(str(path.relative_to(_ROOT)).encode())
            h.update(data)
    return h.hexdigest()


def refresh_kernel_cache() -> bool:
    """Drop cached kernels compiled from other sources; True when something was removed."""
    try:
        digest = sources_hash()
        if _STAMP.is_file() and _STAMP.read_text().strip() == digest:
            return False
        removed = False
        for pattern in ("*.nbi", "*.nbc"):
            for f in _ROOT.rglob(f"__pycache__/{pattern}"):
                f.unlink(missing_ok=True)
                removed = True
        _STAMP.parent.mkdir(exist_ok=True)
        _STAMP.write_text(digest + "\n")
        return removed
    except OSError:  # a read-only install: numba then caches elsewhere or not at all
        return False
