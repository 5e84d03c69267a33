"""``python -m orbhls.validation``: see :mod:`orbhls.validation.cli`."""

import sys

from .cli import main

sys.exit(main())
