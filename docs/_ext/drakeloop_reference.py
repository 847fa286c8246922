"""Reference pages generated from the code at every build, never kept by hand:

- ``drakeloop-cli``: every verb and option, from ``drakeloop.cli.Parser()``;
- ``drakeloop-scenario``: every scenario kind and field (type, default, unit, bounds,
  the comment beside it in the source), from the typed dataclasses of
  ``drakeloop.diagrams.scenario``;
- ``drakeloop-effects``: every effect of ``drakeloop.effects.EFFECTS`` with its
  parameters (units, bounds, defaults) and its law (the class's docstring);
- ``drakeloop-log-format``: the sidecar's fields and vocabularies from
  ``drakeloop.logs``;
- ``pydrake_system``: the port block that opens each system's docstring (Drake's
  own directive, which Drake's docs define the same way), drawn as text.

Each builds docutils nodes directly, so no text from the code is parsed as markup.
"""

import argparse
import ast
import dataclasses
import inspect
import math
import textwrap
import typing

import yaml
from docutils import nodes
from docutils.parsers.rst import Directive


def _Paragraph(text):
    """A paragraph of `text`, its `backticked` parts as literals."""
    paragraph = nodes.paragraph()
    parts = str(text).split("`")
    if len(parts) % 2 == 0:  # unbalanced: all as text
        parts = [str(text)]
    for k, part in enumerate(parts):
        if part:
            paragraph += nodes.literal(text=part) if k % 2 else nodes.Text(part)
    return paragraph


def _Cell(content):
    entry = nodes.entry()
    if isinstance(content, nodes.Node):
        entry += content
    elif isinstance(content, tuple) and content and content[0] == "code":
        entry += nodes.paragraph("", "", nodes.literal(text=content[1]))
    else:
        entry += _Paragraph(content)
    return entry


def Table(headers, rows, widths=None):
    """A docutils table of `headers` and `rows` (cells are text, ("code", text)
    or nodes)."""
    table = nodes.table()
    group = nodes.tgroup(cols=len(headers))
    table += group
    for width in widths or [1] * len(headers):
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    row = nodes.row()
    for header in headers:
        row += _Cell(header)
    head += row
    group += head
    body = nodes.tbody()
    for cells in rows:
        row = nodes.row()
        for cell in cells:
            row += _Cell(cell)
        body += row
    group += body
    return table


def Section(document, title, name):
    """A section whose `name` is a label pages can refer to ({ref}`name`)."""
    section = nodes.section(ids=[nodes.make_id(name)], names=[nodes.fully_normalize_name(
        name)])
    section += nodes.title(text=title)
    document.note_explicit_target(section)
    return section


# ---------------------------------------------------------------------------- CLI


def _Subparsers(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action
    return None


def _OptionRows(parser):
    rows = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        names = ", ".join(action.option_strings) or action.dest
        if action.nargs == 0:
            value = "(flag)"
        else:
            value = action.metavar or (action.type.__name__ if hasattr(
                action.type, "__name__") else "") or action.dest.upper()
            if action.choices:
                value = " | ".join(str(c) for c in action.choices)
        default = "" if action.default in (None, argparse.SUPPRESS, False) or \
            action.nargs == 0 else str(action.default)
        if action.required:
            default = "required"
        helps = (action.help or "").replace("%(default)s", str(action.default)) \
            .replace("%%", "%")
        rows.append([("code", names), str(value), default, helps])
    return rows


class CliDirective(Directive):
    """Every verb of `drakeloop`, each with its usage and options."""

    def run(self):
        from drakeloop.cli import Parser
        document = self.state.document
        parser = Parser()
        out = [_Paragraph(parser.description or ""),
               nodes.literal_block(text=parser.format_usage().strip()),
               Table(["option", "value", "default", "what it does"], _OptionRows(parser),
                     [3, 2, 2, 6])]
        verbs = _Subparsers(parser)
        helps = {a.dest: a.help for a in verbs._choices_actions}
        for name, sub in verbs.choices.items():
            out.append(self._Verb(document, f"drakeloop {name}", sub, helps.get(name)))
        return out

    def _Verb(self, document, title, parser, help_text):
        section = Section(document, title, title)
        if help_text:
            section += _Paragraph(help_text)
        if parser.description and parser.description != help_text:
            section += _Paragraph(parser.description)
        section += nodes.literal_block(text=parser.format_usage().strip())
        rows = _OptionRows(parser)
        if rows:
            section += Table(["option", "value", "default", "what it does"], rows,
                             [3, 2, 2, 6])
        sub = _Subparsers(parser)
        if sub is not None:
            helps = {a.dest: a.help for a in sub._choices_actions}
            for name, child in sub.choices.items():
                section += self._Verb(document, f"{title} {name}", child,
                                      helps.get(name))
        return section


def _LeafVerbs(parser, prefix="drakeloop"):
    sub = _Subparsers(parser)
    if sub is None:
        yield prefix, parser
        return
    for name, child in sub.choices.items():
        yield from _LeafVerbs(child, f"{prefix} {name}")


class OutputsDirective(Directive):
    """Per verb, from its parser: the output it writes, and whether --force and
    --resume are options."""

    def run(self):
        from drakeloop.cli import Parser
        rows = []
        for name, parser in _LeafVerbs(Parser()):
            options = {o for a in parser._actions for o in a.option_strings}
            out = next((a for a in parser._actions if "--out" in a.option_strings), None)
            rows.append([("code", name),
                         "required" if out is not None and out.required else
                         "optional" if out is not None else "none (prints)",
                         "yes" if "--force" in options else "no",
                         "yes" if "--resume" in options else "no"])
        return [Table(["verb", "--out", "--force", "--resume"], rows, [4, 2, 1, 1])]


# ----------------------------------------------------------------------- scenario


def _TypeName(kind):
    if isinstance(kind, str):
        return kind
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin is typing.Union or (origin is not None and str(origin) == "types.UnionType"):
        return " | ".join(_TypeName(a) for a in args)
    if origin in (list, tuple):
        return f"list[{', '.join(_TypeName(a) for a in args)}]"
    if origin is dict:
        return f"dict[{_TypeName(args[0])}, {_TypeName(args[1])}]"
    if kind is type(None):
        return "None"
    return getattr(kind, "__name__", str(kind))


def _FieldComments(cls) -> dict[str, str]:
    """name → the comment on a field's line, or on the lines right above it."""
    try:
        source = textwrap.dedent(inspect.getsource(cls))
    except (OSError, TypeError):
        return {}
    lines = source.splitlines()
    comments = {}
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.AnnAssign) or not isinstance(node.target, ast.Name):
            continue
        start, end = node.lineno - 1, node.end_lineno - 1
        trailing = [line.split("#", 1)[1].strip() for line in lines[start:end + 1]
                    if "#" in line and not line.strip().startswith("#")]
        above = []
        i = start - 1
        while i >= 0 and lines[i].strip().startswith("#"):
            above.insert(0, lines[i].strip().lstrip("#").strip())
            i -= 1
        comments[node.target.id] = " ".join(above + trailing)
    return comments


def _Default(f):
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
    else:
        return "required"
    if dataclasses.is_dataclass(value):
        return f"{type(value).__name__}()"
    if isinstance(value, float) and math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if isinstance(value, (list, tuple, dict)) and len(str(value)) > 60:
        return yaml.safe_dump(_Plain(value), default_flow_style=True, width=60).strip()
    return repr(value) if isinstance(value, str) else str(value)


def _Plain(value):
    if dataclasses.is_dataclass(value):
        return {f.name: _Plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [_Plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _Plain(v) for k, v in value.items()}
    return value


def _Bounds(metadata) -> str:
    parts = []
    if metadata.get("positive"):
        parts.append("> 0")
    if metadata.get("minimum") is not None:
        parts.append(f">= {metadata['minimum']:g}")
    if metadata.get("length") is not None:
        parts.append(f"{metadata['length']} entries")
    if metadata.get("unbounded"):
        parts.append("inf: no limit")
    return ", ".join(parts)


def _Nested(kind):
    """The dataclass a field's type holds (itself, a list's item), if any."""
    if dataclasses.is_dataclass(kind):
        return kind
    args = typing.get_args(kind)
    if typing.get_origin(kind) in (list, tuple) and args and dataclasses.is_dataclass(
            args[0]):
        return args[0]
    return None


def FieldRows(cls, prefix="", seen=()):
    """One row per field of `cls` and of the dataclasses inside it."""
    hints = typing.get_type_hints(cls)
    comments = _FieldComments(cls)
    rows = []
    for f in dataclasses.fields(cls):
        kind = hints.get(f.name, f.type)
        rows.append([("code", prefix + f.name), _TypeName(kind), _Default(f),
                     f.metadata.get("unit", ""), _Bounds(f.metadata),
                     comments.get(f.name, "")])
        nested = _Nested(kind)
        if nested is not None and nested not in seen:
            item = "[i]." if nested is not kind else "."
            rows += FieldRows(nested, f"{prefix}{f.name}{item}", (*seen, cls))
    return rows


class ScenarioDirective(Directive):
    """Every scenario kind with every field, from the dataclasses."""

    def run(self):
        from drakeloop.diagrams import scenario as schema
        document = self.state.document
        out = [_Paragraph(
            "A scenario file holds a `setup` tagged with its kind and an optional "
            "`randomise` mapping; every kind below is a member of the one union "
            f"`Setup` ({len(schema.KINDS)} kinds). A field is set in the file, with "
            "`--set KEY=VALUE` (a dotted path as in the first column) or with "
            "`--scenario-text YAML`.")]
        out.append(Table(["field", "type", "default", "unit", "bounds", "what it is"],
                         FieldRows(schema.Scenario), [3, 3, 2, 1, 2, 5]))
        for kind in schema.KINDS:
            section = Section(document, f"!{kind.__name__}", f"scenario-{kind.__name__}")
            doc = inspect.getdoc(kind) or ""
            module = kind.__module__
            section += _Paragraph(f"{module}.{kind.__name__}")
            for paragraph in doc.split("\n\n"):
                if paragraph.strip():
                    section += _Paragraph(" ".join(paragraph.split()))
            section += Table(["field", "type", "default", "unit", "bounds", "what it is"],
                             FieldRows(kind), [3, 3, 2, 1, 2, 5])
            out.append(section)
        return out


# ------------------------------------------------------------------------ effects


def _Number(x):
    return "inf" if x == math.inf else "-inf" if x == -math.inf else f"{x:g}"


def _UnitText(unit):
    return unit.replace("{e}", "N|N·m").replace("{p}", "m|rad") or "1"


class EffectsDirective(Directive):
    """Every effect of the library, one section each: its target, stage, law
    (the class's docstring) and parameters."""

    def run(self):
        from drakeloop.effects import EFFECTS
        from drakeloop.effects.inertial import INERTIAL_NAMES
        document = self.state.document
        out = [_Paragraph(
            "Units: N for a prismatic joint's effort and m for its position, N·m and "
            "rad for a revolute one's (written N|N·m, m|rad). The stage is where the "
            "effect enters the gap workflow's inverse model: `motion` (it changes the "
            "motion the dynamics see), `load` (it adds effort linear in its linear "
            "parameters) or `command` (it changes the commanded effort on its way to "
            "the joint). A linear parameter is fitted by bounded least squares, the "
            "others by a grid and then bounded nonlinear least squares."),
            Table(["effect", "target", "stage", "residual signature", "plotted against"],
                  [[("code", n), c.target_kind, c.stage, c.signature, c.exposed_by]
                   for n, c in EFFECTS.items()], [3, 1, 1, 3, 2])]
        for name, cls in EFFECTS.items():
            section = Section(document, name, f"effect-{name}")
            section += _Paragraph(f"`{cls.__module__}.{cls.__name__}`: on a "
                                  f"{cls.target_kind}, at the {cls.stage} stage.")
            for paragraph in (inspect.getdoc(cls) or "").split("\n\n"):
                if paragraph.strip():
                    section += _Paragraph(" ".join(paragraph.split()))
            parameters = getattr(cls, "parameters", None)
            if parameters is None:  # per body: ParametersOf(target)
                section += _Paragraph("Parameters, per body of the target: "
                                      + ", ".join(f"`<body>.{n}`" for n in INERTIAL_NAMES))
            else:
                section += Table(
                    ["parameter", "unit", "lower", "upper", "default", "fitted as"],
                    [[("code", p.name), _UnitText(p.unit), _Number(p.lower),
                      _Number(p.upper), "required" if p.default is None else
                      f"{p.default:g}", "linear" if p.linear else
                      "nonlinear" + (", log scale" if p.log_scale else "")]
                     for p in parameters], [3, 2, 1, 1, 1, 2])
            out.append(section)
        return out


# --------------------------------------------------------------------- log format


class LogFormatDirective(Directive):
    """The sidecar's fields and vocabularies, from drakeloop.logs."""

    def run(self):
        from drakeloop import logs
        rows = []
        comments = _FieldComments(logs.ColumnSpec)
        hints = typing.get_type_hints(logs.ColumnSpec)
        for f in dataclasses.fields(logs.ColumnSpec):
            rows.append([("code", f.name), _TypeName(hints.get(f.name, f.type)),
                         _Default(f), comments.get(f.name, "")])
        facts = [["format", logs.FORMAT], ["table files", ", ".join(logs.TABLE_SUFFIXES)],
                 ["role", ", ".join(logs.ROLES)], ["at", ", ".join(logs.AT)],
                 ["over", ", ".join(logs.OVER)]]
        kinds = [[("code", f"<joint>/{kind}"), " or ".join(units)]
                 for kind, units in logs.SIGNAL_UNITS.items()]
        return [Table(["sidecar key", "accepted"], facts, [1, 4]),
                _Paragraph("A joint signal's units in the model (revolute or prismatic); "
                           "a column logged in another unit of the same dimension is "
                           "converted on reading (pint):"),
                Table(["signal", "model unit"], kinds, [2, 2]),
                _Paragraph("Each entry of `columns:` (drakeloop.logs.ColumnSpec):"),
                Table(["field", "type", "default", "what it is"], rows, [1, 1, 1, 5])]


# ----------------------------------------------------------------- pydrake_system


class PydrakeSystemDirective(Directive):
    """Drake's port block: name, input_ports, output_ports, drawn as a box."""

    has_content = True

    def run(self):
        spec = yaml.safe_load("\n".join(self.content)) or {}
        name = str(spec.get("name", "System"))
        inputs = [str(p) for p in spec.get("input_ports", []) or []]
        outputs = [str(p) for p in spec.get("output_ports", []) or []]
        left = max((len(p) for p in inputs), default=0)
        height = max(len(inputs), len(outputs), 1)
        width = len(name) + 4
        lines = []
        for i in range(height):
            port_in = f"{inputs[i]:>{left}} → " if i < len(inputs) else " " * (left + 3)
            port_out = f" → {outputs[i]}" if i < len(outputs) else ""
            middle = name.center(width - 2) if i == (height - 1) // 2 else " " * (width - 2)
            lines.append(f"{port_in}│{middle}│{port_out}")
        pad = " " * (left + 3)
        text = "\n".join([pad + "┌" + "─" * (width - 2) + "┐", *lines,
                          pad + "└" + "─" * (width - 2) + "┘"])
        return [nodes.literal_block(text=text)]


def setup(app):
    app.add_directive("drakeloop-cli", CliDirective)
    app.add_directive("drakeloop-outputs", OutputsDirective)
    app.add_directive("drakeloop-scenario", ScenarioDirective)
    app.add_directive("drakeloop-effects", EffectsDirective)
    app.add_directive("drakeloop-log-format", LogFormatDirective)
    app.add_directive("pydrake_system", PydrakeSystemDirective)
    _SetupDocstrings(app)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


# ------------------------------------------------------------------ docstrings


def _Indent(line):
    return len(line) - len(line.lstrip())


def PlainDocstring(lines):
    """The project's docstrings are plain text read in an editor: an indented
    block after a blank line is a drawing or an example (a literal block here),
    and |x| is a norm, not a substitution. Edits `lines` in place."""
    out, literal_indent, paragraph_indent, previous = [], None, 0, ""
    for i, line in enumerate(lines):
        if literal_indent is not None:
            if line.strip() and _Indent(line) <= literal_indent:
                literal_indent = None
            else:
                out.append(line)
                continue
        if line.strip():
            after_blank = i > 0 and not lines[i - 1].strip()
            if after_blank and _Indent(line) > paragraph_indent and previous and \
                    not previous.rstrip().endswith("::") and \
                    not previous.lstrip().startswith((":", "-", "*", "..")):
                out += ["::", ""]
                literal_indent = paragraph_indent
                out.append(line)
                continue
            if not after_blank or _Indent(line) <= paragraph_indent or not previous:
                paragraph_indent = _Indent(line)
            previous = line
            line = _EscapeBars(line)
        out.append(line)
    lines[:] = out


def _EscapeBars(line):
    """| outside backticks escaped; a `name` glued to a word (`Model`s) set off
    with an escaped space, as reST wants."""
    if "``" in line or line.count("`") % 2:
        return line
    parts = line.split("`")
    for k in range(0, len(parts), 2):  # outside backticks
        parts[k] = parts[k].replace("|", "\\|")
        if k > 0 and parts[k] and (parts[k][0].isalnum() or parts[k][0] in "^("):
            parts[k] = "\\ " + parts[k]
        if k + 1 < len(parts) and parts[k][-1:].isalnum():
            parts[k] += "\\ "
    return "`".join(parts)


def _ProcessDocstring(app, what, name, obj, options, lines):
    PlainDocstring(lines)


def _SetupDocstrings(app):
    app.connect("autodoc-process-docstring", _ProcessDocstring, priority=600)
