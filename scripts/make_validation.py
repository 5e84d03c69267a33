#!/usr/bin/env python3
"""Regenerates docs/validation.md and its figures docs/validation/*.png: runs the validation
package of orbhls (python/orbhls/validation, `python -m orbhls.validation`) on this repository.

    python3 scripts/make_validation.py [--quick] [--out DIR] [--jobs N]

Needs orbhls installed from this checkout with the validation extra (matplotlib):
`pip install ".[validation]"`. `--quick` shortens the runs and the sweeps; `--out` (default
docs/) is where validation.md and validation/ are written.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

try:
    from orbhls.validation import main
except ImportError as e:
    sys.exit(f'{e}; install orbhls with the validation extra: pip install "{ROOT}[validation]"')

sys.exit(main(["--root", str(ROOT), "--out", str(ROOT / "docs"), *sys.argv[1:]]))
