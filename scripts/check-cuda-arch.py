#!/usr/bin/env python3
"""List the GPU code embedded in ELF files (CUDA fatbinaries) and check for an expected arch.

  scripts/check-cuda-arch.py [--expect sm_90] [--verbose] FILE...

FILE: ELF executables, shared libraries or objects built by nvcc, or ar archives of objects. For
each one it prints the SASS (cubin) archs and the PTX archs of its embedded fatbinaries. With
--expect sm_NN (or NN) it exits 1, with a message, when a FILE holds no SASS for that arch; it warns
(exit status unchanged) when some fatbinaries of a FILE lack it. Exit status: 0 ok, 1 expected
SASS missing, 2 usage or unreadable file. Standard library only; no cuobjdump needed.

Layout relied on (64-bit little-endian ELF only):
- Sections, from CUDA's include/fatbinary_section.h: ".nv_fatbin" holds the fatbinary data,
  "__nv_relfatbin" pre-linked relocatable fatbinary data, ".nvFatBinSegment" the control
  structures __fatBinC_Wrapper_t {int magic = 0x466243B1; int version; const unsigned long long
  *data; void *filename_or_fatbins;} whose data field is the address of a fatbinary.
- A fatbinary (CUDA 13 ships no fatbinary.h; from public copies of NVIDIA's older fatbinary.h:
  struct fatBinaryHeader, enum fatBinaryCodeKind; the entry fields from GrigoryEvko/nvopen-tools
  fatbin/FORMAT_SPECIFICATION.md): a header {u32 magic = 0xBA55ED50; u16 version = 1;
  u16 headerSize; u64 fatSize (bytes after the header)}, then entries back to back until fatSize
  is used up, each {u16 kind (1 = PTX, 2 = ELF cubin, 8 = NVVM IR); u16 version;
  u32 headerSize; u32 paddedPayloadSize at offset 8; ...; u32 arch at offset 28 (e.g. 80, 90);
  u64 flags at offset 40}, the payload following the entry header; next entry at
  entry + headerSize + paddedPayloadSize. A linked file holds one fatbinary per translation unit,
  concatenated (8-byte aligned) in .nv_fatbin.
- Flag 0x100000 marks an arch-specific cubin (sm_90a: nvcc 13 writes arch 90 with that flag set).
Checked against nvcc 13.0 output: -arch=sm_90 gives sm_90 cubins + compute_90 PTX (PTX entry
header 80 bytes, payload compressed, flags 0x8011); -gencode arch=compute_80,code=sm_80 gives
sm_80 cubins only.
"""
import argparse
import re
import struct
import sys

FATBIN_MAGIC = 0xBA55ED50
FATBINC_MAGIC = 0x466243B1
KIND_PTX, KIND_ELF, KIND_IR = 1, 2, 8
FLAG_ARCH_SPECIFIC = 0x100000
DATA_SECTIONS = (".nv_fatbin", "__nv_relfatbin")
WRAPPER_SECTION = ".nvFatBinSegment"


class NotElf(Exception):
    pass


def elf_sections(blob):
    """{name: (vaddr, file offset, size, type)} of a 64-bit little-endian ELF."""
    if blob[:4] != b"\x7fELF":
        raise NotElf("not an ELF file")
    if blob[4] != 2 or blob[5] != 1:
        raise NotElf("only 64-bit little-endian ELF is supported")
    shoff, = struct.unpack_from("<Q", blob, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", blob, 0x3A)
    if shoff == 0 or shnum == 0 or shoff + shnum * shentsize > len(blob):
        return {}
    raw = []
    for i in range(shnum):
        name, typ, _flags, addr, off, size = struct.unpack_from("<IIQQQQ", blob, shoff + i * shentsize)
        raw.append((name, typ, addr, off, size))
    strtab = raw[shstrndx][3] if shstrndx < shnum else 0
    out = {}
    for name, typ, addr, off, size in raw:
        end = blob.find(b"\0", strtab + name)
        out[blob[strtab + name:end].decode("ascii", "replace")] = (addr, off, size, typ)
    return out


def parse_fatbin(blob, off, limit):
    """Entries [(kind, arch, flags)] of the fatbinary at off, and its total size; None if invalid."""
    if off + 16 > limit:
        return None
    magic, version, hsize, fsize = struct.unpack_from("<IHHQ", blob, off)
    if magic != FATBIN_MAGIC or version != 1 or hsize < 16 or off + hsize + fsize > limit:
        return None
    entries = []
    p, end = off + hsize, off + hsize + fsize
    while p + 32 <= end:
        kind, _ver, ehsize, padded = struct.unpack_from("<HHII", blob, p)
        if ehsize < 32 or p + ehsize + padded > end:
            return None
        arch, = struct.unpack_from("<I", blob, p + 28)
        flags = struct.unpack_from("<Q", blob, p + 40)[0] if ehsize >= 48 else 0
        entries.append((kind, arch, flags))
        p += ehsize + padded
    return entries, hsize + fsize


def scan(blob, start, end):
    """Fatbinaries found in blob[start:end] at 8-byte steps: {offset: entries}."""
    found = {}
    p = start
    while p + 16 <= end:
        r = parse_fatbin(blob, p, end) if struct.unpack_from("<I", blob, p)[0] == FATBIN_MAGIC else None
        if r:
            found[p] = r[0]
            p += (r[1] + 7) & ~7
        else:
            p += 8
    return found


def ar_members(blob):
    """(offset, size) of the members of an ar archive (60-byte member headers, 2-byte aligned)."""
    p = 8
    while p + 60 <= len(blob):
        size = int(blob[p + 48:p + 58].decode("ascii").strip() or 0)
        name = blob[p:p + 16].decode("ascii", "replace").strip()
        if name not in ("/", "//", "/SYM64/"):
            yield p + 60, size
        p += 60 + size + (size & 1)


def fatbins_of(path):
    """({offset: entries}, where they were found)."""
    with open(path, "rb") as f:
        blob = f.read()
    if blob[:8] == b"!<arch>\n":
        found, where = {}, set()
        for off, size in ar_members(blob):
            member = blob[off:off + size]
            if member[:4] != b"\x7fELF":
                continue
            got, w = fatbins_in(member)
            found.update({off + k: v for k, v in got.items()})
            where.update("archive members' " + x for x in w)
        return found, sorted(where)
    return fatbins_in(blob)


def fatbins_in(blob):
    secs = elf_sections(blob)
    found, where = {}, []
    for name in DATA_SECTIONS:
        if name in secs and secs[name][3] != 8:  # 8 = SHT_NOBITS
            _addr, off, size, _typ = secs[name]
            got = scan(blob, off, off + size)
            if got:
                found.update(got)
                where.append(name)
    # The wrappers' data pointers, for fatbinaries placed elsewhere (resolved by section address;
    # a pointer left for the dynamic loader to fill in reads 0 and is skipped).
    if WRAPPER_SECTION in secs:
        _addr, off, size, _typ = secs[WRAPPER_SECTION]
        for w in range(off, off + size - 23, 8):
            magic, _version, data = struct.unpack_from("<IIQ", blob, w)
            if magic != FATBINC_MAGIC or data == 0:
                continue
            for name, (saddr, soff, ssize, styp) in secs.items():
                if saddr and styp != 8 and saddr <= data < saddr + ssize:
                    foff = soff + (data - saddr)
                    r = parse_fatbin(blob, foff, soff + ssize)
                    if r and foff not in found:
                        found[foff] = r[0]
                        where.append(name + " (via " + WRAPPER_SECTION + ")")
                    break
    if not found:  # no section headers, or the data lies elsewhere: the whole file
        found = scan(blob, 0, len(blob))
        if found:
            where.append("whole-file scan")
    return found, sorted(set(where))


def arch_name(kind, arch, flags):
    suffix = "a" if flags & FLAG_ARCH_SPECIFIC else ""
    if kind == KIND_ELF:
        return "sm_%d%s" % (arch, suffix)
    if kind == KIND_PTX:
        return "compute_%d%s" % (arch, suffix)
    return "kind%d_%d" % (kind, arch)


def summary(names):
    counts = {}
    for n in names:
        counts[n] = counts.get(n, 0) + 1
    key = lambda n: (int("".join(c for c in n.split("_")[-1] if c.isdigit()) or 0), n)
    return ", ".join("%s (%d)" % (n, counts[n]) for n in sorted(counts, key=key)) or "none"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+", metavar="FILE")
    ap.add_argument("--expect", metavar="SM", help="SASS arch that must be present, e.g. sm_90")
    ap.add_argument("--verbose", "-v", action="store_true", help="list every fatbinary")
    a = ap.parse_args()
    expect = None
    if a.expect:
        m = re.fullmatch(r"(?:sm_)?([0-9]+a?)", a.expect.strip().lower())
        if not m:
            ap.error("--expect takes sm_NN (e.g. sm_90), not '%s'" % a.expect)
        expect = "sm_" + m.group(1)
    status = 0
    for path in a.files:
        try:
            found, where = fatbins_of(path)
        except (OSError, ValueError, NotElf, struct.error) as err:
            print("check-cuda-arch: ERROR: %s: %s" % (path, err), file=sys.stderr)
            status = max(status, 2)
            continue
        sass = [arch_name(*e) for es in found.values() for e in es if e[0] == KIND_ELF]
        ptx = [arch_name(*e) for es in found.values() for e in es if e[0] == KIND_PTX]
        other = [arch_name(*e) for es in found.values() for e in es if e[0] not in (KIND_ELF, KIND_PTX)]
        print("%s: %d fatbinar%s%s" % (path, len(found), "y" if len(found) == 1 else "ies",
                                      " in " + ", ".join(where) if where else ""))
        print("  SASS: %s" % summary(sass))
        print("  PTX:  %s" % summary(ptx))
        if other:
            print("  other: %s" % summary(other))
        if a.verbose:
            for off in sorted(found):
                print("  at 0x%x: %s" % (off, ", ".join(arch_name(*e) for e in found[off]) or "empty"))
        if expect is None:
            continue
        if expect not in sass:
            print("check-cuda-arch: ERROR: %s holds no %s SASS (it has SASS: %s; PTX: %s)"
                  % (path, expect, summary(sass), summary(ptx)), file=sys.stderr)
            status = max(status, 1)
            continue
        lacking = [off for off, es in found.items()
                   if not any(e[0] == KIND_ELF and arch_name(*e) == expect for e in es)]
        if lacking:
            print("check-cuda-arch: WARNING: %d of %d fatbinaries in %s hold no %s SASS (--verbose lists "
                  "them)" % (len(lacking), len(found), path, expect), file=sys.stderr)
        print("check-cuda-arch: OK: %s holds %s SASS" % (path, expect))
    return status


if __name__ == "__main__":
    sys.exit(main())
