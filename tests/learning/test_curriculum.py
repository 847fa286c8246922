"""The curriculum factor follows its rule (k ← k^0.997 from 0.3) and survives a
resume through its JSON."""

import json
import math

import pytest

from drakeloop.errors import InputError
from drakeloop.learning.common.curriculum import Curriculum


def test_the_factor_follows_the_slides_rule():
    c = Curriculum()
    assert c.factor == pytest.approx(0.3)
    k = 0.3
    for _ in range(500):
        c, k = c.Next(), k ** 0.997
        assert c.factor == pytest.approx(k, rel=1e-12)
    # by hand: 0.3^(0.997^180) = exp(ln 0.3 · 0.5823) = 0.496
    assert Curriculum(iteration=180).factor == pytest.approx(0.496, abs=1e-3)
    assert 0.999 < Curriculum(iteration=3000).factor < 1.0


def test_a_resumed_curriculum_continues_where_it_stopped():
    c = Curriculum(0.2, 0.99)
    for _ in range(37):
        c = c.Next()
    stored = json.loads(json.dumps(c.ToJson()))
    assert stored["factor"] == pytest.approx(math.exp(math.log(0.2) * 0.99 ** 37))
    resumed = Curriculum.FromJson(stored)
    assert resumed == c and resumed.Next().factor == c.Next().factor


@pytest.mark.parametrize("doc, message", [
    ({"start": 0.0}, "start must be in"), ({"rate": 1.5}, "rate must be in"),
    ({"iteration": -1}, "iteration must be an integer"),
    ({"iteration": "3"}, "iteration must be an integer"),
    ({"speed": 1}, r"unknown key\(s\) \['speed'\]"), ([], "expected a mapping"),
])
def test_bad_curriculum_documents_are_named(doc, message):
    with pytest.raises(InputError, match=f"run.json: .*{message}"):
        Curriculum.FromJson(doc, "run.json")
