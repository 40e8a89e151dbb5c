#!/usr/bin/env bash
# Corpus run: `vorotet info` on every mesh of a directory, and `vorotet offset --distance 1%` on
# the small ones, each under a time limit, recording exit code, wall time, peak memory and the
# last stderr line; checks that a failed command leaves no file behind.
#
# Usage: scripts/corpus.sh DATA_DIR OUT_DIR [options]
#   --vorotet PATH          the program (default: build/apps/vorotet)
#   --timeout S             per-command time limit in seconds (default 60)
#   --offset-below N        offset only meshes with fewer than N triangles (default 20000)
#   --offset-budget S       stop starting offsets once their wall times add up to S (default 900)
#   --no-offset             info only
#
# Meshes are taken in name order for `info` and in (triangles, name) order for `offset`, so two
# runs on the same machine run the same commands. `info` runs with the self-intersection check;
# a mesh where it hits the time limit is rerun with `--no-self-intersections`, and the table says
# so. Each offset writes into its own directory OUT_DIR/offset/NAME/, which must be empty after a
# failure. Each offset that succeeds is validated by `vorotet info` on its output (closed,
# manifold, consistently oriented, no self-intersecting pair).
#
# Writes OUT_DIR/info.tsv, OUT_DIR/offset.tsv (one row per command: name, triangles, exit code,
# wall seconds, peak RSS in KiB, the flags used, the last stderr line), OUT_DIR/info/NAME.json,
# OUT_DIR/log/*.err, and OUT_DIR/summary.md (the tables of docs/RELIABILITY.md, "Corpus run").
# Exit code 0 when no command crashed (signal, exit 1), hung (time limit) or left a file behind
# after failing; 1 otherwise.
set -u

usage() {
  sed -n '2,/^$/s/^# \{0,1\}//p' "$0" >&2
  exit 2
}

[[ $# -ge 2 ]] || usage
data="$1"
out="$2"
shift 2
vorotet="build/apps/vorotet"
limit=60
offset_below=20000
offset_budget=900
do_offset=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vorotet) vorotet="$2"; shift 2 ;;
    --timeout) limit="$2"; shift 2 ;;
    --offset-below) offset_below="$2"; shift 2 ;;
    --offset-budget) offset_budget="$2"; shift 2 ;;
    --no-offset) do_offset=0; shift ;;
    *) usage ;;
  esac
done
[[ -x "$vorotet" ]] || { echo "corpus.sh: $vorotet is not an executable" >&2; exit 2; }
[[ -d "$data" ]] || { echo "corpus.sh: $data is not a directory" >&2; exit 2; }
vorotet="$(cd "$(dirname "$vorotet")" && pwd)/$(basename "$vorotet")"
mkdir -p "$out/info" "$out/offset" "$out/log" "$out/check"
out="$(cd "$out" && pwd)"

# run TAG LIMIT ARGS...: runs `vorotet ARGS` under `timeout LIMIT` and `/usr/bin/time`; sets
# code (124: time limit, 128+N: signal N), wall (s), rss (KiB), msg (last stderr line).
run() {
  local tag="$1" lim="$2"
  shift 2
  local tf="$out/log/$tag.time" ef="$out/log/$tag.err"
  /usr/bin/time -f '%e %M' -o "$tf" timeout -k 5 "$lim" "$vorotet" "$@" >"$out/log/$tag.out" 2>"$ef"
  code=$?
  read -r wall rss <"$tf" || { wall=?; rss=?; }
  # A signal-killed child makes /usr/bin/time write "Command terminated by signal N" first.
  if grep -q '^Command ' "$tf"; then read -r wall rss < <(grep -v '^Command ' "$tf"); fi
  msg="$(grep -v '^$' "$ef" | tail -n 1 | tr '\t' ' ')"
}

# summarize_info JSON: triangles, defects (one phrase) and sign method of `info --json`'s output.
summarize_info() {
  python3 - "$1" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
x = d["defects"]
r = d["read"]
parts = []
def item(n, what):
    if n: parts.append(f"{n} {what}")
item(r["welded_vertices"], "welded vertices")
item(r["unreferenced_vertices"], "unreferenced vertices")
item(r["polygons_triangulated"], "polygons triangulated")
item(x["degenerate_faces"], "degenerate faces")
item(x["duplicate_faces"], "duplicate faces")
item(x["boundary_edges"], "boundary edges")
item(x["non_manifold_edges"], "non-manifold edges")
item(x["non_manifold_vertices"], "non-manifold vertices")
item(x["inconsistent_edges"], "inconsistent edges")
if x["self_intersections_checked"]:
    item(x["self_intersecting_pairs"], "self-intersecting pairs")
else:
    parts.append("self-intersections not checked")
if x["components"] > 1:
    parts.append(f"{x['components']} components")
print(d["triangles"], "; ".join(parts) if parts else "none", x["sign_method"], sep="\t")
EOF
}

bad=0
printf 'name\ttriangles\tcode\twall_s\trss_kib\tflags\tdefects\tsign\tmessage\n' >"$out/info.tsv"
declare -A tri
for f in "$data"/*.off "$data"/*.obj "$data"/*.stl "$data"/*.ply; do
  [[ -f "$f" ]] || continue
  name="$(basename "$f")"
  flags=""
  run "info.$name" "$limit" info "$f" --json
  if [[ $code -eq 124 ]]; then
    echo "info $name: over ${limit} s with the self-intersection check; rerun without" >&2
    flags="--no-self-intersections"
    run "info.$name" "$limit" info "$f" --json --no-self-intersections
  fi
  defects="-"; sign="-"; tri[$name]=""
  if [[ $code -eq 0 ]]; then
    cp "$out/log/info.$name.out" "$out/info/$name.json"
    IFS=$'\t' read -r tri[$name] defects sign < <(summarize_info "$out/info/$name.json")
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "${tri[$name]}" "$code" "$wall" "$rss" \
    "$flags" "$defects" "$sign" "$msg" >>"$out/info.tsv"
  echo "info $name: exit $code, ${wall} s, ${rss} KiB ${flags}" >&2
  [[ $code -eq 1 || $code -eq 124 || $code -ge 128 ]] && bad=1
done

printf 'name\ttriangles\tcode\twall_s\trss_kib\tleft\tcheck\tmessage\n' >"$out/offset.tsv"
if [[ $do_offset -eq 1 ]]; then
  spent=0
  while IFS=$'\t' read -r t name; do
    if (( $(printf '%.0f' "$spent") >= offset_budget )); then
      echo "offset: budget of ${offset_budget} s spent; $name and larger not run" >&2
      printf '%s\t%s\tskipped\t\t\t\t\tbudget spent\n' "$name" "$t" >>"$out/offset.tsv"
      continue
    fi
    dir="$out/offset/$name"
    rm -rf "$dir"
    mkdir -p "$dir"
    run "offset.$name" "$limit" offset "$data/$name" --distance 1% -q -o "$dir/offset.ply"
    spent="$(python3 -c "print($spent + ${wall/\?/0})")"
    off_wall=$wall off_rss=$rss
    left="-"
    check="-"
    if [[ $code -ne 0 ]]; then
      left="$(ls -A "$dir" | tr '\n' ' ')"
      [[ -n "$left" ]] && bad=1
      left="${left:--}"
    else
      off_code=$code off_msg="$msg"
      run "check.$name" "$limit" info "$dir/offset.ply" --json
      if [[ $code -eq 0 ]]; then
        cp "$out/log/check.$name.out" "$out/check/$name.json"
        check="$(python3 -c "
import json, sys
x = json.load(open(sys.argv[1]))['defects']
ok = x['closed'] and x['manifold'] and x['consistently_oriented'] and x['self_intersections_checked'] and x['self_intersecting_pairs'] == 0 and x['degenerate_faces'] == 0
print('valid' if ok else 'INVALID')" "$out/check/$name.json")"
      else
        check="info exit $code"
      fi
      [[ $check == valid ]] || bad=1
      spent="$(python3 -c "print($spent + ${wall/\?/0})")"
      code=$off_code msg="$off_msg"
    fi
    wall=$off_wall rss=$off_rss
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$t" "$code" "$wall" "$rss" "$left" \
      "$check" "$msg" >>"$out/offset.tsv"
    echo "offset $name: exit $code, ${wall} s, ${rss} KiB, left: $left, output: $check" >&2
    [[ $code -eq 1 || $code -eq 124 || $code -ge 128 ]] && bad=1
  done < <(awk -F'\t' -v n="$offset_below" 'NR > 1 && $2 != "" && $2 < n { print $2 "\t" $1 }' \
             "$out/info.tsv" | sort -t$'\t' -k1,1n -k2,2)
fi

python3 - "$out" "$limit" >"$out/summary.md" <<'EOF'
import csv, sys
out, limit = sys.argv[1], sys.argv[2]
def rows(name):
    with open(f"{out}/{name}") as f:
        return list(csv.DictReader(f, delimiter="\t"))
def outcome(code):
    if code == "skipped": return "not run (budget)"
    c = int(code)
    if c == 0: return "ok"
    if c == 2: return "user error (exit 2)"
    if c == 3: return "output error (exit 3)"
    if c == 1 or c >= 128: return "crash (exit 1, signal)"
    if c == 124: return f"time limit ({limit} s)"
    return f"exit {c}"
def klass(r):  # an offset's exit 0 counts as ok only when its output reads back valid
    o = outcome(r["code"])
    if o == "ok" and r.get("check", "valid") != "valid": return "invalid output"
    return o
info, off = rows("info.tsv"), rows("offset.tsv")
classes = ["ok", "invalid output", "user error (exit 2)", "output error (exit 3)",
           "crash (exit 1, signal)", f"time limit ({limit} s)", "not run (budget)"]
for r in info + off:
    if klass(r) not in classes: classes.append(klass(r))
print("| outcome | info | offset 1% |")
print("|---|---|---|")
for c in classes:
    a = sum(klass(r) == c for r in info)
    b = sum(klass(r) == c for r in off)
    print(f"| {c} | {a} | {b} |")
left = sum(r["left"] not in ("-", "") for r in off)
print(f"| file left behind after a failure | 0 | {left} |")
print(f"| meshes | {len(info)} | {len(off)} |")
print()
print("| mesh | triangles | defects (`info`) | info | offset 1% | message |")
print("|---|---|---|---|---|---|")
offby = {r["name"]: r for r in off}
for r in info:
    o = offby.get(r["name"])
    plain = (r["code"] == "0" and r["defects"] == "none" and not r["flags"]
             and (o is None or o["code"] == "skipped" or klass(o) == "ok"))
    if plain: continue
    icell = outcome(r["code"]) + (f", {r['flags']}" if r["flags"] else "")
    if r["code"] == "0": icell += f" ({float(r['wall_s']):.1f} s)"
    ocell, msg = "not run", r["message"] if r["code"] != "0" else ""
    if o is not None:
        ocell = klass(o)
        if o["code"] not in ("0", "skipped"):
            msg = o["message"]
            if o["left"] != "-": ocell += f", left {o['left'].strip()}"
        elif o["code"] == "0":
            ocell += f" ({float(o['wall_s']):.1f} s, output {o['check']})"
    print(f"| {r['name']} | {r['triangles'] or '-'} | {r['defects']} | {icell} | {ocell} | "
          f"{msg.replace('|', '/')} |")
EOF
echo "corpus.sh: $out/summary.md" >&2
exit $bad
