"""The one scenario schema: a typed, frozen description that fixes a run
completely (DESIGN.md rule 1).

A `Scenario` holds its `setup`, one of the kinds in `KINDS` (a kind-tagged union,
as manipulation's `Scenario` holds its drivers): the arm's `ContactStation`, a
robot's `JointStation`, a `DiffDriveBase` for the gap workflow, the
`CrawlerStation`, the `StrikeStation` of the movement primitives, the
`SoftQuadrupedStation` of model-based RL, the arm's `InsertionStation` of
peg-in-hole insertion, ANYmal C's `QuadrupedStation` of legged locomotion. A
new kind of robot or task adds a member here, never a schema.
A file says which with Drake's YAML tag:

    setup: !JointStation
      robot: test_stand/test_stand.urdf
      duration: 20.0

It is loaded with Drake's `yaml_load_typed`; fields left out keep their defaults.
`LoadScenario` applies YAML text and `KEY=VALUE` overrides (KEY a dotted field
of the setup) over the file, loads the effects overlays, and validates once,
after all of them, naming the file and the field (``contact_1d.yaml:
impedance.stiffness[2] must be >= 0, got -5``). `WithOverrides` makes a new
validated scenario from an old one; the objects themselves are frozen.

Files of the earlier layout (the setup's fields at the top, with `kind:
joint_loop` or `kind: diff_drive`, or no kind for the contact station) still
load: they are read as the tagged setup they describe.
"""

import dataclasses
import functools
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load, yaml_load_typed

from drakeloop.assets import FindAsset
from drakeloop.diagrams.contact.contact_station import ContactStation, ValidateContactStation
from drakeloop.diagrams.crawler.crawler_loop import CrawlerStation, ValidateCrawlerStation
from drakeloop.diagrams.effects_overlay import LoadOverlayOf
from drakeloop.diagrams.insertion.insertion_station import (
    InsertionStation,
    ValidateInsertionStation,
)
from drakeloop.diagrams.joint.joint_station import JointStation, ValidateJointStation
from drakeloop.diagrams.mobile.diff_drive_base import DiffDriveBase, ValidateDiffDriveBase
from drakeloop.diagrams.quadruped.quadruped_station import (
    QuadrupedStation,
    ValidateQuadrupedStation,
)
from drakeloop.diagrams.quadruped.soft_quadruped_loop import (
    SoftQuadrupedStation,
    ValidateSoftQuadrupedStation,
)
from drakeloop.diagrams.randomisation import CheckRandomisation, Distribution, Nominal
from drakeloop.diagrams.strike.strike_station import StrikeStation, ValidateStrikeStation
from drakeloop.effects import CheckEffectValues, MakeEffect
from drakeloop.errors import InputError, OverlayError, ScenarioError

Setup = typing.Union[ContactStation, JointStation, DiffDriveBase, CrawlerStation,
                     StrikeStation, SoftQuadrupedStation, InsertionStation,
                     QuadrupedStation]
KINDS = typing.get_args(Setup)
_VALIDATORS = {ContactStation: ValidateContactStation,
               JointStation: ValidateJointStation,
               DiffDriveBase: ValidateDiffDriveBase,
               CrawlerStation: ValidateCrawlerStation,
               StrikeStation: ValidateStrikeStation,
               SoftQuadrupedStation: ValidateSoftQuadrupedStation,
               InsertionStation: ValidateInsertionStation,
               QuadrupedStation: ValidateQuadrupedStation}
_EARLIER_KINDS = {"joint_loop": "JointStation", "diff_drive": "DiffDriveBase"}


@dataclass(frozen=True)
class Scenario:
    setup: Setup = field(default_factory=ContactStation)
    # A dotted field of the setup → the distribution it is drawn from for each
    # episode or trial (`randomisation`, `DrawSetup`); empty: the setup as it is.
    randomise: dict[str, Distribution] = field(default_factory=dict)


MAX_DURATION = 1e5  # s (28 h): longer is a typo, not a run


def ValidateScenario(scenario: Scenario) -> Scenario:
    """Raises `ScenarioError` naming the first bad field; returns the scenario."""
    setup = scenario.setup
    _VALIDATORS[type(setup)](setup)
    duration = getattr(setup, "duration", None)
    if duration is not None and duration > MAX_DURATION:
        raise ScenarioError(f"duration must be <= {MAX_DURATION:g} s, got {duration:g}")
    setting = {}  # body → the index of the effect that sets its inertia
    for i, effect in enumerate(getattr(setup, "effects", ())):
        try:
            CheckEffectValues(effect.name, effect.parameters, effect.target)
        except InputError as e:
            raise ScenarioError(f"effects[{i}] ({effect.name}): {e}") from None
        for body in MakeEffect(effect.name, effect.target).InertiaBodies():
            if body in setting:
                j = setting[body]
                raise ScenarioError(
                    f"effects[{i}] ({effect.name}) and effects[{j}] "
                    f"({setup.effects[j].name}) both set the inertia of {body}; "
                    "one would overwrite the other: keep one")
            setting[body] = i
    CheckRandomisation(setup, scenario.randomise)
    return scenario


def DrawSetup(scenario: Scenario, rng, factor: float = 1.0, exempt=()):
    """(the setup with every `randomise` entry drawn, {path: value drawn}); a
    curriculum `factor` in [0, 1] narrows each draw about the setup's own value
    (nominal + factor·(draw − nominal)), except the paths in `exempt` (drawn over
    their full range: `CheckExempt`). Entries are drawn in sorted order, so a
    seed gives the same values whatever the file's order.

    Raises:
        ScenarioError: a drawn value the setup refuses (a normal draw of a
            negative mass), naming the path and the value.
    """
    if not 0.0 <= factor <= 1.0:
        raise ScenarioError(f"curriculum factor must be in [0, 1], got {factor}")
    CheckExempt(scenario, exempt)
    setup, draws = scenario.setup, {}
    for path in sorted(scenario.randomise):
        nominal = Nominal(setup, path)
        sample = scenario.randomise[path].Sample(rng)
        draws[path] = sample if path in exempt else nominal + factor * (sample - nominal)
    if not draws:
        return setup, draws
    try:
        return WithOverrides(setup, draws), draws
    except ScenarioError as e:
        raise ScenarioError(f"randomise drew {draws}, which the setup refuses: {e}") \
            from None


def CheckExempt(scenario: Scenario, exempt) -> None:
    """Raises `ScenarioError` naming a path of `exempt` (those a curriculum does
    not narrow: the task's own uncertainty, not the domain's) that is not one
    of the scenario's `randomise` entries."""
    for path in exempt:
        if path not in scenario.randomise:
            raise ScenarioError(
                f"curriculum exempt '{path}': not a randomise entry of the scenario "
                f"(it has {sorted(scenario.randomise)})")


# Drake's loader sets the fields of the object it fills one by one, which a
# frozen dataclass refuses; it fills a mutable twin of each class (same name, so
# the tags match), and the result is copied into the frozen classes.
_FROZEN = {}  # twin → its frozen class


@functools.cache
def _Twin(cls):
    if not dataclasses.is_dataclass(cls):
        return cls
    fields = []
    for f in dataclasses.fields(cls):
        kind = _TwinType(f.type)
        if f.default is not dataclasses.MISSING:
            fields.append((f.name, kind, field(default=f.default)))
        else:
            factory = f.default_factory
            fields.append((f.name, kind, field(
                default_factory=lambda factory=factory: _ToTwin(factory()))))
    twin = dataclasses.make_dataclass(cls.__name__, fields)
    _FROZEN[twin] = cls
    return twin


def _TwinType(kind):
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin is list:
        return list[_TwinType(args[0])]
    if origin is dict:
        return dict[args[0], _TwinType(args[1])]
    if origin is typing.Union:
        return typing.Union[tuple(_TwinType(a) for a in args)]
    return _Twin(kind)


def _ToTwin(value):
    if dataclasses.is_dataclass(value):
        twin = _Twin(type(value))
        return twin(**{f.name: _ToTwin(getattr(value, f.name))
                       for f in dataclasses.fields(value)})
    if isinstance(value, list):
        return [_ToTwin(v) for v in value]
    if isinstance(value, dict):
        return {k: _ToTwin(v) for k, v in value.items()}
    return value


def _FromTwin(value):
    if dataclasses.is_dataclass(value):
        return _FROZEN[type(value)](**{f.name: _FromTwin(getattr(value, f.name))
                                       for f in dataclasses.fields(value)})
    if isinstance(value, list):
        return [_FromTwin(v) for v in value]
    if isinstance(value, dict):
        return {k: _FromTwin(v) for k, v in value.items()}
    return value


def _Load(text: str, over, where: str):
    """`yaml_load_typed` of `text` into the twin of `over`'s class, over `over`."""
    try:
        twin = yaml_load_typed(schema=_Twin(type(over)), data=text,
                               defaults=_ToTwin(over))
    except Exception as e:  # yaml_load_typed raises RuntimeError, TypeError...
        culprit = _Culprit(text, over)
        raise ScenarioError(f"{where}: {culprit + ': ' if culprit else ''}{e}") \
            from None
    return _FromTwin(twin)


def _Culprit(text: str, over) -> str | None:
    """The dotted field whose value the loader refused (its messages do not
    always name it), found by loading the fields one at a time."""
    try:
        document = yaml_load(data=text)
    except Exception:
        return None
    if not isinstance(document, dict):
        return None
    cls, prefix = type(over), ""
    if isinstance(over, Scenario):
        setup = document.get("setup")
        tag = setup.get("_tag", "")[1:] if isinstance(setup, dict) else ""
        kinds = {k.__name__: k for k in KINDS}
        if tag not in kinds:
            return None
        cls, document, prefix = kinds[tag], setup, ""
    return _FirstRefused(cls, document, prefix)


def _FirstRefused(cls, mapping: dict, prefix: str) -> str | None:
    types = {f.name: f.type for f in dataclasses.fields(cls)}
    for key, value in mapping.items():
        if key == "_tag":
            continue
        try:
            yaml_load_typed(schema=_Twin(cls), data=yaml.safe_dump({key: value}),
                            defaults=_Twin(cls)())
        except Exception:
            kind = types.get(key)
            if isinstance(value, dict) and dataclasses.is_dataclass(kind):
                return _FirstRefused(kind, value, f"{prefix}{key}.") or prefix + key
            return prefix + key
    return None


def _Setup(text: str, where: str) -> str:
    """The document `text` in the current layout (a tagged `setup`)."""
    try:
        document = yaml_load(data=text) or {}
    except Exception as e:
        raise ScenarioError(f"{where}: not YAML: {e}") from e
    if not isinstance(document, dict):
        raise ScenarioError(f"{where}: a scenario is a mapping with a 'setup'")
    if "setup" in document:
        return text
    # the earlier layout: the setup's fields at the top, its kind in `kind`
    tag = _EARLIER_KINDS.get(document.get("kind"), "ContactStation")
    if "kind" in document and document["kind"] not in _EARLIER_KINDS:
        raise ScenarioError(f"{where}: kind '{document['kind']}': known are "
                            f"{sorted(_EARLIER_KINDS)}")
    body = re.sub(r"^kind:.*$", "", text, flags=re.MULTILINE)
    indented = "".join(f"  {line}" for line in body.splitlines(keepends=True))
    return f"setup: !{tag}\n" + (indented if body.strip() else "  {}\n")


def _Nested(key: str, value):
    for name in reversed(key.split(".")):
        value = {name: value}
    return value


def _ApplyOverrides(setup, overrides, where):
    for override in overrides:
        key, sep, text = override.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(f"{where}: override '{override}' is not KEY=VALUE")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise ScenarioError(f"{where}: override {key}: not YAML: {e}") from e
        setup = _Load(yaml.safe_dump(_Nested(key.strip(), value)), setup,
                      f"{where}: override {key.strip()}")
    return setup


def ScenarioPath(name_or_path) -> Path:
    """The file of a scenario given by name (a file in assets/scenarios/) or by
    path (.yaml, .yml)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    folder = Path(FindAsset("scenarios/README.md")).parent
    known = sorted(p.stem for p in folder.glob("*.yaml"))
    if str(name_or_path) not in known:
        raise ScenarioError(
            f"unknown scenario '{name_or_path}'; known: {known}, or give a "
            "path to a .yaml file")
    return folder / f"{name_or_path}.yaml"


def LoadScenario(name_or_path, *, text: str = "", overrides=(), overlay=None,
                 source=None) -> Scenario:
    """Loads a scenario (a name in assets/scenarios/ or a file), then, in order:
    `text` (YAML of setup fields) merged over it, each `KEY=VALUE` of
    `overrides` (a dotted field of the setup; VALUE is YAML), the effects
    overlay the setup names and `overlay`; then validates it.

    A relative `robot` or `effects_overlay` path is looked up next to the file
    first, then among the assets. `source`: the file `text` came from, for
    messages.

    Raises:
        ScenarioError: the file is missing or unreadable, has an unknown field or
            a value of the wrong type, or fails `ValidateScenario`; the message
            names the file and the field.
    """
    path = ScenarioPath(name_or_path)
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    scenario = _Load(_Setup(path.read_text(), str(path)), Scenario(), str(path))
    setup = scenario.setup
    if text:
        setup = _Load(text, setup, str(source or "--scenario-text"))
    setup = _ApplyOverrides(setup, overrides, str(path))
    changes = {}
    if isinstance(setup, JointStation) and setup.robot and \
            (path.parent / setup.robot).is_file():
        changes["robot"] = str((path.parent / setup.robot).resolve())
    if isinstance(setup, (ContactStation, JointStation)):
        effects = list(setup.effects)
        for extra in (setup.effects_overlay, overlay):
            if extra:
                try:
                    effects += LoadOverlayOf(extra, path)
                except OverlayError as e:
                    raise ScenarioError(f"{path}: {e}") from e
        # loaded; a copy must not load it twice
        changes |= dict(effects=effects, effects_overlay="")
    elif overlay is not None:
        raise ScenarioError(f"{path}: a {type(setup).__name__} takes no effects "
                            "overlay")
    scenario = Scenario(dataclasses.replace(setup, **changes), scenario.randomise)
    try:
        return ValidateScenario(scenario)
    except ScenarioError as e:
        raise ScenarioError(f"{path}: {e}") from e


def WithOverrides(setup, overrides: dict):
    """A copy of the setup `setup` with `overrides` ({"impedance.use_braking":
    False, "duration": 3.0}) set, validated; `setup` is not modified."""
    result = _Load(yaml.safe_dump(functools.reduce(
        _Merge, (_Nested(k, v) for k, v in overrides.items()), {})), setup,
        "overrides")
    ValidateScenario(Scenario(result))
    return result


def _Merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for key, value in b.items():
        out[key] = _Merge(out[key], value) if isinstance(value, dict) and \
            isinstance(out.get(key), dict) else value
    return out


def LoadSetup(name_or_path, **options):
    """The setup of `LoadScenario(name_or_path, **options)`: what the diagrams,
    the gap workflow and the environments take."""
    return LoadScenario(name_or_path, **options).setup
