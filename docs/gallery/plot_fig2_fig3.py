"""
Where should one camera stand? (Figs. 2 and 3)
==============================================

The evaluation of eq. (5) for one camera and one or two people, with the
optimum of eq. (4) as a star: 1.0 at ``d_opt`` in front of one person, about
0.87 for two people side by side.
"""

import matplotlib.pyplot as plt
import numpy as np

import frontview as fv
from frontview.plotting.field import plot_field

spec = fv.ViewSpec(d_opt=2.0, sigma=0.4)
fig = plt.figure(figsize=(11, 4.5), layout="constrained")
left, right = fig.subplots(1, 2)
plot_field([[0.0, 0.0, np.pi / 2]], spec, ax=left, resolution=151, title="Fig. 2: one person")
plot_field([[-1.0, 0.0, np.pi / 2], [1.0, 0.0, np.pi / 2]], spec, ax=right, resolution=151,
           title="Fig. 3: two people")
