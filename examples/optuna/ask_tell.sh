#!/usr/bin/env bash
# Adaptive hyperparameter search with Optuna's ask/tell command line driving `ftma train`:
# no Python linking, any sampler Optuna has (TPE here), a study in SQLite that several
# machines can share. Each trial: `optuna ask` prints {"number": N, "params": {...}} with
# dotted ftma config keys, `ftma train --params-json` takes it as it is, and the objective
# (the evaluation's mean discounted return, higher is better) goes back with `optuna tell`.
#
#   pip install optuna                        # 5.x; any Python
#   FTMA=target/release/ftma TRIALS=20 examples/optuna/ask_tell.sh
#
# Settings (environment): STUDY, STORAGE (default sqlite:///runs/optuna/<study>.db), TRIALS
# (default 10), CONFIG (default configs/smoke.toml), FTMA (default ftma), OPTUNA (default
# optuna), PYTHON (default python3). A trial whose training fails is told as failed.
set -euo pipefail
STUDY=${STUDY:-ftma-smoke-lr-lambda}
mkdir -p runs/optuna
STORAGE=${STORAGE:-sqlite:///runs/optuna/$STUDY.db}
TRIALS=${TRIALS:-10}
CONFIG=${CONFIG:-configs/smoke.toml}
FTMA=${FTMA:-ftma}
OPTUNA=${OPTUNA:-optuna}
PYTHON=${PYTHON:-python3}
# The search space in Optuna's distribution JSON, keyed by ftma config keys.
SPACE='{
  "network.learning_rate": {"name": "FloatDistribution", "attributes": {"low": 0.0001, "high": 0.01, "log": true}},
  "learning.lambda": {"name": "FloatDistribution", "attributes": {"low": 0.3, "high": 0.9}}
}'

json_field() { "$PYTHON" -c 'import json, sys; v = json.load(sys.stdin)[sys.argv[1]]; print("" if v is None else v)' "$1"; }

"$OPTUNA" create-study --study-name "$STUDY" --storage "$STORAGE" --direction maximize --skip-if-exists >/dev/null
for _ in $(seq "$TRIALS"); do
  trial=$("$OPTUNA" ask --study-name "$STUDY" --storage "$STORAGE" --sampler TPESampler --search-space "$SPACE" 2>/dev/null)
  number=$(json_field number <<<"$trial")
  out="runs/optuna/$STUDY/trial-$number"
  if summary=$("$FTMA" train --config "$CONFIG" --params-json "$trial" --out "$out" --json); then
    value=$(json_field eval_return_mean <<<"$summary")
  else
    value=""
  fi
  if [ -n "$value" ]; then
    "$OPTUNA" tell --study-name "$STUDY" --storage "$STORAGE" --trial-number "$number" --values "$value" 2>/dev/null
    echo "trial $number: eval return $value ($out)"
  else
    "$OPTUNA" tell --study-name "$STUDY" --storage "$STORAGE" --trial-number "$number" --state fail 2>/dev/null
    echo "trial $number: failed ($out)"
  fi
done
"$OPTUNA" best-trial --study-name "$STUDY" --storage "$STORAGE" 2>/dev/null
