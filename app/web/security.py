"""The web layer's defences that are not about one endpoint's input: security headers (with a
Content-Security-Policy per page), the lab relay's Origin check and per-address limits.

Content-Security-Policy
    Every response gets :data:`BASE_POLICY` (``default-src 'self'``, ``connect-src 'self'``,
    ``frame-ancestors 'self'``, ``base-uri 'self'``, ``form-action 'self'``,
    ``object-src 'none'``) unless its route set its own or :class:`SecurityHeaders` was given a
    policy for its path. Pages allow their own inline ``<script>`` and ``<style>`` by sha256
    hash, computed once from what the app itself serves (:func:`inline_hashes`), never from a
    response at request time (that would also bless an injected script).

    viser's client page (``viser/client/build/index.html``) is one self-extracting page: an
    inline script decompresses (zstd in WebAssembly) the app's CSS and code and inserts them as
    an inline ``<style>`` and an inline module ``<script>``. Measured in Chromium 156 with the
    policy enforced (``tests/test_browser_security.py``: no ``securitypolicyviolation``, the
    lab's panels and scene appear), it needs:

    - both scripts' hashes (:func:`viser_client_hashes` decodes the page as its script does,
      so the second hash is that of the installed viser's code);
    - ``'wasm-unsafe-eval'``: the zstd decoder and other WebAssembly modules;
    - ``'unsafe-eval'``: viser's Gaussian-splat sorter (WebAssembly with embind, which builds
      its glue with ``Function(...)``) starts with the page; without it the lab works but the
      page throws an ``EvalError`` at start. It also lets viser's run-JavaScript message run,
      which is why the page only ever connects to this server's own relay (``connect-src
      'self'`` and the ``?websocket=`` check of :func:`app.server.mount_lab`);
    - ``worker-src blob:``: the websocket and other workers are blob URLs;
    - ``style-src 'unsafe-inline'``: Mantine and emotion insert ``<style>`` elements at run
      time (a hash of each cannot be known in advance);
    - ``img-src data: blob:``, ``font-src data:``; ``connect-src data: blob:``: a WebAssembly
      module fetched from a data: URL, the environment map's image from a blob: URL.

    None of it names another host: ``connect-src`` allows this origin's http and ws only.

Other headers
    ``X-Content-Type-Options: nosniff``, ``Referrer-Policy: same-origin``,
    ``X-Frame-Options: SAMEORIGIN`` on every HTTP response. :class:`SecurityHeaders` is pure
    ASGI: websockets pass through untouched.

The relay's Origin (:func:`origin_refusal`)
    A browser always sends ``Origin`` with a websocket handshake. Accepted: an Origin whose
    host and port are the request's ``Host`` (same origin), or one listed in
    ``Settings.allowed_origins``. A handshake without Origin comes from a program, not a page:
    accepted only from this machine's own address, 127.0.0.1 or ::1 (test tools and
    benchmarks on the teacher's machine), refused from anywhere else.

Per-address limits (:class:`ConnectionLimits`)
    New relay connections per second per client address (a token bucket) and open tabs per
    address; both generous by default, a classroom NAT may put a whole class behind one
    address. A refusal (429 with a ``detail``) happens before the relay connects to the lab, so
    it costs nearly nothing. Clients at 127.0.0.1 or ::1 are not counted unless
    ``Settings.ws_limit_loopback``: they are programs on this machine (a benchmark, or a
    reverse proxy that does not send ``X-Forwarded-For``, which would put the whole class in
    one bucket; uvicorn takes the client address from ``X-Forwarded-For`` sent from loopback).
"""

from __future__ import annotations

import base64
import hashlib
import ipaddress
import logging
import re
import time
from collections.abc import Callable, Iterable, Mapping
from functools import lru_cache
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlsplit

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.i18n import both

log = logging.getLogger(__name__)

BASE_POLICY: dict[str, tuple[str, ...]] = {
    "default-src": ("'self'",),
    "connect-src": ("'self'",),
    "img-src": ("'self'", "data:"),
    "object-src": ("'none'",),
    "base-uri": ("'self'",),
    "form-action": ("'self'",),
    "frame-ancestors": ("'self'",),
}
"""Every response's policy unless a page needs more (data: images: the pages' icon is
``data:,``)."""

OTHER_HEADERS: tuple[tuple[bytes, bytes], ...] = (
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"same-origin"),
    (b"x-frame-options", b"SAMEORIGIN"),
)


def policy(**directives: Iterable[str]) -> str:
    """:data:`BASE_POLICY` with ``directives`` added (``script_src=...`` → ``script-src``);
    a directive given replaces the base one. Returns the header's value."""
    merged = dict(BASE_POLICY)
    for name, sources in directives.items():
        merged[name.replace("_", "-")] = tuple(dict.fromkeys(sources))
    return "; ".join(f"{name} {' '.join(sources)}" for name, sources in merged.items())


def sha256_source(text: str) -> str:
    """The CSP source expression ``'sha256-…'`` of an inline script or style's text."""
    # The browser hashes the element's text after the HTML parser's newline normalisation.
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    return f"'sha256-{base64.b64encode(digest).decode('ascii')}'"


class _Inline(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=False)
        self.scripts: list[str] = []
        self.styles: list[str] = []
        self._into: list[str] | None = None
        self._text: list[str] = []

    def handle_starttag(self, tag, attrs) -> None:
        if tag == "script" and not any(name == "src" for name, _ in attrs):
            self._into, self._text = self.scripts, []
        elif tag == "style":
            self._into, self._text = self.styles, []

    def handle_data(self, data) -> None:
        if self._into is not None:
            self._text.append(data)

    def handle_endtag(self, tag) -> None:
        if self._into is not None and tag in ("script", "style"):
            self._into.append("".join(self._text))
            self._into = None


def inline_hashes(html: str) -> tuple[list[str], list[str]]:
    """(script hashes, style hashes): the ``'sha256-…'`` sources of every inline ``<script>``
    (without ``src``) and ``<style>`` element of ``html``."""
    parser = _Inline()
    parser.feed(html)
    parser.close()
    return (
        list(dict.fromkeys(sha256_source(s) for s in parser.scripts)),
        list(dict.fromkeys(sha256_source(s) for s in parser.styles)),
    )


# ------------------------------------------------------------------------- viser's page
_VISER_ALPHABET = (
    "!#$%()*+,-./0123456789:;=?@ABCDEFGHIJKLMNOPQRSTUVWXYZ[\\]^_abcdefghijklmnopqrstuvwxyz{|}~"
)
_VISER_SCRIPT = re.compile(r'<script data-p="([^"]*)" data-ss="(\d+)" data-cs="(\d+)">', re.ASCII)


def _viser_decode(text: str) -> bytes:
    """The base-88 decoding of viser's page script (``de`` in ``index.html``)."""
    index = {c: i for i, c in enumerate(_VISER_ALPHABET)}
    whole, rest = divmod(len(text), 5)
    out = bytearray()
    for k in range(0, 5 * whole, 5):
        v = 0
        for c in text[k : k + 5]:
            v = v * 88 + index[c]
        out += (v & 0xFFFFFFFF).to_bytes(4, "big")
    if rest:
        v = 0
        for c in text[5 * whole :]:
            v = v * 88 + index[c]
        out += (v % 256 ** (rest - 1)).to_bytes(rest - 1, "big")
    return bytes(out)


@lru_cache(maxsize=4)
def viser_client_hashes(path: Path) -> tuple[list[str], list[str]] | None:
    """(script hashes, style hashes) viser's client page at ``path`` needs: its inline
    script's and those of the code and CSS it extracts (zstd, as the page does), or None if
    the page is not in the self-extracting format this knows (a viser upgrade)."""
    html = path.read_text(encoding="utf-8")
    scripts, styles = inline_hashes(html)
    match = _VISER_SCRIPT.search(html)
    if match is None:
        return None
    try:
        import zstandard  # viser's own dependency

        ss, cs = int(match.group(2)), int(match.group(3))
        raw = zstandard.ZstdDecompressor().decompress(
            _viser_decode(match.group(1)), max_output_size=ss + cs
        )
        css, code = raw[:ss].decode("utf-8"), raw[ss : ss + cs].decode("utf-8")
    except Exception as e:  # a changed format: the caller falls back and says so
        log.warning("viser's client page could not be decoded for its CSP hashes: %s", e)
        return None
    if cs:
        scripts.append(sha256_source(code.removeprefix("\ufeff")))
    if ss:
        styles.append(sha256_source(css.removeprefix("\ufeff")))
    return scripts, styles


def viser_client_policy(path: Path) -> str:
    """The Content-Security-Policy of viser's client page (measured: see the module's doc)."""
    hashes = viser_client_hashes(path)
    if hashes is None:
        log.warning(
            "viser's client page is not in the known self-extracting format: its CSP allows "
            "inline scripts ('unsafe-inline') instead of their hashes"
        )
        scripts = ["'unsafe-inline'"]
    else:
        scripts = hashes[0]
    return policy(
        script_src=["'self'", *scripts, "'wasm-unsafe-eval'", "'unsafe-eval'"],
        worker_src=["'self'", "blob:"],
        style_src=["'self'", "'unsafe-inline'"],
        img_src=["'self'", "data:", "blob:"],
        font_src=["'self'", "data:"],
        connect_src=["'self'", "data:", "blob:"],
    )


def page_policy(html: str, *, scripts: bool = True) -> str:
    """The policy of one of the app's own pages: its inline scripts and styles by hash;
    ``scripts=False``: no script at all."""
    script_hashes, style_hashes = inline_hashes(html)
    script_src = ["'self'", *script_hashes] if scripts else ["'none'"]
    return policy(script_src=script_src, style_src=["'self'", *style_hashes])


# ------------------------------------------------------------------------- middleware
class SecurityHeaders:
    """ASGI middleware: the security headers on every HTTP response.

    Args:
        app: the ASGI app.
        policies: path (below ``root_path``) → Content-Security-Policy, or a callable
            ``(scope) → policy or None``; None or a path not listed: :data:`BASE_POLICY`.
            A Content-Security-Policy the route set itself is kept.
    """

    def __init__(
        self,
        app: ASGIApp,
        policies: Mapping[str, str] | Callable[[Scope], str | None] | None = None,
    ) -> None:
        self.app = app
        self.policies = policies or {}
        self.default = policy().encode("ascii")

    def _policy(self, scope: Scope) -> bytes:
        if callable(self.policies):
            chosen = self.policies(scope)
        else:
            chosen = self.policies.get(relative_path(scope))
        return chosen.encode("ascii") if chosen else self.default

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", ()))
                present = {name.lower() for name, _ in headers}
                if b"content-security-policy" not in present:
                    headers.append((b"content-security-policy", self._policy(scope)))
                headers.extend(h for h in OTHER_HEADERS if h[0] not in present)
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, send_with_headers)


def relative_path(scope: Scope) -> str:
    """The request's path without the app's ``root_path``."""
    path, root = scope.get("path", ""), scope.get("root_path", "")
    if root and path.startswith(root):
        return path[len(root) :] or "/"
    return path


# ------------------------------------------------------------------------- the relay
def _port(scheme: str, port: int | None) -> int:
    return port if port is not None else (443 if scheme in ("https", "wss") else 80)


def normalize_origin(origin: str) -> str | None:
    """``scheme://host:port`` (lower case, default port filled in) of an Origin, or None."""
    try:
        parts = urlsplit(origin.strip())
        port = parts.port
    except ValueError:
        return None
    if parts.scheme not in ("http", "https") or not parts.hostname:
        return None
    host = parts.hostname.lower()
    host = f"[{host}]" if ":" in host else host
    return f"{parts.scheme}://{host}:{_port(parts.scheme, port)}"


THIS_MACHINE = (ipaddress.ip_address("127.0.0.1"), ipaddress.ip_address("::1"))


def is_this_machine(address: str | None) -> bool:
    """Whether a client is this machine's own programs: exactly 127.0.0.1 or ::1 (the
    teacher's tools, a benchmark, a local reverse proxy). Other loopback aliases (127.0.0.2, …)
    count as any classroom machine (``bench/abuse.py`` attacks from one)."""
    try:
        ip = ipaddress.ip_address(address) if address is not None else None
    except ValueError:
        return False
    if ip is not None and ip.version == 6 and ip.ipv4_mapped is not None:
        ip = ip.ipv4_mapped
    return ip in THIS_MACHINE


def origin_refusal(
    headers: Mapping[str, str],
    scheme: str,
    client: str | None,
    allowed: Iterable[str] = (),
) -> str | None:
    """Why a websocket handshake's Origin is refused (one sentence, pt-BR / English), or None
    when it is accepted (see the module's doc).

    Args:
        headers: the handshake's headers (lower-case names).
        scheme: the request's scheme (``ws`` or ``wss``).
        client: the client's address.
        allowed: extra origins accepted (``http://host:port``).
    """
    origin = headers.get("origin")
    if origin is None:
        if is_this_machine(client):
            return None
        return both("web_origin_missing")
    said = normalize_origin(origin)
    if said is not None:
        if said in {normalize_origin(a) for a in allowed}:
            return None
        host = headers.get("host", "")
        try:
            parts = urlsplit(f"//{host}")
            host_name, host_port = (parts.hostname or "").lower(), parts.port
        except ValueError:
            host_name, host_port = "", None
        origin_parts = urlsplit(said)
        if host_name and origin_parts.hostname == host_name:
            if host_port is None:  # Host without a port: the default one of either scheme
                if origin_parts.port in (80, 443):
                    return None
            elif origin_parts.port == host_port:
                return None
    shown = origin if len(origin) <= 80 else origin[:77] + "..."
    return both("web_origin_foreign", origin=repr(shown))


class TokenBucket:
    """``rate`` tokens per second, at most ``burst`` saved up."""

    def __init__(self, rate: float, burst: float, clock: Callable[[], float] = time.monotonic):
        self.rate, self.burst, self.clock = float(rate), float(burst), clock
        self.tokens, self.stamp = float(burst), clock()

    def _refill(self) -> None:
        now = self.clock()
        self.tokens = min(self.burst, self.tokens + (now - self.stamp) * self.rate)
        self.stamp = now

    def try_take(self, n: float = 1.0) -> bool:
        """Take ``n`` tokens if there are that many; False (nothing taken) otherwise."""
        self._refill()
        if self.tokens >= n:
            self.tokens -= n
            return True
        return False

    def reserve(self, n: float = 1.0) -> float:
        """Take ``n`` tokens, going into debt if needed; the seconds to wait for them."""
        self._refill()
        self.tokens -= n
        return 0.0 if self.tokens >= 0 else -self.tokens / self.rate

    @property
    def full(self) -> bool:
        self._refill()
        return self.tokens >= self.burst


class ConnectionLimits:
    """Per client address: new connections per second (token bucket) and open connections.

    One event loop uses it (no lock). Addresses whose bucket is full again and that have no
    open connection are forgotten when more than ``remember`` are known.
    """

    def __init__(self, rate: float, burst: int, per_address: int, remember: int = 4096):
        self.rate, self.burst, self.per_address, self.remember = rate, burst, per_address, remember
        self._buckets: dict[str, TokenBucket] = {}
        self._open: dict[str, int] = {}

    def admit(self, address: str) -> str | None:
        """Count a new connection from ``address``; why it is refused (pt-BR / English), or
        None when admitted (then :meth:`release` it when it closes)."""
        if len(self._buckets) > self.remember:
            self._forget()
        bucket = self._buckets.get(address)
        if bucket is None:
            bucket = self._buckets[address] = TokenBucket(self.rate, self.burst)
        if not bucket.try_take():
            return both("web_too_many_new")
        if self._open.get(address, 0) >= self.per_address:
            return both("web_too_many_tabs", limit=self.per_address)
        self._open[address] = self._open.get(address, 0) + 1
        return None

    def release(self, address: str) -> None:
        left = self._open.get(address, 0) - 1
        if left > 0:
            self._open[address] = left
        else:
            self._open.pop(address, None)

    def open_count(self, address: str) -> int:
        return self._open.get(address, 0)

    def _forget(self) -> None:
        for address in [a for a, b in self._buckets.items() if b.full and a not in self._open]:
            del self._buckets[address]
