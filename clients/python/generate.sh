#!/usr/bin/env bash
# Regenerates the generated part of the Python client from openapi/openapi.json:
#   geardyn_client/generated/   (openapi-python-client, settings in generator-config.yaml)
#   geardyn_client/stream_lines.py  (the NDJSON line types of every stream, gen_stream_lines.py)
# then makes the generated code run on Python 3.9 (py39_compat.py).
# Fails on any generator warning and when an operation of the document has no function.
#
#   clients/python/generate.sh          regenerate in place (run after openapi.json changes)
#   clients/python/generate.sh --check  only check that the committed files are fresh
#
# The generator is pinned and installed from PyPI into a venv under the target dir.
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
VENV=${GEARDYN_CLIENT_GEN_VENV:-$TARGET_DIR/client-gen-venv}
OPC_VERSION=0.29.1
RUFF_VERSION=0.17.7  # openapi-python-client formats its output with ruff: pinned, for stable files
DOC="$ROOT/openapi/openapi.json"
PKG="$HERE/geardyn_client"

CHECK=0
[ "${1:-}" = "--check" ] && CHECK=1

INSTALLED=$("$VENV/bin/python" -c 'from importlib.metadata import version as v; print(v("openapi-python-client"), v("ruff"))' 2>/dev/null || true)
if [ "$INSTALLED" != "$OPC_VERSION $RUFF_VERSION" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check \
        "openapi-python-client==$OPC_VERSION" "ruff==$RUFF_VERSION"
fi

OUT=$(mktemp -d "${TMPDIR:-/tmp}/geardyn-client-gen.XXXXXX")
trap 'rm -rf "$OUT"' EXIT
LOG="$OUT/generator.log"
# ruff (the generator's post hook, and the calls below) leaves no cache in the output.
export RUFF_NO_CACHE=true
# The generator's post hooks (ruff) are looked up on PATH.
if ! (cd "$OUT" && PATH="$VENV/bin:$PATH" "$VENV/bin/openapi-python-client" generate \
        --path "$DOC" --meta none --config "$HERE/generator-config.yaml" >"$LOG" 2>&1); then
    cat "$LOG" >&2
    echo "openapi-python-client failed" >&2
    exit 1
fi
if grep -qiE "warning|error|unable|will not be generated|cannot" "$LOG"; then
    cat "$LOG" >&2
    echo "openapi-python-client reported problems with openapi/openapi.json (see above)" >&2
    exit 1
fi
# openapi-python-client 0.29 writes Python 3.11+; geardyn-client supports 3.9 and later.
"$VENV/bin/python" "$HERE/py39_compat.py" "$OUT/generated"
"$VENV/bin/ruff" format --isolated --quiet "$OUT/generated"
"$VENV/bin/python" "$HERE/gen_stream_lines.py" "$DOC" >"$OUT/stream_lines.py"
"$VENV/bin/ruff" format --isolated --quiet "$OUT/stream_lines.py"

# Every operation of the document has its function.
"$VENV/bin/python" - "$DOC" "$OUT/generated" <<'PY'
import json, pathlib, re, sys
doc = json.load(open(sys.argv[1]))
ops = [(m.upper(), p, o["operationId"]) for p, item in doc["paths"].items()
       for m, o in item.items() if isinstance(o, dict) and "operationId" in o]
funcs = {f.stem for f in pathlib.Path(sys.argv[2], "api").glob("*/*.py") if f.stem != "__init__"}
snake = lambda s: re.sub(r"(?<!^)(?=[A-Z])", "_", s).lower()
missing = [f"{m} {p}" for m, p, op in ops if snake(op) not in funcs]
if missing:
    sys.exit(f"operations without a generated function: {missing}")
print(f"{len(ops)} operations, each with its generated function")
PY

if [ "$CHECK" = 1 ]; then
    STALE=0
    diff -r -x __pycache__ "$OUT/generated" "$PKG/generated" >"$OUT/diff" 2>&1 || STALE=1
    diff "$OUT/stream_lines.py" "$PKG/stream_lines.py" >>"$OUT/diff" 2>&1 || STALE=1
    if [ "$STALE" = 1 ]; then
        head -40 "$OUT/diff" >&2
        echo "clients/python is stale: run clients/python/generate.sh and commit the result" >&2
        exit 1
    fi
    echo "clients/python's generated code is fresh"
else
    rm -rf "$PKG/generated"
    cp -r "$OUT/generated" "$PKG/generated"
    cp "$OUT/stream_lines.py" "$PKG/stream_lines.py"
    echo "regenerated $PKG/generated and $PKG/stream_lines.py"
fi
