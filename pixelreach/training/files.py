"""Files a reader may open at any moment: written under a temporary name, then renamed over."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


def write_text(text: str, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_json(data: dict, path: str | Path) -> Path:
    return write_text(json.dumps(data, indent=2, default=str) + "\n", path)
