"""The installed extension is a release build stripped of symbols and debug info
(``strip = true`` in pyproject.toml): no ``.symtab`` or ``.debug_*`` sections."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import pytest

import satrise._satrise as native


def elf_section_names(data: bytes) -> list[str]:
    """Section names of a little-endian ELF64 file."""
    assert data[:4] == b"\x7fELF" and data[4] == 2 and data[5] == 1, "not a little-endian ELF64"
    shoff = struct.unpack_from("<Q", data, 0x28)[0]
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x3A)
    def header(i: int) -> tuple[int, int]:
        base = shoff + i * shentsize
        name, offset = struct.unpack_from("<I", data, base)[0], struct.unpack_from("<Q", data, base + 0x18)[0]
        return name, offset
    strtab = header(shstrndx)[1]
    names = []
    for i in range(shnum):
        start = strtab + header(i)[0]
        names.append(data[start : data.index(b"\0", start)].decode())
    return names


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ELF sections: Linux only")
def test_the_extension_is_stripped() -> None:
    path = Path(native.__file__)
    names = elf_section_names(path.read_bytes())
    assert ".text" in names and ".dynsym" in names
    assert ".symtab" not in names, names
    assert not [n for n in names if n.startswith(".debug")], names
    assert path.stat().st_size < 20_000_000, path.stat().st_size
