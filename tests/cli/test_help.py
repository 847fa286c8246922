"""Every option of every verb says what it is (issue 23, item 5)."""

import argparse

from drakeloop.cli import Parser


def _Options(parser, verb=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _Options(sub, (*verb, name))
        elif action.option_strings:
            yield " ".join(verb), action


def test_every_option_has_a_help_line():
    missing = [f"{verb} {action.option_strings[0]}" for verb, action in _Options(Parser())
               if not action.help]
    assert missing == []
