"""Sub-commands of the ``frontview`` CLI, one module each (see :mod:`frontview.cli`)."""
