"""Loaders, checked on the real shipped maps (MovingAI, ROS map_server) and on bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from planharness.errors import MapFormatError
from planharness.maps import builtin_map_names, builtin_map_path, load_map, read_scen
from planharness.maps.builtin import builtin_scen_path, maps_root


def test_movingai_first_line_is_the_top_row() -> None:
    g = load_map("paper/static-dense")
    lines = builtin_map_path("paper/static-dense").read_text().splitlines()[4:]  # type: ignore[union-attr]
    assert g.shape == (20, 20)
    assert g.occ.sum() == 115  # the README's count
    for r, line in enumerate(lines):
        assert g.occ[19 - r].tolist() == [c == "@" for c in line]


def test_scen_coordinates_are_column_and_row_from_top() -> None:
    g = load_map("movingai/room-32-32-4")
    problems = read_scen(builtin_scen_path("movingai/room-32-32-4"))  # type: ignore[arg-type]
    assert len(problems) == 130
    starts = np.array([p.start for p in problems])
    goals = np.array([p.goal for p in problems])
    assert g.point_free(starts).all() and g.point_free(goals).all()
    # Swapping x and y puts starts on blocked cells (the SOURCE.md check): the frame matters.
    assert not g.point_free(starts[:, ::-1]).all()


@pytest.mark.parametrize("name", [n for n in builtin_map_names() if n.startswith("movingai/")])
def test_every_movingai_map_and_scen_parses(name: str) -> None:
    g = load_map(name)
    problems = read_scen(builtin_scen_path(name))  # type: ignore[arg-type]
    assert problems and all((p.width, p.height) == (g.width, g.height) for p in problems)


# Counts from data/maps/ros/SOURCE.md (nav2 map_io rules, trinary).
ROS_COUNTS = {
    "ros/turtlebot3_world_tb3": (384, 384, 7939, 795, 138722, (-10.0, -10.0), 0.05),
    "ros/nav2_depot": (307, 604, 179481, 5947, 0, (0.0, 0.0), 0.05),
    "ros/nav2_TenByTen": (10, 10, 78, 20, 2, (0.0, 0.0), 1.0),
}


@pytest.mark.parametrize("name", sorted(ROS_COUNTS))
def test_ros_maps_follow_map_server(name: str) -> None:
    h, w, n_free, n_occ, n_unknown, origin, res = ROS_COUNTS[name]
    g = load_map(name)
    assert g.shape == (h, w)
    assert g.resolution == res and tuple(g.origin) == origin
    assert g.unknown is not None and int(g.unknown.sum()) == n_unknown
    assert int((g.occ & ~g.unknown).sum()) == n_occ
    assert int((~g.occ).sum()) == n_free  # unknown counts as occupied by default
    g_free = load_map(name, unknown="free")
    assert int((~g_free.occ).sum()) == n_free + n_unknown


def test_ros_image_is_flipped_into_the_frame(tmp_path: Path) -> None:
    from PIL import Image

    img = np.full((2, 3), 254, np.uint8)
    img[0, 0] = 0  # top-left pixel black = occupied
    Image.fromarray(img).save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    g = load_map(tmp_path / "m.yaml")
    assert g.occ[1, 0] and g.occ.sum() == 1  # top image row = top grid row (index H-1)
    assert g.extent == pytest.approx((1.0, 1.3, 2.0, 2.2))
    (tmp_path / "n.yaml").write_text("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                     "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    assert load_map(tmp_path / "n.yaml").occ.sum() == 5  # negated: white is occupied


def test_ascii_grid(tmp_path: Path) -> None:
    (tmp_path / "g.txt").write_text("; a comment\n..#\n@..\n\n")
    g = load_map(tmp_path / "g.txt")
    assert g.occ.tolist() == [[True, False, False], [False, False, True]]


@pytest.mark.parametrize(("name", "text", "needle"), [
    ("ragged.txt", "...\n..\n", "ragged.txt:2: row has 2 cells"),
    ("chars.txt", "..x\n", "unknown cell characters ['x']"),
    ("short.map", "type octile\nheight 3\nwidth 2\nmap\n..\n..\n", "height 3 but 2 map rows"),
    ("nomap.map", "type octile\nheight 1\nwidth 1\n", "no 'map' line"),
    ("terrain.map", "type octile\nheight 1\nwidth 2\nmap\n.?\n", "unknown terrain ['?']"),
    ("bad.yaml", "image: [\n", "not valid YAML"),
    ("keys.yaml", "image: x.pgm\n", "missing key 'resolution'"),
    ("yaw.yaml", "image: x.pgm\nresolution: 1\norigin: [0, 0, 0.5]\noccupied_thresh: 0.6\n"
                 "free_thresh: 0.2\n", "only axis-aligned maps"),
    ("img.yaml", "image: none.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.6\n"
                 "free_thresh: 0.2\n", "which does not exist"),
    ("m.png", "", "unknown map format '.png'"),
])
def test_malformed_maps_give_one_line_naming_the_file(tmp_path: Path, name: str, text: str,
                                                      needle: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(MapFormatError) as info:
        load_map(path)
    message = str(info.value)
    assert needle in message and name in message and "\n" not in message


def test_unknown_builtin_name_lists_builtins() -> None:
    with pytest.raises(MapFormatError, match="no built-in map of that name"):
        load_map("paper/nope")


def test_shipped_data_has_provenance() -> None:
    for collection in ("movingai", "ros", "paper"):
        assert (maps_root() / collection / "SOURCE.md").is_file()
