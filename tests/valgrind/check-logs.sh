#!/bin/sh
# check-logs.sh DIR: fail if any valgrind log in DIR is non-empty (valgrind
# -q writes nothing for a process without errors or leaks); print them.
set -eu
dir=$1
n=$(find "$dir" -name '*.log' | wc -l)
bad=$(find "$dir" -name '*.log' -size +0c | sort)
if [ -n "$bad" ]; then
    for f in $bad; do
        echo "== $f"
        head -60 "$f"
    done
    echo "valgrind: $(echo "$bad" | wc -l) of $n processes reported memory errors or leaks" >&2
    exit 1
fi
echo "valgrind: $n processes, 0 errors, 0 leaks"
