# An atrium (issue 5): an open 20 m x 14 m hall with a doorway in each wall,
# four planters and a fountain in the middle. Most people cross from the
# west door to the east door (around the fountain); some come from or go to
# the north and south doors. Five cameras.
#
# Released cameras drive to waiting spots learnt online from where people
# walk (idle: busy-paths, the paper's "learning about the most transited
# paths", Section VI); `examples/busy_paths_experiment.py` compares that
# with stopping where they were released.
#
# Scale as in `office`: d_opt = 1.0 m, sigma = 0.2 m, robots of 0.15 m radius
# at up to 0.6 m/s, people at 0.25-0.35 m/s; no field-of-view limit.
#
# Numbering: cameras are numbered from 1 here and in plots, from 0 in arrays
# (camera 1 is robot 0); targets are the visitors in order of appearance
# (explicit ones first, then arrivals), "Object 1" in plots, target 0 in
# trace.npz, whose `active` array says when each one is present.
name: atrium
description: >
  Atrium: an open hall with four doorways, planters and a fountain; people
  arrive at random (mostly west to east) and five cameras follow them.
  Released cameras wait at the busiest spots learnt so far (idle: busy-paths).
seed: 0
sim:
  duration: 120.0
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
  - {position: [3.0, 3.0]}     # camera 1
  - {position: [3.0, 11.0]}    # camera 2
  - {position: [17.0, 3.0]}    # camera 3
  - {position: [17.0, 11.0]}   # camera 4
  - {position: [10.0, 2.0]}    # camera 5
world:
  boundary: [[0, 0], [20, 0], [20, 14], [0, 14]]
  obstacles:
    - {circle: [10.0, 7.0, 1.2]}   # fountain
    - {circle: [6.0, 4.5, 0.5]}    # planters
    - {circle: [14.0, 4.5, 0.5]}
    - {circle: [6.0, 9.5, 0.5]}
    - {circle: [14.0, 9.5, 0.5]}
  entrances:
    west: [[0, 6], [0, 8]]
    east: [[20, 6], [20, 8]]
    north: [[9, 14], [11, 14]]
    south: [[9, 0], [11, 0]]
  exits:
    west: [[0, 6], [0, 8]]
    east: [[20, 6], [20, 8]]
    north: [[9, 14], [11, 14]]
    south: [[9, 0], [11, 0]]
navigation:
  radius: 0.15
  path_margin: 0.05
traffic:
  radius: 0.2
  arrivals:
    rate: 0.1
    stop: 100.0
    entrances: {west: 4, north: 1, south: 1}
    exits: {east: 4, north: 1, south: 1}
    speed: [0.25, 0.35]
idle:
  kind: busy-paths
  cell: 0.5
  min_spacing: 3.0   # spread the waiting robots along the traffic, not in one cluster
  warmup: 20
