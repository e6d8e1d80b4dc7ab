# What the client checks share: the pass/fail log, the exit, and a NumPy reader of the NRRD files
# Cutaway writes (no NRRD library, as a user's own script would read them).
import gzip
import sys

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


def finish(client):
    print("%s: %d failure(s)" % (client, len(failures)))
    sys.exit(1 if failures else 0)


def read_nrrd(path):
    """(fields, key/values, array z-y-x[-component], spacing per axis) of a Cutaway NRRD."""
    import numpy

    raw = open(path, "rb").read()
    head, data = raw.split(b"\n\n", 1)
    fields, keys = {}, {}
    for line in head.decode().splitlines()[1:]:
        if line.startswith("#"):
            continue
        if ":=" in line:
            k, v = line.split(":=", 1)
            keys[k] = v
        else:
            k, v = line.split(": ", 1)
            fields[k] = v
    if fields["encoding"] == "gzip":
        data = gzip.decompress(data)
    dtype = {"uint8": numpy.uint8, "uint16": numpy.uint16}[fields["type"]]
    sizes = [int(s) for s in fields["sizes"].split()]
    array = numpy.frombuffer(data, dtype=dtype).reshape(sizes[::-1])  # x fastest in the file
    directions = [v for v in fields["space directions"].split() if v != "none"]
    spacing = [numpy.linalg.norm([float(c) for c in d.strip("()").split(",")]) for d in directions]
    return fields, keys, array, spacing
