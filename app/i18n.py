"""Every text the app shows, in Brazilian Portuguese and English, read from data files.

The texts live in ``app/texts/<lang>/*.yaml`` (one folder per language, one file per part of
the app: ``lab.yaml``, ``engine.yaml`` …); each file maps ``key: text``. A key is unique across
the files of a language, both languages have the same keys, and a text's ``{placeholders}``
(:meth:`str.format` fields) are the same in both (``tests/test_texts.py`` checks it). Nothing
here imports the rest of the app: the engine, the classroom, the lab and the web pages all read
their words through :func:`t`.

``DINAMICA_TEXTS`` (an environment variable) or :func:`use_folder` points at another folder of
the same shape (a course that rewords the lab, or a test).
"""

from __future__ import annotations

import os
import string
from collections.abc import Iterator, Mapping
from pathlib import Path

import yaml

# libyaml's parser when PyYAML was built with it (~10× faster), the same safe subset.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

LANGUAGES = ("pt", "en")
"""Language codes, default first: pt = português do Brasil, en = English."""

LANGUAGE_NAMES = {"pt": "Português (Brasil)", "en": "English"}
"""Each language named in itself (the language switch shows these in every language)."""

TEXTS_DIR = Path(os.environ.get("DINAMICA_TEXTS", Path(__file__).resolve().parent / "texts"))

TEXT: dict[str, dict[str, str]] = {}
"""key → {language: text}, filled from the data files (changed in place by :func:`use_folder`)."""


class TextsError(ValueError):
    """The text files are broken: a duplicate key, a key missing in one language, a text that
    is not a string, or different placeholders in the two languages."""


def read_folder(folder: Path) -> dict[str, dict[str, str]]:
    """key → {language: text} from ``folder/<lang>/*.yaml``; raises :class:`TextsError`."""
    folder = Path(folder)
    by_lang: dict[str, dict[str, str]] = {}
    where: dict[tuple[str, str], str] = {}
    for lang in LANGUAGES:
        texts: dict[str, str] = {}
        files = sorted((folder / lang).glob("*.yaml"))
        if not files:
            raise TextsError(f"no text files in {folder / lang}")
        for path in files:
            data = yaml.load(path.read_text(encoding="utf-8"), Loader=_YAML_LOADER) or {}
            if not isinstance(data, dict):
                raise TextsError(f"{path}: must map keys to texts")
            for key, text in data.items():
                if not isinstance(key, str) or not isinstance(text, str):
                    raise TextsError(f"{path}: {key!r} must be a text, got {type(text).__name__}")
                if key in texts:
                    raise TextsError(f"{path}: {key!r} is also in {where[(lang, key)]}")
                texts[key] = text
                where[(lang, key)] = path.name
        by_lang[lang] = texts
    first, *others = LANGUAGES
    out: dict[str, dict[str, str]] = {}
    for key in by_lang[first]:
        entry = {first: by_lang[first][key]}
        for lang in others:
            if key not in by_lang[lang]:
                raise TextsError(f"{key!r} has no {lang} text (in {where[(first, key)]})")
            entry[lang] = by_lang[lang][key]
            if placeholders(entry[lang]) != placeholders(entry[first]):
                raise TextsError(
                    f"{key!r}: placeholders differ, {first} {sorted(placeholders(entry[first]))}"
                    f" vs {lang} {sorted(placeholders(entry[lang]))}"
                )
        out[key] = entry
    for lang in others:
        extra = set(by_lang[lang]) - set(out)
        if extra:
            raise TextsError(f"{sorted(extra)} have a {lang} text but no {first} one")
    return out


def use_folder(folder: Path) -> None:
    """Read the texts from ``folder`` from now on (every :func:`t` sees them at once)."""
    texts = read_folder(folder)
    TEXT.clear()
    TEXT.update(texts)


def t(key: str, lang: str, **fields: object) -> str:
    """The text ``key`` in language ``lang`` with its ``{fields}`` filled in.

    Raises:
        KeyError: an unknown key or language (a bug in the app, not a user error).
    """
    text = TEXT[key][lang]
    return text.format(**fields) if fields else text


def both(key: str, *, first: str = "pt", **fields: object) -> str:
    """The text ``key`` in both languages, ``first`` first: ``"<pt> / <en>"`` (what a refusal
    says when the language of whoever reads it is not known: an HTTP API answer, a console)."""
    order = sorted(LANGUAGES, key=lambda lang: lang != first)
    return " / ".join(t(key, lang, **fields) for lang in order)


class Text(Mapping[str, str]):
    """One key's text in every language, read at each use (so :func:`use_folder` changes it
    too): ``DIVERGED = Text("classroom_diverged")``, then ``DIVERGED["pt"]``."""

    def __init__(self, key: str):
        self.key = key

    def __getitem__(self, lang: str) -> str:
        return TEXT[self.key][lang]

    def __iter__(self) -> Iterator[str]:
        return iter(TEXT[self.key])

    def __len__(self) -> int:
        return len(TEXT[self.key])

    def __repr__(self) -> str:
        return f"Text({self.key!r})"


def has(key: str) -> bool:
    """Whether ``key`` has a text."""
    return key in TEXT


def placeholders(text: str) -> set[str]:
    """The names of the ``{fields}`` of a format string."""
    return {name for _, name, _, _ in string.Formatter().parse(text) if name}


use_folder(TEXTS_DIR)
