"""The GPU device: one adapter and device for the process, the CPU one where no GPU is."""

from __future__ import annotations

from functools import cache

import wgpu
from wgpu.backends.wgpu_native.extras import set_instance_extras

#: features the renderer uses where the adapter has them (and manages without)
OPTIONAL_FEATURES = ("indirect-first-instance",)


class NoAdapterError(RuntimeError):
    """No GPU adapter, not even a software one: the program cannot draw."""


@cache
def get_device() -> tuple[wgpu.GPUAdapter, wgpu.GPUDevice]:
    """The shared (adapter, device); falls back to a CPU adapter such as Mesa's llvmpipe."""
    _trust_indirect_records()
    adapter = wgpu.gpu.request_adapter_sync(power_preference="high-performance")
    if adapter is None:
        adapter = wgpu.gpu.request_adapter_sync(force_fallback_adapter=True)
    if adapter is None:
        raise NoAdapterError(
            "No graphics adapter found. voxedit needs a GPU driver or Mesa's software "
            "OpenGL (Debian: apt-get install libegl1 libgl1-mesa-dri)."
        )
    # first_instance in indirect draws carries each mesh's origin slot (voxedit.render.renderer)
    wanted = [f for f in OPTIONAL_FEATURES if f in adapter.features]
    return adapter, adapter.request_device_sync(required_features=wanted)


def library_versions() -> dict[str, str]:
    """Versions of the GPU libraries, for the About box."""
    return {"wgpu-py": wgpu.__version__}


def adapter_summary(adapter: wgpu.GPUAdapter) -> str:
    """One line naming the adapter, e.g. 'llvmpipe (LLVM 15.0.6, 256 bits) — CPU, OpenGL'."""
    info = adapter.info
    name = info.get("device") or "unknown device"
    return f"{name} — {info.get('adapter_type', '?')}, {info.get('backend_type', '?')}"


def _trust_indirect_records() -> None:
    """Make the wgpu instance without wgpu's validation of indirect calls, unless the environment asks for it.

    That validation guards against draw records that reach past their buffers, as records written by
    shaders or by untrusted code may: for each indirect draw it checks the records on the GPU at submit and
    costs CPU time at `finish` on every frame (60 of the ~700 µs a frame of the bench view takes to record
    on llvmpipe). voxedit's records are built on the CPU from the chunk store's own ranges and slots
    (`voxedit.kernels.draw_lists.draw_records`), which the store keeps inside its buffers, and a test
    checks them against the buffers. WGPU_VALIDATION_INDIRECT_CALL=1 (with WGPU_DEBUG and
    WGPU_VALIDATION, wgpu's own variables) turns it back on. An instance made before this (by a canvas)
    keeps wgpu's defaults."""
    try:
        set_instance_extras(flags=["WithEnv"])
    except RuntimeError:
        pass
