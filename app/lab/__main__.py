"""``python -m app.lab``: the browser lab alone (the FastAPI app starts it too, later)."""

from __future__ import annotations

import argparse
import sys
import time

from app.lab.server import create_lab


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m app.lab", description="Dinâmica Lab (viser)")
    parser.add_argument("--host", default="127.0.0.1", help="0.0.0.0 for a classroom network")
    parser.add_argument("--port", type=int, default=8080)
    parser.add_argument("--robot", default="planar_2r", help="the robot a new tab opens with")
    parser.add_argument("--lang", default="pt", choices=("pt", "en"))
    args = parser.parse_args(argv)
    try:
        lab = create_lab(args.host, args.port, default_robot=args.robot, default_language=args.lang)
    except (ValueError, OSError) as e:
        print(f"erro / error: {e}", file=sys.stderr)
        return 2
    print(f"Dinâmica Lab: abra / open {lab.url}")
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        lab.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
