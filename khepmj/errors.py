"""The one error type a user can cause: scripts print it as one line and exit 2."""


class KhepmjError(ValueError):
    """A bad input named with what would be accepted (a file, key, value, start point)."""
