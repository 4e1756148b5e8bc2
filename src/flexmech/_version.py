"""The version of flexmech, in one place (read by pyproject.toml and stored in datasets)."""

__version__ = "0.1.0"

#: When this version was made (UTC, ISO 8601): the date of the commit that set it. The
#: ``date_created`` of a dataset made outside a git checkout (from an installed wheel);
#: in a checkout it is the date of the commit checked out. Changed with ``__version__``.
__version_date__ = "2026-12-12T08:37:29Z"
