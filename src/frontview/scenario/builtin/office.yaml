# An office floor (issue 5): a corridor along the south wall, three rooms off
# it through 1.2 m doors, two pillars in the corridor and a desk in each
# room. People come in through the lobby door (west end of the corridor),
# walk to a desk in one of the rooms, stay there for 6 s and leave through the
# lobby or the back door (east end).
#
# Scale: a building, not the Millibots' table top: d_opt = 1.0 m and
# sigma = 0.2 m (the paper's Fig. 2 ratio), robots of 0.15 m radius at up to
# 0.6 m/s, people walking at 0.25-0.35 m/s. The cameras have a 90 degree
# field of view and the walls block their view, so a camera must stand in
# the same room (or corridor) as the people it watches; the planner places
# only at free points that see every target of a group.
#
# Layout (metres): S = [0, 16] x [0, 10]; corridor y in [0, 3]; the wall
# y in [3.0, 3.2] has doors at x in [2.0, 3.2], [7.4, 8.6], [12.8, 14.0];
# room walls at x in [5.3, 5.5] and [10.6, 10.8].
#
# Numbering: cameras are numbered from 1 here and in plots, from 0 in arrays
# (camera 1 is robot 0); targets are the visitors in order of appearance
# (explicit ones first, then arrivals), "Object 1" in plots, target 0 in
# trace.npz, whose `active` array says when each one is present.
name: office
description: >
  Office floor: a corridor with two pillars, three rooms with desks behind
  1.2 m doors. People enter at the lobby, visit a desk for 6 s and leave by
  the lobby or the back door; four cameras with a 90 degree field of view,
  walls blocking the view. Released cameras stop.
seed: 0
sim:
  duration: 90.0
  dt: 0.05
  plan_dt: 0.5
  goal_motion: extrapolate
view:
  d_opt: 1.0
  sigma: 0.2
  fov_deg: 90
policy:
  kind: paper
  threshold: 0.5
  assignment: greedy
  hysteresis: 0.2
robot_defaults:
  max_speed: 0.6
  max_turn_rate_deg: 360
robots:
  - {position: [1.0, 1.0], heading_deg: 0}     # camera 1: corridor, by the lobby
  - {position: [8.0, 1.0], heading_deg: 0}     # camera 2: corridor, middle
  - {position: [15.0, 1.0], heading_deg: 180}  # camera 3: corridor, by the back door
  - {position: [8.0, 8.5], heading_deg: -90}   # camera 4: middle room
world:
  boundary: [[0, 0], [16, 0], [16, 10], [0, 10]]
  obstacles:
    - {rect: [0.0, 3.0, 2.0, 3.2]}     # corridor wall, west of door 1
    - {rect: [3.2, 3.0, 7.4, 3.2]}     # between doors 1 and 2
    - {rect: [8.6, 3.0, 12.8, 3.2]}    # between doors 2 and 3
    - {rect: [14.0, 3.0, 16.0, 3.2]}   # east of door 3
    - {rect: [5.3, 3.2, 5.5, 10.0]}    # wall between rooms 1 and 2
    - {rect: [10.6, 3.2, 10.8, 10.0]}  # wall between rooms 2 and 3
    - {circle: [5.4, 1.5, 0.25]}       # pillars in the corridor
    - {circle: [10.7, 1.5, 0.25]}
    - {rect: [1.5, 6.5, 3.5, 7.5]}     # desks
    - {rect: [7.0, 6.5, 9.0, 7.5]}
    - {rect: [12.5, 6.5, 14.5, 7.5]}
  entrances:
    lobby: [[0, 0.5], [0, 2.5]]
  exits:
    lobby: [[0, 0.5], [0, 2.5]]
    back: [[16, 0.5], [16, 2.5]]
navigation:
  radius: 0.15
  path_margin: 0.05
traffic:
  radius: 0.2
  arrivals:
    rate: 0.08
    stop: 60.0
    entrances: [lobby]
    exits: {lobby: 1, back: 2}
    speed: [0.25, 0.35]
    stops: [[2.5, 5.8], [8.0, 5.8], [13.5, 5.8]]   # in front of the desks
    dwell: 6.0
idle: stop
