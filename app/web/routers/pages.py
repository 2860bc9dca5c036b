"""``/``: the start page (pt-BR by default, ``?lang=en``): the robots, the lab, the API.

One self-contained HTML page: inline CSS, no script, no font or file from anywhere else.
Its words are the ``start_*`` texts of ``app/texts/<lang>/web.yaml``.
"""

from __future__ import annotations

from html import escape

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse

from app.i18n import LANGUAGES, has, t

from ..deps import LibraryDep, SettingsDep
from ..library import RobotLibrary
from ..settings import Settings

router = APIRouter(tags=["pages"])

JOINT_LETTER = {"revolute": "R", "prismatic": "P"}
"""A joint type's letter in the robots' list (the same in every language)."""


CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#1d2430;
background:#f6f7f9;line-height:1.45}
header{background:#1f3a5f;color:#fff;padding:1.2rem 2rem}
header h1{margin:0;font-size:1.8rem}header p{margin:.3rem 0 0}
main{max-width:60rem;margin:0 auto;padding:1rem 2rem 2rem}
nav{display:flex;gap:1rem;flex-wrap:wrap;align-items:center;margin:1rem 0}
a{color:#1f5fa8}a.button{background:#1f5fa8;color:#fff;padding:.55rem 1rem;border-radius:.4rem;
text-decoration:none;font-weight:600}a.lang{margin-left:auto}
ul.robots{list-style:none;padding:0;display:grid;gap:.8rem;
grid-template-columns:repeat(auto-fill,minmax(17rem,1fr))}
ul.robots li{background:#fff;border:1px solid #d8dde5;border-radius:.5rem;padding:.8rem 1rem}
li h3{margin:0 0 .2rem;font-size:1.05rem}li p{margin:.3rem 0}
code{background:#eef1f5;padding:0 .25rem;border-radius:.2rem}.meta{color:#5a6475;font-size:.9rem}
"""


def _lang(value: str | None, default: str) -> str:
    if not value:
        return default
    return "en" if value.lower().startswith("en") else "pt"


def _word(key: str, code: str, lang: str) -> str:
    """The text ``key`` in ``lang``, or ``code`` itself when there is none (a new view or kind
    the start page has no word for yet)."""
    return t(key, lang) if has(key) else code


def start_page(library: RobotLibrary, settings: Settings, lang: str, root: str) -> str:
    """The start page's HTML in ``lang`` ("pt" or "en"); ``root`` prefixes the app's paths."""

    def say(key: str) -> str:  # a text of the data files, as HTML
        return escape(t(key, lang))

    items = []
    for name in library.names:
        model, info = library.models[name], library.info[name]
        title = info.title.get(lang) or info.title.get("pt") or name
        description = info.description.get(lang) or info.description.get("pt") or ""
        types = " ".join(JOINT_LETTER[k] for k in model.joint_type)
        joints = say("start_joint" if model.n == 1 else "start_joints")
        view = _word(f"start_view_{info.view}", info.view, lang)
        kind = _word(f"start_kind_{info.kind}", info.kind, lang)
        items.append(
            f'<li id="robot-{escape(name)}"><h3>{escape(str(title))}</h3>'
            f"<p>{escape(str(description))}</p>"
            f'<p class="meta"><code>{escape(name)}</code> · {model.n} {joints} ({types}) · '
            f"{escape(view)} · {escape(kind)}</p>"
            f'<p class="meta"><a href="{escape(root)}/api/robots/{escape(name)}">'
            f"{say('start_parameters')}</a></p></li>"
        )
    robots = f'<ul class="robots">{"".join(items)}</ul>' if items else f"<p>{say('start_none')}</p>"
    other = next(code for code in LANGUAGES if code != lang)
    return f"""<!DOCTYPE html>
<html lang="{say("start_html_lang")}">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Dinâmica Lab</title>
<link rel="icon" href="data:,">
<style>{CSS}</style>
</head>
<body>
<header><h1>Dinâmica Lab</h1><p>{say("start_tagline")}</p></header>
<main>
<p>{say("start_intro")}</p>
<nav>
<a class="button" id="lab-link" href="{escape(settings.lab_url)}">{say("start_lab")}</a>
<a id="docs-link" href="{escape(root)}/docs">{say("start_docs")}</a>
<a id="teacher-link" href="{escape(root)}/teacher/?lang={lang}">{say("start_teacher")}</a>
<a class="lang" id="lang-link" href="{escape(root)}/?lang={other}"
 hreflang="{other}">{say("start_other_language")}</a>
</nav>
<h2>{say("start_robots")}</h2>
{robots}
</main>
</body>
</html>
"""


@router.get("/", response_class=HTMLResponse, summary="Start page", include_in_schema=False)
def index(
    request: Request, library: LibraryDep, settings: SettingsDep, lang: str | None = None
) -> HTMLResponse:
    """The start page, in pt-BR (default) or English (``?lang=en``)."""
    chosen = _lang(lang, settings.default_lang)
    root = request.scope.get("root_path", "").rstrip("/")
    html = start_page(library, settings, chosen, root)
    return HTMLResponse(html, headers={"Content-Language": t("start_html_lang", chosen)})
