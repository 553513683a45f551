"""Regenerate robots/panelbot.urdf from robots/panelbot.urdf.xacro (or check it is current).

Usage: python scripts/generate_urdf.py [--check]
"""

import argparse
import sys

from panelbot.files import atomic_output
from panelbot.model.loading import bundled_urdf_path, bundled_xacro_path, render_xacro


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--check", action="store_true", help="exit 1 if the file is stale")
    args = parser.parse_args(argv)
    target = bundled_urdf_path()
    text = render_xacro(bundled_xacro_path())
    if args.check:
        current = target.read_text(encoding="utf-8") if target.exists() else ""
        if current != text:
            print(f"{target} is out of date: run python scripts/generate_urdf.py", file=sys.stderr)
            return 1
        return 0
    with atomic_output(target) as stream:
        stream.write(text)
    print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
