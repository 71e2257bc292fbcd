# A crowded room (issue 5): eight cameras and a stream of people share an
# 8 m x 5 m room with a pillar in the middle and a door at each end. Robots
# must drive around the pillar, the walls and each other; the regression
# test `tests/sim/test_world_scenarios.py` checks from the trace that no two
# robots ever overlap and no robot enters an obstacle or leaves the room.
#
# Scale as in `office`; people walk through (they are not obstacles to the
# robots, which are much smaller than the room's doors).
#
# Numbering: cameras are numbered from 1 here and in plots, from 0 in arrays
# (camera 1 is robot 0); targets are the visitors in order of appearance
# (explicit ones first, then arrivals), "Object 1" in plots, target 0 in
# trace.npz, whose `active` array says when each one is present.
name: crowded
description: >
  Crowded room: eight cameras of 0.15 m radius and people arriving every
  couple of seconds share an 8 m x 5 m room with a pillar; zero collisions
  between robots, with walls or with the pillar.
seed: 0
sim:
  duration: 30.0
  dt: 0.05
  plan_dt: 0.5
  goal_motion: extrapolate
view:
  d_opt: 1.0
  sigma: 0.2
policy:
  kind: paper
  threshold: 0.5
  assignment: greedy
  hysteresis: 0.2
robot_defaults:
  max_speed: 0.6
  max_turn_rate_deg: 360
robots:
  - {position: [1.0, 0.6]}
  - {position: [2.5, 0.6]}
  - {position: [4.0, 0.6]}
  - {position: [5.5, 0.6]}
  - {position: [7.0, 0.6]}
  - {position: [1.0, 4.4]}
  - {position: [4.0, 4.4]}
  - {position: [7.0, 4.4]}
world:
  boundary: [[0, 0], [8, 0], [8, 5], [0, 5]]
  obstacles:
    - {rect: [3.6, 2.1, 4.4, 2.9]}   # pillar
  entrances:
    west: [[0, 1.5], [0, 3.5]]
    east: [[8, 1.5], [8, 3.5]]
  exits:
    west: [[0, 1.5], [0, 3.5]]
    east: [[8, 1.5], [8, 3.5]]
navigation:
  radius: 0.15
  path_margin: 0.05
traffic:
  radius: 0.2
  visitors:
    - {entrance: west, exit: east, enter_at: 0.0, speed: 0.3}
    - {entrance: east, exit: west, enter_at: 0.0, speed: 0.3}
  arrivals:
    rate: 0.5
    stop: 20.0
    speed: [0.25, 0.35]
idle: busy-paths
