"""SPH operators: the kernel function, the per-step parameter block and one module per physical step."""
