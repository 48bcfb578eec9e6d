"""geardyn-client: a typed Python client for geardyn.

- `GeardynClient`: one method per endpoint (results are the generated models), NDJSON
  streams as iterators of typed lines (`sweep`, `impact_map_rows`, `stream` for any
  streaming endpoint; closing one cancels the computation), asynchronous jobs (`submit`).
- `ProblemError`: every error answer, with the problem's `type`, `title`, `status`,
  `detail` and `errors` (the offending fields); `StreamFailed` for a stream's `error` line.
- `geardyn_client.arrays`: results as NumPy arrays (pandas DataFrames with the `pandas` extra).
- `geardyn_client.generated`: the code generated from the OpenAPI document (models in
  `generated.models`, one function per operation in `generated.api`).
"""

from .client import GeardynClient, body_of
from .errors import FieldError, GeardynError, JobFailed, ProblemError, StreamFailed
from .jobs import Job, JobStatus
from .streams import LineStream

__all__ = [
    "GeardynClient",
    "body_of",
    "FieldError",
    "GeardynError",
    "JobFailed",
    "ProblemError",
    "StreamFailed",
    "Job",
    "JobStatus",
    "LineStream",
]
__version__ = "0.1.0"
