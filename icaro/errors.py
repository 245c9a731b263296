"""Exception classes of icaro: each message says what was wrong and what was expected, on one line."""

from __future__ import annotations


class IcaroError(Exception):
    """Base class of every error icaro raises on purpose (the command line turns it into exit 2)."""


class ParamsError(IcaroError, ValueError):
    """A parameter file (or a parameter set built in code) is missing a key or holds a bad value."""


class InputError(IcaroError, ValueError):
    """An argument has the wrong shape, holds non-finite values, or names what does not exist (a frame
    asked of a robot that has no such link)."""


class ReachError(IcaroError, ValueError):
    """A state lies outside the legs' reach or within the singularity margin (q_3 near zero)."""


class ClosureError(IcaroError, RuntimeError):
    """The loop-closure solver of the multibody model did not converge for a sample."""


class SingularityError(ClosureError):
    """A sample of a motion whose closure is past the singularity bound (its condition number named);
    the caller that knows where the motion came from adds what to change."""


class CaseError(IcaroError, ValueError):
    """A validation case file is missing, unreadable or invalid."""


class OutputError(IcaroError, ValueError):
    """An output path that icaro must not (or cannot) write: it would replace something icaro did not make."""


class DescriptionError(IcaroError, ValueError):
    """A robot's URDF or loop-closure sidecar that icaro cannot use (names the file and the key)."""
