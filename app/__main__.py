"""``python -m app``: start Dinâmica Lab (the web app and the lab behind one address).

``python -m app demo`` prints a headless demonstration of the engine on the slides' 2R arm;
``python -m app check [--lesson N] [--json] [--jobs N]`` runs every lesson's checks and exercises
(in N worker processes, default one per core);
``python -m app exercises --student ID [--lesson N]`` prints one student's numbers and answers.

The class's saved work (``--data DIR``, default ``./dinamica-data``, or ``--database URL``):
``python -m app db upgrade`` migrates the database to this code's schema and says where it is;
``python -m app class create --name NAME [--class-lang pt] [--lessons 1,2,7]`` prints the new
class's code (``--teacher EMAIL``: its owner); ``python -m app class list`` lists the classes.
``python -m app teacher add EMAIL [--name NAME] [--password-stdin]`` creates a teacher's
account (the password typed twice, or one line of standard input), ``teacher passwd EMAIL``
sets a new password, ``teacher list`` lists the accounts.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from app.dynamics import (
    aba,
    coriolis_matrix,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    mass_matrix_dot,
    potential_energy,
    rnea,
)


def _fmt(a: np.ndarray) -> str:
    return np.array2string(np.asarray(a), precision=4, suppress_small=True, floatmode="fixed")


def demo(robot: str = "planar_2r") -> None:
    """Print M, both C, G, τ (RNEA), θ̈ (ABA) and the energies at one state."""
    arm = load_robot(robot)
    q = np.radians([30.0, -45.0])[: arm.n]
    qd = np.array([1.0, -0.5])[: arm.n]
    qdd = np.array([0.5, 2.0])[: arm.n]
    M = mass_matrix(arm, q)
    C_s = coriolis_matrix(arm, q, qd, form="slides")
    C_c = coriolis_matrix(arm, q, qd, form="christoffel")
    G = gravity_vector(arm, q)
    tau = rnea(arm, q, qd, qdd)
    N_s = mass_matrix_dot(arm, q, qd) - 2 * C_s
    N_c = mass_matrix_dot(arm, q, qd) - 2 * C_c
    print("Dinâmica Lab — demonstração do motor / engine demo\n")
    print(
        f"robot / robô: {arm.name}   θ = {_fmt(q)} rad   θ̇ = {_fmt(qd)} rad/s   θ̈ = {_fmt(qdd)} rad/s²"
    )
    print(f"\nM(θ) [kg·m²] =\n{_fmt(M)}")
    print(f"\nC(θ, θ̇) slides / slides (M_D − ½M_Dᵀ) =\n{_fmt(C_s)}")
    print(f"\nC(θ, θ̇) Christoffel =\n{_fmt(C_c)}")
    print(f"\nC θ̇ (same for both / igual nas duas) = {_fmt(C_s @ qd)} = {_fmt(C_c @ qd)}")
    print(f"G(θ) [N·m] = {_fmt(G)}")
    print(
        f"τ = RNEA(θ, θ̇, θ̈) [N·m] = {_fmt(tau)}   (M θ̈ + C θ̇ + G = {_fmt(M @ qdd + C_c @ qd + G)})"
    )
    print(f"θ̈ = ABA(θ, θ̇, τ) [rad/s²] = {_fmt(aba(arm, q, qd, tau))}")
    print(
        f"K = {kinetic_energy(arm, q, qd):.6f} J   (½ θ̇ᵀMθ̇ = {0.5 * qd @ M @ qd:.6f} J)   P = {potential_energy(arm, q):.6f} J"
    )
    print(
        f"\nN = Ṁ − 2C: ‖N + Nᵀ‖ slides = {np.linalg.norm(N_s + N_s.T):.3e}, Christoffel = {np.linalg.norm(N_c + N_c.T):.3e}"
    )
    print(f"θ̇ᵀNθ̇: slides = {qd @ N_s @ qd:.3e}, Christoffel = {qd @ N_c @ qd:.3e}")


ACTIONS = {"db": ("upgrade",), "class": ("create", "list"), "teacher": ("add", "passwd", "list")}
"""The commands that take an action (``python -m app db upgrade``) and their actions."""


def _lessons(text: str, lessons_dir: str | None) -> tuple[int, ...]:
    """``"1,2,7"`` → (1, 2, 7), each one a lesson that exists."""
    from app.lessons.loader import load_lessons

    try:
        numbers = tuple(int(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise ValueError(
            f"--lessons: whole numbers separated by commas (1,2,7), not {text!r}"
        ) from None
    known = set(load_lessons(lessons_dir).lessons)
    unknown = [n for n in numbers if n not in known]
    if unknown:
        raise ValueError(
            f"--lessons: no lesson {', '.join(map(str, unknown))} "
            f"(aulas / lessons: {', '.join(map(str, sorted(known)))})"
        )
    return numbers


def store_command(args) -> int:
    """``db upgrade``, ``class create``, ``class list`` on the store of ``--data``/``--database``."""
    from app.store import head_revision, open_store

    store = open_store(args.database, args.data)
    try:
        if args.command == "teacher":
            return teacher_command(store, args)
        if args.command == "db":
            print(f"banco / database: {store.where}")
            print(f"esquema / schema: {head_revision()}")
        elif args.action == "create":
            if args.name is None:
                raise ValueError("class create needs --name NAME")
            lessons = _lessons(args.lessons, args.lessons_dir) if args.lessons else ()
            owner = store.teacher_by_email(args.teacher).id if args.teacher else None
            info = store.create_class(args.name, args.class_lang, lessons, owner)
            print(info.code)
            print(
                f"turma / class {info.name!r} ({info.lang}; aulas / lessons: "
                f"{', '.join(map(str, info.lessons)) or '-'}) — {store.where}"
            )
        else:
            classes = store.classes()
            print(f"banco / database: {store.where}")
            if not classes:
                print("nenhuma turma / no classes: python -m app class create --name NAME")
            for info in classes:
                count = len(store.students(info.code))
                lessons = ",".join(map(str, info.lessons)) or "-"
                print(f"{info.code}  {info.lang}  {count:4d}  {lessons:<12}  {info.name}")
    finally:
        store.close()
    return 0


def _password(args, email: str) -> str:
    """The password: one line of standard input (``--password-stdin``), or typed twice."""
    from app.i18n import t

    if args.password_stdin:
        line = sys.stdin.readline().rstrip("\r\n")
        if not line:
            raise ValueError(
                f"{t('teacher_cli_no_password', 'pt')} / {t('teacher_cli_no_password', 'en')}"
            )
        return line
    import getpass

    lang = args.lang
    first = getpass.getpass(t("teacher_cli_ask", lang, email=email))
    if getpass.getpass(t("teacher_cli_again", lang)) != first:
        raise ValueError(f"{t('teacher_cli_mismatch', 'pt')} / {t('teacher_cli_mismatch', 'en')}")
    return first


def teacher_command(store, args) -> int:
    """``teacher add EMAIL``, ``teacher passwd EMAIL``, ``teacher list``."""
    from app.i18n import both

    if args.action == "list":
        rows = store.teachers()
        if not rows:
            print(both("teacher_cli_none"))
        for teacher in rows:
            count = len(store.classes_of(teacher.id))
            print(f"{teacher.id:4d}  {count:3d}  {teacher.email}  {teacher.name}")
        return 0
    if not args.target:
        raise ValueError(f"python -m app teacher {args.action} EMAIL")
    if args.action == "add":
        password = _password(args, args.target)
        teacher = store.add_teacher(args.target, password, args.name or "")
        print(both("teacher_cli_added", email=teacher.email, name=teacher.name))
    else:
        store.teacher_by_email(args.target)  # an unknown e-mail: said before the password
        teacher = store.set_password(args.target, _password(args, args.target))
        print(both("teacher_cli_password_set", email=teacher.email))
    return 0


def _positive(text: str, least: int = 1) -> int:
    """An argument that must be a whole number ≥ ``least`` (``--jobs``: 1)."""
    try:
        n = int(text)
    except ValueError:
        n = least - 1
    if n < least:
        raise argparse.ArgumentTypeError(f"must be a whole number ≥ {least}, got {text!r}")
    return n


def _count(text: str) -> int:
    """A whole number ≥ 0 (``--workers``)."""
    return _positive(text, least=0)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m app",
        description="Dinâmica Lab: start the lab (default), or print an engine demo",
    )
    parser.add_argument(
        "command",
        nargs="?",
        default="serve",
        choices=("serve", "demo", "check", "exercises", *ACTIONS),
    )
    parser.add_argument(
        "action",
        nargs="?",
        default=None,
        help="db: upgrade; class: create or list; teacher: add, passwd or list",
    )
    parser.add_argument("target", nargs="?", default=None, help="teacher add / passwd: EMAIL")
    parser.add_argument(
        "--data",
        default=None,
        metavar="DIR",
        help="folder of the SQLite database (default: ./dinamica-data, created)",
    )
    parser.add_argument(
        "--database",
        default=None,
        metavar="URL",
        help="a database instead of the SQLite file: postgresql+psycopg://user@host:port/db",
    )
    parser.add_argument(
        "--name", default=None, help="class create: the class's name; teacher add: the teacher's"
    )
    parser.add_argument(
        "--teacher", default=None, metavar="EMAIL", help="class create: its owner's account"
    )
    parser.add_argument(
        "--password-stdin",
        action="store_true",
        help="teacher add / passwd: read the password from one line of standard input",
    )
    parser.add_argument(
        "--class-lang", default="pt", choices=("pt", "en"), help="class create: its language"
    )
    parser.add_argument(
        "--lessons", default="", metavar="N,N", help="class create: the lessons it uses (1,2,7)"
    )
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to listen on (0.0.0.0: the classroom network)"
    )
    parser.add_argument(
        "--port", type=int, default=8000, help="port of the one address students open"
    )
    parser.add_argument("--lang", default="pt", choices=("pt", "en"), help="default language")
    parser.add_argument(
        "--allowed-origin",
        action="append",
        default=[],
        metavar="URL",
        help="another origin (http://host:port) whose pages may open the lab's websocket; "
        "repeat for more (the app's own address is always allowed)",
    )
    parser.add_argument("--robot", default="planar_2r", help="robot of the library for the demo")
    parser.add_argument("--lesson", type=int, default=None, help="check / exercises: one lesson")
    parser.add_argument("--json", action="store_true", help="check: JSON for machines")
    parser.add_argument(
        "--jobs",
        type=_positive,
        default=None,
        metavar="N",
        help="check: worker processes that check the lessons in parallel (default: the cores)",
    )
    parser.add_argument(
        "--workers",
        type=_count,
        default=None,
        metavar="N",
        help="lab processes that serve the tabs (default: one per core; 0: the lab in the "
        "app's own process)",
    )
    parser.add_argument("--student", default=None, help="exercises: the student's identifier")
    parser.add_argument("--lessons-dir", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.command in ACTIONS and args.action not in ACTIONS[args.command]:
        choices = " | ".join(ACTIONS[args.command])
        print(f"erro / error: python -m app {args.command} {choices}", file=sys.stderr)
        return 2
    if args.target is not None and args.command != "teacher":
        print(f"erro / error: {args.command} takes no {args.target!r}", file=sys.stderr)
        return 2
    if args.command not in ACTIONS and args.action is not None:
        print(f"erro / error: {args.command} takes no {args.action!r}", file=sys.stderr)
        return 2
    if args.data is not None and args.database is not None:
        print("erro / error: --data ou / or --database, não os dois / not both", file=sys.stderr)
        return 2
    from app.store import StoreError

    try:
        if args.command in ACTIONS:
            return store_command(args)
        if args.command == "demo":
            demo(args.robot)
        elif args.command == "check":
            from app.lessons.check import main as check

            return check(args.lesson, args.json, args.lessons_dir, args.jobs, args.lang)
        elif args.command == "exercises":
            if not args.student:
                parser.error("exercises needs --student ID")
            from app.lessons.check import exercises_table

            return exercises_table(args.student, args.lesson, args.lessons_dir)
        else:
            from app.server import PortInUseError, serve

            try:
                serve(
                    args.host,
                    args.port,
                    lang=args.lang,
                    allowed_origins=tuple(args.allowed_origin),
                    data_dir=args.data,
                    database=args.database,
                    workers=args.workers,
                )
            except PortInUseError as e:
                print(f"erro / error: {e}", file=sys.stderr)
                return 2
    except StoreError as e:  # the database: said in both languages, the chosen one first
        other = "en" if args.lang == "pt" else "pt"
        print(f"erro / error: {e.text(args.lang)}\n  ({e.text(other)})", file=sys.stderr)
        return 2
    except ValueError as e:  # the engine's errors are ValueErrors with a clear message
        print(f"erro / error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
