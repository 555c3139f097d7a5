"""The package version, in one place (imported by the package face and by anything that
records which code produced an output; never import ``bearingdiag`` itself for it)."""

__version__ = "0.1.0"
