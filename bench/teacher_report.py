"""Benchmark (not a test): what the teacher's live roster costs the server for a big class.

    python bench/teacher_report.py                 # 60 students, SQLite in a temp folder
    python bench/teacher_report.py --students 120 --attempts 60 --repeat 20

A class of ``--students`` on every lesson of the course, each with ``--attempts`` exercise
attempts spread over the lessons (a third right) and a few steps done in every lesson, in a
SQLite store in a temp folder. Then ``--repeat`` times: the class's report
(:func:`app.teacher.reports.class_report`: the roster, the per-exercise table, the most common
wrong answers), and the gradebook as CSV. Printed: the rows, and per call the median and the
slowest time in ms. The live roster page reloads every 2 s on the projector: each reload is one
report.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time

from app.lessons import load_lessons
from app.store import open_store
from app.teacher.reports import class_report, gradebook_csv


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=60)
    parser.add_argument("--attempts", type=int, default=40, help="per student")
    parser.add_argument("--repeat", type=int, default=10)
    args = parser.parse_args()
    catalogue = load_lessons()
    lessons = list(catalogue)
    exercises = [(lesson.id, e.id) for lesson in lessons for e in lesson.exercises]
    with tempfile.TemporaryDirectory() as folder:
        store = open_store(data_dir=folder)
        klass = store.create_class("Bench", "pt", [lesson.id for lesson in lessons])
        now = time.time()
        for i in range(args.students):
            student, _ = store.join(klass.code, f"Estudante {i}", f"{i:05d}")
            for k in range(args.attempts):
                lesson, exercise = exercises[(i + k) % len(exercises)]
                verdict = "right" if k % 3 == 0 else "wrong"
                store.record_attempt(student.id, lesson, exercise, {}, f"{k % 7}", verdict, now)
            for lesson in lessons:
                done = [s.id for s in lesson.steps[: 1 + i % len(lesson.steps)]]
                state = {"lesson": {"lesson": lesson.id, "done": done}}
                store.save_state(student.id, json.dumps(state))
        report_ms, csv_ms = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            report = class_report(store, klass.code, catalogue)
            t1 = time.perf_counter()
            gradebook_csv(report, "pt")
            t2 = time.perf_counter()
            report_ms.append(1e3 * (t1 - t0))
            csv_ms.append(1e3 * (t2 - t1))
        store.close()
    print(
        f"class of {args.students} students, {len(lessons)} lessons, {len(exercises)} exercises, "
        f"{args.students * args.attempts} attempts (SQLite)"
    )
    for name, times in (("class_report", report_ms), ("gradebook_csv", csv_ms)):
        print(
            f"  {name:14s} median {statistics.median(times):7.1f} ms, slowest {max(times):7.1f} ms"
        )


if __name__ == "__main__":
    main()
