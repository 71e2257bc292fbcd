"""Region: construction, validation messages, geometry queries, doorways."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from _world_layouts import random_region
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Point, box

from frontview.errors import ScenarioError
from frontview.world.region import Portal, Region

ROOM = [[0, 0], [10, 0], [10, 8], [0, 8]]
PILLAR = [[4, 3], [6, 3], [6, 5], [4, 5]]


def room(**kw):
    return Region(boundary=ROOM, obstacles=[PILLAR], **kw)


def test_area_edges_and_bounds_by_hand():
    r = room()
    assert r.area == pytest.approx(80 - 4)  # 10 x 8 minus the 2 x 2 pillar
    assert r.edges.shape == (8, 2, 2)  # 4 walls + 4 pillar sides
    assert r.bounds == (0.0, 0.0, 10.0, 8.0)
    assert r.diameter == pytest.approx(math.hypot(10, 8))


@given(st.integers(0, 10_000))
def test_free_space_is_on_the_left_of_every_edge(seed):
    r = random_region(seed)
    a, b = r.edges[:, 0], r.edges[:, 1]
    d = b - a
    mid = 0.5 * (a + b)
    length = np.hypot(*d.T)
    # a small step off each edge's middle (overlapping obstacles leave micrometre edges)
    step = np.minimum(1e-6, 1e-3 * length)[:, None]
    normal = np.column_stack([-d[:, 1], d[:, 0]]) / length[:, None]
    left, right = mid + step * normal, mid - step * normal
    assert r.is_free(left).all()
    assert not r.is_free(right).any()


def test_is_free_and_clearance_by_hand():
    r = room()
    assert r.is_free([[1.0, 1.0], [5.0, 4.0], [11.0, 1.0]]).tolist() == [True, False, False]
    assert r.is_free([6.0, 4.0]) is True  # on the pillar's side: closed free space
    # (3.5, 4) is 0.5 m from the pillar: free with clearance 0.5, not with 0.6
    assert r.is_free([3.5, 4.0], clearance=0.5) and not r.is_free([3.5, 4.0], clearance=0.6)


def test_wall_distance_is_signed_by_hand():
    r = room()
    d = r.wall_distance([[1.0, 4.0], [3.0, 4.0], [5.0, 3.5], [-2.0, 4.0]])
    # 1 m from the west wall; 1 m from the pillar; 0.5 m inside it; 2 m outside S
    assert d.tolist() == pytest.approx([1.0, 1.0, -0.5, -2.0])
    assert isinstance(r.wall_distance([1.0, 4.0]), float)


def test_eroded_keeps_mitred_corners_by_hand():
    r = Region.from_polygon(box(0, 0, 10, 10).difference(box(4, 4, 6, 6)))
    e = r.eroded(0.5)
    # the hole grows to [3.5, 6.5]^2 with square corners, the outline shrinks to [0.5, 9.5]^2
    assert e.area == pytest.approx(9.0**2 - 3.0**2)
    assert r.eroded(0.5) is e  # cached
    with pytest.raises(ValueError, match="clearance must be a finite number >= 0"):
        r.eroded(-1.0)


def test_nearest_free_by_hand():
    r = room()
    out = r.nearest_free([[12.0, 4.0], [1.0, 1.0], [5.0, 3.2]], clearance=0.5)
    # outside east wall -> 9.5; a free point stays; inside the pillar near its south side -> 2.5
    np.testing.assert_allclose(out, [[9.5, 4.0], [1.0, 1.0], [5.0, 2.5]], atol=1e-12)


@given(st.integers(0, 10_000), st.sampled_from([0.0, 0.3]))
def test_sample_free_is_free_and_deterministic(seed, clearance):
    r = random_region(seed)
    pts = r.sample_free(50, seed=seed, clearance=clearance)
    assert pts.shape == (50, 2)
    assert (r.wall_distance(pts) >= clearance - 1e-9).all()
    assert np.array_equal(pts, r.sample_free(50, seed=seed, clearance=clearance))


def test_sample_free_rejects_bad_input():
    r = room()
    with pytest.raises(ValueError, match="n must be an integer >= 0"):
        r.sample_free(-1)
    with pytest.raises(ValueError, match="no free space is 9 m away"):
        r.sample_free(3, clearance=9)


def test_from_polygon_holes_become_obstacles():
    poly = box(0, 0, 4, 4).difference(box(1, 1, 2, 2))
    r = Region.from_polygon(poly, obstacles=[[[3, 3], [3.5, 3], [3.5, 3.5]]])
    assert len(r.obstacles) == 2
    assert r.area == pytest.approx(16 - 1 - 0.125)
    with pytest.raises(ScenarioError, match="must be a shapely Polygon"):
        Region.from_polygon(Point(0, 0))


def test_overlapping_obstacles_merge():
    a, b = [[1, 1], [3, 1], [3, 3], [1, 3]], [[2, 2], [4, 2], [4, 4], [2, 4]]
    r = Region(boundary=ROOM, obstacles=[a, b])
    assert r.area == pytest.approx(80 - 7)  # two 2x2 squares overlapping on 1x1
    assert r.edges.shape == (4 + 8, 2, 2)  # the union's outline has 8 sides


# -- validation ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"boundary": [[0, 0], [1, 0]]}, r"Region\.boundary needs at least 3 points, got 2"),
        ({"boundary": [0, 1, 2]}, r"Region\.boundary must have shape \(N, 2\)"),
        ({"boundary": "abc"}, r"Region\.boundary must be a list of \[x, y\] points"),
        ({"boundary": [[0, 0], [1, 1], [2, 2]]}, r"Region\.boundary has zero area"),
        ({"boundary": [[0, 0], [1, 1], [1, 0], [0, 1]]},
         r"Region\.boundary is not a simple polygon"),
        ({"boundary": [[0, 0], [1, 0], [math.nan, 1]]}, r"Region\.boundary must be finite"),
        ({"boundary": ROOM, "obstacles": [[[9, 1], [11, 1], [11, 2], [9, 2]]]},
         r"Region\.obstacles\[0\] is not inside Region\.boundary"),
        ({"boundary": ROOM, "obstacles": [PILLAR, [[20, 1], [21, 1], [21, 2]]]},
         r"Region\.obstacles\[1\] is not inside Region\.boundary"),
        ({"boundary": ROOM, "obstacles": [[[0, 0], [1, 1], [1, 0], [0, 1]]]},
         r"Region\.obstacles\[0\] is not a simple polygon"),
        ({"boundary": ROOM, "obstacles": [ROOM]}, r"Region\.obstacles leave no free space"),
        ({"boundary": ROOM, "obstacles": np.array(PILLAR)},
         r"Region\.obstacles must be a list of polygons, got one \(N, 2\) array"),
        ({"boundary": ROOM, "obstacles": 3}, r"Region\.obstacles must be a list of polygons"),
        ({"boundary": ROOM, "entrances": {"door": [[2, 1], [3, 1]]}},
         r"Region\.entrances\['door'\] .* is not on the outer boundary"),
        # both ends on the boundary, but the segment cuts across the corner
        ({"boundary": ROOM, "exits": {"cut": [[9, 0], [10, 1]]}},
         r"Region\.exits\['cut'\] .* is not on the outer boundary"),
        ({"boundary": ROOM, "obstacles": [[[2, 0], [4, 0], [4, 1], [2, 1]]],
          "entrances": {"door": [[3, 0], [5, 0]]}},
         r"Region\.entrances\['door'\] is blocked by an obstacle"),
        ({"boundary": ROOM, "entrances": {"door": [[1, 0], [1, 0]]}},
         r"Region\.entrances\['door'\] has zero length"),
        ({"boundary": ROOM, "entrances": {"door": [[1, 0]]}},
         r"Region\.entrances\['door'\] must be two finite points"),
        ({"boundary": ROOM, "entrances": {"": [[1, 0], [2, 0]]}},
         r"Region\.entrances\[''\] must be a non-empty string"),
        ({"boundary": ROOM, "entrances": [1, 2]}, r"Region\.entrances must map names to"),
        ({"boundary": ROOM, "exits": [Portal(name="a", segment=[[1, 0], [2, 0]]),
                                      Portal(name="a", segment=[[3, 0], [4, 0]])]},
         r"Region\.exits has duplicate names \['a'\]"),
    ],
)
def test_region_validation_names_the_field(kwargs, match):
    with pytest.raises(ScenarioError, match=match):
        Region(**kwargs)


def test_portal_validation():
    with pytest.raises(ScenarioError, match=r"Portal\.name must be a non-empty string, got 3"):
        Portal(name=3, segment=[[0, 0], [1, 0]])
    with pytest.raises(ScenarioError, match=r"Portal\.segment must be \[\[x0, y0\], \[x1, y1\]\]"):
        Portal(name="a", segment=[["a", 0], [1, 0]])
    with pytest.raises(ScenarioError, match=r"Portal\.segment has zero length"):
        Portal(name="a", segment=[[1, 1], [1, 1]])


# -- scenario-file form ------------------------------------------------------------------------


def test_from_mapping_shapes_by_hand():
    r = Region.from_mapping({
        "boundary": ROOM,
        "obstacles": [{"rect": [1, 1, 3, 2]}, {"circle": [7, 4, 1.0], "sides": 4}, PILLAR],
        "entrances": {"west": [[0, 1], [0, 3]]},
        "exits": {"west": [[0, 1], [0, 3]], "east": [[10, 5], [10, 7]]},
    })
    # rect 2 x 1; a 4-sided circle of radius 1 is a square of diagonal 2 (area 2); pillar 4
    assert r.area == pytest.approx(80 - 2 - 2 - 4)
    assert [p.name for p in r.exits] == ["west", "east"]
    assert r.portal("east").length == 2.0


def test_mapping_round_trip():
    r = room(entrances={"s": [[1, 0], [2, 0]]}, exits={"n": [[8, 8], [9, 8]]})
    again = Region.from_mapping(r.to_mapping())
    assert again.to_mapping() == r.to_mapping()
    assert again.area == r.area


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ([1, 2], r"world must be a mapping with a 'boundary'"),
        ({"obstacles": []}, r"world\.boundary is missing"),
        ({"boundary": ROOM, "obstacle": []},
         r"world\.obstacle is not a known key; did you mean 'obstacles'\?"),
        ({"boundary": ROOM, "zzz": 1}, r"world\.zzz is not a known key; known keys"),
        ({"boundary": ROOM, "obstacles": "rect"}, r"world\.obstacles must be a list"),
        ({"boundary": ROOM, "obstacles": [{"rect": [3, 1, 1, 2]}]},
         r"world\.obstacles\[0\]\.rect must be \[xmin, ymin, xmax, ymax\] with xmin < xmax"),
        ({"boundary": ROOM, "obstacles": [{"rect": "x"}]}, r"world\.obstacles\[0\]\.rect must be"),
        ({"boundary": ROOM, "obstacles": [{"circle": [1, 1, -1]}]},
         r"world\.obstacles\[0\]\.circle must be \[x, y, radius\] with radius > 0"),
        ({"boundary": ROOM, "obstacles": [{"circle": [5, 5, 1], "sides": 2}]},
         r"world\.obstacles\[0\]\.sides must be an integer >= 3, got 2"),
        ({"boundary": ROOM, "obstacles": [{"rectangle": [1, 1, 2, 2]}]},
         r"world\.obstacles\[0\] must be a list of \[x, y\].*did you mean 'rect'\?"),
        ({"boundary": ROOM, "obstacles": [PILLAR, [[9, 1], [11, 1], [11, 2]]]},
         r"world\.obstacles\[1\] is not inside Region\.boundary"),
        ({"boundary": ROOM, "entrances": [[0, 1], [0, 2]]}, r"world\.entrances must map names to"),
        ({"boundary": ROOM, "exits": {"door": [[2, 1], [3, 1]]}},
         r"world\.exits\['door'\] .* is not on the outer boundary"),
        ({"boundary": [[0, 0], [1, 1], [1, 0], [0, 1]]},
         r"world\.boundary is not a simple polygon"),
    ],
)
def test_from_mapping_errors_name_the_key_path(data, match):
    with pytest.raises(ScenarioError, match=match):
        Region.from_mapping(data)


def test_from_mapping_where_prefix():
    with pytest.raises(ScenarioError, match=r"^scenario\.world\.boundary needs at least 3 points"):
        Region.from_mapping({"boundary": [[0, 0], [1, 1]]}, where="scenario.world")


# -- doorways ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("segment", "normal"),
    [
        ([[1, 0], [3, 0]], [0, 1]),  # south wall: into S is +y
        ([[10, 2], [10, 3]], [-1, 0]),  # east wall
        ([[5, 8], [4, 8]], [0, -1]),  # north wall, written right to left
        ([[0, 6], [0, 7]], [1, 0]),  # west wall
    ],
)
def test_inward_normal_and_portal_samples(segment, normal):
    r = room(entrances={"d": segment})
    assert r.inward_normal("d").tolist() == pytest.approx(normal)
    pts = r.sample_portal("d", 20, seed=4, inset=0.3)
    door = shapely.LineString(segment)
    # every sample is 0.3 m inside S, straight in from a point of the doorway
    back = pts - 0.3 * np.asarray(normal)
    assert np.allclose(shapely.distance(shapely.points(back), door), 0.0, atol=1e-12)
    assert r.is_free(pts).all()
    assert np.array_equal(pts, r.sample_portal("d", 20, seed=4, inset=0.3))


def test_portal_lookup():
    r = room(entrances={"south": [[1, 0], [2, 0]]},
             exits={"south": [[1, 0], [2, 0]], "n": [[3, 8], [4, 8]]})
    assert r.portal("south", kind="exit") is r.exits[0]
    assert r.portal("south") is r.entrances[0]
    with pytest.raises(KeyError, match="no exit named 'soth'; did you mean 'south'"):
        r.portal("soth", kind="exit")
    with pytest.raises(ValueError, match="kind must be 'entrance', 'exit' or None"):
        r.portal("south", kind="door")
    with pytest.raises(ValueError, match="inset must be a finite number >= 0"):
        r.sample_portal("n", 3, inset=-1)
    other = Portal(name="x", segment=[[0, 1], [0, 2]])
    with pytest.raises(KeyError, match="is not a doorway of this region"):
        r.inward_normal(other)
