"""Case files: TOML mapped onto strict, typed configuration objects."""

from .loader import apply_overrides, load_case, parse_case, resolved_toml

__all__ = ["apply_overrides", "load_case", "parse_case", "resolved_toml"]
