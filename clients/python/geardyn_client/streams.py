"""NDJSON streams read line by line as typed objects, as the lines arrive.

A `LineStream` is an iterator over one streamed response: each line is parsed into the
generated model of its tag (`"type": "point"` → `SweepLinePoint`) as soon as it has been
received. Closing it — `close()`, leaving a `with` block, or dropping it — closes the
connection, which the service takes as a cancellation and stops computing.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator, Mapping
from typing import Any, Callable, Generic, TypeVar

import httpx

from .errors import StreamFailed
from .stream_lines import LINE_UNIONS, STREAMS

L = TypeVar("L")

#: The tag of the line that ends a stream which failed midway.
ERROR_TAG = "error"


def line_parser(union: str | None) -> Callable[[Mapping[str, Any]], Any]:
    """Parses one line of the union `union` (a name of `stream_lines.LINE_UNIONS`) into its
    model; lines of an unknown union or tag stay dicts."""
    if union is None or union not in LINE_UNIONS:
        return dict
    prop, classes = LINE_UNIONS[union]

    def parse(data: Mapping[str, Any]) -> Any:
        cls = classes.get(data.get(prop))  # type: ignore[arg-type]
        return cls.from_dict(data) if cls is not None else dict(data)

    return parse


def union_of(method: str, path: str) -> str | None:
    """The line union of a streaming operation, matching path templates (`/v1/jobs/{id}`)."""
    for (m, template), union in STREAMS.items():
        pattern = "^" + re.sub(r"\\\{[^}]*\\\}", "[^/]+", re.escape(template)) + "$"
        if m == method.upper() and re.match(pattern, path):
            return union
    return None


class LineStream(Generic[L], Iterator[L]):
    """The lines of one NDJSON response, parsed as they arrive.

    An `error` line raises `StreamFailed` (with the problem's fields) unless
    `raise_on_error=False`, in which case it is yielded like any other line. `lines_read`
    counts the lines received so far.
    """

    def __init__(
        self,
        response: httpx.Response,
        parse: Callable[[Mapping[str, Any]], L],
        *,
        raise_on_error: bool = True,
        on_close: Callable[[], None] | None = None,
    ) -> None:
        self._response = response
        self._lines = response.iter_lines()
        self._parse = parse
        self._raise_on_error = raise_on_error
        self._on_close = on_close
        self._closed = False
        self.lines_read = 0

    def __iter__(self) -> LineStream[L]:
        return self

    def __next__(self) -> L:
        if self._closed:
            raise StopIteration
        for text in self._lines:
            if not text.strip():
                continue
            data = json.loads(text)
            self.lines_read += 1
            if self._raise_on_error and isinstance(data, dict) and data.get("type") == ERROR_TAG:
                self.close()
                raise StreamFailed.from_document(data, type_key="problem_type")
            return self._parse(data)
        self.close()
        raise StopIteration

    def read_all(self) -> list[L]:
        """Every remaining line (the stream is closed afterwards)."""
        with self:
            return list(self)

    def close(self) -> None:
        """Closes the connection; the service cancels the computation if it is still running."""
        if not self._closed:
            self._closed = True
            self._response.close()
            if self._on_close is not None:
                self._on_close()

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self) -> LineStream[L]:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
