#!/usr/bin/env python3
"""The committed EDS files and the README's object tables against what the devices' tables
generate (`antsm eds DEVICE`). Fails with a diff and the command that regenerates them;
--update writes them (each file replaced atomically)."""
import argparse
import difflib
import os
import subprocess
import sys
import tempfile

# device name -> committed EDS, relative to the repository
DEVICES = {"joint-board": "firmware/node/joint_board.eds",
           "arm-controller": "firmware/node/arm_controller.eds"}


def generate(antsm, device, fmt):
    r = subprocess.run([antsm, "eds", device, "--format", fmt], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"check_eds: antsm eds {device} --format {fmt} failed: {r.stderr.strip()}")
    return r.stdout


def markers(device):
    return (f"<!-- antsm eds {device} --format md: begin -->\n",
            f"<!-- antsm eds {device} --format md: end -->\n")


def readme_block(text, device):
    begin, end = markers(device)
    if begin not in text or end not in text:
        return None
    return text.split(begin, 1)[1].split(end, 1)[0]


def write_atomically(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp-")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def diff(want, have, name):
    return "".join(difflib.unified_diff(have.splitlines(True), want.splitlines(True),
                                        f"{name} (committed)", f"{name} (generated)"))


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--antsm", required=True, help="the antsm program")
    p.add_argument("--root", required=True, help="the repository")
    p.add_argument("--update", action="store_true", help="write what the tables generate")
    a = p.parse_args()
    readme_path = os.path.join(a.root, "README.md")
    with open(readme_path) as f:
        readme = f.read()
    new_readme = readme
    stale = []
    for device, rel in DEVICES.items():
        eds = generate(a.antsm, device, "eds")
        path = os.path.join(a.root, rel)
        have = open(path).read() if os.path.exists(path) else ""
        if have != eds:
            stale.append(diff(eds, have, rel) or f"{rel}: missing\n")
            if a.update:
                write_atomically(path, eds)
        table = generate(a.antsm, device, "md")
        block = readme_block(new_readme, device)
        if block is None:
            begin, end = markers(device)
            sys.exit(f"check_eds: README.md has no block {begin.strip()} ... {end.strip()}")
        if block != table:
            stale.append(diff(table, block, f"README.md ({device} table)"))
            begin, _ = markers(device)
            head, rest = new_readme.split(begin, 1)
            new_readme = head + begin + table + rest[len(block):]
        print(f"check_eds: {device}: {rel} and its README table checked")
    if stale and not a.update:
        sys.stdout.write("".join(stale))
        sys.exit("check_eds: the committed files differ from the tables; regenerate with\n"
                 "  scripts/check_eds.py --antsm build/host-release/sil/antsm --root . --update")
    if a.update and new_readme != readme:
        write_atomically(readme_path, new_readme)
    return 0


if __name__ == "__main__":
    sys.exit(main())
