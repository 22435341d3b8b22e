#!/usr/bin/env bash
# Checks that code, tests, docs and scripts speak of the project as it is: no references to the
# periods of work that made it, to issue numbers, to the builds or people that shared the machine,
# and no before/after narratives ("was X, now Y", "X s -> Y s"). History belongs in git log and,
# for users, in CHANGELOG.md by release. Prints every offending line with the rule it breaks and
# exits 1 if there is one; ctest runs it as the fast test scripts/check_wording
# (tests/CMakeLists.txt).
#   bash scripts/check-wording.sh [repository root]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
paths=(lib tools tests docs scripts README.md CHANGELOG.md)
existing=()
for p in "${paths[@]}"; do [ -e "$p" ] && existing+=("$p"); done

# Each rule: an extended regex (matched case-insensitively, per line) and what it forbids.
rules=(
  # An ordinal or relative period of work: an ordinal or "earlier", "this", "that" before the
  # word session, or an ordinal with 's ("the seventh's changes"). A user's recording session
  # ("a 20-sample session", "the spread session") has no such word before it and is fine.
  '\b(first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|previous|earlier|later|last|next|this|that|same)[ -]sessions?\b|a period of work'
  '\b(third|fourth|fifth|sixth|seventh|eighth|ninth|tenth)'"'"'s\b'
  '\bsessions? (ago|before|earlier|later)\b|\bsince the (first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth)\b'
  # Issue numbers and the issue as a period of work: the word issue followed by a number (with a
  # space, a dash or #), "the issue's bar", "a later issue". Upstream bug references name their project ("OpenCV #24871").
  '\bissues?[ -]?#?[0-9]+'
  '\b(the|this|that|a|our|later|earlier|previous|next|foundation) issues?('"'"'s)?\b'
  # Who or what shared the machine or made the change.
  '\bagents?\b|\bother (engineers?|builds?|branches)\b|\b(shared|sharing) the machine\b|\bload [0-9.-]+ from\b'
  '\b(local |on )?branch [`'"'"'"]?[a-z0-9]+-[a-z0-9-]+|\bcommits? (after )?[0-9a-f]{7,40}\b|\bat this commit\b'
  # Before/after narratives: "(was 368433 ms)", "was 2.249, now 2.098", "1.37 s -> 0.64 s",
  # "the former test", "the \"before\" numbers".
  '\bwas [-+]?[0-9][0-9.,]*( ?(ms|s|mm|deg|px|%|x|MB|GB|CPU-s))?\b.*\bnow\b|\(was [-+]?[0-9]|\bit was [0-9]'
  '[0-9][0-9.]* ?(ms|s|mm|deg|px|%|x|MB|GB|CPU-s)? ?(->|→) ?[0-9][0-9.]* ?(ms|s|mm|deg|px|%|x|MB|GB|CPU-s)?\b'
  '\bformer\b|"before" numbers|\bbefore (this|the) (change|fix|rewrite|split)\b|\bafter (this|the) (change|fix|rewrite|split)\b'
)

# Lines that match a rule but do not tell the project's history (each is a mapping of values,
# not a before/after): keep this list short and say why for each.
allowed=(
  # An image resized: a size maps to a size.
  '[0-9]+x[0-9]+ -> [0-9]+x[0-9]+'
  # A board axis: from corner 0 to corner 1.
  'corner 0 -> 1'
  # Value conversions and roundings in test comments: a value maps to its converted value.
  '0\.\.255 -> 0\.\.65535|114\.75 -> 115|131\.2 -> 131'
)

self=scripts/check-wording.sh
found=0
for rule in "${rules[@]}"; do
  hits=$(grep -rnIiE -- "$rule" "${existing[@]}" 2>/dev/null | grep -v "^$self:" || true)
  for a in "${allowed[@]}"; do
    [ -n "$hits" ] && hits=$(printf '%s\n' "$hits" | grep -vE -- "$a" || true)
  done
  if [ -n "$hits" ]; then
    found=1
    printf 'check-wording: lines matching /%s/:\n%s\n\n' "$rule" "$hits"
  fi
done
if [ $found = 1 ]; then
  echo "check-wording: the lines above describe how the project was made, not what it is:" >&2
  echo "  say what the code does now, and why (history goes to git log and CHANGELOG.md)" >&2
  exit 1
fi
echo "check-wording: no history narrative in ${existing[*]}"
