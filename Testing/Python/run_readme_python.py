"""Runs the first Python block of docs/python.md (the Python page the README links to) as a user
would paste it (in an empty folder) and checks what it says it does: it prints the statistics and
writes wavelet.png.
    run_readme_python.py docs/python.md WORK_DIR
"""
import os
import re
import subprocess
import sys

page, work = sys.argv[1], sys.argv[2]
with open(page) as f:
    text = f.read()
block = re.search(r"^```python\n(.*?)^```", text, flags=re.S | re.M).group(1)
os.makedirs(work, exist_ok=True)
picture = os.path.join(work, "wavelet.png")
if os.path.exists(picture):
    os.remove(picture)
proc = subprocess.run([sys.executable, "-c", block], cwd=work, text=True,
                      stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
print(proc.stdout)
if proc.returncode != 0:
    sys.exit("the Python block of docs/python.md failed (exit code %d)" % proc.returncode)
if not re.search(r"slices per voxel, [1-9]\d* slices", proc.stdout):
    sys.exit("the block did not print its statistics")
if not os.path.getsize(picture) > 1000:
    sys.exit("the block did not write wavelet.png")
print("docs/python.md block: OK, %s (%d bytes)" % (picture, os.path.getsize(picture)))
