"""Shipped, validated cases: each a folder with its case file, its reference and its check."""

from .registry import case_module, case_names, case_path

__all__ = ["case_module", "case_names", "case_path"]
