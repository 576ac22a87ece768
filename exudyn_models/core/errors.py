"""The error family of ridebio: every error the library raises on purpose is a :class:`RidebioError`.

- :class:`InputError`: an input outside what the library accepts (a parameter, an option, a case,
  a study table), found before any work starts. The message names the input, its value and the
  allowed range. The command line ends with exit status 2.
- :class:`ArgumentTypeError`: an argument of the wrong kind (an :class:`InputError` and a
  ``TypeError``).
- :class:`FileError`: an input file that cannot be read or is not what it claims (a study file,
  a measured profile); an :class:`InputError`, so it too ends with exit status 2.
- :class:`ModelError`: a model that cannot do what was asked of it although the input was valid
  (Exudyn's solver stopping early, a state that leaves the model's range).

``InputError`` and ``FileError`` are ``ValueError`` and ``ModelError`` is a ``RuntimeError``, so code
written against the built-in types keeps working.
"""
from __future__ import annotations


class RidebioError(Exception):
    """Base of every error ridebio raises on purpose."""


class InputError(RidebioError, ValueError):
    """An input outside its allowed range; the message names it, its value and the range."""


class ArgumentTypeError(InputError, TypeError):
    """An argument of a library call of the wrong kind (None, a road where a harmonic road is
    needed, a half car's parameters given to a full car); the message names the argument and what
    it takes. A ``TypeError`` as Python's own, and an :class:`InputError` (exit status 2)."""


class FileError(InputError):
    """An input file that cannot be read or is damaged; the message names the file and what is wrong."""


class ModelError(RidebioError, RuntimeError):
    """A valid model and input that could not be run to the end (the message says where it stopped)."""
