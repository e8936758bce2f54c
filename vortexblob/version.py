"""The package version (one place, read by the build and by run.json)."""

__version__ = "0.1.0"
