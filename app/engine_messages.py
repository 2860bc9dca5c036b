"""The dynamics engine's error messages in the student's language.

The engine (:mod:`app.dynamics`) raises its errors in English, with the numbers and names that
make them useful ("link 'link2': mass must be positive, got -1.0 kg"). What the lab shows a
student comes through :func:`in_language`, which says the messages a student can cause
(impossible masses and tensors, shape sizes, a singular arm) in Portuguese phrase by phrase,
keeping every number and name. A message it does not know stays in English, marked so.

Pure Python: used by the classroom and by the lab.
"""

from __future__ import annotations

import re

# (English, Portuguese) phrase pairs, longest first where one contains another; applied in
# order. {x} in a pattern is a captured part kept as is.
_PHRASES: tuple[tuple[str, str], ...] = (
    (
        r"inertia violates the triangle inequality I1 \+ I2 >= I3",
        "a inércia viola a desigualdade triangular I1 + I2 ≥ I3",
    ),
    (r"inertia must be positive semidefinite", "a inércia deve ser positiva semidefinida"),
    (r"inertia must be positive definite", "a inércia deve ser positiva definida"),
    (r"principal moments are", "momentos principais"),
    (r"inertia must be symmetric", "a inércia deve ser simétrica"),
    (
        r"inertia must be finite, got non-finite entries in",
        "a inércia deve ser finita; entradas não finitas em",
    ),
    (r"inertia must be a 3×3 matrix, got shape", "a inércia deve ser uma matriz 3×3; forma"),
    (
        r"centre of mass must be 3 finite numbers \(m\)",
        "o centro de massa deve ser 3 números finitos (m)",
    ),
    (
        r"R_0a is not a rotation matrix \(needs R Rᵀ = 𝓘 and det R = \+1;",
        "R_0a não é uma matriz de rotação (precisa de R Rᵀ = 𝓘 e det R = +1;",
    ),
    (
        r"moves no inertia \(D_i = 0\): M\(θ\) is singular, forward dynamics is undefined",
        "não move inércia (D_i = 0): M(θ) é singular e a dinâmica direta não está definida",
    ),
    (
        r"M\(θ\) is not positive definite at this state \(a joint moves no inertia\)",
        "M(θ) não é positiva definida neste estado (uma junta não move inércia)",
    ),
    (
        r"project_state: no configuration with φ = 0 near the guess",
        "nenhuma configuração com φ = 0 perto da pose dada (vínculo fechado inalcançável)",
    ),
    (r"Gauss–Newton steps", "passos de Gauss–Newton"),
    (r"\bafter\b", "após"),
    (r"\bmass must be positive, got", "a massa deve ser positiva; recebido"),
    (r"\bmass must be finite, got", "a massa deve ser finita; recebido"),
    (r"box edge (l[xyz])", r"aresta \1 da caixa"),
    (r"cylinder radius", "raio do cilindro"),
    (r"cylinder height", "altura do cilindro"),
    (r"sphere radius", "raio da esfera"),
    (r"rod length", "comprimento da barra"),
    (r"\bmass\b", "massa"),
    (r"\bdensity\b", "densidade"),
    (r"must be positive, got", "deve ser positivo(a); recebido"),
    (r"must be finite, got", "deve ser finito(a); recebido"),
    (r"\blink '", "elo '"),
    (r"\bjoint '", "junta '"),
    (r"\brobot '", "robô '"),
)
_COMPILED = tuple((re.compile(en), pt) for en, pt in _PHRASES)
_KNOWN = re.compile(
    r"triangle inequality|positive (semi)?definite|symmetric|must be (positive|finite)|"
    r"rotation matrix|moves no inertia|not positive definite|centre of mass|3×3 matrix|"
    r"no configuration with φ = 0"
)
UNTRANSLATED = {"pt": "(mensagem do motor, em inglês) ", "en": ""}


def in_language(text: str, lang: str) -> str:
    """The engine's message ``text`` in ``lang`` ("pt" or "en"); numbers and names kept."""
    if lang == "en":
        return text
    if not _KNOWN.search(text):
        return UNTRANSLATED.get(lang, "") + text
    for pattern, replacement in _COMPILED:
        text = pattern.sub(replacement, text)
    return text
