"""The taper of the spectra and of the run-up's synchronous fit."""

from __future__ import annotations

import numpy as np

__all__ = ["hann"]


def hann(n: int, *, periodic: bool) -> np.ndarray:
    """The Hann window of ``n`` points: periodic (the DFT's, scipy's ``get_window("hann",
    n)``) or symmetric (``fftbins=False``). numpy's ``hanning``, which agrees with scipy's
    to rounding: importing scipy.signal for it took 0.8 s of every ``simulate`` and
    ``runup`` command's start."""
    if periodic and n > 1:
        return np.hanning(n + 1)[:-1]
    return np.hanning(n) if n > 1 else np.ones(n)
