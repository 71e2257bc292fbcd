# Section V, first simulation (Figs. 4 and 5 of the paper): two objects at
# constant but different speeds, two cameras, threshold 0.5.
#
# Numbering: cameras and objects are numbered from 1 here and in plots, as in
# the paper; in arrays (trace.npz) they are numbered from 0, so "camera 1" is
# robot 0 and "Object 2" is target 1.
#
# Set-up, at the Millibots' scale (metres, seconds):
# * d_opt = 0.6 m and sigma = 0.12 m: the paper's Fig. 2 ratio (2 and 0.4)
#   scaled to a 7 cm robot.
# * Both objects walk along the same direction, 40 degrees (up and to the
#   right), facing where they go. Object 1 starts at the origin at 0.04 m/s;
#   Object 2 starts 0.67 m behind it along the track and 0.25 m to its left,
#   at twice the speed (0.08 m/s), so it catches up by 0.04 m/s.
# * While the gap is long no single camera can face both well: the best
#   single-camera evaluation (eq. 5) starts at 0.35 and rises as the gap
#   closes, crossing the 0.5 threshold at about t = 5.05 s. The planner runs
#   every dT = 0.5 s, so it first sees a good joint view at t = 5.5 s.
# * Camera 1 starts near Object 2's optimal position and camera 2 to the right
#   of Object 1's, so the closest-robot rule gives camera 1 Object 2 and
#   camera 2 Object 1. The joint optimum lies beside the trailing Object 2's
#   optimum (the camera must be about d_opt from both, so it sits near the
#   bisector of the pair, which passes close to the trailing object's
#   optimum): camera 1 is the closer and takes both; camera 2 is released and
#   stops.
# * Goals are held between planning steps (goal_motion: hold): the robots get
#   a position set-point every dT, as the paper's Millibots did, and their
#   tracking controller regulates to it (k_rho = 2 /s). The resulting lag keeps
#   each camera's evaluation below the optimum while its object moves.
name: paper-fig4
description: >
  Section V, Figs. 4-5: two objects at different constant speeds, two cameras;
  camera 1 watches Object 2 and camera 2 Object 1 until the best single-camera
  view of both crosses 0.5 (t ~ 5 s), then camera 1 takes both and camera 2 stops.
seed: 0
sim:
  duration: 12.0
  dt: 0.02
  plan_dt: 0.5
  goal_motion: hold
view:
  d_opt: 0.6
  sigma: 0.12
policy:
  kind: paper
  threshold: 0.5
  assignment: greedy
  hysteresis: 0.2
controller:
  kind: kanayama
  k_rho: 2.0
robot_defaults:
  max_speed: 0.25
robots:
  - position: [-0.6, 0.4]     # camera 1
    heading_deg: 0
  - position: [0.9, 0.0]      # camera 2
    heading_deg: 90
targets:
  - kind: constant_velocity   # Object 1: 0.04 m/s along 40 degrees
    start: [0.0, 0.0]
    velocity: [0.0306, 0.0257]
  - kind: constant_velocity   # Object 2: 0.08 m/s along 40 degrees, behind and left
    start: [-0.674, -0.239]
    velocity: [0.0613, 0.0514]
