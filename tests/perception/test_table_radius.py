"""A camera's ``table_radius`` on a table that is not round: perception takes the outline
from the domain, so a radius that disagrees with the table's own is refused in one line."""

from __future__ import annotations

import pytest

from likeme.base.errors import CameraError
from likeme.perception.frames import look_at
from likeme.perception.watch import check_table_radius
from likeme.spec import load_domain, parse_domain

RECTANGLE = {
    "states": ["west", "east", "floor"],
    "table": {"shape": "rectangle", "x": [-0.6, 0.6], "y": [-0.4, 0.4]},
    "regions": {"west": {"shape": "half_plane", "normal": [-1.0, 0.0]},
                "east": {"shape": "half_plane", "normal": [1.0, 0.0]},
                "floor": {"shape": "outside", "reachable": False, "centre": [0.0, 0.9]}},
    "actions": {"go_west": {"skill": "go", "target": "west"},
                "go_east": {"skill": "go", "target": "east"},
                "go_floor": {"skill": "go", "target": "floor"}},
    "kinds": ["mug"],
}


def test_a_round_radius_on_a_rectangular_table_is_refused_naming_the_right_value():
    spec = parse_domain(RECTANGLE, where="rect.toml")
    assert spec.table.radius == pytest.approx((0.6**2 + 0.4**2) ** 0.5)
    wrong = look_at((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0), table_radius=0.6)
    with pytest.raises(CameraError, match=r"table_radius = 0.6 m .*rect.toml.*rectangle.*0\.7211"):
        check_table_radius(wrong, spec)
    check_table_radius(look_at((0.0, 0.0, 1.5), (0.0, 0.0, 0.0), up=(1, 0, 0),
                               table_radius=spec.table.radius), spec)
    check_table_radius(wrong, load_domain(None))   # a round table: the radius may differ
