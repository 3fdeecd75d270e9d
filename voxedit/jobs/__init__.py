"""Background work: immutable mesh requests, an Executor protocol, a scheduler that drops stale results,
the queue of the GPU mesher's work, the column streamer, and the streamer of a lazily opened world's
stored chunks.

This layer imports neither Qt nor wgpu: the window supplies a QThreadPool
executor, tests and `voxedit render` the synchronous one.
"""

from voxedit.jobs.gpu_queue import GpuMeshQueue
from voxedit.jobs.mesh_jobs import (
    Executor,
    MeshRequest,
    MeshResult,
    MeshScheduler,
    PoolExecutor,
    SyncExecutor,
    run_mesh_job,
)
from voxedit.jobs.stored_streaming import StoredChunkStreamer
from voxedit.jobs.streaming import ColumnStreamer

__all__ = [
    "ColumnStreamer",
    "Executor",
    "GpuMeshQueue",
    "MeshRequest",
    "MeshResult",
    "MeshScheduler",
    "PoolExecutor",
    "StoredChunkStreamer",
    "SyncExecutor",
    "run_mesh_job",
]
