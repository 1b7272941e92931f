"""Every level field must be a finite number: inf and nan passed every range check before."""

import gymnasium as gym
import pytest

import orbcatch  # noqa: F401
from orbcatch.errors import ConfigError


@pytest.mark.parametrize("field", ["gravity", "orb_speed", "orb_radius", "substep_dt", "basket_accel"])
@pytest.mark.parametrize("value", [float("inf"), float("nan"), float("-inf")])
def test_non_finite_level_fields_are_one_config_error(field, value):
    with pytest.raises(ConfigError, match=rf"{field} = .* is not a finite number; allowed: a finite float"):
        gym.make("orbcatch/OrbCatch-v0", level={"base": 1, field: value})


def test_an_out_of_range_level_field_is_a_config_error_naming_the_range():
    with pytest.raises(ConfigError, match=r"orb_speed = -1.0 is out of range; allowed: >= 0"):
        gym.make("orbcatch/OrbCatch-v0", level={"base": 1, "orb_speed": -1.0})
