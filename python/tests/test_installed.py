"""Which orbhls the tests import. CI installs the release wheel into a fresh virtual
environment and sets ORBHLS_EXPECT_INSTALLED=1: the package must then come from that
environment's site-packages, not from python/orbhls of the source tree."""

import os
import sys
import sysconfig
from pathlib import Path

import orbhls
import pytest

SOURCE = Path(__file__).resolve().parents[1] / "orbhls"


@pytest.mark.skipif(
    os.environ.get("ORBHLS_EXPECT_INSTALLED") != "1",
    reason="only where the installed wheel is tested (ORBHLS_EXPECT_INSTALLED=1)",
)
def test_orbhls_is_the_installed_wheel():
    package = Path(orbhls.__file__).resolve().parent
    extension = Path(orbhls._orbhls.__file__).resolve()
    site = {Path(sysconfig.get_path(k)).resolve() for k in ("purelib", "platlib")}
    assert package != SOURCE, f"orbhls imported from the source tree: {package}"
    assert package.parent in site, f"orbhls at {package}, not in {sorted(map(str, site))}"
    assert extension.parent == package, extension
    assert Path(sys.prefix).resolve() in package.parents
    # The wheel's files, as installed by pip: the RECORD of its dist-info lists the extension.
    records = list(package.parent.glob("orbhls-*.dist-info/RECORD"))
    assert len(records) == 1, records
    assert f"orbhls/{extension.name}" in records[0].read_text()
