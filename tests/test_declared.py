"""Declarations check and normalise every value when an instance is made, and record what they hold."""

from dataclasses import FrozenInstanceError, dataclass

import pytest

from aemadm_arena.declared import Declared, at_least, between, flag, names, param, whole
from aemadm_arena.errors import ArgumentTypeError, ArgumentValueError


@dataclass(frozen=True)
class Speed(Declared):
    rate: float = param(0.5, "how often, in (0, 1]", check=between(0.0, 1.0, low_open=True))
    limit: float = param(2.0, "the most, >= rate", check=at_least(0.0))
    steps: int = param(3, "how many, >= 1", check=whole(1))
    loud: bool = param(False, "say so", check=flag)
    mode: str = param("fast", "which", choices=("fast", "slow"))
    tags: tuple[str, ...] | None = param(None, "labels", check=names)
    tables: object = param(None, "from Python only", recorded=False)

    def _relations(self) -> None:
        if self.limit < self.rate:
            raise ArgumentValueError(f"limit ({self.limit}) must be >= rate ({self.rate})")


def test_values_are_normalised_and_none_stands_where_it_is_the_default():
    speed = Speed(rate=1, limit=3, tags=["a", "b"])
    assert speed.rate == 1.0 and type(speed.rate) is float and speed.tags == ("a", "b") and speed.tables is None
    with pytest.raises(FrozenInstanceError):
        speed.rate = 0.2


@pytest.mark.parametrize(
    ("given", "error", "match"),
    [
        ({"rate": 0}, ArgumentValueError, r"rate must lie in \(0.0, 1.0\]; got 0.0"),
        ({"rate": "x"}, ArgumentTypeError, r"rate must be a real number; got str"),
        ({"limit": -1}, ArgumentValueError, r"limit must lie in \[0.0, inf\); got -1.0"),
        ({"steps": 1.5}, ArgumentTypeError, r"steps must be an int; got float"),
        ({"steps": 0}, ArgumentValueError, r"steps must be >= 1; got 0"),
        ({"loud": 1}, ArgumentTypeError, r"loud must be a bool; got int"),
        ({"mode": "warp"}, ArgumentValueError, r"mode must be one of 'fast', 'slow'; got 'warp'"),
        ({"tags": "ab"}, ArgumentTypeError, r"tags must be a list of names; got str"),
        ({"tags": ["a", "a"]}, ArgumentValueError, r"tags must be distinct non-empty names"),
        ({"rate": 0.9, "limit": 0.5}, ArgumentValueError, r"limit \(0.5\) must be >= rate \(0.9\)"),
    ],
)
def test_a_bad_value_is_refused_naming_the_parameter(given, error, match):
    with pytest.raises(error, match=match):
        Speed(**given)


def test_parse_refuses_an_undeclared_name_listing_the_declared_ones_with_the_close_one():
    with pytest.raises(ArgumentTypeError, match=r"'speed' takes no parameter 'rat' \(it takes: limit, loud, .*'rate'"):
        Speed.parse({"rat": 0.1}, owner="'speed'")
    assert Speed.parse({"rate": 0.25}, owner="'speed'") == Speed(rate=0.25)


def test_of_takes_an_instance_a_mapping_or_none_and_refuses_another_declaration():
    made = Speed(rate=0.25)
    assert Speed.of(made, owner="'speed'") is made
    assert Speed.of({"rate": 0.25}, owner="'speed'") == made and Speed.of(None, owner="'speed'") == Speed()

    @dataclass(frozen=True)
    class Other(Declared):
        pass

    with pytest.raises(ArgumentTypeError, match="params of 'speed' must be a Speed; got a Other"):
        Speed.of(Other(), owner="'speed'")


def test_record_is_json_ready_and_leaves_out_the_unrecorded():
    record = Speed(tags=("a",), tables={"x": 1}).record()
    assert record == {"rate": 0.5, "limit": 2.0, "steps": 3, "loud": False, "mode": "fast", "tags": ["a"]}
    assert Speed.defaults()["steps"] == 3 and Speed.help()["mode"] == "which (fast | slow)"
