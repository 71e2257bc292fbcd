"""The chi-square quantile and tail the perception gates need, without ``scipy.stats``.

``scipy.stats`` takes about half a second to import; these are the special
functions its ``chi2.ppf`` and ``chi2.sf`` evaluate, so the numbers are the same.
"""

from __future__ import annotations

from typing import Any

from scipy import special

__all__ = ["chi2_ppf", "chi2_sf"]


def chi2_ppf(probability: Any, dof: Any) -> Any:
    """Quantile of the chi-square distribution: ``scipy.stats.chi2.ppf``.

    Examples
    --------
    >>> round(float(chi2_ppf(0.99, 2)), 6)
    9.21034
    """
    return 2.0 * special.gammaincinv(0.5 * dof, probability)


def chi2_sf(x: Any, dof: Any) -> Any:
    """Upper tail of the chi-square distribution: ``scipy.stats.chi2.sf``.

    Examples
    --------
    >>> round(float(chi2_sf(9.21034, 2)), 6)
    0.01
    """
    return special.chdtrc(dof, x)
