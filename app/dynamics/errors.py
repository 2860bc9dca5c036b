"""Errors raised by the dynamics engine: a code and its fields, worded in any language.

Every error is a ``ValueError`` subclass that carries a ``code`` ("mass_not_positive") and
``fields`` (plain values: str, int, float, bool, lists or tuples of them) that name the body,
joint, file or argument at fault and the numbers of the condition it violates, so a student (or
the lab, which shows the message in the student's language) can act on it without reading a
traceback. The sentences live in ``app/texts/<lang>/engine.yaml`` under ``engine.<code>``;
``str(error)`` is the English one, :meth:`DynamicsError.text` any language's.

Three fields are worded by this module, not by a text:

- ``who``: the subject, said before the sentence ("link 'link2': ..."): a ``[kind, name]``
  pair (kind one of :data:`SUBJECTS`, worded by ``engine.who.<kind>``) or a text shown as is;
  ``batch``, the index of the bad entry of a batch, is said after it;
- ``within``: the file or table the error was found in, said first ("robot.yaml: ...");
- a list of tuples in a field with an ``engine.item.<field>`` text: each tuple worded by it
  (``{0} has {1}``), joined by commas;
- ``what``: a quantity, worded by ``engine.what.<what>`` when there is such a text (else shown
  as is); ``part`` the same for what a mesh is used for (``engine.part.visual``).

Errors pickle with their code and fields (engine results cross process boundaries).
"""

from __future__ import annotations

from typing import Any

from app import i18n

SUBJECTS = ("link", "joint", "robot", "body", "frame", "mesh", "state")
"""Kinds of ``who`` subjects (``["link", "link2"]``), each worded by ``engine.who.<kind>``."""

WORDED = ("what", "part")
"""Fields whose value names a text ``engine.<field>.<value>`` (a quantity, a mesh's use)."""

INTERNAL = "internal"
"""The code of an error no student or API user can cause (a bug in the caller): its one field,
``message``, is English in every language."""


def plain(value: Any) -> Any:
    """``value`` as plain Python data (numpy scalars and arrays become floats, ints, lists)."""
    if isinstance(value, (str, bool, int, float)) or value is None:
        return value
    if hasattr(value, "tolist"):  # numpy scalar or array
        return plain(value.tolist())
    if isinstance(value, tuple):
        return tuple(plain(v) for v in value)
    if isinstance(value, (list, set, frozenset)):
        return [plain(v) for v in value]
    return repr(value)


def subject(kind: str, name: object) -> list:
    """The ``who`` field of an error about ``kind`` ``name``: ``subject("link", "link2")``."""
    return [kind, str(name)]


def _words(fields: dict[str, Any], lang: str) -> tuple[str, dict[str, Any]]:
    """(prefix, fields to format the sentence with) for ``fields`` in ``lang``."""
    out = dict(fields)
    prefix = ""
    within = out.pop("within", None)
    if within:
        prefix += f"{within}: "
    who = out.pop("who", None)
    batch = out.pop("batch", None)
    if who is not None:
        said = _who(who, lang)
        if batch:
            said = i18n.t("engine.who.batch", lang, who=said, index=batch)
        prefix += f"{said}: "
    for name in WORDED:
        value = out.get(name)
        if isinstance(value, str) and i18n.has(f"engine.{name}.{value}"):
            out[name] = i18n.t(f"engine.{name}.{value}", lang)
    for name, value in out.items():
        if isinstance(value, (list, tuple)) and i18n.has(f"engine.item.{name}"):
            item = i18n.t(f"engine.item.{name}", lang)
            out[name] = ", ".join(item.format(*v) for v in value)
    return prefix, out


def _who(who: Any, lang: str) -> str:
    if isinstance(who, (list, tuple)) and len(who) == 2 and who[0] in SUBJECTS:
        return i18n.t(f"engine.who.{who[0]}", lang, name=who[1])
    if who == "body":  # the inertia functions' default name
        return i18n.t("engine.who.unnamed_body", lang)
    return str(who)


def _rebuild(cls: type, code: str, fields: dict[str, Any]) -> DynamicsError:
    error = cls.__new__(cls)
    DynamicsError.__init__(error, code, **fields)
    return error


class DynamicsError(ValueError):
    """Base class of the engine's input errors: ``DynamicsError(code, **fields)``.

    Attributes:
        code: the error's code; its texts are ``engine.<code>`` in ``app/texts/*/engine.yaml``.
        fields: the names and numbers the texts are filled with (plain values).

    An old-style ``DynamicsError("a sentence")`` (no such code, no fields) is kept as the
    code :data:`INTERNAL` with that sentence as its message.
    """

    def __init__(self, code: str, /, **fields: Any) -> None:
        if not i18n.has(f"engine.{code}") and not fields:
            code, fields = INTERNAL, {"message": str(code)}
        self.code = code
        self.fields = {k: plain(v) for k, v in fields.items()}
        super().__init__(self.text("en"))

    def text(self, lang: str) -> str:
        """The error's sentence in ``lang`` ("pt" or "en"), its names and numbers filled in."""
        prefix, fields = _words(self.fields, lang)
        return prefix + i18n.t(f"engine.{self.code}", lang).format(**fields)

    def within(self, where: str) -> DynamicsError:
        """The same error (same type, code and fields) said as found in ``where`` (a file)."""
        inner = self.fields.get("within")
        return self.amended(within=f"{where}: {inner}" if inner else where)

    def amended(self, **fields: Any) -> DynamicsError:
        """The same error (same type and code) with some fields added or changed."""
        return _rebuild(type(self), self.code, {**self.fields, **fields})

    def __reduce__(self):
        return _rebuild, (type(self), self.code, self.fields)


class InertiaError(DynamicsError):
    """A mass, centre of mass or inertia tensor that no physical body can have."""


class StateError(DynamicsError):
    """A joint state (θ, θ̇, θ̈, τ, f_ext) of the wrong shape or with NaN / inf."""


class RobotFileError(DynamicsError):
    """A robot description that cannot be read: missing, not XML, unsupported joint, ..."""
