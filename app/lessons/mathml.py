"""Lesson text: Markdown with LaTeX math → Markdown with MathML (rendered by the browser,
with no script and no internet). ``$$…$$`` is a displayed equation, ``$…$`` inline math;
``\\$`` is a dollar sign.
"""

from __future__ import annotations

import functools
import html
import re

_DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.S)
_INLINE = re.compile(r"(?<![\\$])\$(?!\$)(.+?)(?<![\\$])\$")


@functools.lru_cache(maxsize=4096)
def latex_to_mathml(latex: str, display: bool = False) -> str:
    """MathML for one formula (raises ValueError with the formula when it cannot convert)."""
    from latex2mathml.converter import convert

    try:
        out = convert(latex.strip(), display="block" if display else "inline")
    except Exception as e:  # latex2mathml raises various errors for bad input
        raise ValueError(f"cannot render the formula {latex.strip()!r}: {e}") from None
    return out


def formulas(markdown: str) -> list[tuple[str, bool]]:
    """Every (LaTeX, display) of a text, in order."""
    out = [(m.group(1), True) for m in _DISPLAY.finditer(markdown)]
    rest = _DISPLAY.sub(" ", markdown)
    out += [(m.group(1), False) for m in _INLINE.finditer(rest)]
    return out


def render(markdown: str) -> str:
    """The text with every formula replaced by MathML; a formula that does not convert is
    shown as code (and :func:`formulas` + :func:`latex_to_mathml` report it in ``check``)."""

    def one(match, display):
        try:
            math = latex_to_mathml(match.group(1), display)
        except ValueError:
            return f"<code>{html.escape(match.group(1))}</code>"
        return f"\n\n{math}\n\n" if display else math

    text = _DISPLAY.sub(lambda m: one(m, True), markdown)
    text = _INLINE.sub(lambda m: one(m, False), text)
    return text.replace("\\$", "$")


@functools.lru_cache(maxsize=32)
def symbolic_formulas(robot: str, show: tuple[str, ...]) -> tuple[str, ...]:
    """The lesson's formulas derived with sympy for ``robot`` (symbols, not numbers): LaTeX
    strings, in ``show``'s order (``app.dynamics.symbolic``)."""
    from app.dynamics import load_robot
    from app.dynamics.symbolic import symbolic_model

    latex = symbolic_model(load_robot(robot), numeric=False).latex(short=True)
    return tuple(latex[name] for name in show)
