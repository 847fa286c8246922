"""Robot and world descriptions shipped with drakeloop, one folder per robot.

`FindAsset("arm6/arm6.urdf")` returns the absolute path of a file in this folder,
whether drakeloop runs from a checkout, an editable install or a wheel.
"""

from pathlib import Path

_ROOT = Path(__file__).resolve().parent


def FindAsset(relative_path: str) -> Path:
    """Returns the absolute path of `relative_path` inside drakeloop's assets.

    Raises:
        FileNotFoundError: naming the asset and the folder searched.
    """
    path = _ROOT / relative_path
    if not path.is_file():
        raise FileNotFoundError(
            f"asset '{relative_path}' not found in {_ROOT}"
        )
    return path
