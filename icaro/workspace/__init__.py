"""``icaro workspace``: where a closed-chain robot assembles over its motors' ranges, where it nears
a singularity, and the motor forces there (statically and over bounded velocities and
accelerations), sample by sample through the shared closed-chain algebra, in chunks on Dask, into a
resumable Parquet dataset, cross-checked by every other engine (``docs/workspace.md``).

Modules: :mod:`.sampling` (the samples), :mod:`.problem` (what one run evaluates), :mod:`.evaluate`
(one chunk), :mod:`.loci` (the singular loci from neighbouring samples), :mod:`.dataset`
(partitions and resume), :mod:`.cluster` (Dask), :mod:`.run` (a whole run), :mod:`.main` (the
command), :mod:`.outputs` (summary.json), :mod:`.report` (HTML and PDF), :mod:`.bench`, :mod:`.atlas` (the
documents' atlas, from the summaries).
"""
