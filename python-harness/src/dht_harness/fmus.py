"""Where the project's FMUs are: the file of each role and the folders searched for them, in order."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from .options import UsageError

#: the FMUs of this project, by role
FMU_FILES = {
    "plant": "DhtPlant.fmu",
    "coordinated": "DhtCoordinatedController.fmu",
    "baseline": "DhtBaselineController.fmu",
    "cycle": "DhtDriveCycle.fmu",
}
ENV_FMU_DIR = "DHT_FMU_DIR"


def repo_root() -> Optional[Path]:
    """The checkout this package lives in (a folder holding Cargo.toml and data/), if any."""
    for p in Path(__file__).resolve().parents:
        if (p / "Cargo.toml").is_file() and (p / "data").is_dir():
            return p
    return None


def fmu_search_path() -> List[Tuple[Path, str]]:
    """Folders searched for the project's FMUs, in order, with why each is searched."""
    out = []
    env = os.environ.get(ENV_FMU_DIR)
    if env:
        out.append((Path(env), f"${ENV_FMU_DIR}"))
    out.append((Path("dist"), "dist/ in the current folder"))
    root = repo_root()
    if root is not None:
        out.append((root / "dist", "the checkout's dist/"))
    out.append((Path(__file__).resolve().parent / "fmus", "installed with the package"))
    return out


def find_fmu(role: str, fmi_version: Optional[int] = None) -> str:
    """The project FMU of a role (plant, coordinated, baseline) from :func:`fmu_search_path`; with
    ``fmi_version`` 3 the FMI 3.0 one (``fmi3/`` inside each folder)."""
    name = FMU_FILES[role] if fmi_version != 3 else f"fmi3/{FMU_FILES[role]}"
    tried = []
    for folder, why in fmu_search_path():
        p = folder / name
        if p.is_file():
            return str(p)
        tried.append(f"{p} ({why})")
    raise UsageError(
        f"{name} not found; looked in:\n  "
        + "\n  ".join(tried)
        + f"\nbuild it with `cargo run --release -p packaging` in the checkout, set ${ENV_FMU_DIR} to "
        "the folder holding it, or give the file (--plant / --controller)"
    )


def default_dist() -> str:
    """Where `ssp` writes DhtSystem.ssp by default: next to the plant FMU found."""
    try:
        return str(Path(find_fmu("plant")).parent)
    except UsageError:
        return "dist"


def labels(models: Sequence[str]) -> List[str]:
    """Model names, with -1, -2, ... on the names that occur more than once."""
    seen: Dict[str, int] = {}
    out = []
    for m in models:
        seen[m] = seen.get(m, 0) + 1
        out.append(m if models.count(m) == 1 else f"{m}-{seen[m]}")
    return out
