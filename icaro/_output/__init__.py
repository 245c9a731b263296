"""Writing outputs without ever losing what a user owns.

Every command that writes goes through here:

- a folder of outputs (``icaro validate --out DIR`` and the studies) is built in a fresh temporary
  folder beside it and renamed into place at the end (:func:`output_directory`). An existing
  folder is replaced only when icaro made it: the folder carries a marker file, :data:`MARKER`,
  that lists every file and folder icaro wrote there, and a folder holding anything else is refused. An empty
  folder is fine. A failure, Ctrl-C or SIGTERM leaves the previous folder as it was and no
  temporary behind; two runs into the same folder at once: the second is refused.
- a single file (``icaro urdf --out``, ``icaro bench --json``) is written through a temporary
  file moved into place at the end (:func:`write_output_file`); an existing file is replaced only
  when it carries icaro's signature (the text icaro writes at its top), and the move itself cannot
  replace a file that appeared meanwhile (a rename that never replaces, or an atomic exchange
  checked afterwards).

Ownership is decided by content: the marker records the SHA-256 of every file icaro wrote, and a
file whose content does not match (or that is not a regular file, or a folder that cannot be read)
is not icaro's, whatever its name. The swap at the end of a run (the previous folder moved aside,
the new one renamed into place, the previous one removed) runs with SIGINT, SIGTERM and SIGHUP
held back, so those signals land before or after it, never inside; a run killed inside it
(SIGKILL, a power cut) leaves signed temporaries that the next run into the same folder finds
under the lock: it restores the previous folder or finishes the swap, removes the temporaries that
carry its signature, and says so in one line on stderr (:func:`recover`).

Every refusal is an :class:`~icaro.errors.OutputError` naming the path, what is wrong and what to
do, raised before any work starts where it can be (:func:`check_output_directory`).

The modules, by concern (this package re-exports what callers use):

- :mod:`.ownership`: the marker (written, read), the files' hashes, why a folder is not icaro's,
  the signatures of temporaries and of single files;
- :mod:`.folder`: a folder of outputs: the lock, the check, the swap and the recovery after a kill;
- :mod:`.files`: a single output file, checked and moved into place;
- :mod:`.removal`: removing a folder or file icaro owns, and nothing else (``make clean``);
- :mod:`.renames`: renames that never replace (``renameat2``) and the atomic exchange;
- :mod:`.paths`: paths resolved, the parent checked, missing parents made and removed again.

Tests that patch a module global (:data:`.folder._after_step`, an ``exchange``, ``make_ordinary``)
patch the module that looks it up (:mod:`.folder`, :mod:`.files`, ...): a name re-exported here
is a copy, and patching it changes nothing where the work is done.
"""

from __future__ import annotations

from .files import check_output_file, write_output_file
from .folder import SWAP_STEPS, check_output_directory, lock, notice, output_directory, recover
from .ownership import MARKER, read_marker, recorded_files, sha256, write_marker
from .paths import make_parents, remove_created
from .removal import remove_output
from .renames import rename_no_replace

__all__ = ["MARKER", "SWAP_STEPS", "check_output_directory", "check_output_file", "lock", "make_parents", "notice",
           "output_directory", "read_marker", "recorded_files", "recover", "remove_created", "remove_output",
           "rename_no_replace", "sha256", "write_marker", "write_output_file"]
