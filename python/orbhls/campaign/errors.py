"""The campaign's errors and the check for its optional dependencies."""

from __future__ import annotations

import importlib
from types import ModuleType

from .._orbhls import OrbhlsError


class CampaignError(OrbhlsError):
    """A campaign that cannot be run: a bad campaign file (an unknown key, a value outside
    the scenario's valid range, a bad distribution parameter, an empty grid, a method not
    valid on the scenario), or an output folder that holds another campaign.

    An :class:`orbhls.OrbhlsError`, so a ``ValueError``; the message names the campaign
    file and the key, e.g. ``campaign c.toml: [[dispersion]] key "facility.errors.mas":
    ...``.
    """


def require(module: str, extra: str) -> ModuleType:
    """Imports an optional dependency.

    Parameters
    ----------
    module
        The module to import, e.g. ``"pyarrow"``.
    extra
        The extra of the ``orbhls`` package that installs it, e.g. ``"campaign"``.

    Returns
    -------
    ModuleType
        The module.

    Raises
    ------
    ImportError
        The module is not installed; the message names the extra to install.
    """
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"{module} is needed here: install it with `pip install orbhls[{extra}]`"
        ) from e
