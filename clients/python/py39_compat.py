"""Makes the code openapi-python-client 0.29 writes run on Python 3.9 and 3.10 (run by
generate.sh on the generated package; the generator itself targets 3.11+).

Three narrow rewrites, each checked to apply only where expected:
- `Self` comes from `typing_extensions` (it is in `typing` from 3.11 on);
- every module gets `from __future__ import annotations`, so that `X | None` annotations
  are never evaluated at run time;
- `cast(A | B, data)` gets its type as a string, which `cast` accepts unevaluated;
- the file-upload type aliases of `types.py`, the only other run-time `|` between types,
  are spelled with `Union` / `Optional` (an exact, checked replacement).
"""

import pathlib
import re
import sys

CAST = re.compile(r"\bcast\(([^(),\"]+\|[^(),\"]+), ")
TYPING_IMPORT = re.compile(r"^from typing import (.*)$", re.MULTILINE)


# types.py: the aliases as openapi-python-client 0.29 writes them, and their 3.9 spelling.
FILE_ALIASES = (
    """FileContent = IO[bytes] | bytes | str
FileTypes = (
    # (filename, file (or bytes), content_type)
    tuple[str | None, FileContent, str | None]
    # (filename, file (or bytes), content_type, headers)
    | tuple[str | None, FileContent, str | None, Mapping[str, str]]
)""",
    """from typing import Optional, Tuple, Union  # noqa: E402  (added by py39_compat)

FileContent = Union[IO[bytes], bytes, str]
FileTypes = Union[
    # (filename, file (or bytes), content_type)
    Tuple[Optional[str], FileContent, Optional[str]],
    # (filename, file (or bytes), content_type, headers)
    Tuple[Optional[str], FileContent, Optional[str], Mapping[str, str]],
]""",
)


def fix(text: str) -> str:
    if "FileContent = " in text:
        old, new = FILE_ALIASES
        if old not in text:
            raise SystemExit("py39_compat: types.py changed; update FILE_ALIASES")
        text = text.replace(old, new)

    def typing_import(m: "re.Match[str]") -> str:
        names = [n.strip() for n in m.group(1).split(",")]
        if "Self" not in names:
            return m.group(0)
        rest = [n for n in names if n != "Self"]
        out = "from typing_extensions import Self"
        return (f"from typing import {', '.join(rest)}\n" if rest else "") + out

    text = TYPING_IMPORT.sub(typing_import, text)
    text = CAST.sub(lambda m: f'cast("{m.group(1)}", ', text)
    if "from __future__ import annotations" not in text and text.strip():
        lines = text.split("\n")
        # After a module docstring, if any.
        at = 0
        if lines[0].startswith('"""'):
            at = (
                next(
                    i
                    for i, line in enumerate(lines)
                    if line.rstrip().endswith('"""') and (i > 0 or line.count('"""') == 2)
                )
                + 1
            )
        lines.insert(at, "from __future__ import annotations\n")
        text = "\n".join(lines)
    return text


def main(root: str) -> None:
    for path in sorted(pathlib.Path(root).rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        fixed = fix(text)
        if fixed != text:
            path.write_text(fixed, encoding="utf-8")


if __name__ == "__main__":
    main(sys.argv[1])
