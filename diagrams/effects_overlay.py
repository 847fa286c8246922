"""Effects overlays: the effects a scenario's model gets on top of its robot.

A YAML file with a list `effects`, written by `drakeloop gap` and loaded by any
scenario (its `effects_overlay` field, or `drakeloop simulate --effects`):

    effects:
      - {name: coulomb_friction, target: cart_joint, parameters: {force: 20.4}}

Names are those of `drakeloop.effects.EFFECTS`.
"""

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from drakeloop.effects import CheckEffectValues
from drakeloop.errors import InputError, OverlayError


@dataclass
class EffectConfig:
    """One effect: its library name, what it acts on, its parameter values."""

    name: str = ""
    target: str = ""
    parameters: dict[str, float] = field(default_factory=dict)


def LoadEffectsOverlay(path) -> list[EffectConfig]:
    """Reads an effects overlay (YAML with a list `effects`)."""
    path = Path(path)
    if not path.is_file():
        raise OverlayError(f"effects overlay not found: {path}")
    try:
        doc = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as e:
        raise OverlayError(f"{path}: not YAML: {e}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("effects"), list):
        raise OverlayError(f"{path}: an effects overlay needs a list 'effects'")
    effects = []
    for i, entry in enumerate(doc["effects"]):
        if not isinstance(entry, dict):
            raise OverlayError(f"{path}: effects[{i}] must be a mapping")
        unknown = set(entry) - {"name", "target", "parameters"}
        if unknown:
            raise OverlayError(f"{path}: effects[{i}]: unknown key(s) "
                                f"{sorted(unknown)}")
        params = entry.get("parameters") or {}
        if not isinstance(params, dict):
            raise OverlayError(f"{path}: effects[{i}].parameters must be a mapping")
        for key, value in params.items():
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise OverlayError(f"{path}: effects[{i}].parameters.{key} must be a "
                                   f"number, got {value!r}")
        name = str(entry.get("name", ""))
        try:
            CheckEffectValues(name, params, str(entry.get("target", "")))
        except InputError as e:
            raise OverlayError(f"{path}: effects[{i}] ({name}): {e}") from None
        effects.append(EffectConfig(name, str(entry.get("target", "")),
                                    {k: float(v) for k, v in params.items()}))
    return effects


def LoadOverlayOf(overlay, scenario_path) -> list[EffectConfig]:
    """Reads an overlay a scenario file names: a relative path is looked up next
    to the scenario file first, then as given."""
    path = Path(overlay)
    beside = Path(scenario_path).parent / path
    if not path.is_absolute() and beside.is_file():
        path = beside
    return LoadEffectsOverlay(path)


def WriteEffectsOverlay(effects: list[EffectConfig], path, comment="") -> Path:
    path = Path(path)
    doc = dict(effects=[dict(name=e.name, target=e.target,
                             parameters=dict(e.parameters)) for e in effects])
    header = "".join(f"# {line}\n" for line in comment.splitlines())
    path.write_text(header + yaml.safe_dump(doc, sort_keys=False))
    return path
