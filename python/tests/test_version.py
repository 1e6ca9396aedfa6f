"""The installed package carries the version of the library it was built from."""

import importlib.metadata

import vdyn


def test_the_wheel_has_the_library_version():
    # `vdyn.__version__` is compiled in from the library crate; the wheel's version comes from
    # python/Cargo.toml. A release that bumps one and not the other fails here.
    assert importlib.metadata.version("vdyn") == vdyn.__version__
