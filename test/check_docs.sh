#!/usr/bin/env bash
# The manual stays true to the code and to itself:
# - every option `mlsurf reconstruct --help` lists is described in
#   doc/parameters.md;
# - every relative link of README.md and doc/*.md names a file that exists,
#   and every #anchor a heading of that file;
# - every picture in doc/images is used by a page and made by scripts/pictures;
# - no page, header, source or test speaks the work log's words: its sittings
#   or its issue numbers (the history is CHANGES.md's and git's).
#
#   test/check_docs.sh MLSURF SOURCE_DIR
set -uo pipefail
mlsurf=$1
root=$2
cd "$root" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# Options.
options=$("$mlsurf" reconstruct --help | grep -oE '^  (-o, )?--[a-z][a-z-]*' | grep -oE -- '--[a-z-]+' | sort -u)
[ -n "$options" ] || fail "no options read from mlsurf reconstruct --help"
for option in $options; do
  grep -qF -- "\`$option" doc/parameters.md || fail "doc/parameters.md does not describe $option"
done

# Links and anchors. A GitHub anchor is the heading in lower case, without
# punctuation but hyphens and underscores, spaces turned to hyphens.
anchors() { grep -E '^#+ ' "$1" | sed -E 's/^#+ //' | tr 'A-Z' 'a-z' | sed -E 's/[^a-z0-9 _-]//g; s/ /-/g'; }
for page in README.md doc/*.md; do
  dir=$(dirname "$page")
  while read -r target; do
    case $target in http*|mailto:*) continue ;; esac
    file=${target%%#*} anchor=
    [ "$file" != "$target" ] && anchor=${target#*#}
    path=$dir/$file
    [ -z "$file" ] && path=$page
    [ -e "$path" ] || { fail "$page links to $target: no such file"; continue; }
    if [ -n "$anchor" ]; then
      anchors "$path" | grep -qxF -- "$anchor" || fail "$page links to $target: no such heading in $path"
    fi
  done < <(grep -oE '\]\([^)]+\)' "$page" | sed -E 's/^\]\(//; s/\)$//')
done

# Pictures. scripts/pictures names each one, or its stem in a loop
# ("$f-mls-poisson.png" over the assignment files, "bunny-view$v.png").
made_by_script() {
  local stem=${1%.png}
  grep -qF -- "$stem" scripts/pictures && return 0
  case $stem in
    *-mls-poisson) grep -qE "for f in .*\b${stem%-mls-poisson}\b" scripts/pictures ;;
    bunny-view[1-4]) grep -qF 'bunny-view$v' scripts/pictures ;;
    *) return 1 ;;
  esac
}
for picture in doc/images/*.png; do
  name=$(basename "$picture")
  grep -qF "images/$name" README.md doc/*.md || fail "$picture is used by no page"
  made_by_script "$name" || fail "$picture is not made by scripts/pictures"
done

# Work-log words.
hits=$(grep -rniwE 'se[s]sions?' README.md doc include src test examples --include='*.md' --include='*.h' \
  --include='*.cpp' --include='*.sh' --include='*.txt' | grep -v '^test/check_docs.sh' || true)
[ -z "$hits" ] || fail "work-log words:"$'\n'"$hits"
hits=$(grep -rnE '\b[Ii]ssue #?[0-9]+' README.md doc include src test examples | grep -v '^test/check_docs.sh' || true)
[ -z "$hits" ] || fail "issue numbers:"$'\n'"$hits"

[ "$failures" = 0 ] && echo "the manual is consistent" || { echo "$failures failures"; exit 1; }
