"""
Eight cameras along a hallway (Figs. 6 and 7)
=============================================

The paper's second simulation: two people walk left to right at different
speeds past eight cameras. Camera 1 watches both at first; when they drift
apart, its view of the pair falls below the threshold and a second camera is
called in. The evaluation plot shows the handoff, and camera 1's steady state
below 1 while its controller lags the moving optimum, as the paper remarks.
"""

import matplotlib.pyplot as plt

import frontview as fv
from frontview.plotting.evaluation import plot_evaluation
from frontview.plotting.trajectories import plot_trajectories

trace = fv.simulate(fv.load_scenario("paper-fig6"), seed=0)

fig = plt.figure(figsize=(10, 4.5), layout="constrained")
plot_trajectories(trace, ax=fig.add_subplot())

# %%
# The evaluation over time: the best a single camera could do against the
# threshold on top, each camera's own evaluation below.

fig = plt.figure(figsize=(8, 5.5), layout="constrained")
plot_evaluation(trace, axes=list(fig.subplots(2, 1, sharex=True)))

# %%
# The run's summary numbers, as ``frontview run`` writes them to ``metrics.json``:

metrics = fv.compute_metrics(trace)
print(f"mean evaluation {metrics.mean_evaluation:.3f}, coverage {metrics.coverage:.0%}, "
      f"handoffs {metrics.handoffs}")
