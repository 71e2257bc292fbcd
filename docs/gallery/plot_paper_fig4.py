"""
Two cameras, two people (Figs. 4 and 5)
=======================================

The paper's first simulation: the trajectories with time marks, then each
camera's evaluation over time beside the best a single camera could do.
"""

import matplotlib.pyplot as plt

import frontview as fv
from frontview.plotting.evaluation import plot_evaluation
from frontview.plotting.trajectories import plot_trajectories

trace = fv.simulate(fv.load_scenario("paper-fig4"), seed=0)

fig = plt.figure(figsize=(9, 5), layout="constrained")
plot_trajectories(trace, ax=fig.add_subplot())

# %%
# The evaluation over time: the single-camera curve against the threshold on
# top, each camera's own evaluation below, in the colour of its path.

fig = plt.figure(figsize=(8, 5.5), layout="constrained")
plot_evaluation(trace, axes=list(fig.subplots(2, 1, sharex=True)))
