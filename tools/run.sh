#!/usr/bin/env bash
# Main job: environment + `snakemake -j2` on config/config.yaml. Extra args go to snakemake
# (`tools/run.sh -n`, `tools/run.sh results/predict/arm2/lift/summary.parquet`).
# `tools/run.sh --report [FILE.html]` first brings the targets up to date (a report needs
# every file it shows), then writes the self-contained HTML report (default report.html).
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
if [ -n "$report" ]; then
  snakemake -j2 "${rest[@]}"
  exec snakemake -j2 --report "$report" "${rest[@]}"
fi
exec snakemake -j2 "${rest[@]}"
