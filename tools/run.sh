#!/usr/bin/env bash
# Main job: environment + `snakemake -j2` on config/config.yaml. Extra args go to snakemake
# (`tools/run.sh -n`, `tools/run.sh results/predict/arm2/lift/summary.parquet`).
# `tools/run.sh --report [FILE.html]` first brings the targets up to date (a report needs
# every file it shows), then writes the self-contained HTML report (default report.html).
# Published data are fetched first (predyn.data; README "Data").
set -euo pipefail
source "$(dirname "$0")/env.sh"
report="" rest=() configfiles=()
while [ $# -gt 0 ]; do
  case "$1" in
    --report=*) report=${1#--report=}; shift ;;
    --report)
      if [ $# -gt 1 ] && [[ "$2" == *.html || "$2" == *.zip ]]; then report=$2; shift 2; else report=report.html; shift; fi ;;
    # snakemake's --configfile takes several files: `--configfile X target` would read the
    # target as a config file. Keep X and any further *.yaml/*.yml/*.json, pass them last.
    --configfile | --configfiles)
      shift
      if [ $# -gt 0 ]; then configfiles+=("$1"); shift; fi
      while [ $# -gt 0 ] && [[ "$1" == *.yaml || "$1" == *.yml || "$1" == *.json ]]; do configfiles+=("$1"); shift; done ;;
    --configfile=* | --configfiles=*) configfiles+=("${1#*=}"); shift ;;
    *) rest+=("$1"); shift ;;
  esac
done
[ ${#configfiles[@]} -eq 0 ] || rest+=(--configfile "${configfiles[@]}")
# Published data (data/registry.yaml): fetched into the data directory and verified by hash
# before the workflow starts ($PREDYN_DATA_DIR, default the user cache; files from
# $PREDYN_DATA_MIRROR when set, else ../shared/data when it exists, else their sources). A
# failed fetch is reported (each file, its URL, where to put it by hand; the stages skipped)
# and the workflow runs what needs no data. The workflow gets the directory as data_dir.
if [ -z "${PREDYN_DATA_MIRROR:-}" ] && [ -d ../shared/data ]; then
  PREDYN_DATA_MIRROR="$(cd ../shared/data && pwd)"
  export PREDYN_DATA_MIRROR
fi
args=(${rest[@]+"${rest[@]}"})
if data_dir="$(python -m predyn.data path 2>/dev/null)"; then
  python -m predyn.data fetch --quiet ||
    echo "[predyn] data incomplete: the stages listed above are skipped; the rest runs" >&2
  export PREDYN_DATA_REPORTED=1 # the workflow does not list the skipped stages again
  # data_dir into the first --config (a later data_dir=... of the caller wins), or a new one
  args=() placed=0
  for a in ${rest[@]+"${rest[@]}"}; do
    args+=("$a")
    if [ "$placed" = 0 ] && { [ "$a" = "--config" ] || [ "$a" = "-C" ]; }; then
      args+=("data_dir=$data_dir")
      placed=1
    fi
  done
  [ "$placed" = 1 ] || args+=(--config "data_dir=$data_dir")
else
  echo "[predyn] data: predyn.data does not run here ($(command -v python)): no fetch, data_dir from the config" >&2
fi
if [ -n "$report" ]; then
  snakemake -j2 "${args[@]}"
  exec snakemake -j2 --report "$report" "${args[@]}"
fi
exec snakemake -j2 "${args[@]}"
