"""What this machine can hold: the memory a run may plan for, read before the work starts."""

from __future__ import annotations

import os


def available_memory() -> int:
    """Bytes of memory available to a new allocation now (Linux ``MemAvailable``; elsewhere the
    physical memory), never less than 256 MiB."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return max(int(line.split()[1]) * 1024, 256 * 2**20)
    except (OSError, ValueError, IndexError):
        pass
    try:
        return max(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"), 256 * 2**20)
    except (ValueError, OSError, AttributeError):
        return 2**32
