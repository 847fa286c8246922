"""The options every verb that takes a scenario has, and loading it with them:
`--set KEY=VALUE` (repeatable; KEY a dotted field of the scenario's setup, VALUE
YAML) and `--scenario-text YAML` (fields of the setup, merged over the file)."""

import math

from drakeloop.errors import ScenarioError


def Add(parser):
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        dest="overrides",
                        help="override a field of the scenario's setup, e.g. "
                             "--set duration=3 or --set controller.position_gain="
                             "[20]; repeatable; validated like the file")
    parser.add_argument("--scenario-text", default="", metavar="YAML",
                        help="YAML of setup fields merged over the scenario file, "
                             "e.g. '{duration: 3, seed: 2}'")


def Load(args, *, name=None, overlay=None, duration=None):
    """The scenario `name` (default: `args.scenario`) with the verb's
    `--scenario-text`, `--set` and `duration` applied, in that order, and
    validated after them."""
    from drakeloop.diagrams.scenario import LoadScenario
    overrides = list(args.overrides)
    if duration is not None:
        overrides.append(f"duration={YamlNumber(duration)}")
    return LoadScenario(name or args.scenario, text=args.scenario_text,
                        overrides=overrides, overlay=overlay)


def YamlNumber(value: float) -> str:
    """`value` as YAML writes it (.nan, .inf, -.inf for the non-finite)."""
    if math.isnan(value):
        return ".nan"
    if math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    return repr(float(value))


def NotFor(scenario, verb: str, kinds) -> ScenarioError:
    """The error for a scenario whose kind the verb does not run."""
    names = ", ".join(k.__name__ for k in kinds)
    return ScenarioError(f"{verb}: scenario of kind {type(scenario.setup).__name__}; "
                         f"this verb takes {names}")
