"""The dynamics engine's errors in the student's language, by their code.

The engine (:mod:`app.dynamics`) raises :class:`~app.dynamics.DynamicsError` with a ``code``
and ``fields`` (the names and numbers that make it useful); each language says it from the
texts ``engine.<code>`` of ``app/texts/<lang>/engine.yaml``. :func:`error_text` is what the
classroom, the lab and the API show: the coded error in ``lang``, or, for an error without a
code (numpy's, or a message already turned into text), its English message, marked so in
another language.

Pure Python: used by the classroom, the lab and the web API.
"""

from __future__ import annotations

from app import i18n
from app.dynamics.errors import INTERNAL, DynamicsError


def error_text(error: BaseException | str, lang: str) -> str:
    """``error`` said in ``lang`` ("pt" or "en"), its names and numbers kept."""
    if isinstance(error, DynamicsError):
        return error.text(lang)  # an uncoded one (code "internal") is marked as English
    return i18n.t(f"engine.{INTERNAL}", lang, message=str(error))
