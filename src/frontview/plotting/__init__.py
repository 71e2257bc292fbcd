"""Plotting: functions take ``ax=None``, return artists, never call ``plt.show()``."""
