"""icaro.multibody.sidecar: the loop-closure sidecar read the same way everywhere, and its refusals."""

from __future__ import annotations

import pytest

from icaro.errors import DescriptionError
from icaro.multibody.sidecar import read_sidecar


def test_inline_and_block_lists_read_alike():
    inline = "closed_loop: [[a, b]]\ntype: [6D]\nname_mot: [m]\n"
    block = "closed_loop:\n  - ['a', 'b']\ntype:\n  - 6d\nname_mot:\n  - m\n"
    assert read_sidecar(inline) == read_sidecar(block) == ([("a", "b")], ["6d"], ["m"])


@pytest.mark.parametrize("key", ["closed_loop", "type"])
def test_an_alias_bomb_is_refused_in_one_short_line(key):
    """Nine nested YAML aliases of nine names: 9^8 items when expanded. PyYAML shares the lists (no
    expansion), but the message printed the bad entry in full (226 MB and 32 s for 9^8)."""
    levels = "".join(f"{chr(98 + k)}: &{chr(98 + k)} [{', '.join(['*' + chr(97 + k)] * 9)}]\n" for k in range(7))
    loops, types = ("[*h]", "[6d]") if key == "closed_loop" else ("[[p, q]]", "[*h]")
    text = "a: &a [x, x, x, x, x, x, x, x, x]\n" + levels + f"closed_loop: {loops}\ntype: {types}\nname_mot: [m]\n"
    with pytest.raises(DescriptionError, match=rf"<s>: {key}\[0\]: expected") as info:
        read_sidecar(text, source="<s>")
    assert len(str(info.value)) < 300 and "\n" not in str(info.value)
