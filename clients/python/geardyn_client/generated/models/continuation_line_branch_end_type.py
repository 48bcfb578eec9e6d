from __future__ import annotations

from typing import Literal

ContinuationLineBranchEndType = Literal["branch-end"]

CONTINUATION_LINE_BRANCH_END_TYPE_VALUES: set[ContinuationLineBranchEndType] = {
    "branch-end",
}


def check_continuation_line_branch_end_type(
    value: str,
) -> ContinuationLineBranchEndType:
    if value in CONTINUATION_LINE_BRANCH_END_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_BRANCH_END_TYPE_VALUES!r}"
    )
