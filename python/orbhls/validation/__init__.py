"""The validation report of orbhls against the paper's experiments (Mishra et al., Sec. VI):
``docs/validation.md`` and its figures, regenerated from runs of the shipped scenarios through
the public API (:meth:`orbhls.Scenario.from_dict`, :meth:`orbhls.Scenario.run`,
:class:`orbhls.Model`).

    python -m orbhls.validation [--quick] [--out DIR] [--root REPO] [--jobs N]

Needs matplotlib (``pip install orbhls[validation]``) and the repository's ``assets/``
(``--root``, default: the current folder).

Modules: :mod:`.claims` (the paper's claims, their measured values and verdict rules),
one module per experiment (:mod:`.scenario1_fixed`, :mod:`.scenario1_vehicle`,
:mod:`.scenario2`, :mod:`.theorems`, :mod:`.delay_sweep`, :mod:`.cutoff_sweep`), each with
``runs(settings)`` and ``analyse(context, results)``; :mod:`.runs` (changed keys and the
runs), :mod:`.analysis`, :mod:`.plotting` and :mod:`.report` (the markdown).
"""

from .cli import generate, main

__all__ = ["generate", "main"]
