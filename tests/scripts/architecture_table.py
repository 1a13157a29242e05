"""docs/architecture.md's module table against CMake: each module's "uses" column names exactly the
dcgplan modules its lib/src/<module>/CMakeLists.txt links (DEPENDS dcgplan::...), and every module
has a row. Prints each difference and exits 1 when there is one. Only the standard library.

Usage: architecture_table.py SOURCE_DIR
"""
import glob
import os
import re
import sys

source = sys.argv[1]
cmake = {}
for path in glob.glob(os.path.join(source, "lib", "src", "*", "CMakeLists.txt")):
    text = open(path, encoding="utf-8").read()
    match = re.search(r"dcgplan_module\((\w+)(.*?)\)\s*$", text, re.S | re.M)
    if not match:
        continue
    depends = re.search(r"DEPENDS(.*)", match.group(2), re.S)
    cmake[match.group(1)] = set(re.findall(r"dcgplan::(\w+)", depends.group(1) if depends else ""))

table = {}
for line in open(os.path.join(source, "docs", "architecture.md"), encoding="utf-8"):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) != 4 or not re.fullmatch(r"`\w+`", cells[0]):
        continue
    uses = re.sub(r"\([^)]*\)", "", cells[2])  # "geometry (the mesh reader)" -> "geometry"
    table[cells[0].strip("`")] = {u.split()[0] for u in uses.split(",") if u.strip() and u.strip() != "—"}

problems = []
for module in sorted(set(cmake) | set(table)):
    if module not in table:
        problems.append(f"{module}: in CMake, no row in docs/architecture.md")
    elif module not in cmake:
        problems.append(f"{module}: a row in docs/architecture.md, no module in lib/src")
    elif cmake[module] != table[module]:
        problems.append(f"{module}: CMake links {sorted(cmake[module])}, the table says {sorted(table[module])}")
print("\n".join(problems) if problems else f"architecture table: {len(cmake)} modules agree with CMake")
sys.exit(1 if problems else 0)
