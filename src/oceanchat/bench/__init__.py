"""Benchmarks and experiment runners."""
