"""Tick locators for figures of many panels: only the ticks that are drawn.

Imported by the plotting functions at call time (it imports matplotlib).
"""

from __future__ import annotations

from matplotlib.ticker import MaxNLocator

#: Relative slack on the view limits for a tick on the edge [fraction of the view span].
_EDGE = 1e-9


class InViewLocator(MaxNLocator):
    """A :class:`~matplotlib.ticker.MaxNLocator` that returns only the ticks in view.

    MaxNLocator also returns a tick beyond each end of the view; matplotlib builds a Tick
    (five artists) for every location a locator returns, drawn or not, and on a figure of
    12 panels building ticks is a third of the drawing time.
    """

    def __call__(self) -> list[float]:
        if self.axis is None:  # not attached to an axis yet: nothing is in view
            return []
        low, high = sorted(self.axis.get_view_interval())
        slack = _EDGE * (high - low)
        return [float(v) for v in super().__call__() if low - slack <= v <= high + slack]
