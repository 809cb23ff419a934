"""Operability campaigns on Dask distributed (docs/campaign.md): matrices of closed-loop
connection runs over sea states, headings, arms, planners, references, joints and seeds; the
results, one row per case; the operability tables, envelopes, heat maps and report.

Command line: `mla campaign run|operability ...` or `python3 -m openmla.campaign ...`.
"""
from .matrix import Case, Matrix, MatrixError, check_scenarios, load_matrix, parse_matrix
from .operability import tables, write_operability
from .runner import case_metrics, read_results, run_campaign, run_case

__all__ = ["Case", "Matrix", "MatrixError", "case_metrics", "check_scenarios", "load_matrix",
           "parse_matrix", "read_results", "run_campaign", "run_case", "tables",
           "write_operability"]
