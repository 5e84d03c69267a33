"""What every experiment's analysis is given: the settings, the figure folder and the models."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import orbhls

from .analysis import wrench_at_base
from .plotting import Figures
from .runs import Result, Settings


@dataclass
class Context:
    settings: Settings
    figures: Figures
    _models: dict = field(default_factory=dict)

    def orbital(self, result: Result) -> orbhls.Model:
        """The floating-base orbital robot of a run's scenario (its ``orbital.urdf``)."""
        path = (self.settings.scenarios / result.config["orbital"]["urdf"]).resolve()
        if path not in self._models:
            self._models[path] = orbhls.Model.from_urdf(path, floating_base=True)
        return self._models[path]

    def wrench_at_base(self, result: Result) -> np.ndarray:
        """``J_b^T F_e`` of a run: the F/T reading given to the HLS moved to {B} at the measured
        joints (series ``q`` and ``f_e_measured``)."""
        frame = result.config["orbital"].get("ee_frame", "tool")
        s = result.series
        return wrench_at_base(self.orbital(result), s["q"], s["f_e_measured"], frame)
