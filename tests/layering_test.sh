#!/usr/bin/env bash
# The layering of the sources (README, "What is here"): core <- estimators <- planners/pipeline <- bench, and the
# planners use the model in core/ (core/scaled_scene.h), never an estimator. Fails naming every include that
# runs against an arrow.
set -u
cd "$1" || exit 2
bad=0
check() {  # check FOLDER PATTERN: no file under FOLDER includes a header matching PATTERN
  local hits
  hits=$(grep -rnE "#include \"($2)/" "$1" --include=*.h --include=*.cc || true)
  if [ -n "$hits" ]; then
    echo "layering: $1/ must not include $2/:"
    echo "$hits"
    bad=1
  fi
}
check core 'estimators|planners|pipeline|bench'
check estimators 'planners|pipeline|bench'
check planners 'estimators|pipeline|bench'
check pipeline 'bench'
[ "$bad" -eq 0 ] && echo "layering: ok"
exit "$bad"
