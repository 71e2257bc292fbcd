# Section V, second simulation (Figs. 6 and 7 of the paper): a hallway with
# eight cameras and two objects moving from left to right at different
# constant speeds, threshold 0.5.
#
# Numbering: cameras and objects are numbered from 1 here and in plots, as in
# the paper; in arrays (trace.npz) they are numbered from 0, so "camera 6" is
# robot 5 and "Object 1" is target 0.
#
# Set-up, at the Millibots' scale (metres, seconds):
# * d_opt = 0.6 m, sigma = 0.12 m (the paper's Fig. 2 ratio, scaled).
# * The hallway runs along +x, about 1.1 m wide (y from -0.05 to 1.05).
#   Cameras 1-4 stand along its lower wall (y = -0.05, x = 0.5, 1.7, 2.9,
#   4.1) and cameras 5-8 along its upper wall (y = 1.05, x = 0.3, 1.5, 2.7,
#   3.9).
# * Both objects walk along +x, facing where they go: Object 1 at 0.09 m/s
#   from (0.3, 0.55), Object 2 at 0.05 m/s from (0.2, 0.45), so Object 1
#   draws ahead by 0.04 m/s.
# * At first one camera can face both (best single-camera evaluation 0.88):
#   camera 1, the closest to that optimum, watches both and follows the
#   small circles of Fig. 6. As the gap grows the joint view degrades and
#   falls below 0.5 at about t = 5.2 s; at the next planning step (t = 5.5 s)
#   each object gets its own camera. Camera 1, trailing the joint optimum,
#   is the closest robot to Object 2's optimal position and keeps Object 2;
#   camera 6, on the upper wall just ahead, is called in for Object 1.
# * Goals are held between planning steps (goal_motion: hold): a position
#   set-point every dT = 0.5 s, as the paper's robots received. The tracking
#   controller (k_rho = 1.5 /s) then lags behind a moving optimum by about
#   v / k_rho + v dT / 2, which keeps camera 1's steady-state evaluation of
#   Object 2 below 1 (about 0.92). Camera 6 starts ahead of Object 1's
#   optimum; Object 1 walks into camera 6's ideal distance while the robot is
#   still manoeuvring, so camera 6's evaluation overshoots (about 0.95) and
#   then falls to its lagging steady state (about 0.77): the paper's handoff
#   transient.
name: paper-fig6
description: >
  Section V, Figs. 6-7: a hallway with 8 cameras; two objects moving left to
  right at different speeds. Camera 1 watches both until the joint view falls
  below 0.5 (t ~ 5 s); then camera 6 is called in for Object 1 and camera 1
  keeps Object 2, at a steady state below 1 because of controller lag.
seed: 0
sim:
  duration: 15.0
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
  k_rho: 1.5
robot_defaults:
  max_speed: 0.25
robots:
  - {position: [0.5, -0.05], heading_deg: 90}    # camera 1 (lower wall)
  - {position: [1.7, -0.05], heading_deg: 90}    # camera 2
  - {position: [2.9, -0.05], heading_deg: 90}    # camera 3
  - {position: [4.1, -0.05], heading_deg: 90}    # camera 4
  - {position: [0.3, 1.05], heading_deg: -90}    # camera 5 (upper wall)
  - {position: [1.5, 1.05], heading_deg: -90}    # camera 6
  - {position: [2.7, 1.05], heading_deg: -90}    # camera 7
  - {position: [3.9, 1.05], heading_deg: -90}    # camera 8
targets:
  - kind: constant_velocity    # Object 1: 0.09 m/s along +x
    start: [0.3, 0.55]
    velocity: [0.09, 0.0]
  - kind: constant_velocity    # Object 2: 0.05 m/s along +x
    start: [0.2, 0.45]
    velocity: [0.05, 0.0]
