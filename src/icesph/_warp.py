"""Warp initialisation in one place: quiet start, device resolution with a clear error."""


import warp as wp

__all__ = ["init", "resolve_device"]

_initialised = False


def init() -> None:
    global _initialised
    if not _initialised:
        wp.config.log_level = wp.LOG_WARNING
        wp.init()
        _initialised = True


def resolve_device(name: str) -> str:
    """Return a Warp device name, or raise ``ValueError`` saying which devices exist."""
    init()
    available = [d.alias for d in wp.get_devices()]
    if name == "cuda" and wp.get_cuda_device_count() > 0:
        return "cuda:0"
    if name in available:
        return name
    raise ValueError(f"device {name!r} is not available here; available devices: {', '.join(available)}")
